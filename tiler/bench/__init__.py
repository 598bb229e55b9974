"""Benchmarks behind ``tiler bench <name>``: one module each, with ``register(subparsers)``."""
