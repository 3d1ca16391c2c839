"""Record a run for the rerun viewer: the robot and board in 3-D, the wrist camera's captures
with the Board Detector's matches, the wrench the PCAC estimates against the one it wants,
planned paths, the gripper's width, the tree with its statuses, each skill's log lines under
its own entity (``log/skills/<node name>``) and the judge's events, on the ``sim_time``
timeline.

``Recorder`` is a run listener: it hears the skills' hooks (events, captures, detections,
the controllers they start) and the run's ticks. The scene's geometry comes from
``sim.geometry``; this module never touches MuJoCo itself.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import py_trees
import rerun as rr
import rerun.blueprint as rrb

from configs.errors import InputError
from control.interfaces import Controller
from control.joint_controller import JointTrajectoryController
from control.pcac import Pcac
from control.pcac_config import AXES
from control.transforms import R_to_quat
from perception.interfaces import BoardEstimate, RgbdFrame
from rgc import skill_time
from rgc.backend import SimCell
from rgc.listener import RunListener
from rgc.report import RunReport
from skills.context import SkillContext

_EVERY_TICKS = 4  # log the 3-D scene at 25 Hz of simulated time


def blueprint() -> rrb.Blueprint:
    """The 3-D scene over the wrench and gripper plots on the left; the wrist camera, the tree
    with its statuses (and, in a tab, where the trial's time went, logged at the end) and the
    log (skills, judge, run) on the right."""
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                rrb.Spatial3DView(name="cell", origin="world"),
                rrb.Horizontal(
                    rrb.TimeSeriesView(name="wrench (task frame)", origin="wrench"),
                    rrb.TimeSeriesView(name="gripper", origin="state"),
                    column_shares=[3, 1],
                ),
                row_shares=[3, 1],
            ),
            rrb.Vertical(
                rrb.Spatial2DView(name="wrist camera", origin="world/camera"),
                rrb.Tabs(
                    rrb.TextDocumentView(name="tree", origin="tree"),
                    rrb.TextDocumentView(name="trial time by skill", origin="time"),
                ),
                rrb.TextLogView(name="skills and judge", origin="log"),
                row_shares=[2, 3, 2],
            ),
            column_shares=[3, 2],
        ),
        collapse_panels=True,
    )


def skill_log_path(who: str) -> str:
    r"""The entity of a tree node's log lines: ``log/skills/<node name>``, the name's ``/``
    (a subtree's prefix) as path levels, each level escaped for rerun, so
    ``key/insert key (Algorithm 1)`` logs to ``log/skills/key/insert\ key\ \(Algorithm\ 1\)``.
    """
    parts = [rr.escape_entity_path_part(p) for p in who.split("/") if p]
    return "/".join(["log/skills", *parts])


def _xyzw(R: np.ndarray) -> list[float]:
    w, x, y, z = R_to_quat(R)
    return [x, y, z, w]


def _transform(T: np.ndarray) -> rr.Transform3D:
    return rr.Transform3D(translation=T[:3, 3], quaternion=_xyzw(T[:3, :3]))


class Recorder(RunListener):
    """A rerun recording of one run in the simulated cell (saved to ``rrd`` or streamed to a
    spawned viewer)."""

    def __init__(self, rrd: str | None, spawn: bool, tree: str, seed: int) -> None:
        if rrd is not None and not Path(rrd).parent.exists():
            raise InputError(f"{rrd}: folder {Path(rrd).parent} does not exist")
        self.rec = rr.RecordingStream("rgc", recording_id=f"{Path(tree).stem}-seed-{seed}")
        if rrd is not None:
            self.rec.save(rrd, default_blueprint=blueprint())
        if spawn:
            self.rec.spawn(default_blueprint=blueprint())
        self._ticks = 0
        self._controller: Controller | None = None
        self._tree_status: dict[str, str] = {}
        self._judge_seen: set[str] = set()
        self._cell: SimCell | None = None
        self._geometry: Any = None

    # -- the run -----------------------------------------------------------------------------
    def on_start(self, cell: Any, ctx: SkillContext) -> None:
        if not isinstance(cell, SimCell):
            raise InputError("the rerun recording needs the simulated cell")
        from sim.geometry import SceneGeometry

        self._cell = cell
        self._geometry = SceneGeometry(cell.world)
        self._log_static(cell)

    def on_tick(self, cell: Any, root: py_trees.behaviour.Behaviour) -> None:
        self._ticks += 1
        if self._ticks % _EVERY_TICKS:
            return
        world = cell.world
        self._time(world.time)
        positions, quats = self._geometry.body_poses()
        for path, p, q in zip(self._geometry.body_paths, positions, quats, strict=True):
            self.rec.log(path, rr.Transform3D(translation=p, quaternion=[*q[1:], q[0]]))
        self.rec.log("world/hand", _transform(world.ee_pose()))
        c = self._controller
        if isinstance(c, Pcac) and c.started:
            for i, axis in enumerate(AXES):
                self.rec.log(f"wrench/estimated/{axis}", rr.Scalars(c.applied_wrench[i]))
                self.rec.log(f"wrench/commanded/{axis}", rr.Scalars(c.commanded_wrench[i]))
                if c.params.force_axes[i]:
                    self.rec.log(f"wrench/desired/{axis}", rr.Scalars(c.params.force[i]))
            self.rec.log(
                "world/commanded", rr.Transform3D(translation=c.x_init, quaternion=_xyzw(c.R_init))
            )
        self.rec.log("state/gripper_width", rr.Scalars(world.gripper.width()))
        self._log_tree(root)
        self._log_judge(cell)

    def on_end(self, report: RunReport) -> None:
        if report.sim_time_s is not None:
            self._time(report.sim_time_s)
        failure = report.failure
        text = f"run {report.status}, judge {report.judge.points} points" + (
            "" if failure is None else f"; failed in {failure.skill}: {failure.reason}"
        )
        self.rec.log("log/run", rr.TextLog(text, level="INFO" if failure is None else "ERROR"))
        breakdown = skill_time.markdown(skill_time.trial_time([report]).to_json(), limit=40)
        self.rec.log(
            "time",
            rr.TextDocument("\n".join(breakdown), media_type=rr.MediaType.MARKDOWN),
        )
        self.rec.flush()
        self.rec.disconnect()

    # -- the skills' hooks -------------------------------------------------------------------
    def on_event(self, t: float, who: str, text: str) -> None:
        self._time(t)
        level = "WARN" if "FAILURE" in text else "INFO"
        self.rec.log(skill_log_path(who), rr.TextLog(f"{who}: {text}", level=level))

    def on_capture(self, who: str, frame: RgbdFrame) -> None:
        self._time(frame.t)
        if self._cell is not None:  # the true camera pose
            cam = frame.base_T_ee @ self._cell.world.config.camera.mount.T
            self.rec.log("world/camera", _transform(cam))
        self.rec.log("world/camera/rgb", rr.Image(frame.rgb))
        self.rec.log("world/camera/depth", rr.DepthImage(frame.depth, meter=1.0))

    def on_output(self, who: str, port: str, value: Any) -> None:
        # the board belief after each update (the camera's, each touch fit, each success);
        # its error against the truth is the report's, not the recording's
        if port == "board_pose" and self._cell is not None:
            self._time(self._cell.time)
            self.rec.log("world/board_estimate", _transform(np.asarray(value, dtype=float)))
            self.rec.log("log/board_estimate", rr.TextLog(f"{who}: board_pose updated"))

    def on_detection(self, who: str, frame: RgbdFrame, estimate: BoardEstimate) -> None:
        pts = getattr(estimate, "live_px", None)
        if pts is not None and len(pts):
            self.rec.log(
                "world/camera/rgb/sift_inliers",
                rr.Points2D(np.asarray(pts)[:, :2], radii=1.5, colors=[[0, 255, 0]]),
            )
        self.rec.log("world/board_detected", _transform(np.asarray(estimate.base_T_board)))

    def on_controller(self, who: str, t: float, controller: Controller | None) -> None:
        self._controller = controller
        if isinstance(controller, JointTrajectoryController):
            self._time(t)
            self._log_plan(controller)

    # -- what is logged ----------------------------------------------------------------------
    def _time(self, t: float) -> None:
        self.rec.set_time("sim_time", duration=float(t))

    def _log_static(self, cell: SimCell) -> None:
        for path, length in (
            ("world/hand", 0.05),
            ("world/commanded", 0.03),
            ("world/board_true", 0.08),
            ("world/board_detected", 0.1),
        ):
            self.rec.log(path, rr.TransformAxes3D(axis_length=length), static=True)
        for shape in self._geometry.shapes:
            self.rec.log(
                shape.path,
                rr.Transform3D(
                    translation=shape.xyz, quaternion=[*shape.quat_wxyz[1:], shape.quat_wxyz[0]]
                ),
                static=True,
            )
            rgba = np.asarray(shape.rgba, dtype=np.uint8)
            if shape.kind == "mesh":
                if shape.mesh_file is not None:
                    self.rec.log(
                        shape.path,
                        rr.Asset3D(path=shape.mesh_file, albedo_factor=rgba),
                        static=True,
                    )
            elif shape.kind == "box":
                self.rec.log(
                    shape.path,
                    rr.Boxes3D(half_sizes=[shape.size], colors=[rgba], fill_mode="solid"),
                    static=True,
                )
            elif shape.kind == "cylinder":
                radius, half_length = shape.size
                self.rec.log(
                    shape.path,
                    rr.Cylinders3D(
                        lengths=[2 * half_length], radii=[radius], colors=[rgba], fill_mode="solid"
                    ),
                    static=True,
                )
        intr = cell.world.camera.intrinsics
        self.rec.log(
            "world/camera",
            rr.Pinhole(
                image_from_camera=intr.K,
                resolution=[intr.width, intr.height],
                camera_xyz=rr.ViewCoordinates.RDF,
            ),
            static=True,
        )
        self.rec.log("world/board_true", _transform(cell.true_board_pose()), static=True)

    def _log_plan(self, jtc: JointTrajectoryController) -> None:
        model = jtc.model
        traj = jtc.trajectory
        step = max(1, int(0.02 / traj.dt))
        points = np.array([model.fk(q)[:3, 3] for q in traj.q[::step]])
        self.rec.log("world/plan", rr.LineStrips3D([points], colors=[[255, 160, 0]], radii=0.002))

    def _log_tree(self, root: py_trees.behaviour.Behaviour) -> None:
        changed = False
        for node in root.iterate():
            status = node.status.name
            if self._tree_status.get(node.name) != status:
                self._tree_status[node.name] = status
                changed = True
        if changed:
            self.rec.log(
                "tree", rr.TextDocument(py_trees.display.unicode_tree(root, show_status=True))
            )

    def _log_judge(self, cell: SimCell) -> None:
        for name, t in cell.judge().events.items():
            if t is not None and name not in self._judge_seen:
                self._judge_seen.add(name)
                self.rec.log("log/judge", rr.TextLog(f"judge latched {name} at {t:.2f} s"))
