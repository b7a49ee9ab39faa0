"""The corpus: published flows (`flows.py`) and maps (`maps.py`) as `System` objects.

System            one system: vector field or map, parameters, and (after `prepare`) the RK4
                  step, the mean period and a state on the attractor
all_systems       every corpus system, flows then maps, optionally only those named
PERIOD_HINTS      time scale of each flow used to start the step search (dysts' "period")

`prepare()` finds the time scales from the equations: the RK4 step (`reference.integrator_step`
at the hint), a transient of 200 hint periods, then the power-weighted mean period of the first
coordinate (`nolds_sc.theiler.mean_period`, the definition the estimators use) from 400 hint
periods sampled 100 times per hint period. Records are sampled in units of that mean period.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import reference as ref

#: Time scale of each flow (dysts' metadata field "period"), used only as the starting point
#: of the step search and of the transient; the mean period used everywhere else is computed.
PERIOD_HINTS = {
    "Aizawa": 2.5837, "Arneodo": 3.1641, "ArnoldWeb": 67.25, "BeerRNN": 181.58,
    "BickleyJet": 97826.57, "BlinkingRotlet": 2.9520625, "Bouali": 3.0411, "BurkeShaw": 0.78333,
    "CaTwoPlusQuasiperiodic": 0.65614, "CellularNeuralNetwork": 3.2, "ChenLee": 2.8043,
    "CircadianRhythm": 27.0, "Colpitts": 4.2676, "Dadras": 3.2886, "DoubleGyre": 13.953,
    "Duffing": 7.4496, "Finance": 9.8932, "ForcedBrusselator": 20.411,
    "ForcedVanDerPol": 14.476875, "GlycolyticOscillation": 50.45999420049144, "Hadley": 1.4541,
    "HastingsPowell": 135.19, "HindmarshRose": 1.752, "HyperBao": 0.5831505997603473,
    "HyperJha": 0.8564467295817622, "HyperLu": 0.7162856981996777,
    "HyperQi": 0.06186038560173437, "HyperWang": 0.6481520567576332,
    "HyperYan": 0.9127028626966961, "IsothermalChemical": 0.7302799999999999,
    "JerkCircuit": 19.4546, "Laser": 0.94667, "LiuChen": 8.0164, "Lorenz84": 6.2586,
    "LorenzBounded": 1.3716, "LorenzStenflo": 3.8877142857142855, "LuChenCheng": 0.92333,
    "MultiChua": 2.2586, "NoseHoover": 5.8673, "OscillatingFlow": 23.857,
    "PehlivanWei": 3.7487330316742087, "Qi": 0.40820999999999996,
    "RabinovichFabrikant": 2.3356, "RikitakeDynamo": 5.8975, "Rucklidge": 6.0721,
    "SaltonSea": 0.96738, "SprottA": 6.3728461538461545, "SprottC": 8.8852, "SprottF": 19.244,
    "SprottH": 20.229, "SprottJ": 4.836, "SprottK": 7.006, "SprottM": 5.3644, "SprottN": 4.8135,
    "SprottP": 5.3414, "SprottR": 7.0133, "SprottTorus": 13.607,
    "SwingingAtwood": 0.3417647058823529, "ThomasLabyrinth": 6.05, "Tsucs2": 0.34526,
    "VallisElNino": 2.2087, "WangSun": 26.958, "YuWang": 1.3366, "ZhouChen": 0.87518,
}


@dataclass
class System:
    name: str
    kind: str  # "flow" or "map"
    rhs: object
    p: np.ndarray
    x0: np.ndarray
    citation: str = ""
    param_names: tuple = ()
    note: str = ""
    # filled by prepare() (flows), or given from the stored reference table
    step: float = math.nan  # RK4 step (time units)
    step_deviation: float = math.nan
    mean_period: float = 1.0  # time units (flows), 1 iteration (maps)
    state: np.ndarray | None = None  # a state on the attractor
    time: float = 0.0  # the time of that state (non-autonomous flows)
    scale: float = math.nan  # std of the first coordinate
    info: dict = field(default_factory=dict)

    @property
    def steps_per_period(self) -> float:
        return self.mean_period / self.step

    def prepare(self):
        """Find the step, the transient end, the mean period (see the module docstring)."""
        if self.kind == "map":
            traj, s = ref.map_trajectory(self.rhs, self.x0, self.p, n=10_000)
            self.state, self.scale = s, float(np.std(traj[:, 0]))
            self.mean_period = 1.0
            return self
        from nolds_sc.theiler import mean_period

        hint = PERIOD_HINTS[self.name]
        h, dev = ref.integrator_step(self.rhs, self.x0, self.p, period=hint, scale=1.0)
        m = max(1, int(round(hint / h)))
        s, t = ref.flow_advance(self.rhs, self.x0, self.p, h=h, n=200 * m)
        probe, _, _ = ref.flow_trajectory(self.rhs, s, self.p, h=h, m=max(1, m // 100),
                                          n=40_000, t0=t)
        # the attractor's size: the median of the coordinates' spreads (a forced system's phase
        # grows without bound and must not set the tolerance)
        scale = float(np.median(np.std(probe, axis=0)))
        # the step again, from the attractor and against its size
        h, dev = ref.integrator_step(self.rhs, s, self.p, period=hint, scale=scale, t0=t)
        dt_probe = h * max(1, m // 100)
        self.step, self.step_deviation = float(h), float(dev)
        self.mean_period = float(mean_period(probe[:, 0]) * dt_probe)
        self.state, self.time = s, float(t)
        self.scale = float(np.std(probe[:, 0]))
        return self

    def record(self, n, *, samples_per_period=50, noise=0.0, seed=0):
        """(series, dt): the first coordinate, n samples at `samples_per_period` per mean period
        (maps: every iterate), starting `seed` x 97 mean periods (maps: x 997 iterates) after the
        stored attractor state, plus Gaussian white noise of `noise` x its standard deviation."""
        if self.state is None:
            self.prepare()
        rng = np.random.default_rng(seed)
        if self.kind == "map":
            _, s = ref.map_trajectory(self.rhs, self.state, self.p, n=997 * seed + 1)
            traj, _ = ref.map_trajectory(self.rhs, s, self.p, n=n)
            dt = 1.0
        else:
            dt = self.mean_period / samples_per_period
            m = max(1, math.ceil(dt / self.step))
            h = dt / m
            s, t = ref.flow_advance(self.rhs, self.state, self.p, h=h,
                                    n=int(97 * seed * samples_per_period * m), t0=self.time)
            traj, _, _ = ref.flow_trajectory(self.rhs, s, self.p, h=h, m=m, n=n, t0=t)
        x = traj[:, 0].copy()
        if noise:
            x += noise * np.std(x) * rng.standard_normal(n)
        return x, dt


def _make(entry, kind):
    params = tuple(entry["params"])
    return System(name=entry["name"], kind=kind, rhs=entry["rhs"],
                  p=np.array([v for _, v in params], float),
                  x0=np.array(entry["x0"], float), citation=entry.get("citation", ""),
                  param_names=tuple(k for k, _ in params), note=entry.get("note", ""))


def all_systems(names=None):
    """Every corpus system (flows, then maps), or only those in `names`."""
    from .flows import FLOWS
    from .maps import MAPS

    out = [_make(e, "flow") for e in FLOWS] + [_make(e, "map") for e in MAPS]
    if names is not None:
        wanted = set(names)
        out = [s for s in out if s.name in wanted]
    return out
