"""The board belief: the board pose as a Gaussian that every observation of a board feature
refines (an iterated extended Kalman update, i.e. Gauss-Newton on the prior plus the
observations, each weighted by its uncertainty).

The state is a small perturbation ``delta = [x, y, z, rx, ry, rz]`` (m, rad) of the mean pose in
the BOARD frame: ``base_T_board = mean @ exp(delta)``. An observation says that a point
measured in the base frame (a fingertip from the joint encoders) lies on a board feature, along
some board-frame directions: a touch of the top face constrains the normal (z), a touch of an
edge that edge's normal, a part that went into a hole the hole's plane. Its residual along each
direction d is ``d . (board_T_base(delta) p - f) / sigma``.

Pure numpy; the camera's estimate is the prior (``BoardBelief.from_estimate``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

Vec = NDArray[np.float64]
Mat = NDArray[np.float64]

#: Gauss-Newton iterations of one update (the model is nearly linear for mm and tenths of deg)
_ITERATIONS = 5
#: the Jacobian's finite-difference step (m, rad)
_EPS = 1e-7


@dataclass(frozen=True)
class Observation:
    """A measured point that lies on a board feature along some directions.

    Attributes:
        name: what was observed ("top 1", "edge -x a", "keyhole"), for the log.
        point: the measured point, base frame, m.
        feature: where that point is on the board, board frame, m.
        directions: board-frame unit vectors (k x 3) along which the point is on the feature.
        sigma: each direction's 1-sigma, m (k).
    """

    name: str
    point: Vec
    feature: Vec
    directions: Mat
    sigma: Vec

    def __post_init__(self) -> None:
        d = np.atleast_2d(np.asarray(self.directions, dtype=float))
        s = np.atleast_1d(np.asarray(self.sigma, dtype=float))
        if d.shape[1] != 3 or s.shape != (d.shape[0],):
            raise ValueError(f"observation {self.name}: k directions (k x 3) need k sigmas")
        if np.any(s <= 0.0):
            raise ValueError(f"observation {self.name}: sigma must be > 0")
        d = d / np.linalg.norm(d, axis=1, keepdims=True)
        object.__setattr__(self, "directions", d)
        object.__setattr__(self, "sigma", s)
        object.__setattr__(self, "point", np.asarray(self.point, dtype=float).reshape(3))
        object.__setattr__(self, "feature", np.asarray(self.feature, dtype=float).reshape(3))

    def residual(self, base_T_board: Mat) -> Vec:
        """Whitened residual (k) of the observation for a board pose."""
        R, t = base_T_board[:3, :3], base_T_board[:3, 3]
        local = R.T @ (self.point - t)
        return (self.directions @ (local - self.feature)) / self.sigma


def perturbed(mean: Mat, delta: Vec) -> Mat:
    """``mean @ exp(delta)``, delta = [x, y, z, rx, ry, rz] in the board frame."""
    T = np.eye(4)
    T[:3, :3] = pin.exp3(np.asarray(delta[3:], dtype=float))
    T[:3, 3] = delta[:3]
    return mean @ T


@dataclass(frozen=True)
class BoardBelief:
    """The board pose estimate and its uncertainty.

    Attributes:
        base_T_board: the mean pose, 4x4.
        covariance: 6x6 covariance of the board-frame perturbation [x, y, z, rx, ry, rz]
            (m^2, rad^2) about the mean.
        sources: what has refined it so far, in order (the camera first).
    """

    base_T_board: Mat
    covariance: Mat
    sources: tuple[str, ...] = field(default=())

    @classmethod
    def from_estimate(
        cls, base_T_board: Mat, sigma_xyz: Sequence[float], sigma_rpy: Sequence[float]
    ) -> BoardBelief:
        """A belief centred on an estimate (the camera's) with independent 1-sigmas, board
        frame: m along x, y, z and rad about them."""
        s = np.concatenate([np.asarray(sigma_xyz, float), np.asarray(sigma_rpy, float)])
        if s.shape != (6,) or np.any(s <= 0.0):
            raise ValueError("a belief needs six positive sigmas")
        return cls(np.array(base_T_board, dtype=float), np.diag(s**2), ("camera",))

    @property
    def sigma(self) -> Vec:
        """1-sigma of each perturbation axis: m (x, y, z), rad (rx, ry, rz)."""
        return np.sqrt(np.diag(self.covariance))

    def point_covariance(self, feature: Vec) -> Mat:
        """Covariance (3x3, board frame, m^2) of where a board point ``feature`` is."""
        f = np.asarray(feature, dtype=float)
        J = np.hstack([np.eye(3), -pin.skew(f)])  # d(exp(delta) f)/d delta at 0
        return J @ self.covariance @ J.T

    def lateral_sigma(self, base_point: Vec) -> float:
        """1-sigma (m) of the board's position in its own plane at a base-frame point: the
        largest axis of the x-y covariance there."""
        T = self.base_T_board
        f = T[:3, :3].T @ (np.asarray(base_point, dtype=float) - T[:3, 3])
        C = self.point_covariance(f)[:2, :2]
        return float(np.sqrt(max(np.linalg.eigvalsh(C)[-1], 0.0)))

    def mahalanobis(self, observation: Observation) -> float:
        """How far ``observation`` is from what the belief predicts, in standard deviations
        of their combined uncertainty (for gating outliers: a touch of something else)."""
        r, J = self._linearise([observation], np.zeros(6))
        S = J @ self.covariance @ J.T + np.eye(r.size)
        return float(np.sqrt(r @ np.linalg.solve(S, r)))

    def update(self, observations: Sequence[Observation], source: str) -> BoardBelief:
        """The belief after ``observations`` (Gauss-Newton from the mean, prior weighted by
        the covariance); the covariance is the inverse of the final information matrix."""
        if not observations:
            return self
        info0 = np.linalg.inv(self.covariance)
        delta = np.zeros(6)
        for _ in range(_ITERATIONS):
            r, J = self._linearise(observations, delta)
            step = np.linalg.solve(info0 + J.T @ J, info0 @ delta + J.T @ r)
            delta = delta - step
            if np.linalg.norm(step) < 1e-10:
                break
        _, J = self._linearise(observations, delta)
        cov = np.linalg.inv(info0 + J.T @ J)
        return BoardBelief(
            perturbed(self.base_T_board, delta), 0.5 * (cov + cov.T), (*self.sources, source)
        )

    def _linearise(self, observations: Sequence[Observation], delta: Vec) -> tuple[Vec, Mat]:
        """Whitened residuals at ``delta`` and their Jacobian (forward differences)."""

        def residuals(d: Vec) -> Vec:
            T = perturbed(self.base_T_board, d)
            return np.concatenate([o.residual(T) for o in observations])

        r = residuals(delta)
        J = np.empty((r.size, 6))
        for i in range(6):
            step = delta.copy()
            step[i] += _EPS
            J[:, i] = (residuals(step) - r) / _EPS
        return r, J

    def residuals(self, observations: Sequence[Observation]) -> Vec:
        """Each observation's residual at the mean, m (not whitened): for the log."""
        if not observations:
            return np.zeros(0)
        return np.concatenate([o.residual(self.base_T_board) * o.sigma for o in observations])
