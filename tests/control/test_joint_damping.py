"""The joint trajectory controller's modal damping."""

from __future__ import annotations

import numpy as np

from control.joint_controller import modal_damping


def test_a_diagonal_inertia_gets_the_per_joint_damping() -> None:
    M, K = np.diag([1.0, 2.0, 0.5]), np.array([100.0, 50.0, 10.0])
    assert np.allclose(modal_damping(M, K, 0.7), np.diag(2 * 0.7 * np.sqrt(K * np.diag(M))))


def test_each_mode_is_damped_by_zeta() -> None:
    rng = np.random.default_rng(0)
    A = rng.normal(size=(7, 7))
    M = A @ A.T + 0.1 * np.eye(7)
    K = rng.uniform(10.0, 600.0, 7)
    D = modal_damping(M, K, 1.0)
    # in the coordinates where M is the identity, D and K share eigenvectors and each
    # eigenvalue of D is 2 sqrt of K's
    w, V = np.linalg.eigh(M)
    inv_root = (V / np.sqrt(w)) @ V.T
    k, U = np.linalg.eigh(inv_root @ np.diag(K) @ inv_root)
    d = np.diag(U.T @ inv_root @ D @ inv_root @ U)
    assert np.allclose(d, 2.0 * np.sqrt(k))
    assert np.allclose(D, D.T) and np.linalg.eigvalsh(D).min() > 0.0


def _delayed_loop(M: np.ndarray, K: np.ndarray, D: np.ndarray, delay: int) -> float:
    """Largest |q| after 2 s of a PD hold about 0 from q = 0.1, the command applied ``delay``
    1 ms cycles after the state it was computed from (a robot's network loop)."""
    dt, q, dq = 1e-3, np.full(len(K), 0.1), np.zeros(len(K))
    queue = [np.zeros(len(K))] * delay
    M_inv = np.linalg.inv(M)
    for _ in range(2000):
        queue.append(-K * q - D @ dq)
        tau = queue.pop(0)
        dq = dq + dt * (M_inv @ tau)
        q = q + dt * dq
    return float(np.abs(q).max())


def test_two_joints_in_line_oscillate_with_per_joint_damping_not_with_modal() -> None:
    # joints 1 and 3 in line: large inertias that move together, their difference light
    # (an FR3 at q2 = 0 with 0.1 kg m^2 of rotor inertia each, in round numbers)
    M = np.array([[1.0, 0.9], [0.9, 0.95]])
    K = np.array([600.0, 600.0])
    per_joint = np.diag(2.0 * np.sqrt(K * np.diag(M)))
    assert _delayed_loop(M, K, per_joint, delay=2) > 1.0  # it grows
    assert _delayed_loop(M, K, modal_damping(M, K, 1.0), delay=2) < 1e-3  # it settles
