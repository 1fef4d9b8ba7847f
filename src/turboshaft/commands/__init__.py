"""Implementations of the ``turboshaft`` subcommands (argument parsing and output only)."""
