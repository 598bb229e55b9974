"""Benchmarks behind ``tiler bench <name>``: one module each, with ``measure(**options) -> dict``
(plain keyword arguments, no argparse) and ``report(result) -> str`` (the printed table)."""
