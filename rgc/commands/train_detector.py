"""`rgc train-detector`: render a training set, train the learned Board Detector, export it.

Renders ``--views`` views of seeds ``--seed-base ..`` (rgc.learn.dataset; the default seeds
start at 1 000 000, far from every bench's), holds out a seeded part, trains the keypoint
network (rgc.learn.train) and writes into ``--out``: ``board_keypoints.onnx`` (the network),
``board_keypoints.json`` (how it was made and how it did on the held-out views) and
``views.npz`` (the rendered set; ``--data`` reuses one). To use the network, point
configs/detector.yaml's ``learned.model`` at it (the shipped one is configs/
board_keypoints.onnx, made by the command in its JSON record). Needs the extra rgc[learn].
"""

from __future__ import annotations

import argparse
import platform
import shlex
import sys
import time
from dataclasses import asdict
from pathlib import Path

from configs.errors import InputError

MODEL, RECORD, DATA = "board_keypoints.onnx", "board_keypoints.json", "views.npz"


def _check(args: argparse.Namespace) -> None:
    for name, low in (("views", 2), ("epochs", 1), ("batch", 1), ("workers", 1), ("threads", 1)):
        if getattr(args, name) < low:
            raise InputError(f"--{name}: at least {low}, got {getattr(args, name)}")
    if not 0.0 < args.val_fraction < 1.0:
        raise InputError(f"--val-fraction: between 0 and 1, got {args.val_fraction}")
    if args.data and not Path(args.data).is_file():
        raise InputError(f"--data {args.data}: no such file")


def run(args: argparse.Namespace) -> int:
    _check(args)
    try:
        import torch
        from tqdm import tqdm
    except ImportError as exc:
        raise InputError(
            f"rgc train-detector needs the learn extra ({exc.name} is missing): "
            "pip install 'rgc[learn]'"
        ) from exc
    from perception.detector_config import load_detector_config
    from rgc.learn.dataset import KeypointSet, render_set
    from rgc.learn.train import TrainSettings, evaluate, export_onnx, fit, write_record

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    learned = load_detector_config().learned
    t0 = time.perf_counter()
    if args.data:
        data = KeypointSet.load(Path(args.data))
        if data.names != tuple(learned.keypoints):
            raise InputError(
                f"--data {args.data}: its keypoints {list(data.names)} are not "
                f"configs/detector.yaml's {list(learned.keypoints)}"
            )
        render_s = None
    else:
        with tqdm(total=args.views, desc="rendering views", unit="view") as bar:
            data = render_set(
                args.views,
                args.seed_base,
                args.faults,
                args.workers,
                progress=lambda done: bar.update(done - bar.n),
            )
        data.save(out / DATA)
        render_s = round(time.perf_counter() - t0, 1)
    settings = TrainSettings(
        epochs=args.epochs,
        batch=args.batch,
        val_fraction=args.val_fraction,
        split_seed=args.seed,
        threads=args.threads,
    )
    steps = -(-round(len(data) * (1 - settings.val_fraction)) // settings.batch)
    t1 = time.perf_counter()
    with tqdm(total=settings.epochs * steps, desc="training", unit="step") as bar:

        def progress(epoch: int, step: int, loss: float) -> None:
            bar.update(1)
            bar.set_postfix(epoch=epoch + 1, loss=f"{loss:.3f}")

        net, train_idx, val_idx, losses = fit(data, settings, progress)
    train_s = round(time.perf_counter() - t1, 1)
    frame_scale = data.frame_px[0] / learned.input_size[0]
    held_out = evaluate(net, data, val_idx, learned.min_belief, frame_scale)
    export_onnx(net, out / MODEL, learned.input_size)
    record = {
        "command": "rgc train-detector " + shlex.join(sys.argv[2:]),
        "views": len(data),
        "seeds": [int(data.seeds.min()), int(data.seeds.max())],
        "fault_profile": data.profile,
        "data": args.data or DATA,
        # the set is a function of its seeds and profile: this command renders it again
        "render_command": f"rgc train-detector --out DIR --views {len(data)} --seed-base "
        f"{int(data.seeds.min())} --faults {data.profile}",
        "data_bytes": int(data.images.nbytes + data.keypoints.nbytes + data.visible.nbytes),
        "train_views": len(train_idx),
        "held_out_views": len(val_idx),
        "settings": asdict(settings),
        "input_size": list(learned.input_size),
        "keypoints": list(learned.keypoints),
        "loss_per_epoch": [round(v, 5) for v in losses],
        "held_out": held_out,
        "render_s": render_s,
        "train_s": train_s,
        "machine": f"{platform.machine()}, torch {torch.__version__}, {settings.threads} threads",
    }
    write_record(out / RECORD, record)
    print(
        f"trained on {len(train_idx)} views, held out {len(val_idx)}: keypoints found "
        f"{held_out['found']}, missed {held_out['missed']}, false {held_out['false']}; error "
        f"median {held_out['error_px_median']} px, 90th percentile {held_out['error_px_p90']} px "
        f"(640 x 480 frame); training {train_s:.0f} s"
    )
    print(f"wrote {out / MODEL} and {out / RECORD}")
    return 0
