"""The model's Lyapunov spectrum, Kaplan-Yorke dimension and phase-space contraction.

Index
-----
lyapunov_spectrum(params, k=...)   leading k exponents by k perturbed trajectories + QR
kaplan_yorke(exponents)             Kaplan-Yorke (Lyapunov) dimension of a spectrum
flow_divergence(model, q)           -tr(D W(q)): divergence of the smooth flow in (q, p)
ln_det_impact(w_total, w_sphere, e) ln |det| of the impact saltation matrix, per impact
ln_det_reduced_mass(model, q)       ln det of the mass matrix in the independent coordinates

Method (extends :func:`sim.lyapunov`, model-spec 5.5). A reference and k perturbed
trajectories, each with its own event detection, in the 2n = 14 independent coordinates
z = (theta1..theta_n, thetadot1..thetadot_n / omega0). Once per impact all k + 1 are
synchronised as in :func:`sim.lyapunov`: each is advanced past its own impact, then all to the
common time (latest impact) + margin * 2 pi/omega0 with no further impact in between. There,
and at ``substeps - 1`` further equal times between impacts, the k differences dz_i are
re-orthonormalised by modified Gram-Schmidt (dz = Q R) and the perturbed states reset to
z_ref + delta0 q_i; lambda_i = sum ln(R_ii / delta0) / elapsed time.

Why the extra renormalisations between impacts: the motor damps the crank speed at a rate
(M0/omega0) W_00 of 40-1000 1/s (W_00 the crank's constrained inverse inertia), so the most
contracted direction shrinks by e^-8 to e^-30 per revolution; a difference that small is buried
in the two trajectories' independent integration errors (a few 1e-8 per revolution at rtol
1e-9), and the tail of the spectrum would measure integrator noise. Renormalising every
1/``substeps`` of a revolution keeps every difference well above that noise.

Contraction check. The sum of all 14 exponents is the mean rate of change of ln(volume) in z.
Along the reference trajectory it is computed independently, without any perturbation:

* smooth flow: in the canonical coordinates (q_ind, p = M_red qdot_ind) the conservative part
  keeps volume (Liouville), so the divergence is that of the dissipative generalised forces,
  -tr(D W) with D = (M0/omega0) e_0 e_0^T + c_t K and W = T M_red^-1 T^T the constrained inverse
  mass matrix (spec 3.2); going back to z adds -d/dt ln det M_red (a boundary term after
  integration);
* impacts: the saltation matrix S = h_y + (F+ - h_y F- - h_t) g_y / (g_y F- + g_t) of the jump
  qdot+ = qdot- - W j_n P has det S = r^2 with r = (w_s - e w_m)/(w_m + w_s) (one factor r from
  the velocity jump along W j_n, one from the event-time correction; for a ball on a wall,
  w_s = 0, this is the familiar e^2). Frictionless impacts only (mu = 0).

``tests/sim/test_lyapunov_spectrum.py`` checks both formulas against finite-difference
Jacobian determinants of the integrated map.
"""
from __future__ import annotations

import math
import time
from typing import Callable

import numpy as np

from . import _kernels as kn
from .contraction import _Recorder, flow_divergence, ln_det_impact, ln_det_reduced_mass  # noqa: F401
from .integrator import Trajectory
from .lyapunov import _set_from_z, _z, check_renormalisation, start_after_impact
from .params import SimParams
from .results import LyapunovSpectrumResult

from nolds_sc.renames import renamed_keywords

__all__ = ["lyapunov_spectrum", "kaplan_yorke", "flow_divergence", "ln_det_impact",
           "ln_det_reduced_mass"]


# ------------------------------------------------------------------------ Kaplan-Yorke --

def kaplan_yorke(exponents) -> tuple[float, bool]:
    """Kaplan-Yorke dimension D = j + (lambda_1 + ... + lambda_j) / |lambda_{j+1}|.

    Parameters
    ----------
    exponents : sequence of float
        Lyapunov exponents (any order; sorted descending here).

    Returns
    -------
    (D, complete) : (float, bool)
        ``complete`` is False when the sum of all given exponents is still >= 0: the
        dimension is then only known to exceed ``len(exponents)`` and D is nan.
        D = 0 when the largest exponent is negative.

    References
    ----------
    Kaplan J. L., Yorke J. A. (1979), Chaotic behavior of multidimensional difference
    equations, Lecture Notes in Mathematics 730, 204-227.
    """
    lam = np.sort(np.asarray(exponents, dtype=np.float64))[::-1]
    if lam.size == 0 or not np.all(np.isfinite(lam)):
        return math.nan, False
    if lam[0] < 0:
        return 0.0, True
    s = np.cumsum(lam)
    j = int(np.nonzero(s >= 0)[0][-1])  # last index with a non-negative partial sum
    if j == lam.size - 1:
        return math.nan, False
    return float(j + 1 + s[j] / abs(lam[j + 1])), True


# --------------------------------------------------------------------------- spectrum --

def _mgs(D: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Modified Gram-Schmidt of the columns of D: (V, r) with V's columns orthogonal, not
    normalised (column i has norm r[i]), so that D = (V / r) R with R_ii = r[i]."""
    V = np.array(D, dtype=np.float64, copy=True)
    k = V.shape[1]
    r = np.empty(k)
    for i in range(k):
        r[i] = float(np.linalg.norm(V[:, i]))
        if r[i] == 0.0 or not np.isfinite(r[i]):
            continue
        qi = V[:, i] / r[i]
        for j in range(i + 1, k):
            V[:, j] -= (qi @ V[:, j]) * qi
    return V, r


@renamed_keywords(formerly_positional=("k",), revolutions="renormalisations",
                  seed="random_state")
def lyapunov_spectrum(params: SimParams, *, k: int = 4, renormalisations: int = 1000,
                      transient_revolutions: int = 100, substeps: int = 20,
                      delta0: float = 1e-6, margin: float = 0.05, discard: int | None = None,
                      rtol: float = 1e-9, atol: float = 1e-11, random_state: int = 0,
                      samples_per_revolution: int = 400,
                      progress: Callable[[float], None] | None = None
                      ) -> LyapunovSpectrumResult:
    """Leading k Lyapunov exponents of the simulated model and its Kaplan-Yorke dimension.

    Parameters
    ----------
    params : SimParams
        Parameter set; clock schedule (the paper's) and ``allow_reimpact=False``.
    k : int
        Number of exponents, 1 <= k <= 2 n (14 for the paper's 7 segments).
    renormalisations : int
        Impact-synchronised renormalisations (one per impact, about one per revolution; schema
        1 called it ``revolutions``).
    transient_revolutions : int
        Nominal revolutions (2 pi/omega0 each) integrated before the perturbations start.
    substeps : int
        Renormalisations per revolution: one after each impact plus ``substeps - 1`` at equal
        times T/substeps apart (T = 2 pi/omega0) until the next impact. ``substeps=1`` with
        ``k=1`` is exactly :func:`sim.lyapunov` (same calls, same floating-point result).
        Default 20: the fastest contraction (the motor) then shrinks a difference by at most
        about e^-2 between renormalisations.
    delta0 : float
        Separation of each perturbed trajectory in z (rad), restored at each renormalisation.
    margin : float
        Renormalise ``margin * T`` seconds after the latest of the k + 1 impacts.
    discard : int, optional
        Impact renormalisations at the start left out of the estimate (frame alignment).
        Default ``min(10, renormalisations // 4)``.
    rtol, atol : float
        Integrator tolerances of every trajectory.
    random_state : int
        Seed of the initial directions (``numpy.random.default_rng``).
    samples_per_revolution : int
        Samples of the reference per T for the flow-divergence integral of the contraction
        check (trapezoid rule).
    progress : callable, optional
        Called with the completed fraction.

    Returns
    -------
    LyapunovSpectrumResult
        Exponents (nats/s, in Gram-Schmidt order, which is descending up to the errors), their
        batch-means standard errors and spreads, the Kaplan-Yorke dimension, the sum of the
        exponents and the contraction rate computed along the reference trajectory, the
        convergence record and the settings.

    Notes
    -----
    Cost: k + 1 trajectories, about 0.04-0.07 s per trajectory and revolution at rtol 1e-9
    on the project's shared 2-core machine (measured for 400 revolutions after 100 transient
    ones: k = 6 took 127-273 s, k = 14 231-261 s, against 29-49 s for :func:`sim.lyapunov`).

    References
    ----------
    Benettin G., Galgani L., Giorgilli A., Strelcyn J.-M. (1980), Lyapunov characteristic
    exponents for smooth dynamical systems and for Hamiltonian systems; a method for
    computing all of them, Meccanica 15, 9-30.
    Müller P. C. (1995), Calculation of Lyapunov exponents for dynamic systems with
    discontinuities, Chaos, Solitons & Fractals 5, 1671-1681 (saltation matrices).
    """
    k, discard = _check_arguments(params, k, renormalisations, transient_revolutions, substeps,
                                  delta0, discard, margin, samples_per_revolution)
    n = params.n_segments
    dim = 2 * n
    t_wall = time.perf_counter()
    w0 = params.omega0_rad_s
    T = params.drop_period_s
    horizon = 10 * T
    dt_sub = T / substeps
    ref = Trajectory(params, rtol=rtol, atol=atol)
    ref.advance(transient_revolutions * T)
    start_after_impact(ref, horizon, margin * T)
    rec = _Recorder(ref.model, T / samples_per_revolution)
    rec.start(ref)
    rng = np.random.default_rng(random_state)
    U = rng.standard_normal((k, dim))
    zr = _z(ref, n, w0)
    V, r = _mgs(U.T)
    perts = []
    for i in range(k):
        p_i = ref.copy()
        _set_from_z(p_i, zr + V[:, i] * (delta0 / r[i]), n, w0)
        perts.append(p_i)
    ens = _Ensemble(ref, perts, rec, horizon)
    t0 = ref.t
    th0 = ref.y[0]
    sums = np.zeros(k)
    t_imp: list[float] = []
    cum: list[np.ndarray] = []
    n_sub = 0
    skipped = 0
    done = 0
    while done < renormalisations:
        at_impact, first = ens.advance(dt_sub if substeps > 1 else None, margin * T)
        zr = _z(ref, n, w0)
        Dz = np.empty((dim, k))
        for i in range(k):
            Dz[:, i] = _z(perts[i], n, w0) - zr
        bad = []
        if at_impact:
            sid0 = int(first[0][kn.L_SID])
            bad = [i for i in range(k) if int(first[i + 1][kn.L_SID]) != sid0]
        V, r = _mgs(Dz)
        if bad or not np.all(np.isfinite(r)) or np.any(r == 0.0):
            # a perturbed trajectory lost its one-to-one impact correspondence: restart it
            # from the reference along a fresh direction, rebuild the frame, count nothing
            skipped += 1
            bad = bad or [i for i in range(k) if not (np.isfinite(r[i]) and r[i] > 0)]
            for i in bad:
                ens.restart(i)
                Dz[:, i] = rng.standard_normal(dim)
            V, r = _mgs(Dz)
            ens.renormalise(zr, V, r, delta0, n, w0)
            if at_impact:
                done += 1
            continue
        if done >= discard:
            sums += np.array([math.log(x / delta0) for x in r])
            if at_impact:
                t_imp.append(ref.t)
                cum.append(sums.copy())
            else:
                n_sub += 1
        elif at_impact:
            t0 = ref.t
            th0 = ref.y[0]
        ens.renormalise(zr, V, r, delta0, n, w0)
        if at_impact:
            done += 1
            if progress is not None and done % 10 == 0:
                progress(done / renormalisations)
    if progress is not None:
        progress(1.0)
    settings = dict(k=k, renormalisations=renormalisations,
                    transient_revolutions=transient_revolutions, substeps=substeps, delta0=delta0, margin=margin, discard=discard,
                    rtol=rtol, atol=atol, random_state=random_state,
                    samples_per_revolution=samples_per_revolution,
                    coordinates="z = (theta1..theta_n, thetadot1..thetadot_n / omega0)",
                    orthonormalisation="modified Gram-Schmidt")
    t_rev = 2 * math.pi * (ref.t - t0) / (ref.y[0] - th0)
    return _result(params, k, t_imp, cum, t0, t_rev, rec, n_sub, skipped, delta0, settings, t_wall)


def _check_arguments(params, k, renormalisations, transient_revolutions, substeps, delta0,
                     discard, margin, samples_per_revolution):
    """Refuse what `lyapunov_spectrum` cannot do; returns (k, discard) (its default filled in)."""
    if params.allow_reimpact:
        raise ValueError("lyapunov_spectrum needs allow_reimpact=False (the sphere states would "
                         "have to be part of the perturbation)")
    if params.schedule != "clock":
        raise ValueError(f"schedule = {params.schedule!r}: lyapunov_spectrum supports the clock "
                         "schedule only (with crank-triggered drops the release times of the "
                         "spheres in flight join the state); use sim.lyapunov for the largest "
                         "exponent of schedule='crank'")
    dim = 2 * params.n_segments
    if not (isinstance(k, (int, np.integer)) and 1 <= k <= dim):
        raise ValueError(f"k = {k!r}; need an integer in [1, {dim}] (2 n independent "
                         "coordinates)")
    k = int(k)
    discard = check_renormalisation(renormalisations, transient_revolutions, delta0, discard,
                                    margin)
    if not (isinstance(substeps, int) and 1 <= substeps <= 1000):
        raise ValueError(f"substeps = {substeps!r}; need an integer in [1, 1000]")
    if not (isinstance(samples_per_revolution, int) and samples_per_revolution >= 10):
        raise ValueError(f"samples_per_revolution = {samples_per_revolution!r}; need an integer "
                         ">= 10")
    return k, discard


class _Ensemble:
    """The reference trajectory (recorded for the contraction rate) and its k perturbed copies,
    advanced together to the next renormalisation."""

    def __init__(self, ref, perts, rec, horizon):
        self.ref, self.perts, self.rec, self.horizon = ref, perts, rec, horizon
        self.trajs = [ref] + perts

    def adv(self, i, t_end, stop):
        if i == 0:
            return self.rec.advance(self.ref, t_end, stop)
        st_, imp_, _ = self.trajs[i].advance(t_end, stop_at_impact=stop)
        return st_, imp_

    def next_imp(self, i):
        st_, imp_ = self.adv(i, self.trajs[i].t + self.horizon, True)
        if st_ != "impact":
            raise RuntimeError(f"no impact within {self.horizon:.3g} s after t = "
                               f"{self.trajs[i].t:.6g} s; the estimate needs one impact per "
                               "revolution")
        return imp_[-1]

    def advance(self, dt_sub, margin_s):
        """To the next renormalisation: `dt_sub` later (None: no sub-steps), or, when one of
        them impacts before, past the same number of impacts each and to the common time
        `margin_s` after the last of them. Returns (at_impact, the first impact row of each)."""
        m = len(self.trajs)
        counts = [0] * m
        last = [0.0] * m
        first = [None] * m
        t_target = self.ref.t + dt_sub if dt_sub is not None else math.inf
        for i in range(m):
            if dt_sub is not None:
                st, imp = self.adv(i, t_target, True)
                if st == "impact":
                    counts[i] = 1
                    last[i] = imp[-1, kn.L_T]
                    first[i] = imp[-1]
            else:
                row = self.next_imp(i)
                counts[i] = 1
                last[i] = row[kn.L_T]
                first[i] = row
        at_impact = any(counts)
        if at_impact:
            for i in range(m):
                if counts[i] == 0:
                    row = self.next_imp(i)
                    counts[i] = 1
                    last[i] = row[kn.L_T]
                    first[i] = row
            self._synchronise(counts, last, margin_s)
        return at_impact, first

    def _synchronise(self, counts, last, margin_s):
        m = len(self.trajs)
        for _ in range(50):
            t_m = max(last) + margin_s
            for i in range(m):
                if self.trajs[i].t < t_m:
                    st, imp = self.adv(i, t_m, True)
                    if st == "impact":
                        counts[i] += 1
                        last[i] = imp[-1, kn.L_T]
            cmax = max(counts)
            if any(c < cmax for c in counts):
                for i in range(m):
                    if counts[i] < cmax:
                        row = self.next_imp(i)
                        counts[i] += 1
                        last[i] = row[kn.L_T]
                continue
            if all(tr.t == t_m for tr in self.trajs):
                return
        raise RuntimeError("could not synchronise the trajectories between impacts")

    def restart(self, i):
        """Perturbed trajectory i restarts from a copy of the reference."""
        self.perts[i] = self.ref.copy()
        self.trajs[i + 1] = self.perts[i]

    def renormalise(self, zr, V, r, delta0, n, w0):
        """Each perturbed trajectory at delta0 from the reference along its frame vector."""
        for i in range(len(self.perts)):
            self.perts[i].y[2 * n + 2:] = self.ref.y[2 * n + 2:]
            _set_from_z(self.perts[i], zr + V[:, i] * (delta0 / r[i]), n, w0)


def _result(params, k, t_imp, cum, t0, t_rev, rec, n_sub, skipped, delta0, settings, t_wall):
    """The exponents, their spread and standard errors, the Kaplan-Yorke dimension and the
    contraction rates, from the impact renormalisations."""
    dim = 2 * params.n_segments
    t_arr = np.asarray(t_imp)
    c_arr = np.asarray(cum).reshape(-1, k)
    if t_arr.size < 4:
        raise RuntimeError("fewer than 4 valid renormalisations; cannot estimate the exponents")
    # the estimate ends at the last impact renormalisation (sub-renormalisations after it are
    # dropped so that every block and the contraction cover the same window)
    running = c_arr / (t_arr - t0)[:, None]
    lam = running[-1].copy()
    half = running[running.shape[0] // 2:]
    spread = 0.5 * (half.max(axis=0) - half.min(axis=0))
    stderr = np.full(k, math.nan)
    ky_err = math.nan
    t_end = float(t_arr[-1])
    if t_arr.size >= 20:
        edges = np.linspace(0, t_arr.size, 11).astype(int)[1:] - 1
        tc = np.concatenate([[t0], t_arr[edges]])
        cc = np.vstack([np.zeros(k), c_arr[edges]])
        blocks = np.diff(cc, axis=0) / np.diff(tc)[:, None]
        stderr = np.std(blocks, axis=0, ddof=1) / math.sqrt(blocks.shape[0])
        kys = [kaplan_yorke(b) for b in blocks]
        if all(ok for _, ok in kys):
            v = np.array([d for d, _ in kys])
            ky_err = float(np.std(v, ddof=1) / math.sqrt(v.size))
    ky, ky_complete = kaplan_yorke(lam)
    flow, jumps, boundary = rec.contraction(t0, t_end)
    span = t_end - t0
    if params.mu_friction != 0.0:
        flow = jumps = boundary = math.nan  # det S = r^2 holds for frictionless impacts only
    warnings = []
    if not ky_complete:
        warnings.append(f"the sum of the {k} exponents is still >= 0: the Kaplan-Yorke "
                        f"dimension exceeds {k}; ask for more exponents")
    if k < dim:
        warnings.append(f"k = {k} < {dim}: the sum of the exponents is not the full "
                        "contraction rate (only k = 2 n can be compared with it)")
    if skipped:
        warnings.append(f"{skipped} renormalisation(s) skipped (impact mismatch); their "
                        "intervals count in the elapsed time, not in the stretches")
    lam_ro = lam.copy()
    return LyapunovSpectrumResult(
        k=k, exponents=lam_ro, exponents_bits=lam / math.log(2.0),
        exponents_per_revolution=lam * t_rev, stderr=stderr, spread=spread,
        kaplan_yorke=ky, kaplan_yorke_complete=ky_complete, kaplan_yorke_stderr=ky_err,
        sum_exponents=float(np.sum(lam)),
        contraction_rate=(flow + jumps + boundary) / span,
        contraction_flow=flow / span, contraction_impacts=jumps / span,
        contraction_boundary=boundary / span,
        t_s=t_arr, running=running, mean_revolution_s=float(t_rev),
        n_renormalisations=int(t_arr.size), n_substep_renormalisations=int(n_sub),
        skipped=skipped, delta0=delta0, span_s=float(span), params=params,
        settings=settings,
        warnings=tuple(warnings), wall_s=time.perf_counter() - t_wall)
