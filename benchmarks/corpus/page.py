"""docs/validation.md from the corpus results: the tables, the calibration, what moved.

summary_table, calibration_table, reference_table, per_system_table, moved_table
robust_spread    the relative error spread that nolds_sc/calibration.py holds
recalibrate      raw rows -> rows as the package reports them (systematic terms, consensus)
split_coverage   out-of-sample check of the calibration (systems split in two)
cmd_page, cmd_calibrate   the `page` and `calibrate` commands of benchmarks/bench_corpus.py
"""
from __future__ import annotations

import math

from benchmarks.bench_corpus import METHOD_ORDER, ROOT, chaotic, load_reference, read_results


def summary_table(rows, methods, lengths, noises):
    from benchmarks.corpus.evaluate import score

    lines = ["| method | N | noise | chaotic records | with a number | median abs. error | within 10 % | "
             "within 25 % | off > 2x | truth in ci95 |", "|---|---|---|---|---|---|---|---|---|---|"]
    for m in methods:
        for n in lengths:
            for nz in noises:
                sel = [r for r in rows if r["method"] == m and r["n"] == n and r["noise"] == nz
                       and r["chaotic"]]
                if not sel:
                    continue
                s = score(sel)
                if s["numbers"] == 0:
                    lines.append(f"| {m} | {n:,} | {nz:.0%} | {s['records']} | 0 | | | | | |")
                    continue
                lines.append(
                    f"| {m} | {n:,} | {nz:.0%} | {s['records']} | {s['numbers']} "
                    f"({s['numbers'] / s['records']:.0%}) | {s['median_abs_error']:.1%} | "
                    f"{s['within10']:.0%} | {s['within25']:.0%} | {s['off2x']:.0%} | "
                    f"{s['coverage']:.0%} |")
    return "\n".join(lines)


def calibration_table(rows, methods):
    """Coverage of the intervals scaled to other nominal levels (half-widths x z_p / 1.96), per
    method and condition."""
    levels = ((0.5, 0.674), (0.8, 1.282), (0.95, 1.96))
    lines = ["| method | N | noise | records with a number | "
             + " | ".join(f"nominal {p:.0%}" for p, _ in levels) + " |",
             "|---|---|---|---|" + "---|" * len(levels)]
    conds = sorted({(r["n"], r["noise"]) for r in rows})
    for m in methods:
        for n, nz in conds:
            sel = [r for r in rows if r["method"] == m and r["chaotic"] and r["n"] == n
                   and r["noise"] == nz and all(math.isfinite(r[k]) for k in ("exponent", "lo", "hi"))]
            if not sel:
                continue
            cells = []
            for _, z in levels:
                f = z / 1.96
                hit = [r["exponent"] - f * (r["exponent"] - r["lo"]) <= r["truth"]
                       <= r["exponent"] + f * (r["hi"] - r["exponent"]) for r in sel]
                cells.append(f"{sum(hit) / len(hit):.0%}")
            lines.append(f"| {m} | {n:,} | {nz:.0%} | {len(sel)} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _fmt(v, digits=3):
    return "–" if not math.isfinite(v) else f"{v:.{digits}g}"


def reference_table(ref):
    lines = ["| system | kind | dim | lambda_1 | lambda_2 | Kaplan-Yorke | mean period | "
             "lambda_1 per mean period | halves | run (periods) | chaotic |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, r in sorted(ref.items(), key=lambda kv: (kv[1]["kind"], kv[0])):
        lam = r["exponents"]
        lines.append(
            f"| {name} | {r['kind']} | {r['dim']} | {lam[0]:.4g} | "
            f"{_fmt(lam[1], 3) if len(lam) > 1 else '–'} | {r['kaplan_yorke']:.3f} | "
            f"{r['mean_period']:.4g} | {r['lambda_per_period']:.3g} | "
            f"{r['first_half'][0]:.4g} / {r['second_half'][0]:.4g} | {r['periods']} | "
            f"{'yes' if chaotic(r) else 'no (escapes)' if r.get('escapes') else 'no' if r['converged'] else 'no (not converged)'} |")
    return "\n".join(lines)


def per_system_table(rows, methods, n, noise):
    by = {}
    for r in rows:
        if r["n"] == n and r["noise"] == noise:
            by.setdefault(r["system"], {})[r["method"]] = r
    lines = ["| system | truth | dim, tau | " + " | ".join(methods) + " |",
             "|---|---|---|" + "---|" * len(methods)]
    for name in sorted(by):
        rs = by[name]
        any_r = next(iter(rs.values()))
        cells = []
        for m in methods:
            r = rs.get(m)
            if r is None:
                cells.append("")
            elif not math.isfinite(r["exponent"]):
                why = r["divergence"] or r["reason"].split(":")[0][:30]
                cells.append(f"n.d. ({why})")
            elif not r["chaotic"]:  # a negative control: no relative error to a ~0 reference
                cells.append(f"{r['exponent']:.3g} [{r['lo']:.3g}, {r['hi']:.3g}]")
            else:
                inside = r["lo"] <= r["truth"] <= r["hi"]
                err = (r["exponent"] - r["truth"]) / r["truth"] if r["truth"] else math.nan
                cells.append(f"{r['exponent']:.3g} [{r['lo']:.3g}, {r['hi']:.3g}] "
                             f"{err:+.0%}{'' if inside else ' **x**'}")
        tag = "" if any_r["chaotic"] else " (not scored)"
        lines.append(f"| {name}{tag} | {any_r['truth']:.3g} | {any_r['dim']}, {any_r['tau']} | "
                     + " | ".join(cells) + " |")
    return "\n".join(lines)


def moved_table(before, after, methods):
    """Per method, on the records both runs hold: numbers, median error, coverage before/after."""
    from benchmarks.corpus.evaluate import score

    key = lambda r: (r["system"], r["n"], r["noise"], r["method"])  # noqa: E731
    b = {key(r): r for r in before if r["chaotic"]}
    a = {key(r): r for r in after if r["chaotic"]}
    common = sorted(set(a) & set(b))
    lines = ["| method | records | numbers before -> after | median abs. error | within 10 % | "
             "truth in ci95 |", "|---|---|---|---|---|---|"]
    for m in methods:
        ks = [k for k in common if k[3] == m]
        if not ks:
            continue
        sb, sa = score([b[k] for k in ks]), score([a[k] for k in ks])
        f = lambda s, k, p=True: (f"{s[k]:.0%}" if p else str(s[k])) if k in s else "–"  # noqa: E731
        lines.append(f"| {m} | {len(ks)} | {sb['numbers']} -> {sa['numbers']} | "
                     f"{f(sb, 'median_abs_error')} -> {f(sa, 'median_abs_error')} | "
                     f"{f(sb, 'within10')} -> {f(sa, 'within10')} | "
                     f"{f(sb, 'coverage')} -> {f(sa, 'coverage')} |")
    return "\n".join(lines)


PAGE_HEAD = """# Validation on published systems the estimators were never tuned on

<!-- generated by `python benchmarks/bench_corpus.py page`; edit benchmarks/bench_corpus.py or
benchmarks/corpus/validation_tail.md instead -->

Every accuracy figure before this page came from four classical systems (Hénon, logistic,
Lorenz, Rössler), the ones the estimators were developed on. This page measures them on
{n_sys} other systems ({n_flows} flows, {n_maps} maps), {n_chaotic} of them chaotic, as a user
would meet them: one coordinate, recorded at an arbitrary rate, everything chosen
automatically (`nolds-sc lyap FILE --column x [--method M]`).

**The corpus** (`benchmarks/corpus/`). Flows: the equations and parameters of the dysts
collection (W. Gilpin, "Chaos as an interpretable benchmark for forecasting and data-driven
modelling", NeurIPS Datasets and Benchmarks 2021), only the systems at even 0-based positions of
its alphabetically sorted names (the odd positions are held out for an independent check of
this work; the four delay equations among the even ones are left out); equations written anew
in `flows.py` and checked against the collection's own vector fields at 44 states per system (largest relative difference 7e-14). Maps
(`maps.py`): Hénon, Lozi, Ikeda, Tinkerbell, Holmes' Duffing map, Burgers, delayed logistic,
logistic (r = 4 and 3.9), sine and tent maps at the parameters of J. C. Sprott, *Chaos and
Time-Series Analysis* (2003), Appendix A.

**The reference exponents** are computed here from the equations (`reference.py`), not taken
from the collection's metadata: Benettin/QR on the variational equations (directional
derivatives by central differences), RK4 with the step at which one mean period integrated with
h and h/2 agrees to 1e-6 of the attractor size, run on the attractor and doubled until the two
halves' lambda_1 agree within 2 % (or 2e-3 nats per mean period). Checks (tests/test_corpus.py):
the tent map's ln 1.99 and the logistic map's ln 2 exactly, Hénon 0.4193 (Sprott 0.41922) with
exponent sum ln 0.3, Lorenz 0.905 (Sprott 0.9056) with exponent sum -(sigma + 1 + beta).

**The records**: the first coordinate, 10^4, 4x10^4 and 10^5 samples; flows at 25, 35, 50, 70
or 100 samples per mean period (the power-weighted mean period of the first coordinate,
`nolds_sc.theiler.mean_period`; assigned to the flows in turn), maps every iterate; noise-free
and with 1 % and 5 % Gaussian white measurement noise (of the record's standard deviation).

**The methods**: `consensus` (`nolds-sc lyap --method consensus`, `nolds_sc.lyap_consensus`);
`default` (what `nolds-sc lyap` reports: Rosenstein's number, "not determined" when the
cross-check's Kantz or spectrum interval excludes Rosenstein's, `consensus.contradiction`;
replayed from the members' rows); and the consensus's members, each as it runs alone: `rosenstein` (the `nolds-sc lyap` default), `kantz`,
`spectrum` (lambda_1 of `nolds-sc lyapspec`, NaN when flagged spurious), `rosenstein_d1` and
`kantz_d1` (the same one embedding dimension higher); `wolf`. `kantz` and `wolf` are as
`--method kantz|wolf --no-cross-check` reports them; with the cross-check, item 10. "n.d." means
the estimator reported NaN (not determined) and says why. The systematic terms of
`nolds_sc/calibration.py` in force (relative 1-sigma at 10^4 / 4x10^4 / 10^5 samples of a
noise-free record, noise estimate 0): {systematic}; on a 4x10^4-sample record with 1 % / 5 % noise
(noise estimate 0.012 / 0.057, the corpus's medians): {noisy}.
"""

MOVED_TEXT = """Before: `benchmarks/corpus/results_before.csv`, the stored run before the latest change
to the estimators (now: a "bounded" curve's interval reaches the rate the flat curve cannot
exclude, 2026-12-24; `bench_corpus.py rerun --divergence bounded` re-ran the 53 records with a
bounded row); after: `results.csv`. Both with today's terms and rules, on the (record, method)
rows both hold: what moved here moved through the rows (only the upper ends of bounded
intervals did) and the term; the new cross-check rule's effect is in that change's section.
"""

PER_SYSTEM_TEXT = """Each cell: estimate [95 % interval] and its error against the reference;
**x** marks an interval that misses the reference; n.d. (reason) a NaN. Systems marked "not
scored" are not chaotic, escape, or have no converged reference (see the last table): their
cells show the estimate and interval only.
"""

REFERENCE_TEXT = """`halves`: lambda_1 of the two halves of the run; `chaotic`: converged and
lambda_1 above 0.01 nats per mean period (maps: per iteration), and its records stay bounded.
Systems that are not chaotic, whose reference did not converge within the time budget, or whose
records escape to infinity are not scored: what the estimators report for them is listed in the
per-system tables (for the non-chaotic ones, a negative control).
"""

_BASE = {"rosenstein_d1": "rosenstein", "kantz_d1": "kantz"}


def robust_spread(rows, method):
    """(1.4826 x median |ln(estimate / reference)|, count) over the chaotic records with a
    positive number: a robust standard deviation of the relative error (shown on the page)."""
    import numpy as np

    v = [math.log(r["exponent"] / r["truth"]) for r in rows
         if r["method"] == method and r["chaotic"] and math.isfinite(r["exponent"])
         and r["exponent"] > 0]
    return (1.4826 * float(np.median(np.abs(v))) if v else math.nan), len(v)


def _widened(r, rel):
    from nolds_sc.calibration import widen_by

    return widen_by(r["exponent"], r["lo"], r["hi"], rel)


def _noise_part(r, terms):
    """The noise part of the term (`calibration.systematic`'s third part) for row r."""
    from nolds_sc.calibration import NOISE_POWER

    base = _BASE.get(r["method"], r["method"])
    coef = terms.get(base, (0.0, 0.0, 0.0))[2] if terms else 0.0
    eps = r.get("noise_est", math.nan)
    return coef * eps**NOISE_POWER if coef and math.isfinite(eps) and eps > 0 else 0.0


def needed_term(rows, target, extra=None):
    """The smallest relative term with which the widened intervals of `rows` (chaotic, with a
    number) hold the reference on the share `target` of them (bisection to 1e-4). `extra(r)`:
    a part of the term already known for row r, added in quadrature (the noise part when the
    length parts are fitted, the length parts when the noise part is)."""
    sel = [r for r in rows if r["chaotic"] and all(math.isfinite(r[k]) for k in ("exponent", "lo", "hi"))]
    if not sel:
        return math.nan
    extra = extra or (lambda r: 0.0)
    known = [extra(r) for r in sel]

    def coverage(rel):  # as `recalibrate` widens: not a "bounded" curve's slope
        return sum(lo <= r["truth"] <= hi for r, k in zip(sel, known) for lo, hi in
                   [(r["lo"], r["hi"]) if r["divergence"] == "bounded"
                    else _widened(r, math.hypot(rel, k))]) / len(sel)

    a, b = 0.0, 4.0
    if coverage(a) >= target:
        return 0.0
    while b - a > 1e-4:
        c = 0.5 * (a + b)
        a, b = (a, c) if coverage(c) >= target else (c, b)
    return b


CALIBRATION_LENGTHS = (10_000, 40_000, 100_000)
#: The noise part is measured on the noisy records of this length (1 % and 5 % noise).
NOISE_CALIBRATION_LENGTH = 40_000


def fit_terms(rows, target=None, previous=None):
    """(floor, per_sample, noise_coef) of each estimator.

    floor and per_sample from its noise-free records of the CALIBRATION_LENGTHS it has (at
    least two): sigma(n)^2 = floor^2 + per_sample / n, with per_sample from the needed terms
    (`needed_term`) at the shortest and the longest length, and the floor the smallest that
    keeps sigma(n) at or above the needed term at every length (and not below the robust error
    spread at the longest): the intervals hold the reference on `target` of the records at each
    length. The tail of the errors (persistent biases of a few systems) does not shrink with n
    as the bulk does, so the floor comes from the quantile, not from the spread. The noise part
    of `previous` (a noise-free record has a small noise estimate too) is added in quadrature.

    noise_coef from its noisy records of NOISE_CALIBRATION_LENGTH samples: the smallest with
    which the records of each noise level reach `target`, with the length parts just fitted.
    """
    from nolds_sc.calibration import COVERAGE_TARGET, NOISE_POWER, systematic

    target = COVERAGE_TARGET if target is None else target
    previous = previous or {}
    out = {}
    for m in ("rosenstein", "kantz", "wolf", "spectrum"):
        at = {n: [r for r in rows if r["method"] == m and r["noise"] == 0 and r["n"] == n]
              for n in CALIBRATION_LENGTHS}
        at = {n: v for n, v in at.items() if any(math.isfinite(r["exponent"]) for r in v)}
        if len(at) < 2:
            continue
        need = {n: needed_term(v, target, lambda r: _noise_part(r, previous)) for n, v in at.items()}
        n1, n2 = min(need), max(need)
        per = max((need[n1] ** 2 - need[n2] ** 2) / (1 / n1 - 1 / n2), 0.0)
        floor = max([math.sqrt(max(s * s - per / n, 0.0)) for n, s in need.items()]
                    + [robust_spread(at[n2], m)[0]])
        coef = 0.0
        length_terms = {m: (floor, per, 0.0)}
        for nz in sorted({r["noise"] for r in rows if r["noise"] > 0}):
            sel = [r for r in rows if r["method"] == m and r["noise"] == nz
                   and r["n"] == NOISE_CALIBRATION_LENGTH and math.isfinite(r.get("noise_est", math.nan))]
            if not any(math.isfinite(r["exponent"]) for r in sel):
                continue
            # the part differs per record (coef x eps^p), so the bisection is on coef itself
            def part_rows(c, sel=sel):
                return [dict(r, _known=systematic(m, r["n"], length_terms),
                             _part=c * r["noise_est"] ** NOISE_POWER) for r in sel]
            lo_c, hi_c = 0.0, 100.0
            if _coverage_with(part_rows(0.0)) < target:
                while hi_c - lo_c > 1e-4:
                    mid = 0.5 * (lo_c + hi_c)
                    lo_c, hi_c = (lo_c, mid) if _coverage_with(part_rows(mid)) >= target else (mid, hi_c)
                coef = max(coef, hi_c)
        out[m] = (floor, per, coef)
    return out


def _coverage_with(rows):
    """Coverage of rows widened by hypot(_known, _part) (chaotic, with a number)."""
    sel = [r for r in rows if r["chaotic"] and all(math.isfinite(r[k]) for k in ("exponent", "lo", "hi"))]
    if not sel:
        return 1.0
    return sum(lo <= r["truth"] <= hi for r in sel for lo, hi in
               [(r["lo"], r["hi"]) if r["divergence"] == "bounded"
                else _widened(r, math.hypot(r["_known"], r["_part"]))]) / len(sel)


def calibrated_terms(raw, rounds=8):
    """fit_terms on the raw rows as the package decides them with those same terms: the
    record-span rule reads the widened interval, so which rows have a number depends on the
    terms, and the noise part and the length parts each enter the other's fit; a few rounds of
    (decide with the terms, fit the terms on the raw intervals of the rows that keep a number)
    reach a fixed point."""
    terms = {}
    for _ in range(rounds):
        decided = recalibrate(raw, terms)
        has = {_key(r) for r in decided if math.isfinite(r["exponent"])}
        new = fit_terms([r if _key(r) in has else dict(r, exponent=math.nan) for r in raw],
                        previous=terms)
        if new == terms:
            break
        terms = new
    return terms


def _key(r):
    return r["system"], r["n"], r["noise"], r["seed"], r["method"]


def recalibrate(rows, terms, rules=True):
    """The rows as the package reports them with the systematic terms `terms` (a dict like
    `nolds_sc.calibration.SYSTEMATIC`): member intervals widened (`calibration.widen`'s formula),
    and the consensus decided again from the widened members (`consensus._decide`). The raw
    rows must come from a run with the terms at zero (`results.csv` records which). With `rules`,
    the decisions added since that run that are functions of a row alone are replayed (the
    record-span rule `divergence.short_record`), so that the rows are what the package reports."""
    from nolds_sc.consensus import CONSENSUS_RTOL, _decide

    from benchmarks.corpus.evaluate import MEMBER_METHOD

    from nolds_sc.calibration import systematic as _sigma
    from nolds_sc.divergence import short_record_message

    inv = {v: k for k, v in MEMBER_METHOD.items()}
    out, groups = [], {}
    for r in rows:
        base = _BASE.get(r["method"], r["method"])
        r = dict(r)
        # the package widens fitted estimates only: not a "bounded" curve's overall slope
        if (base in terms and r["divergence"] != "bounded"
                and all(math.isfinite(r[k]) for k in ("exponent", "lo", "hi"))):
            rel = _sigma(base, r["n"], terms, noise=r.get("noise_est", math.nan))
            if rel > 0:
                r["lo"], r["hi"] = _widened(r, rel)
        if rules and base in ("rosenstein", "kantz", "wolf") and r["divergence"] in ("exponential", ""):
            msg = short_record_message(r["exponent"], r["lo"], r["n"], r["dt"])
            if msg is not None:  # divergence.short_record, replayed (after the term, as there)
                r.update(exponent=math.nan, lo=math.nan, hi=math.nan, reason=msg[:300],
                         divergence="short-record" if r["divergence"] else "")
        if r["method"] != "consensus":
            out.append(r)
        groups.setdefault((r["system"], r["n"], r["noise"], r["seed"]), {})[r["method"]] = r
    from nolds_sc.consensus import CONTRADICTING, contradiction

    for key, m in groups.items():
        if rules and "rosenstein" in m and any(o in m for o in CONTRADICTING):
            # `nolds-sc lyap` (default): Rosenstein, "not determined" when the cross-check's
            # Kantz or spectrum interval excludes its interval (consensus.contradiction)
            ros = m["rosenstein"]
            rows_ = [dict(name=inv[k], dim=v["dim"], exponent=v["exponent"], ci95=(v["lo"], v["hi"]),
                          status=v["divergence"]) for k, v in m.items() if k in inv]
            why = contradiction(rows_)
            out.append(dict(ros, method="default", **(dict(exponent=math.nan, lo=math.nan, hi=math.nan,
                                                          divergence="contradicted",
                                                          reason=why[:300]) if why else {})))
        if "consensus" not in m:
            continue
        members = {inv[k]: dict(name=inv[k], dim=v["dim"], exponent=v["exponent"],
                                ci95=(v["lo"], v["hi"]), status=v["divergence"])
                   for k, v in m.items() if k in inv}
        est, (lo, hi), reason, _ = _decide(members, CONSENSUS_RTOL)
        out.append(dict(m["consensus"], exponent=est, lo=lo, hi=hi,
                        divergence="determined" if math.isfinite(est) else "not determined",
                        reason=reason[:300]))
    return out


def split_coverage(rows, methods):
    """Out-of-sample check of the calibration: the systems split in two (alternately in
    alphabetical order); each half's records are scored with the spreads measured on the other."""
    names = sorted({r["system"] for r in rows})
    half = {n: i % 2 for i, n in enumerate(names)}
    scored = []
    for h in (0, 1):
        # measured as the shipped terms are: on the other half's calibration records
        train = [r for r in rows if half[r["system"]] != h]
        test = [r for r in rows if half[r["system"]] == h]
        scored += recalibrate(test, calibrated_terms(train))
    return scored


def calibration_rows(path=None):
    """The rows the terms are measured on: the noise-free CALIBRATION_LENGTHS records and the
    noisy NOISE_CALIBRATION_LENGTH ones, with the current table's chaotic flags."""
    ref = load_reference()
    rows = [r for r in read_results(*([path] if path else []))
            if (r["noise"] == 0 and r["n"] in CALIBRATION_LENGTHS)
            or (r["noise"] > 0 and r["n"] == NOISE_CALIBRATION_LENGTH)]
    for r in rows:
        r["chaotic"] = chaotic(ref[r["system"]])
    return rows


def rounded(terms):
    """The terms as shipped: rounded up (the needed term sits on the edge of a step in coverage)."""
    return {m: (math.ceil(f * 1e4) / 1e4, math.ceil(p * 10) / 10, math.ceil(c * 1e3) / 1e3)
            for m, (f, p, c) in terms.items()}


def cmd_calibrate(args):
    """The terms for nolds_sc/calibration.py from the calibration records (`calibration_rows`),
    and the robust error spreads for comparison."""
    rows = calibration_rows(args.results)
    for m, (floor, per, coef) in rounded(calibrated_terms(rows)).items():
        spreads = ", ".join(f"{n}: {robust_spread([r for r in rows if r['n'] == n and r['noise'] == 0], m)[0]:.3f}"
                            for n in CALIBRATION_LENGTHS)
        print(f"    {m!r}: ({floor:.4f}, {per:.1f}, {coef:.3f}),  # robust spread of all the raw "
              f"noise-free estimates {spreads}")


def cmd_page(args):
    from nolds_sc.calibration import SYSTEMATIC, systematic

    ref = load_reference()
    raw = read_results(args.results)
    for r in raw:  # the flags of the current table (e.g. `escapes`), not those at run time
        r["chaotic"] = chaotic(ref[r["system"]])
    rows = recalibrate(raw, SYSTEMATIC)
    methods = [m for m in METHOD_ORDER if any(r["method"] == m for r in rows)]
    lengths = sorted({r["n"] for r in rows})
    noises = sorted({r["noise"] for r in rows})
    parts = [PAGE_HEAD.format(n_sys=len(ref), n_chaotic=sum(chaotic(r) for r in ref.values()),
                              n_flows=sum(r["kind"] == "flow" for r in ref.values()),
                              n_maps=sum(r["kind"] == "map" for r in ref.values()),
                              systematic=", ".join(
                                  f"{k} {systematic(k, 10_000):.3f} / {systematic(k, 40_000):.3f} / "
                                  f"{systematic(k, 100_000):.3f}" for k in SYSTEMATIC),
                              noisy=", ".join(
                                  f"{k} {systematic(k, 40_000, noise=0.012):.3f} / "
                                  f"{systematic(k, 40_000, noise=0.057):.3f}" for k in SYSTEMATIC)),
             "## Summary: every method, every condition\n",
             "Chaotic systems only (reference converged, lambda_1 above 0.01 nats per mean period). "
             "Intervals as the package reports them (with the calibrated systematic term).\n",
             summary_table(rows, methods, lengths, noises),
             "\n## Calibration: coverage against nominal\n",
             "The 95 % intervals scaled to 50 % and 80 % (half-widths x z_p / 1.96). With the "
             "shipped systematic terms (measured on the noise-free records of 10^4, 4x10^4 and 10^5 "
             "samples and the 4x10^4-sample records with 1 % and 5 % noise of all the systems "
             "here, see nolds_sc/calibration.py; so in-sample for those five conditions, and out of "
             "sample for the 10^4 and 10^5-sample records with 1 % and 5 % noise, which the "
             "noise part was not measured on):\n",
             calibration_table(rows, methods),
             "\nOut of sample (the systems split alternately in alphabetical order; each half "
             "scored with the terms measured on the other half's records of the same five "
             "conditions):\n",
             calibration_table(split_coverage(raw, methods), methods),
             "\nWithout the systematic term (the estimators' own intervals):\n",
             calibration_table(recalibrate(raw, {}), methods)]
    if args.before:
        before = read_results(args.before)
        for r in before:
            r["chaotic"] = chaotic(ref[r["system"]])
        parts += ["\n## What moved\n", MOVED_TEXT,
                  moved_table(recalibrate(before, SYSTEMATIC), rows, methods)]
    for n in lengths:
        for nz in noises:
            if any(r["n"] == n and r["noise"] == nz for r in rows):
                parts += [f"\n## Per system: {n:,} samples, {nz:.0%} noise\n", PER_SYSTEM_TEXT,
                          per_system_table(rows, methods, n, nz)]
    parts += ["\n## The reference exponents\n", REFERENCE_TEXT, reference_table(ref)]
    out = ROOT / "docs" / "validation.md"
    tail = (ROOT / "benchmarks" / "corpus" / "validation_tail.md").read_text()
    out.write_text("\n".join(parts) + "\n\n" + tail)
    print(f"wrote {out}")
