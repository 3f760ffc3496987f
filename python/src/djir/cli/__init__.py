"""The ``djir`` command line (one module per group of subcommands)."""
