"""Python handle on the compiled integrator: one trajectory with its sphere bookkeeping.

Index
-----
Trajectory(params, ...)     state (q, qdot, work), time, step size, spheres in flight
Trajectory.advance(t_end)   integrate to t_end (optionally sampling, or stopping after an impact)
Trajectory.copy()           independent copy (for two-trajectory Lyapunov estimates)
Trajectory.project()        put the state back on the slider constraint (after editing it)
initial_state(params)       the spec 3.6 initial condition (undeformed rod,
                            theta1 = theta1* - omega0 t_imp0)
"""
from __future__ import annotations


import numpy as np

from . import _kernels as kn
from .model import Model, build_model, rigid_state
from .params import SimParams, validate

__all__ = ["Trajectory", "initial_state"]


def initial_state(p: SimParams) -> np.ndarray:
    """State (q, qdot, W_motor = 0, W_damp = 0) at t = 0 (model-spec section 3.6) of the
    SimParams `p`: the rigid slider-crank (`rigid_state`) at crank speed ``p.omega0_rad_s``,
    at the crank angle from which that speed reaches ``p.impact_theta1_rad`` at
    ``p.t_first_impact_s``."""
    th1 = p.impact_theta1_rad - p.omega0_rad_s * p.t_first_impact_s
    y = np.concatenate([rigid_state(p, th1, p.omega0_rad_s), [0.0, 0.0]])
    return y


def _fp(p: SimParams, m: Model, rtol: float, atol: float) -> np.ndarray:
    fp = np.zeros(kn.N_FP)
    x_drop, y_imp = p.drop_point
    dtd = p.drop_period_s
    fp[kn.FP_KT] = m.kt
    fp[kn.FP_CT] = m.ct
    fp[kn.FP_M0] = p.M0_N_m
    fp[kn.FP_OMEGA0] = p.omega0_rad_s
    fp[kn.FP_G] = p.g_m_s2
    fp[kn.FP_E] = p.e_restitution
    fp[kn.FP_MU] = p.mu_friction
    fp[kn.FP_WS00] = m.Ws[0, 0]
    fp[kn.FP_WS01] = m.Ws[0, 1]
    fp[kn.FP_WS11] = m.Ws[1, 1]
    fp[kn.FP_XDROP] = x_drop
    fp[kn.FP_YREL] = y_imp + p.contact_offset_m + p.drop_height_m
    fp[kn.FP_HC] = p.contact_offset_m
    fp[kn.FP_DTDROP] = dtd
    fp[kn.FP_TR0] = p.t_first_impact_s - dtd
    fp[kn.FP_THSTAR] = p.impact_theta1_rad
    fp[kn.FP_L1] = p.L1_m
    fp[kn.FP_L] = p.l_m
    fp[kn.FP_RTOL] = rtol
    fp[kn.FP_ATOL] = atol
    fp[kn.FP_HMAX] = dtd / 20.0
    fp[kn.FP_TPROJ] = dtd
    fp[kn.FP_MSPH] = p.sphere_mass_kg
    fp[kn.FP_YDEAD] = -(p.L1_m + p.L2_m) - 0.1
    return fp


class Trajectory:
    """One trajectory of the mechanism with its spheres; advanced by the numba kernel.

    Parameters
    ----------
    params : SimParams
    rtol, atol : float
        DOP853 tolerances (atol in rad and rad/s). Spec 4.1 recommends 1e-9 and 1e-11.
    y0 : array, optional
        Initial state (q, qdot) or (q, qdot, W_motor, W_damp); default :func:`initial_state`.
        It is projected onto the slider constraint.
    spheres : bool
        If False, no sphere is ever dropped (free mechanism; for tests).
    """

    def __init__(self, params: SimParams, *, rtol: float = 1e-9, atol: float = 1e-11,
                 y0: np.ndarray | None = None, spheres: bool = True):
        validate(params)
        if not (0 < rtol < 1 and 0 < atol < 1):
            raise ValueError(f"rtol = {rtol!r}, atol = {atol!r}; both must lie in (0, 1)")
        self.params = params
        self.model = build_model(params)
        self.fp = _fp(params, self.model, rtol, atol)
        self.ip = np.zeros(kn.N_IP, dtype=np.int64)
        self.ip[kn.IP_SCHED] = 0 if params.schedule == "clock" else 1
        self.ip[kn.IP_REIMP] = 1 if params.allow_reimpact else 0
        self.ip[kn.IP_MAXIMP] = 50
        N = self.model.N
        if y0 is None:
            y0 = initial_state(params)
        y0 = np.asarray(y0, dtype=np.float64)
        if y0.shape == (2 * N,):
            y0 = np.concatenate([y0, [0.0, 0.0]])
        if y0.shape != (2 * N + 2,):
            raise ValueError(f"y0 has shape {y0.shape}; need ({2 * N},) or ({2 * N + 2},)")
        self.y = np.ascontiguousarray(y0.copy())
        self.fst = np.zeros(kn.N_FS)
        self.fst[kn.FS_H] = 1e-5
        self.fst[kn.FS_TPROJ] = self.fp[kn.FP_TPROJ]
        self.cnt = np.zeros(kn.N_CNT, dtype=np.int64)
        self.sph = np.zeros((kn.MAXS, kn.N_SP))
        if spheres:
            self.cnt[kn.CNT_NEXTK] = 1
            kn._add_sphere(self.sph, self.fp[kn.FP_TR0], self.fp, 0)
        else:
            self.cnt[kn.CNT_NEXTK] = 1 << 40  # first release never comes
            self.fp[kn.FP_THSTAR] = 1e300
        self.project()

    def project(self) -> None:
        """Project the state onto the slider constraint (position and velocity), in place."""
        m = self.model
        ws = np.empty((m.N + 6, m.N))
        kn.project(self.y, m.A, m.Iv, m.sig, m.aC, ws, kn.size_tag(m.N))

    @property
    def t(self) -> float:
        return float(self.fst[kn.FS_T])

    @property
    def nfev(self) -> int:
        return int(self.cnt[kn.CNT_NFEV])

    def copy(self) -> "Trajectory":
        new = object.__new__(Trajectory)
        new.params = self.params
        new.model = self.model
        new.fp = self.fp.copy()
        new.ip = self.ip.copy()
        new.y = self.y.copy()
        new.fst = self.fst.copy()
        new.cnt = self.cnt.copy()
        new.sph = self.sph.copy()
        return new

    def advance(self, t_end: float, *, samp_t0: float = 0.0, samp_dt: float = 0.0,
                n_samples: int = 0, samp_index: int | None = None,
                stop_at_impact: bool = False, log_size: int = 64):
        """Integrate to ``t_end`` (s).

        Returns ``(status, impacts, samples)``: status is "done" or "impact" (stopped right after
        an impact when ``stop_at_impact``); impacts an (k, 18) array (columns
        ``_kernels.LOG_NAMES``); samples the states at t_i = samp_t0 + i samp_dt in
        (t, t_end], at most ``n_samples`` rows.
        """
        m = self.model
        if samp_index is not None:
            self.cnt[kn.CNT_ISAMP] = samp_index
        self.ip[kn.IP_STOPIMP] = 1 if stop_at_impact else 0
        samples = np.empty((max(n_samples, 1), self.y.shape[0]))
        self.cnt[kn.CNT_NSAMP] = 0
        logs = []
        while True:
            log = np.zeros((log_size, kn.N_LOG))
            self.cnt[kn.CNT_NIMP] = 0
            st = kn.integrate(self.y, float(t_end), self.fst, self.cnt, self.sph, m.A, m.Iv, m.w,
                              m.sig, m.aC, self.fp, self.ip, float(samp_t0),
                              float(samp_dt) if n_samples > 0 else 0.0, samples, log,
                              kn.size_tag(m.N))
            logs.append(log[:self.cnt[kn.CNT_NIMP]])
            if st == kn.ST_LOGFULL:
                continue
            if st == kn.ST_NOSLOT:
                raise RuntimeError("more than %d spheres in flight; the drop schedule piles "
                                   "spheres "
                                   "up (is the crank stalled?)" % kn.MAXS)
            if st == kn.ST_HMIN:
                raise RuntimeError(f"step size underflow at t = {self.t:.9g} s; the motion is not "
                                   "resolvable (check the parameters)")
            break
        impacts = np.concatenate(logs) if logs else np.zeros((0, kn.N_LOG))
        status = "impact" if st == kn.ST_IMPACT else "done"
        return status, impacts, samples[:self.cnt[kn.CNT_NSAMP]]
