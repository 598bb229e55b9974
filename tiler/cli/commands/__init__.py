"""One module per ``tiler`` subcommand, each with ``register(subparsers)``."""
