"""Fit the keypoint network to a rendered set, check it on a held-out part, export it to ONNX.

The set is split by a seeded permutation (``split_seed``): the held-out views are never
trained on. Targets are Gaussian belief maps (``sigma_cells`` at the maps' resolution, half
the input's) at the visible keypoints, zero elsewhere, as DOPE's; the loss is CenterNet's
focal loss on them (``_focal_loss``). Each batch is perturbed on the fly (per-channel gain
and offset, brightness, sensor noise, a blur now and then): the colour and texture part of
the domain randomization, the geometric and lighting part being in the rendered views.
Torch runs on ``threads`` CPU threads, seeded, so a training run is repeatable on one machine.

The exported network is checked before it is kept: OpenCV's DNN module must give the same
belief maps as PyTorch on a random input.
"""

from __future__ import annotations

import json
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
import torch.nn.functional as F

from perception.learned_keypoints import MAP_STRIDE, peaks, scale_px
from rgc.learn.dataset import KeypointSet
from rgc.learn.network import KeypointNet

#: the ONNX operator set: OpenCV 5's DNN module reads it
OPSET = 17


@dataclass(frozen=True)
class TrainSettings:
    """How the network is trained.

    Attributes:
        epochs: passes over the training views.
        batch: views per step.
        lr: Adam's initial learning rate (cosine decay to 2 % of it).
        val_fraction: share of the views held out for the check.
        split_seed: seeds the split, the weights' initialisation and the batches.
        sigma_cells: the target maps' Gaussian standard deviation, map cells.
        threads: PyTorch's CPU threads.
    """

    epochs: int = 30
    batch: int = 32
    lr: float = 2e-3
    val_fraction: float = 0.15
    split_seed: int = 0
    sigma_cells: float = 1.5
    threads: int = 2


def _targets(kp_in: torch.Tensor, visible: torch.Tensor, h: int, w: int, sigma: float):
    """Belief maps (N, K, h, w) for keypoints at input px (N, K, 2)."""
    c = (kp_in + 0.5) / MAP_STRIDE - 0.5  # map cells
    v = torch.arange(h, dtype=torch.float32).view(1, 1, h, 1)
    u = torch.arange(w, dtype=torch.float32).view(1, 1, 1, w)
    d2 = (u - c[..., 0, None, None]) ** 2 + (v - c[..., 1, None, None]) ** 2
    return torch.exp(-d2 / (2 * sigma**2)) * visible[..., None, None]


def _focal_loss(pred: torch.Tensor, target: torch.Tensor, centre: torch.Tensor) -> torch.Tensor:
    """CenterNet's penalty-reduced focal loss (Zhou et al., "Objects as Points", 2019): each
    keypoint's own cell is pulled to 1, every other cell to 0 with its penalty reduced by
    (1 - target)^4 near a keypoint; normalised by the keypoints' count. Plain MSE on maps
    that are almost all zero lets a network settle on zero everywhere (it did)."""
    p = pred.clamp(1e-4, 1.0 - 1e-4)
    pos = -((1.0 - p) ** 2) * torch.log(p) * centre
    neg = -((1.0 - target) ** 4) * p**2 * torch.log(1.0 - p) * (1.0 - centre)
    return (pos.sum() + neg.sum()) / centre.sum().clamp(min=1.0)


def _centres(kp_in: torch.Tensor, visible: torch.Tensor, h: int, w: int) -> torch.Tensor:
    """1 at each visible keypoint's nearest map cell (N, K, h, w), else 0."""
    c = torch.round((kp_in + 0.5) / MAP_STRIDE - 0.5).long()
    ok = (visible > 0) & (c[..., 0] >= 0) & (c[..., 0] < w) & (c[..., 1] >= 0) & (c[..., 1] < h)
    out = torch.zeros(*kp_in.shape[:2], h, w)
    n, k = torch.nonzero(ok, as_tuple=True)
    out[n, k, c[n, k, 1], c[n, k, 0]] = 1.0
    return out


def _augment(x: torch.Tensor, g: torch.Generator) -> torch.Tensor:
    """Colour and sensor perturbations of a batch (N, 3, H, W) in [0, 1]."""
    n = x.shape[0]

    def uniform(lo: float, hi: float, *shape: int) -> torch.Tensor:
        return lo + (hi - lo) * torch.rand(*shape, generator=g)

    x = x * uniform(0.8, 1.2, n, 3, 1, 1) * uniform(0.7, 1.3, n, 1, 1, 1)
    x = x + uniform(-0.06, 0.06, n, 3, 1, 1)
    blur = torch.rand(n, generator=g) < 0.3
    if blur.any():
        x[blur] = F.avg_pool2d(x[blur], 3, 1, 1, count_include_pad=False)
    x = x + torch.randn(x.shape, generator=g) * uniform(0.0, 0.04, n, 1, 1, 1)
    return x.clamp(0.0, 1.0)


def _tensor(images: np.ndarray) -> torch.Tensor:
    return torch.from_numpy(images).permute(0, 3, 1, 2).float().div_(255.0)


def split(n: int, val_fraction: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Train and held-out indices of ``n`` views (a seeded permutation)."""
    order = np.random.default_rng(seed).permutation(n)
    n_val = max(1, round(n * val_fraction)) if n > 1 else 0
    return np.sort(order[n_val:]), np.sort(order[:n_val])


def evaluate(
    net: KeypointNet, data: KeypointSet, idx: np.ndarray, min_belief: float, frame_scale: float
) -> dict[str, Any]:
    """Keypoint errors on views ``idx``, px of the full frame (``frame_scale`` x the input)."""
    net.eval()
    errors, found, missed, false = [], 0, 0, 0
    with torch.no_grad():
        for start in range(0, len(idx), 64):
            part = idx[start : start + 64]
            maps = net(_tensor(data.images[part])).numpy()
            for j, i in enumerate(part):
                cells, _ = peaks(maps[j], min_belief)
                px = scale_px(cells, MAP_STRIDE)
                ok = np.isfinite(px[:, 0])
                vis = data.visible[i]
                found += int((ok & vis).sum())
                missed += int((~ok & vis).sum())
                false += int((ok & ~vis).sum())
                e = np.linalg.norm(px[ok & vis] - data.keypoints[i][ok & vis], axis=1)
                errors.extend((e * frame_scale).tolist())
    e = np.asarray(errors)
    return {
        "views": len(idx),
        "found": found,
        "missed": missed,
        "false": false,
        "error_px_median": round(float(np.median(e)), 3) if len(e) else None,
        "error_px_mean": round(float(e.mean()), 3) if len(e) else None,
        "error_px_p90": round(float(np.percentile(e, 90)), 3) if len(e) else None,
    }


def fit(
    data: KeypointSet,
    settings: TrainSettings,
    progress: Callable[[int, int, float], None] | None = None,
) -> tuple[KeypointNet, np.ndarray, np.ndarray, list[float]]:
    """The trained network, the train and held-out indices, and the loss per epoch.
    ``progress(epoch, step, loss)`` after each step."""
    torch.set_num_threads(settings.threads)
    torch.manual_seed(settings.split_seed)
    g = torch.Generator().manual_seed(settings.split_seed)
    train_idx, val_idx = split(len(data), settings.val_fraction, settings.split_seed)
    k = data.keypoints.shape[1]
    net = KeypointNet(k)
    opt = torch.optim.Adam(net.parameters(), lr=settings.lr)
    steps_per_epoch = max(1, -(-len(train_idx) // settings.batch))
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(
        opt, T_max=settings.epochs * steps_per_epoch, eta_min=0.02 * settings.lr
    )
    _, h, w, _ = data.images.shape
    hm, wm = h // MAP_STRIDE, w // MAP_STRIDE
    losses: list[float] = []
    for epoch in range(settings.epochs):
        net.train()
        order = train_idx[torch.randperm(len(train_idx), generator=g).numpy()]
        total = 0.0
        for step in range(steps_per_epoch):
            part = order[step * settings.batch : (step + 1) * settings.batch]
            if len(part) == 0:
                continue
            x = _augment(_tensor(data.images[part]), g)
            kp = torch.from_numpy(data.keypoints[part])
            vis = torch.from_numpy(data.visible[part].astype(np.float32))
            y = _targets(kp, vis, hm, wm, settings.sigma_cells)
            loss = _focal_loss(net(x), y, _centres(kp, vis, hm, wm))
            opt.zero_grad()
            loss.backward()
            opt.step()
            sched.step()
            value = loss.item()
            total += value * len(part)
            if progress:
                progress(epoch, step, value)
        losses.append(total / max(1, len(train_idx)))
    net.eval()
    return net, train_idx, val_idx, losses


def export_onnx(net: KeypointNet, path: Path, input_size: tuple[int, int]) -> None:
    """Write ``net`` as ONNX, input ``image`` (1, 3, H, W) in [0, 1], output ``belief``."""
    import cv2

    w, h = input_size
    dummy = torch.rand(1, 3, h, w, generator=torch.Generator().manual_seed(0))
    net.eval()
    with warnings.catch_warnings():
        # the TorchScript exporter: the torch.export one needs onnxscript, which adds nothing
        # for a network of plain convolutions
        warnings.simplefilter("ignore", DeprecationWarning)
        torch.onnx.export(
            net,
            (dummy,),
            str(path),
            dynamo=False,
            input_names=["image"],
            output_names=["belief"],
            opset_version=OPSET,
        )
    dnn = cv2.dnn.readNetFromONNX(str(path))
    dnn.setInput(dummy.numpy())
    gap = float(np.abs(dnn.forward() - net(dummy).detach().numpy()).max())
    if gap > 1e-3:
        raise RuntimeError(f"{path}: OpenCV's DNN and PyTorch differ by {gap:.2g} on a belief map")


def write_record(path: Path, record: dict[str, Any]) -> None:
    path.write_text(json.dumps(record, indent=2) + "\n")
