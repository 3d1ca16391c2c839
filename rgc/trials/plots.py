"""The bench's figures as PNG, drawn with OpenCV (already a dependency; no plotting library).

Three charts: success rate per task beside the paper's, a histogram of trial times, and a
scatter of the board pose errors. Each takes plain numbers and writes one file.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

W, H = 720, 420
LEFT, RIGHT, TOP, BOTTOM = 70, 20, 64, 60
FONT = cv2.FONT_HERSHEY_SIMPLEX
INK = (40, 40, 40)
GRID = (225, 225, 225)
BLUE = (200, 120, 40)  # BGR
ORANGE = (40, 140, 240)


def nice_ticks(lo: float, hi: float, n: int = 5) -> list[float]:
    """Round tick values covering [lo, hi] with about ``n`` steps of 1, 2 or 5 x 10^k."""
    span = hi - lo if hi > lo else 1.0
    raw = span / n
    mag = 10.0 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1.0, 2.0, 5.0, 10.0) if m * mag >= raw)
    first = math.floor(lo / step) * step
    ticks = []
    t = first
    while t <= hi + 1e-9 * step:
        ticks.append(round(t, 10))
        t += step
    if ticks[-1] < hi:
        ticks.append(round(t, 10))
    return ticks


def _fmt(v: float) -> str:
    return f"{v:g}" if abs(v) >= 1e-3 or v == 0 else f"{v:.1e}"


def _text(img: np.ndarray, s: str, xy: tuple[int, int], scale: float = 0.45, center=False):
    (w, h), _ = cv2.getTextSize(s, FONT, scale, 1)
    x, y = xy
    if center:
        x -= w // 2
    cv2.putText(img, s, (int(x), int(y + h // 2)), FONT, scale, INK, 1, cv2.LINE_AA)


@dataclass
class _Axes:
    """A white canvas with x and y axes, ticks, labels and a title; maps data to pixels."""

    x_range: tuple[float, float]
    y_range: tuple[float, float]
    title: str
    xlabel: str
    ylabel: str
    x_ticks: bool = True

    def __post_init__(self) -> None:
        self.img = np.full((H, W, 3), 255, np.uint8)
        self.xt = nice_ticks(*self.x_range)
        self.yt = nice_ticks(*self.y_range)
        self.x0, self.x1 = self.xt[0], self.xt[-1]
        self.y0, self.y1 = self.yt[0], self.yt[-1]
        self._frame()

    def px(self, x: float, y: float) -> tuple[int, int]:
        u = LEFT + (x - self.x0) / ((self.x1 - self.x0) or 1.0) * (W - LEFT - RIGHT)
        v = H - BOTTOM - (y - self.y0) / ((self.y1 - self.y0) or 1.0) * (H - TOP - BOTTOM)
        return round(u), round(v)

    def _frame(self) -> None:
        img = self.img
        for y in self.yt:
            u0, v = self.px(self.x0, y)
            u1, _ = self.px(self.x1, y)
            cv2.line(img, (u0, v), (u1, v), GRID, 1)
            _text(img, _fmt(y), (u0 - 8 - 7 * len(_fmt(y)), v))
        if self.x_ticks:
            for x in self.xt:
                u, v = self.px(x, self.y0)
                cv2.line(img, (u, v), (u, v + 5), INK, 1)
                _text(img, _fmt(x), (u, v + 16), center=True)
        o, xe, ye = self.px(self.x0, self.y0), self.px(self.x1, self.y0), self.px(self.x0, self.y1)
        cv2.line(img, o, xe, INK, 1)
        cv2.line(img, o, ye, INK, 1)
        _text(img, self.title, (W // 2, 16), 0.55, center=True)
        _text(img, self.xlabel, ((LEFT + W - RIGHT) // 2, H - 18), center=True)
        _text(img, self.ylabel, (8, TOP - 22))

    def save(self, path: Path) -> Path:
        if not cv2.imwrite(str(path), self.img):
            raise OSError(f"{path}: cannot write the PNG")
        return path


def success_bars(
    path: Path,
    tasks: Sequence[str],
    rates_pct: Sequence[float],
    paper_pct: Sequence[float],
    title: str,
    paper_label: str = "framework",
) -> Path:
    """Bars of this bench's success rate per task, the paper's row ``paper_label`` beside
    each."""
    n = len(tasks)
    ax = _Axes((0.0, float(n)), (0.0, 100.0), title, "", "success [%]", x_ticks=False)
    for i, (task, ours, paper) in enumerate(zip(tasks, rates_pct, paper_pct, strict=True)):
        for j, (value, colour) in enumerate(((ours, BLUE), (paper, ORANGE))):
            a = ax.px(i + 0.15 + 0.35 * j, 0.0)
            b = ax.px(i + 0.15 + 0.35 * (j + 1), value)
            cv2.rectangle(ax.img, (a[0], b[1]), (b[0] - 2, a[1]), colour, -1)
            label = f"{value:.1f}".removesuffix(".0")
            _text(ax.img, label, ((a[0] + b[0]) // 2, b[1] - 10), 0.4, center=True)
        _text(ax.img, task, (ax.px(i + 0.5, 0.0)[0], H - BOTTOM + 16), center=True)
    _legend(ax.img, [("this bench", BLUE), (f"paper ({paper_label})", ORANGE)])
    return ax.save(path)


def histogram(path: Path, values: Sequence[float], title: str, xlabel: str) -> Path:
    """A histogram of ``values`` (about sqrt(n) bins); an empty axis when there are none."""
    vals = np.asarray([v for v in values if v is not None], float)
    if vals.size == 0:
        ax = _Axes((0.0, 1.0), (0.0, 1.0), title + " (none)", xlabel, "runs")
        return ax.save(path)
    lo, hi = float(vals.min()), float(vals.max())
    if hi - lo < 1e-9:
        lo, hi = lo - 0.5, hi + 0.5
    bins = max(1, min(30, round(math.sqrt(vals.size))))
    counts, edges = np.histogram(vals, bins=bins, range=(lo, hi))
    ax = _Axes((lo, hi), (0.0, float(counts.max())), title, xlabel, "runs")
    for c, e0, e1 in zip(counts, edges[:-1], edges[1:], strict=True):
        a, b = ax.px(e0, 0.0), ax.px(e1, float(c))
        if c:
            cv2.rectangle(ax.img, (a[0] + 1, b[1]), (b[0] - 1, a[1]), BLUE, -1)
    return ax.save(path)


def scatter(
    path: Path, xs: Sequence[float], ys: Sequence[float], title: str, xlabel: str, ylabel: str
) -> Path:
    """Points (x, y); the axes start at 0 (errors are magnitudes)."""
    x = np.asarray(xs, float)
    y = np.asarray(ys, float)
    x_hi = float(x.max()) if x.size else 1.0
    y_hi = float(y.max()) if y.size else 1.0
    ax = _Axes((0.0, x_hi or 1.0), (0.0, y_hi or 1.0), title, xlabel, ylabel)
    for u, v in zip(x, y, strict=True):
        cv2.circle(ax.img, ax.px(float(u), float(v)), 4, BLUE, -1, cv2.LINE_AA)
    return ax.save(path)


def _legend(img: np.ndarray, items: list[tuple[str, tuple[int, int, int]]]) -> None:
    x, y = W - RIGHT - 170, TOP - 34
    for label, colour in items:
        cv2.rectangle(img, (x, y - 5), (x + 12, y + 5), colour, -1)
        _text(img, label, (x + 18, y))
        y += 16
