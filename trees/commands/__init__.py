"""Handlers of the `rgc` subcommands that are not built into trees.cli itself."""
