"""Test-wide setup: ``sim`` chooses MuJoCo's GL backend before any test imports mujoco."""

import sim  # noqa: F401
