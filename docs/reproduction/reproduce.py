"""Regenerate every number and figure of docs/reproduction.md.

    python docs/reproduction/reproduce.py estimates  # exponents from the six link-5 records
    python docs/reproduction/reproduce.py checked    # what nolds-sc reports on them (checked)
    python docs/reproduction/reproduce.py switches   # ground truth + estimates, open choices
    python docs/reproduction/reproduce.py figures    # Figs. 4-8 equivalents (PNG)
    python docs/reproduction/reproduce.py tables     # the Markdown tables the page includes
    python docs/reproduction/reproduce.py spectrum   # the model's Lyapunov spectra (slow, ~25 min)
    python docs/reproduction/reproduce.py all        # the first five, in this order

The ground truth against omega0 comes from one `sc-sim sweep` command (see the page); this script
reads its table, docs/reproduction/ground_truth_sweep.csv. Outputs go next to this file.
It imports both `sim` and `nolds_sc`'s analyses, which the packages themselves never do (sim
imports only nolds_sc's executor and file writer): it plays the experimenter who simulates a
record and then analyses it as data.
"""
from __future__ import annotations

import json
import math
import os
import sys
import time
import warnings

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
DATA = os.path.join(ROOT, "data")
MATERIALS = ("aluminum", "steel")
OMEGAS = (25.0, 30.0, 35.0)
COLUMNS = ("x_c5_m", "y_c5_m")
# the paper's largest exponents ("in bits"; units not stated), Fig. 8 and the text of Sec. 5
PAPER = {("aluminum", 25.0): 0.40, ("aluminum", 30.0): 0.67, ("aluminum", 35.0): 0.91,
         ("steel", 25.0): 0.36, ("steel", 30.0): 0.54, ("steel", 35.0): 0.74}
LN2 = math.log(2.0)
SWITCHES = [  # (label, changes to the baseline of model-spec section 4)
    ("baseline (clock drops, paper k_t, rigid sphere, M0 = 5 N m)", {}),
    ("crank-triggered drops (schedule B)", {"schedule": "crank"}),
    ("beam k_t = EI/l", {"kt_rule": "beam"}),
    ("lumped-ring sphere (S2)", {"sphere_model": "lumped"}),
    ("M0 = 2.5 N m", {"M0_N_m": 2.5}),
    ("M0 = 10 N m", {"M0_N_m": 10.0}),
]


def _record(material, omega):
    return os.path.join(DATA, f"sim_{material}_w{omega:g}.csv")


def _num(v):
    return None if v is None or not math.isfinite(float(v)) else float(v)


# ---------------------------------------------------------------- estimates from the records --

def estimates() -> None:
    """Wolf, Rosenstein, Kantz, spectrum and a surrogate test on x and y of link 5."""
    from nolds_sc import (choose_embedding, lyap_kantz, lyap_rosenstein, lyap_spectrum,
                          lyap_wolf, read_series, surrogate_test)
    from nolds_sc.results import EstimateWarning

    out = []
    for material in MATERIALS:
        for omega in OMEGAS:
            for col in COLUMNS:
                t0 = time.perf_counter()
                ts = read_series(_record(material, omega), column=col)
                x = ts.data
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", EstimateWarning)
                    emb = choose_embedding(x)
                    kw = dict(dim=emb.dim, tau=emb.tau, theiler=emb.theiler, dt=ts.dt)
                    res = {"rosenstein": lyap_rosenstein(x, **kw), "kantz": lyap_kantz(x, **kw),
                           "wolf": lyap_wolf(x, **kw)}
                    spec = lyap_spectrum(x, **kw)
                    sur = surrogate_test(x, dim=emb.dim, tau=emb.tau, theiler=emb.theiler,
                                         n_surrogates=19, random_state=0)
                row = {"material": material, "omega0_rad_s": omega, "column": col,
                       "n_samples": int(x.size), "dt_s": ts.dt, "dim": emb.dim, "tau": emb.tau,
                       "theiler": emb.theiler, "auto": list(emb.auto),
                       "embedding_warnings": list(emb.warnings)}
                for name, r in res.items():
                    row[name] = {"exponent_nats_s": _num(r.exponent),
                                 "ci95": [_num(v) for v in r.ci95],
                                 "divergence": getattr(r, "divergence", None),
                                 "warnings": list(r.warnings)}
                row["spectrum"] = {"exponents": spec.exponents.tolist(),
                                   "spurious": spec.spurious.tolist(), "zero": spec.zero,
                                   "warnings": list(spec.warnings)}
                row["surrogates"] = {"statistic": sur.statistic, "p_value": sur.p_value,
                                     "reject": bool(sur.reject), "n": sur.n}
                row["wall_s"] = time.perf_counter() - t0
                out.append(row)
                print(f"{material:8s} {omega:4.0f} {col}: dim {emb.dim} tau {emb.tau} "
                      f"theiler {emb.theiler}; R {row['rosenstein']['exponent_nats_s']} "
                      f"K {row['kantz']['exponent_nats_s']} W {row['wolf']['exponent_nats_s']} "
                      f"spec {np.round(spec.exponents, 2)} zero {spec.zero}; surrogates "
                      f"p={sur.p_value:.2f}; {row['wall_s']:.0f} s", flush=True)
    _write_json("estimates.json", out)


def checked() -> None:
    """What `nolds-sc` itself reports on the six records (x and y of link 5), every cross-check
    on: the default `lyap`, `lyap --method wolf` (the paper's method) and `lyapspec`, each
    `--json` (about 4 min) -> checked.json, which the claims table reads."""
    import subprocess

    out = []
    for material in MATERIALS:
        for omega in OMEGAS:
            for col in COLUMNS:
                row = {"material": material, "omega0_rad_s": omega, "column": col}
                for key, args in (("default", ["lyap"]), ("wolf", ["lyap", "--method", "wolf"]),
                                  ("spectrum", ["lyapspec"])):
                    proc = subprocess.run([sys.executable, "-m", "nolds_sc", *args,
                                           _record(material, omega), "--column", col, "--json"],
                                          capture_output=True, text=True, check=True)
                    env = json.loads(proc.stdout)
                    r = env["result"]
                    lam, ci = ((r["exponents"][0], r["ci95"][0]) if key == "spectrum"
                               else (r["exponent"], r["ci95"]))
                    row[key] = {"exponent_nats_s": lam, "ci95": ci,
                                "divergence": r.get("divergence"),
                                "zero": r.get("zero") if key == "spectrum" else None,
                                "first_warning": (env["warnings"] or [None])[0]}
                out.append(row)
                print(f"{material:8s} {omega:4.0f} {col}: "
                      + ", ".join(f"{k} {row[k]['exponent_nats_s']}"
                                  for k in ("default", "wolf", "spectrum")), flush=True)
    _write_json("checked.json", out)


# --------------------------------------------------------------------------- switches sweep --

SWITCH_METHODS = ("rosenstein", "kantz", "wolf")


def switches() -> None:
    """Ground truth and data-based estimates at omega0 = 30 for each open choice of the paper:
    the sweep computes the ground truth and writes each point's record (sim runs no analysis);
    `nolds-sc lyap --json` then analyses every record with each method, here."""
    import tempfile

    from sim.sweep import SweepSettings, sweep, write_table

    points = [{"material": m, "omega0_rad_s": 30.0, **changes}
              for m in MATERIALS for _, changes in SWITCHES]
    out = os.path.join(HERE, "switches.csv")
    t0 = time.perf_counter()

    def progress(done, total, row):
        print(f"[{done}/{total}] {row.get('material')} {row.get('status')} "
              f"{row.get('gt_exponent_nats_s')} ({time.perf_counter() - t0:.0f} s)", flush=True)

    with tempfile.TemporaryDirectory(prefix="switches-") as records:
        settings = SweepSettings(renormalisations=3000, min_renormalisations=2000, rtol=1e-8,
                                 atol=1e-10, delta0=1e-5, record_columns=COLUMNS, record_revolutions=1000,
                                 records_dir=records)
        rows = sweep(points, out, settings, progress=progress)
        for row in rows:
            path = row.pop("record", "")
            wall = row.pop("wall_s", None)
            if row.get("status") == "ok" and path:
                for col in COLUMNS:
                    for method in SWITCH_METHODS:
                        row.update(analyse_record(path, col, method))
            row["record"], row["wall_s"] = "", wall
        write_table(rows, out)


def analyse_record(csv_path: str, column: str, method: str, surrogates: int = 0) -> dict:
    """Columns ``<column>_<method>_*`` from ``nolds-sc lyap --json`` on a record (the --json
    envelope, schema 2, docs/cli.md): exponent, interval, embedding, verdict, warnings."""
    import subprocess

    pre = f"{column}_{method}_"
    cmd = [sys.executable, "-m", "nolds_sc", "lyap", csv_path, "--column", column,
           "--method", method, "--json"]
    if surrogates and method != "wolf":
        cmd += ["--surrogates", str(surrogates)]
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=3600)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return {pre + "error": f"{type(exc).__name__}: {exc}"}
    if proc.returncode != 0:
        msg = (proc.stderr.strip().splitlines() or [f"exit code {proc.returncode}"])[-1]
        return {pre + "error": msg}
    env = json.loads(proc.stdout)
    d, emb = env["result"], env["selection"]["embedding"] or {}
    lo, hi = d.get("ci95") or (None, None)
    row = {pre + "exponent_nats_s": d.get("exponent"), pre + "ci_low": lo, pre + "ci_high": hi,
           pre + "dim": emb.get("dim"), pre + "tau": emb.get("tau"),
           pre + "divergence": d.get("divergence") or "n/a",
           pre + "n_warnings": len(env["warnings"]), pre + "error": ""}
    if "surrogates" in env["checks"]:
        row[pre + "surrogate_p"] = env["checks"]["surrogates"]["p_value"]
        row[pre + "surrogate_reject"] = env["checks"]["surrogates"]["reject"]
    return row


# ------------------------------------------------------------------------------- figures --

def figures() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    import sim
    from nolds_sc import delay_embed, read_series
    from nolds_sc.plots import plot

    # Fig. 4: link 5 with and without impacts over the first revolutions; the difference shows
    # what the impacts do (the rigid-body motion dominates x_C5 itself)
    p = sim.aluminum(30.0)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), layout="constrained")
    recs = {}
    for drop, lw, label in ((False, 1.0, "without impacts"), (True, 2.2, "with impacts")):
        recs[drop] = rec = sim.simulate(p, t_end=1.0, dt_out=2e-4, drop_spheres=drop)
        axes[0].plot(rec.t_s, rec.x_c5_m, lw=lw, label=label)
    for name in ("x_c5_m", "y_c5_m"):
        diff = (getattr(recs[True], name) - getattr(recs[False], name)) * 1e3
        axes[1].plot(recs[True].t_s, diff, lw=0.8, label=f"{name[0]}_C5 with - without")
    axes[0].set(xlabel="t [s]", ylabel="x_C5 [m]")
    axes[0].set_title("Fig. 4a: link 5, aluminium, omega0 = 30 rad/s", fontsize=9)
    axes[1].set(xlabel="t [s]", ylabel="difference [mm]")
    axes[1].set_title("with minus without impacts (first impact at 0.004 s)", fontsize=9)
    for ax in axes:
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    _save(fig, "fig4_link5_with_without_impact.png")

    # Figs. 5 and 6: 3-D phase portraits (delay coordinates of x_C5 from the records)
    est = _read_json("estimates.json")
    for k, material in enumerate(MATERIALS):
        fig = plt.figure(figsize=(13, 4.3), layout="constrained")
        for j, omega in enumerate(OMEGAS):
            ts = read_series(_record(material, omega), column="x_c5_m")
            row = next(r for r in est if r["material"] == material and r["omega0_rad_s"] == omega
                       and r["column"] == "x_c5_m")
            pts = np.asarray(delay_embed(ts.data[:6000], dim=3, tau=row["tau"]))
            ax = fig.add_subplot(1, 3, j + 1, projection="3d")
            ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], lw=0.25)
            ax.set_title(f"{material}, omega0 = {omega:g} rad/s, tau = {row['tau']} samples",
                         fontsize=9)
        _save(fig, f"fig{5 + k}_phase_portraits_{material}.png")

    # Fig. 7: the spectrum from data at 35 rad/s, and the ground truth's convergence
    from nolds_sc import choose_embedding, lyap_spectrum

    fig, axes = plt.subplots(1, 2, figsize=(11, 4), layout="constrained")
    for ax, material in zip(axes, MATERIALS):
        ts = read_series(_record(material, 35.0), column="x_c5_m")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            emb = choose_embedding(ts.data)
            spec = lyap_spectrum(ts.data, dim=emb.dim, tau=emb.tau, theiler=emb.theiler,
                                 dt=ts.dt)
        plot(spec, ax)
        ax.set_title(f"Fig. 7: spectrum from x_C5, {material}, omega0 = 35 rad/s", fontsize=9)
    _save(fig, "fig7_spectrum_from_data.png")

    # Fig. 8: largest exponent against omega0: ground truth, paper, estimates from the records
    rows = _sweep_rows()
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), layout="constrained", sharey=True)
    for ax, material in zip(axes, MATERIALS):
        rs = sorted((r for r in rows if r["material"] == material and r["status"] == "ok"),
                    key=lambda r: r["omega0_rad_s"])
        w = [r["omega0_rad_s"] for r in rs]
        ax.errorbar(w, [r["gt_exponent_nats_s"] for r in rs],
                    yerr=[2 * r["gt_stderr_nats_s"] for r in rs], marker="o", ms=3, capsize=2,
                    label="model's own exponent (ground truth, +-2 s.e.)")
        trev = {r["omega0_rad_s"]: r["mean_revolution_s"] for r in rs}
        pw = list(OMEGAS)
        ax.plot(pw, [PAPER[(material, o)] * LN2 for o in pw], "s--", color="k",
                label="paper, read as bits/s")
        ax.plot(pw, [PAPER[(material, o)] * LN2 / trev.get(o, 2 * math.pi / o) for o in pw],
                "^:", color="k", label="paper, read as bits/revolution")
        rec = [r for r in est if r["material"] == material and r["column"] == "x_c5_m"]
        for method, marker in (("wolf", "D"), ("rosenstein", "v"), ("kantz", "x")):
            pts = [(r["omega0_rad_s"], r[method]["exponent_nats_s"]) for r in rec
                   if r[method]["exponent_nats_s"] is not None]
            if pts:
                ax.plot(*zip(*pts), marker, ms=7, label=f"{method} from x_C5 (record)")
        ax.plot([r["omega0_rad_s"] for r in rec], [r["spectrum"]["exponents"][0] for r in rec],
                "*", ms=11, label="spectrum λ1 from x_C5 (record)")
        ax.set(xlabel="omega0 [rad/s]", title=f"Fig. 8: {material}")
        ax.grid(alpha=0.3)
        ax.axhline(0, color="0.6", lw=0.8)
    axes[0].set_ylabel("largest exponent [nats/s]")
    axes[1].legend(fontsize=7)
    _save(fig, "fig8_exponent_vs_omega0.png")


# -------------------------------------------------------------------------------- tables --

def tables() -> None:
    rows = _sweep_rows()
    est = _read_json("estimates.json")
    gt = {(r["material"], r["omega0_rad_s"]): r for r in rows if r["status"] == "ok"}
    long = {}
    with open(os.path.join(HERE, "ground_truth_8000.csv"), encoding="utf-8") as fh:
        import csv

        for r in csv.DictReader(fh):
            long.setdefault((r["material"], float(r["omega0_rad_s"])), []).append(r)
    lines = ["| material | omega0 [rad/s] | paper (\"bits\") | paper as bits/s → nats/s | "
             "paper as bits/rev → nats/s | ground truth, sweep [nats/s] (renormalisations, "
             "spread) | ground truth, long runs [nats/s] (revolutions, spread) | "
             "sweep in bits/s | sweep in bits/rev |",
             "|---|---|---|---|---|---|---|---|---|"]
    for m in MATERIALS:
        for o in OMEGAS:
            r = gt.get((m, o))
            runs = "; ".join(f"{float(x['exponent_nats_s']):.3f} ({x['revolutions']}, "
                             f"{100 * float(x['spread_rel']):.1f} %)" for x in long.get((m, o), []))
            trev = r["mean_revolution_s"] if r else 2 * math.pi / o
            head = (f"| {m} | {o:g} | {PAPER[(m, o)]:.2f} | {PAPER[(m, o)] * LN2:.3f} | "
                    f"{PAPER[(m, o)] * LN2 / trev:.3f} | ")
            if r is None:
                lines.append(head + f"not computed | {runs} | | |")
                continue
            lam = r["gt_exponent_nats_s"]
            lines.append(head + f"{lam:.3f} ± {2 * r['gt_stderr_nats_s']:.3f} "
                         f"({r['gt_renormalisations']}, {100 * r['gt_spread_rel']:.1f} %) | "
                         f"{runs} | {lam / LN2:.3f} | {lam * trev / LN2:.3f} |")
    _write("table_truth.md", lines)

    lines = ["| material | omega0 | column | dim, tau, theiler | Wolf [nats/s] | "
             "Rosenstein [nats/s] | Kantz [nats/s] | spectrum λ1 (zero at) | surrogates | "
             "ground truth |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in est:
        g = gt.get((r["material"], r["omega0_rad_s"]))

        def fmt(m):
            d = r[m]
            if d["exponent_nats_s"] is None:
                return f"none ({d['divergence'] or 'no exponential divergence'})"
            lo, hi = d["ci95"]
            ci = f" [{lo:.2f}, {hi:.2f}]" if lo is not None and hi is not None else ""
            return f"{d['exponent_nats_s']:.2f}{ci}"

        sp = r["spectrum"]
        lam1 = next((v for v, s in zip(sp["exponents"], sp["spurious"]) if not s), None)
        zero = "none" if sp["zero"] is None else f"λ{sp['zero'] + 1}"
        s = r["surrogates"]
        verdict = (f"{'rejects' if s['reject'] else 'cannot reject'} linear noise "
                   f"(p = {s['p_value']:.2f})")
        lines.append(
            f"| {r['material']} | {r['omega0_rad_s']:g} | {r['column']} | {r['dim']}, {r['tau']}, "
            f"{r['theiler']} | {fmt('wolf')} | {fmt('rosenstein')} | {fmt('kantz')} | "
            f"{'n/a' if lam1 is None else f'{lam1:.2f}'} ({zero}) | {verdict} | "
            f"{'n/a' if g is None else format(g['gt_exponent_nats_s'], '.2f')} |")
    _write("table_estimates.md", lines)

    sw_path = os.path.join(HERE, "switches.csv")
    if os.path.exists(sw_path):
        srows = _switch_rows()
        lines = ["| material | choice | ground truth [nats/s] | spread | revolutions | "
                 "Wolf x / y [nats/s] | Rosenstein x / y | Kantz x / y |",
                 "|---|---|---|---|---|---|---|---|"]
        for r in srows:
            label = r["label"]

            def est_of(method):
                vals = []
                for col in COLUMNS:
                    v = r.get(f"{col}_{method}_exponent_nats_s")
                    vals.append("none" if v in (None, "") else f"{float(v):.2f}")
                return " / ".join(vals)

            lam = r["gt_exponent_nats_s"]
            lines.append(f"| {r['material']} | {label} | {lam:.3f} ± "
                         f"{2 * r['gt_stderr_nats_s']:.3f} | {100 * r['gt_spread_rel']:.0f} % | "
                         f"{r['gt_renormalisations']} | {est_of('wolf')} | "
                         f"{est_of('rosenstein')} | {est_of('kantz')} |")
        _write("table_switches.md", lines)
    _write("table_claims.md", _claims(rows, est))


def _claims(rows, est) -> list[str]:
    gt = {(r["material"], r["omega0_rad_s"]): r for r in rows if r["status"] == "ok"}
    have = all((m, o) in gt for m in MATERIALS for o in OMEGAS)
    lines = ["| claim of the paper | in this model (ground truth) | from the records (data), "
             "the estimators' raw numbers | from the records, as `nolds-sc` reports them "
             "(every check on) |", "|---|---|---|---|"]
    if not have:
        return lines + ["| (ground-truth sweep missing) | | | |"]
    told = _told()

    def lam(m, o):
        return gt[(m, o)]["gt_exponent_nats_s"], 2 * gt[(m, o)]["gt_stderr_nats_s"]

    def data(method, m, o, col="x_c5_m"):
        r = next(r for r in est if r["material"] == m and r["omega0_rad_s"] == o
                 and r["column"] == col)
        if method == "lambda1":
            return r["spectrum"]["exponents"][0]
        return r[method]["exponent_nats_s"]

    def grows(f, m):
        v = [f(m, o) for o in OMEGAS]
        return None not in v and v[0] < v[1] < v[2]

    sw = _switch_rows()
    crank = [r for r in sw if r["label"].startswith("crank")]
    crank_zero = crank and all(abs(r["gt_exponent_nats_s"]) < 0.05 for r in crank)
    level = [lab for lab, _ in SWITCHES
             if {r["material"]: r for r in sw if r["label"] == lab}.keys() >= set(MATERIALS)
             and _al_vs_steel(sw, lab) != "steel higher"]
    pos = all(lam(m, o)[0] - lam(m, o)[1] > 0 for m in MATERIALS for o in OMEGAS)
    n_wolf = sum(1 for m in MATERIALS for o in OMEGAS if (data("wolf", m, o) or 0) > 0)
    n_rej = sum(1 for r in est if r["surrogates"]["reject"])
    n_none = sum(1 for r in est for k in ("rosenstein", "kantz")
                 if r[k]["exponent_nats_s"] is None)
    lines.append(f"| largest exponent positive (chaos) | {'holds' if pos else 'does not hold'} for "
                 "the paper's clock-driven drops: all six > 0 by more than 2 s.e."
                 + ("; it does not hold for crank-triggered drops (|λ1| < 0.05 nats/s, table of "
                    "choices)" if crank_zero else "") + " | Wolf and the "
                 f"spectrum's λ1 are positive on {n_wolf} of 6 x_C5 records; the surrogate test "
                 f"rejects linear noise on {n_rej} of {len(est)}; Rosenstein and Kantz find no "
                 f"exponential divergence in {n_none} of {2 * len(est)} analyses | "
                 f"{told('positive')} |")
    fine = {}
    for m in MATERIALS:
        rs = sorted((r for r in rows if r["material"] == m and r["status"] == "ok"),
                    key=lambda r: r["omega0_rad_s"])
        drops = sum(1 for a, b in zip(rs, rs[1:]) if b["gt_exponent_nats_s"] + 2 * b[
            "gt_stderr_nats_s"] < a["gt_exponent_nats_s"] - 2 * a["gt_stderr_nats_s"])
        fine[m] = (len(rs), drops)
    g_truth = ", ".join(f"{m} {'yes' if grows(lambda m_, o: lam(m_, o)[0], m) else 'no'}"
                        for m in MATERIALS)
    g_wolf = ", ".join(f"{m} {'yes' if grows(lambda m_, o: data('wolf', m_, o), m) else 'no'}"
                       for m in MATERIALS)
    g_spec = ", ".join(f"{m} {'yes' if grows(lambda m_, o: data('lambda1', m_, o), m) else 'no'}"
                       for m in MATERIALS)
    lines.append(f"| exponent grows with omega0 | 25 < 30 < 35 rad/s: {g_truth}; over the sweep "
                 + ", ".join(f"{m}: {fine[m][0]} points, {fine[m][1]} significant decrease(s) "
                             "(beyond 2 s.e.) from one point to the next" for m in MATERIALS)
                 + f" | Wolf (x_C5): {g_wolf}; spectrum λ1 (x_C5): {g_spec} | "
                 f"{told('grows')} |")
    al_gt = [o for o in OMEGAS if lam("aluminum", o)[0] > lam("steel", o)[0]]
    al_w = [o for o in OMEGAS if (data("wolf", "aluminum", o) or 0) > (data("wolf", "steel", o)
                                                                        or 0)]
    al_s = [o for o in OMEGAS if data("lambda1", "aluminum", o) > data("lambda1", "steel", o)]
    lines.append(f"| aluminium above steel | {'holds' if len(al_gt) == 3 else 'does not hold'}: "
                 f"aluminium higher at {len(al_gt)} of 3 speeds; at 30 rad/s steel stays higher "
                 "(beyond 2 s.e.) under every open choice except: "
                 + (", ".join(f"{lab} ({_al_vs_steel(sw, lab)})" for lab in level) or "none")
                 + " (table of choices) | Wolf "
                 f"(x_C5): aluminium higher at {len(al_w)} of 3; spectrum λ1: {len(al_s)} of 3 | "
                 f"{told('aluminium')} |")
    zeros = [r for r in est if r["spectrum"]["zero"] is not None]
    zx = sum(1 for r in zeros if r["column"] == "x_c5_m")
    lines.append("| one zero exponent | expected for any flow with a time-like direction, so not "
                 "evidence of ODE dynamics (model-spec §6); the simulator computes only the "
                 "largest exponent | the spectrum from data identifies one zero exponent on "
                 f"{len(zeros)} of {len(est)} records ({zx} of 6 x_C5, {len(zeros) - zx} of 6 "
                 f"y_C5) | {told('zero')} |")
    return lines


_TOLD = {"default": "the default `lyap`", "wolf": "`lyap --method wolf`",
         "spectrum": "`lyapspec`'s λ1"}


def _told():
    """told(claim): the claims table's last cell, from checked.json (what `nolds-sc` reports on
    the six records, `checked`) and from the record-design runs (convergence*.json and
    long_record*.json, `convergence.py`; rate.json, `rate.py`): how many numbers the tool gives
    and what they say."""
    import glob

    path = os.path.join(HERE, "checked.json")
    if not os.path.exists(path):
        return lambda claim: "(run `reproduce.py checked`)"
    chk = _read_json("checked.json")
    long = [r for f in sorted(glob.glob(os.path.join(HERE, "convergence*.json")))
            for r in _read_json(os.path.basename(f))]
    long += [r for f in sorted(glob.glob(os.path.join(HERE, "long_record*.json")))
             for r in _read_json(os.path.basename(f))["rows"]]
    if os.path.exists(os.path.join(HERE, "rate.json")):
        long += _read_json("rate.json")

    def lam(key, m, o, col="x_c5_m"):
        return next(r[key]["exponent_nats_s"] for r in chk if r["material"] == m
                    and r["omega0_rad_s"] == o and r["column"] == col)

    def speeds(key, m):
        v = [lam(key, m, o) for o in OMEGAS]
        if None in v:
            return f"{m} untested (a number at {3 - v.count(None)} of 3 speeds)"
        return f"{m} {'yes' if v[0] < v[1] < v[2] else 'no'}"

    none = all(r[k]["exponent_nats_s"] is None for r in chk for k in _TOLD)
    untested = ("untested: neither the default nor Wolf nor `lyapspec` gives a number at any "
                "speed, for either material "
                "(x_C5 and y_C5)")

    def cell(claim):
        if claim == "positive":
            n = {k: sum(1 for r in chk if r[k]["exponent_nats_s"] is not None) for k in _TOLD}
            n_long = sum(1 for r in long if r.get("exponent") is not None)
            text = ("numbers: " + ", ".join(f"{_TOLD[k]} {n[k]} of {len(chk)}" for k in _TOLD)
                    + f" records; {n_long} in the {len(long)} analyses of longer, faster and other "
                    "records (up to 10^5 revolutions, up to 1 kHz: \"What record determines the "
                    "exponent\")")
            if none and not n_long:
                text += ": every one \"not determined\", so these records do not test the claim"
            return text
        if claim == "grows":
            return untested if none else "; ".join(
                f"{_TOLD[k]} (x_C5): " + ", ".join(speeds(k, m) for m in MATERIALS) for k in _TOLD)
        if claim == "aluminium":
            if none:
                return untested
            out = []
            for k in _TOLD:
                both = [o for o in OMEGAS if lam(k, "aluminum", o) is not None
                        and lam(k, "steel", o) is not None]
                higher = sum(1 for o in both if lam(k, "aluminum", o) > lam(k, "steel", o))
                out.append(f"{_TOLD[k]} (x_C5): both materials have a number at {len(both)} of 3 "
                           "speeds" + (f", aluminium higher at {higher}" if both else ""))
            return "; ".join(out)
        zeros = sum(1 for r in chk if r["spectrum"]["zero"] is not None)
        return (f"`lyapspec` identifies one zero exponent on {zeros} of {len(chk)} records (a "
                "spectrum whose λ1 the record does not support is \"not determined\" whole)")

    return cell


def _switch_rows() -> list[dict]:
    """Rows of switches.csv with the label of their choice."""
    from sim.sweep import read_table

    path = os.path.join(HERE, "switches.csv")
    if not os.path.exists(path):
        return []
    keys = {k for _, ch in SWITCHES for k in ch}
    out = []
    for r in read_table(path):
        if r["status"] != "ok":
            continue
        for lab, ch in SWITCHES:
            same = all(str(r.get(k)) == str(v) for k, v in ch.items())
            others_default = all(r.get(k) in (None, "") for k in keys - set(ch))
            if same and others_default:
                out.append(dict(r, label=lab))
                break
    return out


def _al_vs_steel(sw, label) -> str:
    """'steel' or 'aluminium' if one is higher beyond 2 s.e. (combined), else 'level'."""
    by = {r["material"]: r for r in sw if r["label"] == label}
    a, s = by["aluminum"], by["steel"]
    d = a["gt_exponent_nats_s"] - s["gt_exponent_nats_s"]
    e = 2 * math.hypot(a["gt_stderr_nats_s"], s["gt_stderr_nats_s"])
    return "aluminium higher" if d > e else "steel higher" if d < -e else "level"


# --------------------------------------------------------------------------------- helpers --

def _sweep_rows():
    """Rows of the ground-truth sweep: its table, plus the journal of a run still going."""
    from sim.sweep import read_table

    path = os.path.join(HERE, "ground_truth_sweep.csv")
    rows = {r["key"]: r for r in read_table(path)} if os.path.exists(path) else {}
    if os.path.exists(path + ".journal.jsonl"):
        with open(path + ".journal.jsonl", encoding="utf-8") as fh:
            for line in fh:
                try:
                    r = json.loads(line)
                except json.JSONDecodeError:
                    continue
                rows[r["key"]] = r
    return list(rows.values())

# ------------------------------------------------------------- the model's own spectrum --

SPECTRUM_K = 6            # exponents at each of the six points
SPECTRUM_REVOLUTIONS = 400
# where all 14 are computed: aluminium at 30 rad/s, and steel at 35 rad/s, whose six
# leading exponents still sum to > 0 (Kaplan-Yorke dimension > 6)
FULL_POINTS = (("aluminum", 30.0), ("steel", 35.0))
FULL_REVOLUTIONS = 400


def _renormalisations(settings: dict) -> int:
    """The renormalisations of a stored run (``revolutions`` in the rows written before the
    schema-2 renames, nolds_sc.renames)."""
    return settings.get("renormalisations", settings.get("revolutions"))


def spectrum() -> None:
    """sim.lyapunov_spectrum at the six points (k = SPECTRUM_K) and k = 14 at FULL_POINTS,
    and sim.lyapunov with the same revolutions at the six points (the leading exponent on
    equal terms).

    Each finished point is saved to spectrum.json at once (a rerun skips points already there
    with the same settings), then table_spectrum.md is written.
    """
    import sim

    path = os.path.join(HERE, "spectrum.json")
    done = _read_json("spectrum.json") if os.path.exists(path) else []
    jobs = [(m, w, SPECTRUM_K, SPECTRUM_REVOLUTIONS) for m in MATERIALS for w in OMEGAS]
    jobs += [(m, w, 14, FULL_REVOLUTIONS) for m, w in FULL_POINTS]
    jobs += [(m, w, 0, SPECTRUM_REVOLUTIONS) for m in MATERIALS for w in OMEGAS]  # 0: lyapunov
    for material, omega, k, revs in jobs:
        if any(d["params"]["material"] == material and d["params"]["omega0_rad_s"] == omega
               and d.get("k", 0) == k and _renormalisations(d["settings"]) == revs
               for d in done):
            continue
        p = sim.preset(material, omega)
        if k == 0:
            res = sim.lyapunov(p, renormalisations=revs)
            row = res.to_dict()
            row["k"] = 0
            row["command"] = (f"sc-sim lyap --material {material} --omega0 {omega:g} "
                              f"--renormalisations {revs} --json")
            msg = f"lambda1 {res.exponent:.3f} +- {res.stderr:.3f}"
        else:
            res = sim.lyapunov_spectrum(p, k=k, renormalisations=revs)
            row = res.to_dict()
            row["command"] = (f"sc-sim lyap --material {material} --omega0 {omega:g} "
                              f"--spectrum {k} --renormalisations {revs} --json")
            msg = f"lambda1 {res.exponents[0]:.3f}, KY {res.kaplan_yorke:.3f}"
        done.append(row)
        _write_json("spectrum.json", done)
        print(f"{material} {omega:g} k={k}: {res.wall_s:.0f} s, {msg}", flush=True)
    _spectrum_table(done)


def _spectrum_table(rows) -> None:
    """table_spectrum.md (six points) and table_spectrum_full.md (k = 14) from spectrum.json."""
    truth = {}
    with open(os.path.join(HERE, "ground_truth_8000.csv"), encoding="utf-8") as fh:
        next(fh)
        for line in fh:
            f = line.split(",")
            if int(f[2]) == 8000:
                truth[(f[0], float(f[1]))] = float(f[4])
    ly = {(r["params"]["material"], r["params"]["omega0_rad_s"]): r for r in rows
          if r.get("k", 0) == 0}

    def fmt(v, e):
        return f"{v:.2f} ± {2 * e:.2f}" if e is not None and e == e else f"{v:.2f}"

    def ky(r):
        if r["kaplan_yorke"] is None:
            return f"> {r['k']}"
        return fmt(r["kaplan_yorke"], r["kaplan_yorke_stderr"])

    spec = sorted((r for r in rows if r.get("k", 0) > 0),
                  key=lambda r: (r["k"], r["params"]["material"], r["params"]["omega0_rad_s"]))
    head = (["material", "ω0 [rad/s]", "k"] + [f"λ{i + 1}" for i in range(SPECTRUM_K)]
            + ["Kaplan-Yorke dimension", "sim.lyapunov, same revolutions",
               "sim.lyapunov, 8000 revolutions", "revolutions", "seconds"])
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in spec:
        mat, om = r["params"]["material"], r["params"]["omega0_rad_s"]
        lam = [fmt(v, e) for v, e in zip(r["exponents"][:SPECTRUM_K],
                                         r["stderr"][:SPECTRUM_K])]
        same = ly.get((mat, om))
        same_s = fmt(same["exponent"], same["stderr"]) if same else "not run"
        lines.append("| " + " | ".join(
            [mat, f"{om:g}", str(r["k"])] + lam
            + [ky(r), same_s, f"{truth.get((mat, om), math.nan):.2f}",
               str(r["n_renormalisations"]), f"{r['wall_s']:.0f}"]) + " |")
    _write("table_spectrum.md", lines)
    head = ["material", "ω0 [rad/s]", "the 14 exponents [nats/s]", "Kaplan-Yorke dimension",
            "sum of the 14 [nats/s]", "contraction along the reference [nats/s] (flow, "
            "impacts, boundary)", "difference [nats/s]", "revolutions", "seconds"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in spec:
        if r["k"] != 14:
            continue
        lines.append("| " + " | ".join([
            r["params"]["material"], f"{r['params']['omega0_rad_s']:g}",
            ", ".join(f"{v:.2f}" for v in r["exponents"]), ky(r),
            f"{r['sum_exponents']:.2f}",
            f"{r['contraction_rate']:.2f} ({r['contraction_flow']:.2f}, "
            f"{r['contraction_impacts']:.2f}, {r['contraction_boundary']:.3f})",
            f"{r['sum_exponents'] - r['contraction_rate']:+.2f}",
            str(r["n_renormalisations"]), f"{r['wall_s']:.0f}"]) + " |")
    _write("table_spectrum_full.md", lines)


def _save(fig, name):
    import matplotlib.pyplot as plt

    fig.savefig(os.path.join(HERE, name), dpi=110)
    plt.close(fig)
    print("wrote", name)


def _write(name, lines):
    with open(os.path.join(HERE, name), "w", encoding="utf-8") as fh:
        fh.write("\n".join(lines) + "\n")
    print("wrote", name)


def _write_json(name, obj):
    with open(os.path.join(HERE, name), "w", encoding="utf-8") as fh:
        json.dump(obj, fh, indent=1)
    print("wrote", name)


def _read_json(name):
    with open(os.path.join(HERE, name), encoding="utf-8") as fh:
        return json.load(fh)


STAGES = {"estimates": estimates, "checked": checked, "switches": switches, "figures": figures,
          "tables": tables}
EXTRA = {"spectrum": spectrum}

if __name__ == "__main__":
    names = sys.argv[1:] or ["all"]
    if names == ["all"]:
        names = list(STAGES)
    for n in names:
        if n not in STAGES and n not in EXTRA:
            sys.exit(f"unknown stage {n!r}; choose from {', '.join(STAGES)}, "
                     f"{', '.join(EXTRA)} or all")
    for n in names:
        t = time.perf_counter()
        {**STAGES, **EXTRA}[n]()
        print(f"{n}: {time.perf_counter() - t:.0f} s", flush=True)
