"""The D435i-like noise model on synthetic depth and colour images (no rendering)."""

from __future__ import annotations

import numpy as np
import pytest

from sim.camera import ColorNoiseConfig, DepthNoiseConfig, apply_color_noise, apply_depth_noise


def test_depth_noise_grows_with_the_square_of_distance() -> None:
    cfg = DepthNoiseConfig(unit=0.0, dropout=0.0)
    rng = np.random.default_rng(0)
    stds = []
    for z in (0.4, 0.8):
        depth = np.full((200, 200), z, dtype=np.float32)
        stds.append(float(np.std(apply_depth_noise(depth, cfg, rng) - z)))
    expected = [z * z * cfg.subpixel / (cfg.focal_px * cfg.baseline) for z in (0.4, 0.8)]
    assert stds == pytest.approx(expected, rel=0.05)
    assert stds[1] / stds[0] == pytest.approx(4.0, rel=0.1)


def test_depth_is_quantised_to_the_unit() -> None:
    cfg = DepthNoiseConfig(unit=0.001, dropout=0.0)
    depth = np.full((50, 50), 0.5123, dtype=np.float32)
    out = apply_depth_noise(depth, cfg, np.random.default_rng(1))
    assert np.allclose(out / 0.001, np.round(out / 0.001), atol=1e-3)


def test_out_of_range_edges_and_dropout_are_invalid() -> None:
    cfg = DepthNoiseConfig(dropout=0.1, min_range=0.28)
    depth = np.full((100, 100), 0.5, dtype=np.float32)
    depth[:, :10] = 0.2  # too near
    depth[:, 60:] = 0.7  # a step: stereo shadow at the edge
    out = apply_depth_noise(depth, cfg, np.random.default_rng(2))
    assert np.all(out[:, :10] == 0.0)
    assert np.all(out[:, 59:61] == 0.0)
    interior = out[:, 15:55]
    assert np.mean(interior == 0.0) == pytest.approx(0.1, abs=0.02)


def test_same_seed_same_noise() -> None:
    depth = np.full((30, 30), 0.6, dtype=np.float32)
    cfg = DepthNoiseConfig(dropout=0.05)
    a = apply_depth_noise(depth, cfg, np.random.default_rng(7))
    b = apply_depth_noise(depth, cfg, np.random.default_rng(7))
    assert np.array_equal(a, b)


def test_colour_noise_has_the_configured_sigma_and_gain() -> None:
    rgb = np.full((200, 200, 3), 100, dtype=np.uint8)
    out = apply_color_noise(rgb, ColorNoiseConfig(sigma=3.0, gain=1.2), np.random.default_rng(3))
    assert out.dtype == np.uint8
    assert float(out.mean()) == pytest.approx(120.0, abs=0.2)
    assert float(out.astype(float).std()) == pytest.approx(3.0, rel=0.05)
