"""MuJoCo simulation of the Franka Panda and the Robothon 2021 task board.

Importing this package selects EGL for MuJoCo's offscreen rendering (it works on the CPU here),
unless the user chose a backend with MUJOCO_GL already. It must run before mujoco is imported,
so every module of rgc that imports mujoco lives in this package.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
