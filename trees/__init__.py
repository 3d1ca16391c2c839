"""The sequencer: YAML behavior trees, their loader, the runner and the `rgc` command."""

import sim  # noqa: F401  (chooses MuJoCo's GL backend before anything here imports mujoco)
