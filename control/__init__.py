"""Behavioral control: robot model, observers, PCAC, trajectories, IK and planning.

Works on plain state through the Robot interface; never imports mujoco.
"""
