"""Run the estimators on corpus records exactly as the CLI runs them, and score the results.

estimate       one record, one method -> a row (exponent or None, ci95, divergence, choices)
score          rows + reference exponents -> error and coverage summary
METHODS        "rosenstein" (the `nolds-sc lyap` default), "kantz", "wolf", "spectrum" (lambda_1),
               and "rosenstein_d1", "kantz_d1": the same one embedding dimension higher

Every call is fully automatic (`choose_embedding` for tau, dim and the Theiler window, then the
estimator with its defaults), as `nolds-sc lyap FILE --column x [--method M]` and
`nolds-sc lyapspec FILE` do.  A result "has a number" when its exponent is finite; an
estimator that reports NaN says "not determined" (its reason is in `divergence`/warnings).
"""
from __future__ import annotations

import math
import time
import warnings

import numpy as np

METHODS = ("rosenstein", "kantz", "wolf", "spectrum", "rosenstein_d1", "kantz_d1")


def _embedding(x, emb, methods):
    """(embedding, None) or (None, rows saying that the automatic embedding failed)."""
    from nolds_sc import choose_embedding

    if emb is not None:
        return emb, None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return choose_embedding(x), None
    except ValueError as exc:
        return None, [dict(method=m, dim=0, tau=0, theiler=0, exponent=math.nan, lo=math.nan,
                           hi=math.nan, divergence="embedding failed", reason=str(exc)[:300],
                           n_warnings=1, seconds=0.0) for m in methods]


def estimate(x, dt, method, emb=None):
    """One fully automatic estimate. Returns (row dict, embedding choice)."""
    from nolds_sc import lyap_kantz, lyap_rosenstein, lyap_spectrum, lyap_wolf

    t0 = time.perf_counter()
    emb, failed = _embedding(x, emb, (method,))
    if failed:
        return failed[0], None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        dim = emb.dim + 1 if method.endswith("_d1") else emb.dim
        kw = dict(dim=dim, tau=emb.tau, dt=dt, theiler=emb.theiler)
        row = dict(method=method, dim=dim, tau=emb.tau, theiler=emb.theiler)
        base = method.removesuffix("_d1")
        try:
            if base == "rosenstein":
                r = lyap_rosenstein(x, **kw)
            elif base == "kantz":
                r = lyap_kantz(x, **kw)
            elif method == "wolf":
                r = lyap_wolf(x, **kw)
            elif method == "spectrum":
                r = lyap_spectrum(x, **kw)
            else:
                raise ValueError(method)
        except ValueError as exc:  # too short for this embedding, etc.
            row.update(exponent=math.nan, lo=math.nan, hi=math.nan, divergence="error",
                       reason=str(exc)[:200], n_warnings=1, seconds=time.perf_counter() - t0)
            return row, emb
    if method == "spectrum":
        lam, (lo, hi) = float(r.exponents[0]), r.ci95[0]
        if bool(r.spurious[0]):
            lam = math.nan
        div = "spurious" if bool(r.spurious[0]) else "spectrum"
    else:
        lam, (lo, hi) = float(r.exponent), r.ci95
        div = getattr(r, "divergence", "")
    row.update(exponent=lam, lo=float(lo), hi=float(hi), divergence=div,
               reason="; ".join(r.warnings)[:300], n_warnings=len(r.warnings),
               seconds=round(time.perf_counter() - t0, 3))
    return row, emb


#: consensus member names -> the method names of the corpus tables
MEMBER_METHOD = {"rosenstein": "rosenstein", "kantz": "kantz", "spectrum": "spectrum",
                 "rosenstein_dim+1": "rosenstein_d1", "kantz_dim+1": "kantz_d1"}


def estimate_consensus(x, dt, emb=None):
    """`lyap_consensus` on the automatic embedding: (rows, embedding), one row for the consensus
    and one per member (named as in METHODS), all from the same call."""
    from nolds_sc import lyap_consensus

    t0 = time.perf_counter()
    emb, failed = _embedding(x, emb, ("consensus",) + tuple(MEMBER_METHOD.values()))
    if failed:
        return failed, None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            res = lyap_consensus(x, dim=emb.dim, tau=emb.tau, dt=dt, theiler=emb.theiler)
        except ValueError as exc:
            return [dict(method="consensus", dim=emb.dim, tau=emb.tau, theiler=emb.theiler,
                         exponent=math.nan, lo=math.nan, hi=math.nan, divergence="error",
                         reason=str(exc)[:300], n_warnings=1, seconds=0.0)], emb
    secs = round(time.perf_counter() - t0, 3)
    base = dict(tau=emb.tau, theiler=emb.theiler)
    rows = [dict(base, method="consensus", dim=emb.dim, exponent=res.exponent, lo=res.ci95[0],
                 hi=res.ci95[1], divergence="determined" if res.determined else "not determined",
                 reason=res.reason[:300], n_warnings=len(res.warnings), seconds=secs)]
    for m in res.members:
        rows.append(dict(base, method=MEMBER_METHOD[m["name"]], dim=m["dim"],
                         exponent=m["exponent"], lo=m["ci95"][0], hi=m["ci95"][1],
                         divergence=m["status"][:40], reason="", n_warnings=0, seconds=0.0))
    return rows, emb


def score(rows, truth_key="truth"):
    """Summary of rows that carry `truth`: counts, error quantiles, coverage."""
    n = len(rows)
    num = [r for r in rows if math.isfinite(r["exponent"])]
    out = dict(records=n, numbers=len(num))
    if not num:
        return out
    err = np.array([(r["exponent"] - r[truth_key]) / r[truth_key] for r in num])
    cov = np.array([r["lo"] <= r[truth_key] <= r["hi"] for r in num])
    out.update(
        median_abs_error=float(np.median(np.abs(err))),
        within10=float(np.mean(np.abs(err) <= 0.10)),
        within25=float(np.mean(np.abs(err) <= 0.25)),
        off2x=float(np.mean((r_ := np.array([r["exponent"] / r[truth_key] for r in num])) > 2)
                    + np.mean(r_ < 0.5)),
        coverage=float(np.mean(cov)),
    )
    return out
