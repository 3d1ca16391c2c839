"""The learned detector's training set: views rendered by our simulator, never downloaded.

View ``i`` is the cell of seed ``seed_base + i`` under the fault profile (sim.keypoint_views:
its camera unit's lens, intrinsics and noise, its board print and mount, the board drawn
from a wider region, random lights, a jittered overhead view). Frames are resized to the
network's input here, and the labels with them, so the set is small: 57.6 kB a view at
160 x 120. Views are rendered in worker processes (spawned: each its own renderer).
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from configs.errors import InputError
from perception.detector_config import load_detector_config
from perception.learned_keypoints import scale_px, to_input

#: the board keypoints lie on the top face: z = 0 in the board frame
TOP_FACE_Z = 0.0


@dataclass(frozen=True)
class KeypointSet:
    """Views and labels at the network's input size.

    Attributes:
        images: (N, H, W, 3) uint8, RGB.
        keypoints: (N, K, 2) float32, px of the input image.
        visible: (N, K) bool: inside the image.
        seeds: (N,) the view's seed.
        names: the K keypoints' names (configs/detector.yaml ``learned.keypoints``).
        frame_px: the camera frames' width and height before resizing, px.
        profile: the fault profile the views' cells were drawn from.
    """

    images: NDArray[np.uint8]
    keypoints: NDArray[np.float32]
    visible: NDArray[np.bool_]
    seeds: NDArray[np.int64]
    names: tuple[str, ...]
    frame_px: tuple[int, int]
    profile: str

    def __len__(self) -> int:
        return len(self.images)

    def save(self, path: Path) -> None:
        np.savez_compressed(
            path,
            images=self.images,
            keypoints=self.keypoints,
            visible=self.visible,
            seeds=self.seeds,
            names=np.array(self.names),
            frame_px=np.array(self.frame_px),
            profile=np.array(self.profile),
        )

    @classmethod
    def load(cls, path: Path) -> KeypointSet:
        try:
            z = np.load(path)
            return cls(
                z["images"],
                z["keypoints"],
                z["visible"],
                z["seeds"],
                tuple(z["names"].tolist()),
                (int(z["frame_px"][0]), int(z["frame_px"][1])),
                str(z["profile"]),
            )
        except (OSError, KeyError, ValueError) as exc:
            raise InputError(
                f"{path}: not a keypoint set written by rgc train-detector ({exc})"
            ) from exc


def _board_keypoints() -> tuple[tuple[str, ...], NDArray[np.float64]]:
    kps = load_detector_config().learned.keypoints
    xyz = np.array([[x, y, TOP_FACE_Z] for x, y in kps.values()])
    return tuple(kps), xyz


Rendered = tuple[NDArray[np.uint8], NDArray, NDArray, tuple[int, int]]


def _render(seed: int, profile: str) -> Rendered:
    """One view at the input size (runs in a worker)."""
    import sim  # noqa: F401  (MUJOCO_GL before mujoco)
    from sim.faults import draw_faults, load_fault_profile
    from sim.keypoint_views import render_view

    config = load_detector_config()
    _, xyz = _board_keypoints()
    faults = draw_faults(load_fault_profile(profile), seed)
    view = render_view(seed, faults, xyz, config.overhead.T)
    size = config.learned.input_size
    rgb = view.frame.rgb
    h, w = rgb.shape[:2]
    factor = np.array([size[0] / w, size[1] / h])
    return to_input(rgb, size), scale_px(view.keypoints_px, factor), view.visible, (w, h)


def render_set(
    views: int,
    seed_base: int,
    profile: str = "real",
    workers: int = 1,
    progress: Callable[[int], None] | None = None,
) -> KeypointSet:
    """Render ``views`` views of seeds ``seed_base ..``; ``progress(done)`` after each."""
    if views < 1:
        raise InputError(f"views: at least 1, got {views}")
    names, _ = _board_keypoints()
    seeds = list(range(seed_base, seed_base + views))
    out: list[Rendered | None] = [None] * views
    if workers <= 1:
        for i, seed in enumerate(seeds):
            out[i] = _render(seed, profile)
            if progress:
                progress(i + 1)
    else:
        ctx = multiprocessing.get_context("spawn")
        with cf.ProcessPoolExecutor(workers, mp_context=ctx) as pool:
            futures = {pool.submit(_render, s, profile): i for i, s in enumerate(seeds)}
            for done, fut in enumerate(cf.as_completed(futures), 1):
                out[futures[fut]] = fut.result()
                if progress:
                    progress(done)
    images = np.stack([o[0] for o in out if o is not None])
    keypoints = np.stack([o[1] for o in out if o is not None]).astype(np.float32)
    visible = np.stack([o[2] for o in out if o is not None])
    frame_px = next(o[3] for o in out if o is not None)
    seeds_arr = np.array(seeds, dtype=np.int64)
    return KeypointSet(images, keypoints, visible, seeds_arr, names, frame_px, profile)
