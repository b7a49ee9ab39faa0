"""Frozen result dataclasses of the simulator (no numerics).

Index
-----
ImpactLog        one row per applied impact: time, link, d, normal velocities, impulse, energy lost
SimRecord        uniformly sampled record of link-5 position, crank and slider, plus the impact log
GroundTruthResult  the model's own largest exponent with its convergence curve
LyapunovSpectrumResult   its leading k exponents, Kaplan-Yorke dimension, contraction check
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .params import SimParams

__all__ = ["ImpactLog", "SimRecord", "GroundTruthResult", "LyapunovSpectrumResult"]


def _ro(a) -> np.ndarray:
    a = np.array(a, dtype=np.float64, copy=True)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class ImpactLog:
    """Applied impacts, one entry per impact (arrays of equal length).

    Attributes
    ----------
    t_s : impact time (s)
    link : impacted link, paper numbering 2..n+1
    d_m : distance of the contact point from node A_link along the link (m)
    u_minus_m_s, u_plus_m_s : normal relative velocity n.(v_sphere - v_E) before/after (m/s);
        u_minus < 0 (approach), u_plus = -e u_minus
    impulse_N_s : normal impulse P on the sphere (N s), >= 0
    friction_impulse_N_s : tangential impulse (N s), 0 unless mu > 0
    energy_lost_J : kinetic energy lost by mechanism plus sphere (J), >= 0
    dT_mech_J : change of the mechanism's kinetic energy (J)
    sphere : index k of the sphere (release number)
    theta1_rad : crank angle at the impact (rad, unwrapped)
    x_contact_m, y_contact_m : contact point (m)
    w_total_1_kg, w_sphere_1_kg : normal inverse masses w_m + w_s and w_s (1/kg)
    Gqdot_plus_m_s : slider velocity residual G qdot right after the jump (m/s)
    ut_minus_m_s, ut_plus_m_s : tangential relative velocity before/after (m/s)
    """

    t_s: np.ndarray
    link: np.ndarray
    d_m: np.ndarray
    u_minus_m_s: np.ndarray
    u_plus_m_s: np.ndarray
    impulse_N_s: np.ndarray
    friction_impulse_N_s: np.ndarray
    energy_lost_J: np.ndarray
    dT_mech_J: np.ndarray
    sphere: np.ndarray
    theta1_rad: np.ndarray
    x_contact_m: np.ndarray
    y_contact_m: np.ndarray
    w_total_1_kg: np.ndarray
    w_sphere_1_kg: np.ndarray
    Gqdot_plus_m_s: np.ndarray
    ut_minus_m_s: np.ndarray
    ut_plus_m_s: np.ndarray

    @classmethod
    def from_array(cls, a: np.ndarray, names: tuple[str, ...]) -> "ImpactLog":
        a = np.asarray(a, dtype=np.float64).reshape(-1, len(names))
        return cls(**{name: _ro(a[:, i]) for i, name in enumerate(names)})

    def __len__(self) -> int:
        return int(self.t_s.shape[0])

    def to_dict(self) -> dict:
        return {k: getattr(self, k).tolist() for k in self.__dataclass_fields__}


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class SimRecord:
    """Uniformly sampled record of one simulation.

    Attributes
    ----------
    t_s : sample times (s), uniform with step ``dt_s``
    x_c5_m, y_c5_m : mass centre of the output link (link 5 by default) (m)
    theta1_rad, omega1_rad_s : crank angle (unwrapped) and speed
    x_slider_m : slider position (m)
    bend_c5_rad : bending of the output link: the mean of the spring angles at its two end
        joints, (Theta_{i+1} - Theta_{i-1}) / 2 for link i (rad); what a strain gauge on the link
        measures, up to the factor h k_t / (2 l E I) (surface strain per radian)
    states : (n_samples, 2N) array (q in rad, qdot in rad/s) or None (``all_states=False``)
    work_motor_J, work_damping_J : cumulative motor and damping work since t = 0 (J)
    impacts : ImpactLog of the impacts within the recorded window
    impacts_all : ImpactLog of every impact since t = 0 (transient included)
    params : SimParams used; link : output link; dt_s : sampling interval (s)
    transient_s : discarded initial time (s); nfev : right-hand-side evaluations; wall_s : run time
    """

    t_s: np.ndarray
    x_c5_m: np.ndarray
    y_c5_m: np.ndarray
    theta1_rad: np.ndarray
    omega1_rad_s: np.ndarray
    x_slider_m: np.ndarray
    bend_c5_rad: np.ndarray
    work_motor_J: np.ndarray
    work_damping_J: np.ndarray
    states: np.ndarray | None
    impacts: ImpactLog
    impacts_all: ImpactLog
    params: SimParams
    link: int
    dt_s: float
    transient_s: float
    rtol: float
    atol: float
    nfev: int
    wall_s: float

    def __len__(self) -> int:
        return int(self.t_s.shape[0])


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class GroundTruthResult:
    """Largest Lyapunov exponent of the model by two-trajectory renormalisation (spec 5.5).

    Attributes
    ----------
    exponent : float, nats/s
    exponent_bits : float, bits/s (exponent / ln 2)
    exponent_per_revolution : float, nats per mean crank revolution
    spread : float, nats/s; half the range of the running estimate over the last half of the run
    spread_std : float, nats/s; standard deviation of the running estimate over the last half
    stderr : float, nats/s; batch-means standard error (10 consecutive blocks of renormalisations)
    converged : bool, spread <= 5 % of |exponent| (or the target_spread asked of lyapunov)
    t_s : renormalisation times (s); log_stretch : ln(d_k / delta0) at each
    running : running estimate (nats/s) after each renormalisation (the convergence curve)
    mean_revolution_s : mean crank revolution time over the run (s)
    n_renormalisations, skipped : renormalisations done / intervals without one (impact mismatch)
    delta0 : initial separation in z = (q_ind, qdot_ind / omega0)
    params : SimParams; settings : dict of the estimator settings; wall_s : run time (s)
    """

    exponent: float
    exponent_bits: float
    exponent_per_revolution: float
    spread: float
    spread_std: float
    stderr: float
    converged: bool
    t_s: np.ndarray
    log_stretch: np.ndarray
    running: np.ndarray
    mean_revolution_s: float
    n_renormalisations: int
    skipped: int
    delta0: float
    params: SimParams
    settings: dict = field(default_factory=dict)
    wall_s: float = 0.0

    def to_dict(self, *, curve: bool = False) -> dict:
        d = {
            "exponent": self.exponent,
            "exponent_bits": self.exponent_bits,
            "exponent_per_revolution": self.exponent_per_revolution,
            "spread": self.spread,
            "spread_std": self.spread_std,
            "stderr": None if self.stderr != self.stderr else self.stderr,  # nan -> null
            "converged": bool(self.converged),
            "units": {"exponent": "nats/s", "exponent_bits": "bits/s",
                      "exponent_per_revolution": "nats/revolution", "spread": "nats/s",
                      "stderr": "nats/s"},
            "mean_revolution_s": self.mean_revolution_s,
            "n_renormalisations": self.n_renormalisations,
            "skipped": self.skipped,
            "delta0": self.delta0,
            "settings": dict(self.settings),
            "wall_s": self.wall_s,
            "params": self.params.to_dict(),
        }
        if curve:
            d["t_s"] = self.t_s.tolist()
            d["running"] = self.running.tolist()
        return d


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class LyapunovSpectrumResult:
    """Leading k Lyapunov exponents of the model (k perturbed trajectories + QR), its
    Kaplan-Yorke dimension and the contraction rate along the reference trajectory.

    Attributes
    ----------
    k : int, number of exponents
    exponents : (k,) nats/s, in Gram-Schmidt order (descending up to the errors)
    exponents_bits : (k,) bits/s; exponents_per_revolution : (k,) nats per mean revolution
    stderr : (k,) nats/s; batch-means standard error (10 consecutive blocks; nan below 20
        impact renormalisations)
    spread : (k,) nats/s; half range of each running estimate over the last half of the run
    kaplan_yorke : Kaplan-Yorke dimension (nan when ``kaplan_yorke_complete`` is False)
    kaplan_yorke_complete : False when the k exponents still sum to >= 0 (dimension > k)
    kaplan_yorke_stderr : batch-means standard error of the dimension (nan if a block's
        dimension is undefined)
    sum_exponents : nats/s; the sum of the k exponents
    contraction_rate : nats/s; d ln(volume in z)/dt averaged over the same window along the
        reference, computed without perturbations: contraction_flow (smooth flow, -tr(D W)),
        contraction_impacts (sum of ln|det S| = 2 ln|(w_s - e w_m)/(w_m + w_s)|) and
        contraction_boundary (-Delta ln det M_red / span); equals sum_exponents when k = 2 n
    t_s : impact-renormalisation times (s); running : (n, k) running estimates there (nats/s)
    mean_revolution_s : mean crank revolution (s); span_s : time the estimate covers (s)
    n_renormalisations : impact renormalisations counted; n_substep_renormalisations : the
        renormalisations between impacts counted; skipped : intervals left out (impact mismatch)
    delta0 : separation in z; params : SimParams; settings : estimator settings
    warnings : tuple of str; wall_s : run time (s)
    """

    k: int
    exponents: np.ndarray
    exponents_bits: np.ndarray
    exponents_per_revolution: np.ndarray
    stderr: np.ndarray
    spread: np.ndarray
    kaplan_yorke: float
    kaplan_yorke_complete: bool
    kaplan_yorke_stderr: float
    sum_exponents: float
    contraction_rate: float
    contraction_flow: float
    contraction_impacts: float
    contraction_boundary: float
    t_s: np.ndarray
    running: np.ndarray
    mean_revolution_s: float
    span_s: float
    n_renormalisations: int
    n_substep_renormalisations: int
    skipped: int
    delta0: float
    params: SimParams
    settings: dict = field(default_factory=dict)
    warnings: tuple = ()
    wall_s: float = 0.0

    def __post_init__(self):
        for name in ("exponents", "exponents_bits", "exponents_per_revolution", "stderr",
                     "spread", "t_s", "running"):
            object.__setattr__(self, name, _ro(getattr(self, name)))

    def to_dict(self, *, curve: bool = False) -> dict:
        def num(v):
            v = float(v)
            return None if v != v else v  # nan -> null

        d = {
            "k": self.k,
            "exponents": [num(v) for v in self.exponents],
            "exponents_bits": [num(v) for v in self.exponents_bits],
            "exponents_per_revolution": [num(v) for v in self.exponents_per_revolution],
            "stderr": [num(v) for v in self.stderr],
            "spread": [num(v) for v in self.spread],
            "kaplan_yorke": num(self.kaplan_yorke),
            "kaplan_yorke_complete": bool(self.kaplan_yorke_complete),
            "kaplan_yorke_stderr": num(self.kaplan_yorke_stderr),
            "sum_exponents": num(self.sum_exponents),
            "contraction_rate": num(self.contraction_rate),
            "contraction_flow": num(self.contraction_flow),
            "contraction_impacts": num(self.contraction_impacts),
            "contraction_boundary": num(self.contraction_boundary),
            "units": {"exponents": "nats/s", "exponents_bits": "bits/s",
                      "exponents_per_revolution": "nats/revolution", "stderr": "nats/s",
                      "contraction_rate": "nats/s", "kaplan_yorke": "dimensionless"},
            "mean_revolution_s": self.mean_revolution_s,
            "span_s": self.span_s,
            "n_renormalisations": self.n_renormalisations,
            "n_substep_renormalisations": self.n_substep_renormalisations,
            "skipped": self.skipped,
            "delta0": self.delta0,
            "settings": dict(self.settings),
            "warnings": list(self.warnings),
            "wall_s": self.wall_s,
            "params": self.params.to_dict(),
        }
        if curve:
            d["t_s"] = self.t_s.tolist()
            d["running"] = self.running.tolist()
        return d
