"""The sequencer: YAML behavior trees, their loader, the runner and the `rgc` command."""
