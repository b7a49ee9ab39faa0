"""Parameter sets of the flexible slider-crank simulator (SI units throughout).

Index
-----
SimParams        frozen parameter set; every switch of model-spec section 7 is a field
aluminum(...)    preset of model-spec section 4, aluminium bar (E = 70 GPa, rho = 2700 kg/m^3)
steel(...)       same geometry, steel bar (E = 200 GPa, rho = 7850 kg/m^3)
preset(name)     look a preset up by name ("aluminum" or "steel")
validate(p)      raise ``ValueError`` for impossible parameters (called by ``simulate``)

Values marked [chosen] in ``model-spec.md`` are the defaults here; the paper gives none for them.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

__all__ = ["SimParams", "aluminum", "steel", "preset", "validate", "PRESETS"]

_KT_RULES = ("paper", "beam")
_SPHERE_MODELS = ("rigid", "lumped")
_SCHEDULES = ("clock", "crank")


@dataclass(frozen=True, slots=True, kw_only=True)
class SimParams:
    """One complete, immutable parameter set of the simulator.

    Parameters (all SI; the unit is in the name where it could be ambiguous)
    ----------
    material : str
        Label only ("aluminum", "steel" or anything).
    E_Pa, rho_kg_m3 : float
        Young's modulus (Pa) and density (kg/m^3) of the bar.
    n_segments : int
        Number n of rigid rod segments (links 2..n+1). Paper: 7.
    l_m : float
        Segment length (m). Paper: 0.045 m (so L2 = n l).
    L1_m : float
        Crank length (m). Paper: 0.12 m.
    h_m, b_m : float
        In-plane thickness (bending direction) and out-of-plane width of the bar (m)
        [chosen 1/8" x 1"].
    crank_mass_kg : float or None
        Crank mass (kg); None means the same bar, rho * b * h * L1 [chosen].
    m_slider_kg : float
        Slider point mass (kg) [chosen 0.05].
    J_motor_kg_m2 : float
        Motor rotor inertia added to the crank (kg m^2) [chosen 0].
    omega0_rad_s : float
        No-load motor speed (rad/s). Paper: 25, 30, 35.
    M0_N_m : float
        Motor stall torque (N m); torque M0 (1 - omega1/omega0) [chosen 5].
    kt_rule : {"paper", "beam"}
        Joint stiffness rule: paper k_t = EI/(n l) or beam-consistent k_t = EI/l (spec E8).
    kt_scale : float
        Extra factor on k_t (1 = as the rule says); large values approach the rigid limit.
    zeta : float
        Stiffness-proportional joint damping ratio of the first bending mode (dimensionless) [0].
    g_m_s2 : float
        Gravity (m/s^2), acting along -y.
    e_restitution : float
        Newton's coefficient of restitution in [0, 1]. Paper: 0.5.
    mu_friction : float
        Coulomb friction coefficient at the impact (>= 0) [chosen 0].
    sphere_mass_kg : float
        Total sphere mass M (kg). Paper: 0.1.
    sphere_particles : int
        Number q of ring particles. Paper: 8.
    sphere_radius_m : float
        Ring circumradius R (m) [chosen 0.02]; does not affect the rod.
    sphere_k_N_m : float
        Cross-spring constant k_s (N/m) [chosen 5000].
    sphere_model : {"rigid", "lumped"}
        Impact mass of the sphere: S1 rigid body of mass M, or S2 lumped ring (impulse on P_q only).
    schedule : {"clock", "crank"}
        Drop schedule: A clock-driven every 2 pi/omega0, or B released when theta1 crosses
        theta1* + 2 pi k.
    impact_link : int
        Paper number s (2..n+1) of the nominally impacted link [chosen 5].
    impact_distance_m : float or None
        Distance d from node A_s of the nominal impact point (m); None means l/2 [chosen].
    impact_theta1_rad : float
        Crank angle theta1* at the nominal impact (rad) [chosen pi/2].
    contact_offset_m : float
        Contact offset h_c above the rod centreline (m) [chosen 0].
    t_first_impact_s : float
        Nominal time of the first impact (s). Paper: 0.004.
    allow_reimpact : bool
        If True a sphere keeps flying ballistically after its impact and may hit again
        (rigid sphere only). Default False: one impact per sphere, as in the paper.
    """

    material: str = "aluminum"
    E_Pa: float = 70e9
    rho_kg_m3: float = 2700.0
    n_segments: int = 7
    l_m: float = 0.045
    L1_m: float = 0.12
    h_m: float = 3.175e-3
    b_m: float = 25.4e-3
    crank_mass_kg: float | None = None
    m_slider_kg: float = 0.05
    J_motor_kg_m2: float = 0.0
    omega0_rad_s: float = 30.0
    M0_N_m: float = 5.0
    kt_rule: str = "paper"
    kt_scale: float = 1.0
    zeta: float = 0.0
    g_m_s2: float = 9.81
    e_restitution: float = 0.5
    mu_friction: float = 0.0
    sphere_mass_kg: float = 0.1
    sphere_particles: int = 8
    sphere_radius_m: float = 0.02
    sphere_k_N_m: float = 5000.0
    sphere_model: str = "rigid"
    schedule: str = "clock"
    impact_link: int = 5
    impact_distance_m: float | None = None
    impact_theta1_rad: float = math.pi / 2
    contact_offset_m: float = 0.0
    t_first_impact_s: float = 0.004
    allow_reimpact: bool = False

    # ---- derived quantities (properties; no numerics beyond closed forms) ----
    @property
    def L2_m(self) -> float:
        """Undeformed rod length n l (m)."""
        return self.n_segments * self.l_m

    @property
    def area_m2(self) -> float:
        return self.b_m * self.h_m

    @property
    def I_m4(self) -> float:
        """Area moment b h^3 / 12 (m^4)."""
        return self.b_m * self.h_m ** 3 / 12.0

    @property
    def EI_N_m2(self) -> float:
        return self.E_Pa * self.I_m4

    @property
    def segment_mass_kg(self) -> float:
        return self.rho_kg_m3 * self.area_m2 * self.l_m

    @property
    def crank_mass(self) -> float:
        if self.crank_mass_kg is None:
            return self.rho_kg_m3 * self.area_m2 * self.L1_m
        return self.crank_mass_kg

    @property
    def kt_N_m_rad(self) -> float:
        """Joint stiffness k_t (N m/rad) by ``kt_rule`` times ``kt_scale``."""
        if self.kt_rule == "paper":
            kt = self.EI_N_m2 / (self.n_segments * self.l_m)
        else:
            kt = self.EI_N_m2 / self.l_m
        return kt * self.kt_scale

    @property
    def distance_m(self) -> float:
        """Nominal impact distance d from node A_s (m)."""
        return 0.5 * self.l_m if self.impact_distance_m is None else self.impact_distance_m

    @property
    def drop_period_s(self) -> float:
        """Nominal revolution time 2 pi / omega0 (s), the clock drop period."""
        return 2.0 * math.pi / self.omega0_rad_s

    @property
    def drop_height_m(self) -> float:
        """Fall height h_im = g (2 pi/omega0)^2 / 2 (m)."""
        return 0.5 * self.g_m_s2 * self.drop_period_s ** 2

    def rigid_rod_angle(self, theta1: float) -> float:
        """Rod inclination (clockwise, rad) of the rigid slider-crank at crank angle theta1."""
        return math.asin(self.L1_m * math.sin(theta1) / self.L2_m)

    @property
    def drop_point(self) -> tuple[float, float]:
        """(x_drop, y_E*) in m: the nominal impact point in rigid kinematics."""
        th1 = self.impact_theta1_rad
        thr = self.rigid_rod_angle(th1)
        s_along = (self.impact_link - 2) * self.l_m + self.distance_m
        x = self.L1_m * math.cos(th1) + s_along * math.cos(thr)
        y = self.L1_m * math.sin(th1) - s_along * math.sin(thr)
        return x, y

    def replace(self, **changes) -> "SimParams":
        """Return a copy with ``changes`` applied (``dataclasses.replace``)."""
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        d = dataclasses.asdict(self)
        d.update(kt_N_m_rad=self.kt_N_m_rad, x_drop_m=self.drop_point[0],
                 y_impact_m=self.drop_point[1], drop_height_m=self.drop_height_m,
                 drop_period_s=self.drop_period_s)
        return d


def aluminum(omega0_rad_s: float = 30.0, **changes) -> SimParams:
    """Aluminium preset of model-spec section 4 (E = 70 GPa, rho = 2700 kg/m^3) at crank speed
    `omega0_rad_s` (rad/s, default 30); `changes` override any field, E_Pa and rho_kg_m3
    included."""
    return SimParams(**{"material": "aluminum", "E_Pa": 70e9, "rho_kg_m3": 2700.0,
                        "omega0_rad_s": omega0_rad_s, **changes})


def steel(omega0_rad_s: float = 30.0, **changes) -> SimParams:
    """Steel preset of model-spec section 4 (E = 200 GPa, rho = 7850 kg/m^3) at crank speed
    `omega0_rad_s` (rad/s, default 30); `changes` override any field, E_Pa and rho_kg_m3
    included."""
    return SimParams(**{"material": "steel", "E_Pa": 200e9, "rho_kg_m3": 7850.0,
                        "omega0_rad_s": omega0_rad_s, **changes})


PRESETS = {"aluminum": aluminum, "steel": steel}


def preset(name: str, omega0_rad_s: float = 30.0, **changes) -> SimParams:
    """Preset by name: ``"aluminum"`` (alias ``"aluminium"``) or ``"steel"``, called with
    `omega0_rad_s` (the crank speed, rad/s) and `changes` (fields to override)."""
    key = {"aluminium": "aluminum"}.get(name, name)
    if key not in PRESETS:
        raise ValueError(f"unknown material {name!r}; use one of {sorted(PRESETS)}")
    return PRESETS[key](omega0_rad_s, **changes)


def _positive(p: SimParams, names: tuple[str, ...], *, allow_zero: bool = False) -> None:
    for name in names:
        v = getattr(p, name)
        if not math.isfinite(v) or v < 0 or (v == 0 and not allow_zero):
            need = ">= 0" if allow_zero else "> 0"
            raise ValueError(f"{name} = {v!r}; it must be finite and {need}")


def validate(p: SimParams) -> None:
    """Raise ``ValueError`` naming the parameter if ``p`` describes an impossible system."""
    _positive(p, ("E_Pa", "rho_kg_m3", "l_m", "L1_m", "h_m", "b_m", "m_slider_kg",
                  "omega0_rad_s", "kt_scale", "sphere_mass_kg", "sphere_radius_m",
                  "sphere_k_N_m", "t_first_impact_s"))
    _positive(p, ("J_motor_kg_m2", "M0_N_m", "zeta", "g_m_s2", "mu_friction"), allow_zero=True)
    if p.crank_mass_kg is not None:
        _positive(p, ("crank_mass_kg",))
    if not (isinstance(p.n_segments, int) and p.n_segments >= 2):
        raise ValueError(f"n_segments = {p.n_segments!r}; need an integer >= 2")
    if not (isinstance(p.sphere_particles, int) and p.sphere_particles >= 4):
        raise ValueError(f"sphere_particles = {p.sphere_particles!r}; need an integer >= 4")
    if not (0.0 <= p.e_restitution <= 1.0):
        raise ValueError(f"e_restitution = {p.e_restitution!r}; it must lie in [0, 1]")
    if p.kt_rule not in _KT_RULES:
        raise ValueError(f"kt_rule = {p.kt_rule!r}; use one of {_KT_RULES}")
    if p.sphere_model not in _SPHERE_MODELS:
        raise ValueError(f"sphere_model = {p.sphere_model!r}; use one of {_SPHERE_MODELS}")
    if p.schedule not in _SCHEDULES:
        raise ValueError(f"schedule = {p.schedule!r}; use one of {_SCHEDULES}")
    if p.L2_m <= p.L1_m * 1.5:
        raise ValueError(f"rod length n*l = {p.L2_m:.4g} m must exceed 1.5 * crank length "
                         f"L1 = {p.L1_m:.4g} m for a working slider-crank")
    if not (2 <= p.impact_link <= p.n_segments + 1):
        raise ValueError(f"impact_link = {p.impact_link!r}; links are numbered "
                         f"2..{p.n_segments + 1}")
    if not (0.0 <= p.distance_m <= p.l_m):
        raise ValueError(f"impact_distance_m = {p.distance_m!r}; it must lie in [0, l = {p.l_m}]")
    if p.allow_reimpact and p.sphere_model != "rigid":
        raise ValueError("allow_reimpact=True needs sphere_model='rigid' (the lumped ring's "
                         "post-impact internal motion is not integrated)")
    # the vertical drop line must cut the connecting rod at every crank angle:
    # x_A2 = L1 cos(theta1) <= L1 and x_C >= L2 - L1 (rigid kinematics)
    x_drop = p.drop_point[0]
    lo, hi = p.L1_m, p.L2_m - p.L1_m
    margin = 0.02 * p.L2_m
    if not (lo + margin < x_drop < hi - margin):
        raise ValueError(
            f"drop line x = {x_drop:.5f} m (impact_link={p.impact_link}, "
            f"impact_distance_m={p.distance_m:.4g}, impact_theta1_rad={p.impact_theta1_rad:.4g}) "
            f"misses the rod for some crank angles; it must lie in ({lo + margin:.4f}, "
            f"{hi - margin:.4f}) m")
