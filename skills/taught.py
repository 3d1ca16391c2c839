"""The app baseline's localization, which is none: the board pose it was taught at.

A Franka Desk app (the paper's Table II "App" row) replays waypoints taught at one fixed board
pose; it never looks for the board. ``TaughtBoard`` gives the tree that knowledge in the form
the motions read, ``board_pose`` = the taught ``base_T_board`` of configs/app_baseline.yaml, so
that each task pose is the taught board pose composed with the board's geometry (eq. (1) with
the camera's factors replaced by a constant). It writes no ``board_belief``: without one, the
insertions search their fixed largest radius, as a Desk insertion block's search pattern is
fixed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from py_trees.common import Status
from py_trees.ports import PortInformation

from skills.base import Skill, SkillParams, timeout_field
from skills.registry import register


@dataclass(frozen=True)
class TaughtBoardParams(SkillParams):
    timeout_s: float = timeout_field(1.0)


@register
class TaughtBoard(Skill):
    """Write the board pose the app was taught at (configs/app_baseline.yaml's ``taught``)
    to ``board_pose``; it succeeds at once and senses nothing."""

    Params = TaughtBoardParams
    summary = "the board pose taught at setup (configs/app_baseline.yaml) -> board_pose"
    INPUT_PORTS = {}
    OUTPUT_PORTS = {
        "board_pose": PortInformation(
            data_type=np.ndarray, description="base_T_board, 4x4: the taught pose"
        )
    }

    def step(self) -> Status:
        taught = self.ctx.app.taught
        self.output("board_pose", taught.base_T_board)
        self.feedback_message = f"taught board at {list(taught.xyz)} m, yaw {taught.yaw_deg:g} deg"
        return Status.SUCCESS
