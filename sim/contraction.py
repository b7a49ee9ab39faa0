"""The phase-space contraction of the model computed along one trajectory, without any
perturbation: the check of the sum of the Lyapunov spectrum (sim.spectrum, whose module
docstring derives the formulas; also importable from there).

flow_divergence(model, q)           -tr(D W(q)): divergence of the smooth flow in (q, p)
ln_det_reduced_mass(model, q)       ln det of the mass matrix in the independent coordinates
ln_det_impact(w_total, w_sphere, e) ln |det| of the impact saltation matrix, per impact
_Recorder                           the three sampled along the reference of a spectrum run
"""
from __future__ import annotations

import numpy as np

from . import _kernels as kn
from .integrator import Trajectory
from .model import Model

__all__ = ["flow_divergence", "ln_det_reduced_mass", "ln_det_impact"]


def _reduced(model: Model, q: np.ndarray):
    """(M_red, T) for rows q: T = dq/dq_ind (N x n), M_red = T^T M T (n x n)."""
    q = np.atleast_2d(q)
    N = model.N
    n = N - 1
    s, c = np.sin(q), np.cos(q)
    sc = model.sig * c
    C = s[:, :, None] * s[:, None, :] + sc[:, :, None] * sc[:, None, :]
    M = model.A * C + np.diag(model.Iv)
    G = model.aC * sc
    T = np.zeros((q.shape[0], N, n))
    T[:, np.arange(n), np.arange(n)] = 1.0
    T[:, n, :] = -G[:, :n] / G[:, n:n + 1]
    Mr = np.einsum("rki,rkl,rlj->rij", T, M, T)
    return Mr, T


def _dissipation_matrix(model: Model) -> np.ndarray:
    """D = -dQ/dqdot (N x N): motor slope on the crank plus joint damping c_t K."""
    p = model.params
    N = model.N
    D = np.zeros((N, N))
    D[0, 0] = p.M0_N_m / p.omega0_rad_s
    for i in range(1, N - 1):
        D[i, i] += model.ct
        D[i + 1, i + 1] += model.ct
        D[i, i + 1] -= model.ct
        D[i + 1, i] -= model.ct
    return D


def flow_divergence(model: Model, q: np.ndarray) -> np.ndarray:
    """Divergence -tr(D W(q)) (1/s) of the smooth flow in the coordinates (q_ind, p).

    Parameters
    ----------
    model : Model
        From :func:`sim.model.build_model`.
    q : array (N,) or (m, N)
        Configurations (rad).

    Returns
    -------
    ndarray (m,)
        Divergence of the vector field in (q_ind, p = M_red qdot_ind), 1/s. The divergence in
        z = (q_ind, qdot_ind/omega0) is this minus d/dt ln det M_red(q(t)).
    """
    Mr, T = _reduced(model, q)
    W = T @ np.linalg.inv(Mr) @ np.swapaxes(T, 1, 2)
    D = _dissipation_matrix(model)
    return -np.einsum("ij,rji->r", D, W)


def ln_det_reduced_mass(model: Model, q: np.ndarray) -> np.ndarray:
    """ln det M_red(q) (M_red in kg m^2 units) for rows q (rad; shape (N,) or (m, N)) of the
    `model` (:func:`sim.model.build_model`); one value per row."""
    Mr, _ = _reduced(model, q)
    return np.linalg.slogdet(Mr)[1]


def ln_det_impact(w_total: np.ndarray, w_sphere: np.ndarray, e: float) -> np.ndarray:
    """ln |det S| of the impact saltation matrix: 2 ln |(w_s - e w_m)/(w_m + w_s)|.

    Parameters
    ----------
    w_total, w_sphere : array
        Normal inverse masses w_m + w_s and w_s (1/kg) of each impact (impact-log columns
        ``w_total_1_kg``, ``w_sphere_1_kg``).
    e : float
        Coefficient of restitution.
    """
    wt = np.asarray(w_total, dtype=np.float64)
    ws = np.asarray(w_sphere, dtype=np.float64)
    wm = wt - ws
    return 2.0 * np.log(np.abs(ws - e * wm) / wt)


class _Recorder:
    """Flow divergence and ln det M_red sampled along the reference, and its impacts."""

    def __init__(self, model: Model, dt: float):
        self.model = model
        self.dt = dt
        self.t: list[np.ndarray] = []
        self.div: list[np.ndarray] = []
        self.lnm: list[np.ndarray] = []
        self.imp: list[np.ndarray] = []

    def _add(self, t: np.ndarray, q: np.ndarray) -> None:
        Mr, T = _reduced(self.model, q)
        Wr = np.linalg.inv(Mr)
        W = T @ Wr @ np.swapaxes(T, 1, 2)
        self.t.append(t)
        self.div.append(-np.einsum("ij,rji->r", _dissipation_matrix(self.model), W))
        self.lnm.append(np.linalg.slogdet(Mr)[1])

    def start(self, tr: Trajectory) -> None:
        self._add(np.array([tr.t]), tr.y[None, :self.model.N])

    def advance(self, tr: Trajectory, t_end: float, stop_at_impact: bool):
        t_a = tr.t
        nmax = int((t_end - t_a) / self.dt) + 2
        st, imp, smp = tr.advance(t_end, samp_t0=t_a, samp_dt=self.dt, n_samples=nmax,
                                  samp_index=1, stop_at_impact=stop_at_impact)
        N = self.model.N
        ts = t_a + self.dt * np.arange(1, smp.shape[0] + 1)
        self._add(np.concatenate([ts, [tr.t]]),
                  np.concatenate([smp[:, :N], tr.y[None, :N]]))
        if imp.shape[0]:
            self.imp.append(imp)
        return st, imp

    def contraction(self, t0: float, t1: float) -> tuple[float, float, float]:
        """(flow integral, impact sum, boundary term) over [t0, t1] (nats)."""
        t = np.concatenate(self.t)
        div = np.concatenate(self.div)
        lnm = np.concatenate(self.lnm)
        order = np.argsort(t, kind="stable")
        t, div, lnm = t[order], div[order], lnm[order]
        sel = (t >= t0) & (t <= t1)
        t, div, lnm = t[sel], div[sel], lnm[sel]
        flow = float(np.sum(0.5 * (div[1:] + div[:-1]) * np.diff(t)))
        boundary = -float(lnm[-1] - lnm[0])
        imps = np.concatenate(self.imp) if self.imp else np.zeros((0, kn.N_LOG))
        sel = (imps[:, kn.L_T] > t0) & (imps[:, kn.L_T] <= t1)
        e = self.model.params.e_restitution
        jumps = float(np.sum(ln_det_impact(imps[sel, kn.L_WTOT], imps[sel, kn.L_WS], e)))
        return flow, jumps, boundary
