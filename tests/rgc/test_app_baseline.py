"""The app baseline (issue 16): trees/app.yaml solves a board standing where it was taught, the
bench's ``--placement`` puts the board there (exactly, or with a person's error within the
configured range, seeded on a stream of its own), and bad placements are refused."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from configs.app_baseline import load_app_baseline
from configs.errors import ConfigError, InputError
from control.transforms import pose_xyz_yaw
from rgc.cli import main
from rgc.trials import BenchSettings, run_bench
from rgc.trials.markdown import _failures
from sim.placement import (
    PLACEMENTS,
    person_error,
    placed_config,
    placement_region,
    run_placement,
)
from sim.scene import load_world_config
from sim.world import World
from trees.paths import TREES_DIR

APP = TREES_DIR / "app.yaml"


def test_the_app_tree_solves_a_board_at_its_taught_pose(tmp_path: Path) -> None:
    """One bench run of the app tree on the real cell, the board where it was taught: every
    task latched by the judge (20 points), from the taught pose alone."""
    out = tmp_path / "bench"
    args = ["--runs", "1", "--seed-base", "1", "--workers", "1", "--placement", "taught"]
    code = main(["bench", "rgc:app.yaml", *args, "--out", str(out)])
    results = json.loads((out / "results.json").read_text())
    (run,) = results["runs"]
    assert code == 0 and run["status"] == "SUCCESS", run["failure"]
    assert run["placement"] == {"name": "taught"}
    judge = run["judge"]
    assert judge["started"] and judge["stopped"] and judge["points"] == 20
    assert all(t is not None for t in judge["events"].values())
    # the tree's only belief is the taught pose; the board stands there (but for real's tilt)
    board = run["board"]
    assert [u["who"] for u in board["updates"]] == ["taught board"]
    taught = load_app_baseline().taught
    assert board["estimated_pose"]["xyz"] == pytest.approx(list(taught.xyz), abs=1e-12)
    assert board["trans_error_mm"] < 0.5 and board["rot_error_deg"] <= 0.3 + 1e-6
    names = [s["name"] for s in run["skills"]]
    assert not any("Algorithm 1" in n or "relocalize" in n or "again" in n for n in names)
    # summary.md: the measured App row, with its tree and placement, beside the paper's
    s = results["summary"]
    assert s["placement"]["name"] == "taught" and s["table_ii"]["Button"]["rate_pct"] == 100.0
    md = (out / "summary.md").read_text()
    row = "| **this bench: App** (`app.yaml`, placement taught, real, 1 runs) | 100.0 | 100.0 |"
    assert row in md
    assert "| paper: App (10 runs) | 100 | 100 | 100 | 75 | 193 |" in md


def test_a_replaced_board_misses_the_taught_pose_within_the_range_seed_by_seed() -> None:
    app = load_app_baseline()
    xy, yaw = app.replaced.xy_mm * 1e-3, app.replaced.yaw_deg
    errors = [person_error(seed, app) for seed in range(300)]
    dx = np.array([e.dx for e in errors])
    dy = np.array([e.dy for e in errors])
    dyaw = np.array([e.dyaw_deg for e in errors])
    for values, bound in ((dx, xy), (dy, xy), (dyaw, yaw)):
        assert np.all(np.abs(values) <= bound)
        assert values.min() < -0.9 * bound and values.max() > 0.9 * bound  # the whole range
    assert person_error(7, app) == errors[7] and errors[7] != errors[8]  # seeded, per seed
    # the taught placement is the pose itself; random leaves the World's region as it is
    t = app.taught
    taught = placement_region("taught", 7, app)
    assert taught is not None and taught.x == (t.xyz[0],) * 2 and taught.yaw_deg == (t.yaw_deg,) * 2
    assert placement_region("random", 7, app) is None
    base = load_world_config()
    assert placed_config("random", 7, base) is base


def test_the_world_stands_the_board_where_the_person_put_it_and_draws_the_rest_as_before() -> None:
    """The board is the taught pose plus this seed's error, on the table at the config's z; the
    World's own generator (its camera noise) is where a randomly placed board leaves it."""
    app, seed = load_app_baseline(), 11
    e = person_error(seed, app)
    placed = World(seed, placed_config("replaced", seed, load_world_config()))
    drawn = World(seed)
    got = {
        "placed": placed.truth.base_T_board,
        "drawn": drawn.truth.base_T_board,
        "same_rng": placed.rng.bit_generator.state == drawn.rng.bit_generator.state,
    }
    placed.close()
    drawn.close()
    x, y, z = app.taught.xyz
    expected = pose_xyz_yaw(x + e.dx, y + e.dy, z, math.radians(app.taught.yaw_deg + e.dyaw_deg))
    np.testing.assert_allclose(got["placed"], expected, atol=1e-12)
    assert got["same_rng"]
    assert not np.allclose(got["drawn"], expected, atol=1e-3)
    # the run's report says where the person put it (what summary.md's failures show)
    board_x, board_y = got["placed"][:2, 3] - np.asarray(app.taught.xyz[:2])
    record = run_placement("replaced", seed, app)
    assert record["name"] == "replaced"
    assert record["person_error"]["dx_mm"] == pytest.approx(board_x * 1e3, abs=1e-3)
    assert record["person_error"]["dy_mm"] == pytest.approx(board_y * 1e3, abs=1e-3)
    assert run_placement("random", seed, app) == {"name": "random"}


def test_summary_md_lists_where_a_failed_run_s_board_was_put_back() -> None:
    runs = [
        {
            "seed": 9401,
            "skill": "turn key",
            "reason": "timed out",
            "points": 5,
            "person_error": {"dx_mm": 2.81, "dy_mm": -2.79, "dyaw_deg": 0.4123},
        },
    ]
    lines = _failures({"runs": runs, "by_skill": {"turn key": 1}})
    assert "| seed | skill | reason | judge points | board put back |" in lines
    assert "| 9401 | turn key | timed out | 5 | x +2.8 mm, y -2.8 mm, yaw +0.41 deg |" in lines
    runs[0]["person_error"] = None  # a board drawn at random: no column
    assert "| seed | skill | reason | judge points |" in _failures({"runs": runs, "by_skill": {}})


def test_bad_placements_are_refused_with_one_line(tmp_path: Path, capsys) -> None:
    assert PLACEMENTS == ("random", "taught", "replaced")
    with pytest.raises(SystemExit) as info:
        main(["bench", str(APP), "--runs", "1", "--placement", "sideways"])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert "invalid choice: 'sideways'" in err and len(err.strip().splitlines()) == 1
    with pytest.raises(InputError, match="unknown board placement 'sideways'"):
        run_bench(BenchSettings(tree=APP, runs=1, out=tmp_path / "o", placement="sideways"))
    assert not (tmp_path / "o").exists()
    assert main(["run", str(APP), "--robot", "172.16.0.2", "--placement", "taught"]) == 2
    assert "not with --robot" in capsys.readouterr().err
    bad = tmp_path / "app_baseline.yaml"
    bad.write_text("taught: {xyz: [0.5, 0.0, 0.04]}\nreplaced: {xy_mm: -1.0}\n")
    with pytest.raises(ConfigError, match=r"replaced\.xy_mm: must be >= 0\.0"):
        load_app_baseline(bad)
    bad.write_text("taught: {xyz: [0.5, 0.0, -0.01]}\n")
    with pytest.raises(ConfigError, match="above the table"):
        load_app_baseline(bad)


def test_the_tree_may_be_given_as_an_option_too(tmp_path: Path, capsys) -> None:
    """``rgc bench --tree <app tree>`` (the issue's spelling) is ``rgc bench <app tree>``; two
    different trees are a one-line usage error."""
    from rgc.cli import _tree_option, build_parser

    parser = build_parser()
    for command in ("bench", "run"):
        extra = ["--runs", "1"] if command == "bench" else []
        args = parser.parse_args([command, "--tree", "rgc:app.yaml", *extra])
        _tree_option(parser, args)
        assert args.tree == "rgc:app.yaml"
    missing = tmp_path / "nope.yaml"
    assert main(["run", "--tree", str(missing), "--quiet"]) == 2
    assert f"{missing}: no such tree file" in capsys.readouterr().err
    with pytest.raises(SystemExit) as info:
        main(["bench", "rgc:taskboard.yaml", "--tree", "rgc:app.yaml", "--runs", "1"])
    assert info.value.code == 2
    err = capsys.readouterr().err.strip()
    assert "two trees given" in err and len(err.splitlines()) == 1
