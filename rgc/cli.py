"""The `rgc` command: parses arguments, dispatches to a subcommand, maps errors to exit codes.

Exit status (DESIGN.md): 0 success, 1 the task failed, 2 bad input (one line, no traceback).
"""

from __future__ import annotations

import argparse
import importlib
import importlib.metadata
import os
import sys
from collections.abc import Callable, Sequence
from typing import NoReturn

from configs.errors import InputError, RgcError
from trees.paths import resolve_tree

EXIT_OK = 0
EXIT_TASK_FAILED = 1
EXIT_BAD_INPUT = 2


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line on stderr and exit 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


Handler = Callable[[argparse.Namespace], int]


def _command(name: str) -> Handler:
    """The handler of ``rgc.commands.<name>``, imported only when that command runs (so that
    ``rgc validate`` never loads the simulator)."""

    def handler(args: argparse.Namespace) -> int:
        return importlib.import_module(f"rgc.commands.{name}").run(args)

    return handler


def _validate(args: argparse.Namespace) -> int:
    from trees.spec import parse_tree_file

    spec = parse_tree_file(resolve_tree(args.tree))
    nodes = list(spec.root.iterate())
    skills = sorted({n.skill for n in nodes if n.skill})
    print(f"{args.tree}: valid, main tree '{spec.main}', {len(nodes)} nodes, skills {skills}")
    return EXIT_OK


def _show(args: argparse.Namespace) -> int:
    from pathlib import Path

    from trees import show
    from trees.spec import parse_tree_file

    spec = parse_tree_file(resolve_tree(args.tree))
    outputs = [(args.dot, lambda: show.dot(spec.root))]
    if args.xml:
        from trees.export import to_xml

        outputs.append((args.xml, lambda: to_xml(spec.root, spec.main)))
    written = False
    for target, render in outputs:
        if target:
            out = Path(target)
            if not out.parent.exists():
                raise InputError(f"{out}: folder {out.parent} does not exist")
            out.write_text(render())
            print(f"wrote {out}")
            written = True
    if not written:
        print(show.unicode(spec.root, verbose=args.verbose))
    return EXIT_OK


def _sim(args: argparse.Namespace) -> int:
    from sim import snapshot  # imports mujoco: only when needed
    from sim.world import World

    world = World(seed=args.seed)
    if args.snapshot:
        path = snapshot.render_snapshot(world, args.snapshot)
        print(f"wrote {path} (seed {args.seed})")
    else:
        snapshot.view(world)
    return EXIT_OK


def _add_placement_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--placement",
        choices=["random", "taught", "replaced"],
        default="random",
        help="where the simulated board is put: random (default: drawn per seed from the "
        "placement region), taught (the app baseline's taught pose, configs/app_baseline.yaml), "
        "replaced (that pose plus a person's error, drawn per seed)",
    )


def _add_tree_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "tree",
        nargs="?",
        default=None,
        metavar="TREE",
        help="YAML or BehaviorTree.CPP XML tree; rgc:NAME is a shipped one (default: "
        "rgc:taskboard.yaml)",
    )
    p.add_argument(
        "--tree",
        dest="tree_option",
        metavar="TREE",
        default=None,
        help="the tree, as an option instead of the positional TREE",
    )


def _tree_option(parser: argparse.ArgumentParser, args: argparse.Namespace) -> None:
    """``--tree`` into ``args.tree``; both, naming two trees, is a usage error."""
    option = getattr(args, "tree_option", None)
    if option is None:
        return
    if args.tree is not None and args.tree != option:
        parser.error(f"two trees given: TREE {args.tree!r} and --tree {option!r}")
    args.tree = option


def build_parser() -> argparse.ArgumentParser:
    """The full command-line contract of DESIGN.md."""
    try:
        version = importlib.metadata.version("rgc")
    except importlib.metadata.PackageNotFoundError:  # running from a source tree
        version = "unknown"
    parser = _Parser(
        prog="rgc",
        description="Autonomous robotic assembly with behavior trees and situated skills.",
    )
    parser.add_argument("--version", action="version", version=f"rgc {version}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True

    p = sub.add_parser("run", help="run a tree on the simulated task board")
    _add_tree_arg(p)
    p.add_argument("--seed", type=int, default=0, help="world seed (board pose, noise)")
    p.add_argument(
        "--faults",
        metavar="PROFILE",
        default="real",
        help="fault profile of configs/faults.yaml, drawn for the seed (default: real; ideal: "
        "the unperturbed cell)",
    )
    _add_placement_arg(p)
    p.add_argument("--report", metavar="FILE.json", help="write the run report as JSON")
    rec = p.add_mutually_exclusive_group()
    rec.add_argument("--rrd", metavar="FILE.rrd", help="save a rerun recording")
    rec.add_argument("--spawn", action="store_true", help="open the rerun viewer live")
    p.add_argument("--quiet", action="store_true", help="no live tree in the terminal")
    real = p.add_argument_group(
        "a real robot (extra rgc[franka]; README: Running on a real Franka)"
    )
    real.add_argument(
        "--robot", metavar="HOST", help="run on the Franka at HOST, not in simulation"
    )
    cam = real.add_mutually_exclusive_group()
    cam.add_argument("--camera", metavar="SERIAL", help="the wrist RealSense's serial number")
    cam.add_argument("--camera-file", metavar="FILE.db3", help="a RealSense recording instead")
    real.add_argument("--yes", action="store_true", help="do not ask before the arm moves")
    real.add_argument(
        "--realtime",
        choices=["enforce", "ignore"],
        default=None,
        help="libfranka's real-time requirement (default: configs/franka.yaml)",
    )
    p.set_defaults(handler=_command("run"))

    p = sub.add_parser("bench", help="many seeded runs: the paper's Tables I and II")
    _add_tree_arg(p)
    p.add_argument("--runs", type=int, required=True, help="number of runs")
    p.add_argument("--seed-base", type=int, default=0, help="first seed")
    p.add_argument("--workers", type=int, default=None, help="parallel processes")
    p.add_argument("--out", metavar="DIR", default="bench-out", help="output folder")
    p.add_argument(
        "--faults",
        metavar="PROFILE",
        default="real",
        help="fault profile of configs/faults.yaml (default: real; ideal: the unperturbed cell)",
    )
    _add_placement_arg(p)
    p.add_argument(
        "--rrd-failures", action="store_true", help="rerun recordings of failed runs (DIR/failures)"
    )
    p.add_argument("--ray", metavar="ADDRESS", help="run on this Ray cluster (extra rgc[ray])")
    p.add_argument(
        "--error-budget",
        metavar="N",
        type=int,
        default=0,
        help="localise the board of N seeds with each error source alone (summary.md)",
    )
    p.set_defaults(handler=_command("bench"))

    p = sub.add_parser(
        "validate", help="check a tree (grammar, parameters, config names, ports); no simulation"
    )
    p.add_argument("tree", metavar="TREE", help="YAML or BehaviorTree.CPP XML tree")
    p.set_defaults(handler=_validate)

    p = sub.add_parser("skills", help="list the skills and node kinds, their parameters and ports")
    p.add_argument("name", nargs="?", metavar="NAME", help="one skill or node kind in full")
    p.add_argument("--markdown", action="store_true", help="print as Markdown (all: the reference)")
    p.add_argument(
        "--write-readme",
        metavar="FILE",
        help="rewrite the reference between FILE's skills-reference markers (README.md)",
    )
    p.set_defaults(handler=_command("skills"))

    p = sub.add_parser("show", help="print a tree, or write it as Graphviz or BT.CPP XML")
    _add_tree_arg(p)
    p.add_argument(
        "-v", "--verbose", action="store_true", help="with every node's parameters and ports"
    )
    p.add_argument("--dot", metavar="FILE", help="write Graphviz dot")
    p.add_argument("--xml", metavar="FILE", help="write BehaviorTree.CPP v4 XML (Groot)")
    p.set_defaults(handler=_show)

    p = sub.add_parser("detect", help="the Board Detector alone, against ground truth")
    p.add_argument("--seed", type=int, default=0, help="world seed (board pose, noise)")
    p.add_argument(
        "--method",
        choices=["paper", "refined", "learned"],
        default=None,
        help="default: detector.yaml",
    )
    p.add_argument(
        "--faults",
        metavar="PROFILE",
        default="real",
        help="fault profile of configs/faults.yaml, drawn for the seed (default: real; ideal: "
        "the unperturbed cell)",
    )
    p.add_argument("--report", metavar="FILE.json", help="write the errors and time as JSON")
    p.set_defaults(handler=_command("detect"))

    p = sub.add_parser(
        "calibrate", help="camera intrinsics, then hand-eye, from ChArUco views (simulation)"
    )
    p.add_argument("--seed", type=int, default=0, help="world seed (target pose, views, noise)")
    p.add_argument("--out", metavar="FILE", default=None, help="default: configs/hand_eye.yaml")
    p.add_argument(
        "--camera-out",
        metavar="FILE",
        default=None,
        help="the camera's intrinsics (default: camera_calibration.yaml beside --out)",
    )
    p.add_argument("--poses", type=int, default=None, help="views (default: hand_eye.yaml)")
    p.add_argument(
        "--method",
        choices=["tsai", "park", "horaud", "andreff", "daniilidis"],
        default=None,
        help="solver whose result is written (default: hand_eye.yaml, tsai)",
    )
    p.set_defaults(handler=_command("calibrate"))

    p = sub.add_parser(
        "reference", help="capture the Board Detector's reference image of the board's print"
    )
    p.add_argument("--seed", type=int, default=0, help="world seed (board pose, noise)")
    p.add_argument(
        "--out", metavar="FILE", default=None, help="default: configs/taskboard_reference.png"
    )
    p.add_argument(
        "--px-per-mm", type=float, default=2.0, help="resolution of the rectified image (2)"
    )
    p.set_defaults(handler=_command("reference"))

    p = sub.add_parser(
        "train-detector",
        help="render views and train the learned Board Detector (extra rgc[learn])",
    )
    p.add_argument("--out", metavar="DIR", required=True, help="where the network is written")
    p.add_argument("--views", type=int, default=1500, help="views to render (1500)")
    p.add_argument("--seed-base", type=int, default=1_000_000, help="first view's seed (1000000)")
    p.add_argument("--faults", metavar="PROFILE", default="real", help="fault profile (real)")
    p.add_argument("--data", metavar="FILE.npz", help="train on this rendered set instead")
    p.add_argument("--epochs", type=int, default=30, help="passes over the views (30)")
    p.add_argument("--batch", type=int, default=32, help="views per step (32)")
    p.add_argument(
        "--val-fraction", type=float, default=0.15, help="share held out for the check (0.15)"
    )
    p.add_argument("--seed", type=int, default=0, help="seeds the split and the training (0)")
    p.add_argument("--workers", type=int, default=2, help="rendering processes (2)")
    p.add_argument("--threads", type=int, default=2, help="PyTorch's CPU threads (2)")
    p.set_defaults(handler=_command("train_detector"))

    p = sub.add_parser("robot", help="a real (or protocol-simulated) Franka: check, recover")
    p.add_argument(
        "action",
        choices=["check", "recover"],
        help="check: state, model, a "
        "hold, the loop's rate; recover: clear a reflex (automatic error recovery)",
    )
    p.add_argument("host", metavar="HOST", help="the robot's address (FCI)")
    p.add_argument(
        "--realtime",
        choices=["enforce", "ignore"],
        default=None,
        help="libfranka's real-time requirement (default: configs/franka.yaml, enforce; "
        "ignore for franka-sim or a kernel without PREEMPT_RT)",
    )
    p.add_argument("--hold", type=float, default=None, metavar="S", help="check: hold for S s")
    p.set_defaults(handler=_command("robot"))

    p = sub.add_parser("sim", help="render or view the simulated scene")
    p.add_argument("--seed", type=int, default=0)
    how = p.add_mutually_exclusive_group(required=True)
    how.add_argument("--snapshot", metavar="FILE.png", help="render the scene to a PNG")
    how.add_argument("--view", action="store_true", help="open MuJoCo's passive viewer")
    p.set_defaults(handler=_sim)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the `rgc` console script; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    _tree_option(parser, args)
    handler: Handler = args.handler
    try:
        return handler(args)
    except InputError as exc:
        print(f"rgc: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except RgcError as exc:
        print(f"rgc: error: {exc}", file=sys.stderr)
        return EXIT_TASK_FAILED
    except KeyboardInterrupt:
        print("rgc: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the output piped into a reader that stopped (`| head`)
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
