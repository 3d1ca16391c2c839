"""A real cell: the Franka arm and hand on pylibfranka, a RealSense camera on pyrealsense2.

Implements the ``Robot``, ``Gripper`` and ``Camera`` protocols of ``control.interfaces`` and
``perception.interfaces``. Imports ``control`` and ``perception`` (interfaces and shared math)
only, never ``sim``. Its dependencies are the optional extra ``rgc[franka]``.
"""
