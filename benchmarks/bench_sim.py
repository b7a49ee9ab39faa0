"""Benchmark of the simulator: simulated seconds per wall second.

Usage::

    NUMBA_NUM_THREADS=1 python benchmarks/bench_sim.py [--t-end 30] [--material aluminum]
        [--omega0 30] [--kt-rule paper] [--dt-out 0.001] [--repeat 3]
    NUMBA_NUM_THREADS=1 python benchmarks/bench_sim.py --invariants

``--invariants`` prints the accuracy figures of issue 6 instead: energy drift without motor and
impacts, constraint residuals, restitution error and the work-energy residual with them.

Target (issue 6): >= 4 simulated s per wall s for the aluminium preset at omega0 = 30 rad/s with
the paper's k_t, default tolerances (rtol 1e-9, atol 1e-11) and 1 kHz output. The first call
compiles (or loads the numba cache); it is timed separately and not counted.
"""
import argparse
import os
import sys
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

import numpy as np  # noqa: E402

import sim  # noqa: E402
from sim.model import build_model, constraint, energy, rigid_state  # noqa: E402


def invariants(material: str, omega0: float, t_end: float) -> None:
    p = sim.preset(material, omega0)
    # 1. energy without motor and impacts, from a bent state (spec 5.1)
    q0 = p.replace(M0_N_m=0.0)
    y0 = rigid_state(q0, 1.0, 30.0)
    n = q0.n_segments
    y0[1:n + 1] += 0.03 * np.sin(np.pi * np.arange(n) / (n - 1))
    for rtol, atol in ((1e-10, 1e-12), (1e-9, 1e-11)):
        r = sim.simulate(q0, t_end=10.0, dt_out=1e-3, drop_spheres=False, y0=y0,
                         all_states=True, rtol=rtol, atol=atol)
        E = energy(build_model(q0), r.states)
        rel = np.abs(E - E[0]) / abs(E[0])
        slope = np.polyfit(r.t_s, E - E[0], 1)[0] / abs(E[0])
        print(f"energy (M0 = 0, no impacts, 10 s, rtol {rtol:g}): max |E - E0|/|E0| = "
              f"{rel.max():.2e}; drift {abs(slope):.2e} per s; 1-s max {rel[r.t_s <= 1].max():.2e}")
    # 2.-4. with motor and impacts
    r = sim.simulate(p, t_end=t_end, dt_out=1e-3, all_states=True)
    m = build_model(p)
    phi, gv = constraint(m, r.states)
    print(f"constraint over {t_end:g} s with motor and impacts: "
          f"max |phi| = {np.abs(phi).max():.2e} m, max |G qdot| = {np.abs(gv).max():.2e} m/s")
    imp = r.impacts_all
    err = np.abs(imp.u_plus_m_s / imp.u_minus_m_s + p.e_restitution)
    loss = 0.5 * (1 - p.e_restitution ** 2) * imp.u_minus_m_s ** 2 / imp.w_total_1_kg
    print(f"restitution over {len(imp)} impacts: max |u+/u- + e| = {err.max():.2e}; max relative "
          f"energy-loss error {np.max(np.abs(imp.energy_lost_J / loss - 1)):.2e}")
    E = energy(m, r.states)
    jumps = np.array([imp.dT_mech_J[imp.t_s <= t].sum() for t in r.t_s])
    res = (E - E[0]) - r.work_motor_J - r.work_damping_J - jumps
    print(f"work-energy residual: max {np.abs(res).max():.2e} J (motor work "
          f"{r.work_motor_J[-1]:.3g} J, sum of impact jumps {jumps[-1]:.3g} J)")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=30.0, help="simulated seconds per repeat")
    ap.add_argument("--material", default="aluminum")
    ap.add_argument("--omega0", type=float, default=30.0)
    ap.add_argument("--kt-rule", default="paper")
    ap.add_argument("--dt-out", type=float, default=1e-3)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--invariants", action="store_true", help="accuracy figures instead")
    a = ap.parse_args(argv)
    if a.invariants:
        invariants(a.material, a.omega0, a.t_end)
        return 0
    p = sim.preset(a.material, a.omega0, kt_rule=a.kt_rule)
    t0 = time.perf_counter()
    sim.simulate(p, t_end=0.05, dt_out=a.dt_out)
    warm = time.perf_counter() - t0
    print(f"first call (compile or cache load + 0.05 s simulated): {warm:.2f} s")
    rates = []
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        r = sim.simulate(p, t_end=a.t_end, dt_out=a.dt_out)
        wall = time.perf_counter() - t0
        rates.append(a.t_end / wall)
        print(f"{a.material} omega0={a.omega0:g} kt_rule={a.kt_rule}: {a.t_end:g} s simulated in "
              f"{wall:.2f} s wall -> {a.t_end / wall:.2f} sim s/wall s; "
              f"{r.nfev / a.t_end:.3g} RHS evaluations per simulated s; {len(r.impacts)} impacts")
    med = sorted(rates)[len(rates) // 2]
    print(f"best {max(rates):.2f}, median {med:.2f} simulated s per wall s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
