"""The run report of DESIGN.md as typed values, and its JSON.

``RunReport.to_json()`` is the file ``rgc run --report`` writes and each entry of a bench's
``results.json``: seed, tree, status, simulated and wall time, the board's true and estimated
pose with their errors, the judge's view, every skill node's record and the failure.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from control.pose import pose_json
from control.transforms import rotation_angle
from skills.context import SkillRecord

Status = Literal["SUCCESS", "FAILURE"]


@dataclass(frozen=True)
class Failure:
    """Why a run failed: the skill (tree node) where it did, and the reason it gave."""

    skill: str
    reason: str


@dataclass(frozen=True)
class MethodEstimate:
    """One Board Detector method's ``base_T_board`` on the run's first frame, or why it found
    none (rgc.method_comparison)."""

    pose: NDArray[np.float64] | None
    failure: str | None = None


@dataclass(frozen=True)
class BoardReport:
    """The board's true pose (simulation only) against the run's estimate, ``base_T_board``:
    the last one (after every refinement), the camera's alone (the first), and each update
    in between (``updates``: who wrote it, when, the pose); and ``methods``: every detector
    method's estimate on the frame of the run's first detection (for Table I only)."""

    true_pose: NDArray[np.float64] | None = None
    estimated_pose: NDArray[np.float64] | None = None
    vision_pose: NDArray[np.float64] | None = None
    updates: tuple[BoardUpdate, ...] = ()
    methods: dict[str, MethodEstimate] = field(default_factory=dict)

    def method_error(self, method: str) -> tuple[float | None, float | None]:
        """``method``'s translation (mm) and rotation (deg) error; None where it has none."""
        m = self.methods.get(method)
        return self._error(None if m is None else m.pose)

    def _error(self, T: NDArray[np.float64] | None) -> tuple[float | None, float | None]:
        if self.true_pose is None or T is None:
            return None, None
        R = T[:3, :3].T @ self.true_pose[:3, :3]
        return (
            float(np.linalg.norm(T[:3, 3] - self.true_pose[:3, 3]) * 1e3),
            float(np.degrees(rotation_angle(R))),
        )

    @property
    def trans_error_mm(self) -> float | None:
        return self._error(self.estimated_pose)[0]

    @property
    def rot_error_deg(self) -> float | None:
        return self._error(self.estimated_pose)[1]

    @property
    def vision_trans_error_mm(self) -> float | None:
        return self._error(self.vision_pose)[0]

    @property
    def vision_rot_error_deg(self) -> float | None:
        return self._error(self.vision_pose)[1]

    def to_json(self) -> dict[str, Any]:
        def pose(T: NDArray[np.float64] | None) -> dict[str, Any] | None:
            return None if T is None else pose_json(T)

        def update(u: BoardUpdate) -> dict[str, Any]:
            trans, rot = self._error(u.pose)
            return {"who": u.who, "t": u.t, "pose": pose(u.pose), "trans_error_mm": trans,
                    "rot_error_deg": rot}  # fmt: skip

        return {
            "true_pose": pose(self.true_pose),
            "estimated_pose": pose(self.estimated_pose),
            "trans_error_mm": self.trans_error_mm,
            "rot_error_deg": self.rot_error_deg,
            "vision": {
                "pose": pose(self.vision_pose),
                "trans_error_mm": self.vision_trans_error_mm,
                "rot_error_deg": self.vision_rot_error_deg,
            },
            "updates": [update(u) for u in self.updates],
            "methods": {
                name: {
                    "pose": pose(m.pose),
                    "trans_error_mm": self.method_error(name)[0],
                    "rot_error_deg": self.method_error(name)[1],
                    "failure": m.failure,
                }
                for name, m in self.methods.items()
            },
        }


@dataclass(frozen=True)
class BoardUpdate:
    """One estimate of the board a skill wrote (``board_pose``): who, at the robot's time t."""

    who: str
    t: float
    pose: NDArray[np.float64]


@dataclass(frozen=True)
class ComputeCall:
    """One computation a skill waited for: ``what`` (detection, ik, planning) by ``who`` at the
    robot's time ``t``, taking ``seconds`` of wall time."""

    who: str
    t: float
    what: str
    seconds: float


@dataclass(frozen=True)
class ComputeReport:
    """The wall time the skills spent computing in a run, call by call."""

    calls: tuple[ComputeCall, ...] = ()

    @property
    def total_s(self) -> float:
        return sum(c.seconds for c in self.calls)

    def by_kind(self) -> dict[str, float]:
        out: dict[str, float] = {}
        for c in self.calls:
            out[c.what] = out.get(c.what, 0.0) + c.seconds
        return out

    def to_json(self) -> dict[str, Any]:
        kinds = self.by_kind()
        return {
            **{f"{what}_s": kinds.get(what, 0.0) for what in ("detection", "ik", "planning")},
            "calls": len(self.calls),
        }


@dataclass(frozen=True)
class JudgeReport:
    """What the board's firmware saw (DESIGN.md's ``judge`` section).

    Attributes:
        started, stopped: the trial clock started (blue button, plug and key home), stopped
            (all tasks latched, then the red button).
        timed_out: the trial ran past the firmware's limit.
        trial_time_s: from start to stop, or to now while it runs; None before the start.
        points: the firmware's score.
        events: each event's simulated time when it latched, or None.
        batteries_out: when each cell left its cradle, or None.
        effective_trial_time_s: the trial time plus the wall time the skills computed during
            the trial (detection, IK, planning happen at frozen simulated time; a real cell
            would wait for them); None without a trial time.
    """

    started: bool = False
    stopped: bool = False
    timed_out: bool = False
    trial_time_s: float | None = None
    points: int = 0
    events: dict[str, float | None] = field(default_factory=dict)
    batteries_out: dict[str, float | None] = field(default_factory=dict)
    effective_trial_time_s: float | None = None

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> JudgeReport:
        return cls(**data)

    def with_compute(self, compute: ComputeReport) -> JudgeReport:
        """This report with its effective trial time: the compute spent from the trial's
        start to its stop (to now while it runs) added to the trial time."""
        start = self.events.get("start_button")
        if self.trial_time_s is None or start is None:
            return self
        stop = start + self.trial_time_s
        spent = sum(c.seconds for c in compute.calls if start <= c.t <= stop)
        return dataclasses.replace(self, effective_trial_time_s=self.trial_time_s + spent)

    def to_json(self) -> dict[str, Any]:
        return {
            "started": self.started,
            "stopped": self.stopped,
            "timed_out": self.timed_out,
            "trial_time_s": self.trial_time_s,
            "points": self.points,
            "events": dict(self.events),
            "batteries_out": dict(self.batteries_out),
            "effective_trial_time_s": self.effective_trial_time_s,
        }

    def summary(self) -> str:
        """One phrase for a run's last line: points and the trial's time, or why it has none."""
        if not self.started:
            return f"judge {self.points} points, trial not started"
        if self.timed_out:
            return f"judge {self.points} points, trial timed out"
        if not self.stopped:
            running = f"{self.trial_time_s:.1f} s"
            return f"judge {self.points} points, trial not stopped (running for {running})"
        return f"judge {self.points} points, trial time {self.trial_time_s:.1f} s"


@dataclass(frozen=True)
class RunReport:
    """One run of a tree (DESIGN.md, "rgc run --report").

    Attributes:
        seed: the world's seed.
        tree: the tree file, resolved.
        status: the root's outcome.
        sim_time_s: simulated time at the end (None: the run crashed before it had a world).
        wall_time_s: wall time of the whole run, world construction included.
        board: the board's true and estimated pose.
        judge: what the board's firmware saw.
        skills: each skill node's record, in the order the nodes were built.
        failure: where and why the run failed; None when it succeeded.
        compute: the wall time the skills spent in detection, IK and planning.
        profile: the fault profile's name and the values this seed drew.
        placement: how the board was put (``sim.placement.run_placement``: ``random``,
            ``taught``, or ``replaced`` with the person's error this seed drew); None where
            unknown (a real cell, a run that crashed before it had a world).
        commit: the source commit that ran (``-dirty`` with uncommitted changes), or None.
        traceback: a crash outside the tree, for the bench's failure list, or None.
    """

    seed: int
    tree: str
    status: Status
    sim_time_s: float | None
    wall_time_s: float
    board: BoardReport
    judge: JudgeReport
    skills: list[SkillRecord]
    failure: Failure | None
    compute: ComputeReport = field(default_factory=ComputeReport)
    profile: dict[str, Any] = field(default_factory=lambda: {"name": "shipped", "values": {}})
    placement: dict[str, Any] | None = None
    commit: str | None = None
    traceback: str | None = None

    @property
    def succeeded(self) -> bool:
        return self.status == "SUCCESS"

    def with_profile(self, name: str, values: dict[str, Any]) -> RunReport:
        return dataclasses.replace(self, profile={"name": name, "values": values})

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "seed": self.seed,
            "tree": self.tree,
            "status": self.status,
            "sim_time_s": self.sim_time_s,
            "wall_time_s": self.wall_time_s,
            "board": self.board.to_json(),
            "judge": self.judge.to_json(),
            "skills": [dataclasses.asdict(r) for r in self.skills],
            "failure": None if self.failure is None else dataclasses.asdict(self.failure),
            "compute_time_s": self.compute.total_s,
            "compute": self.compute.to_json(),
            "profile": self.profile,
            "placement": self.placement,
            "commit": self.commit,
        }
        if self.traceback is not None:
            out["traceback"] = self.traceback
        return out

    def summary(self) -> str:
        """The run's last line on the terminal."""
        sim = "-" if self.sim_time_s is None else f"{self.sim_time_s:.1f} s"
        failure = self.failure
        return (
            f"{self.status}: seed {self.seed}, sim {sim}, wall {self.wall_time_s:.1f} s, "
            + self.judge.summary()
            + (
                ""
                if self.judge.effective_trial_time_s is None
                else f" ({self.judge.effective_trial_time_s:.1f} s with compute)"
            )
            + ("" if failure is None else f"; failed in {failure.skill}: {failure.reason}")
        )
