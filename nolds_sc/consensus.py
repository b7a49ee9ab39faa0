"""Largest Lyapunov exponent from several estimators at once, and whether they agree.

lyap_consensus    Rosenstein, Kantz and the spectrum's lambda_1 on one embedding, Rosenstein and
                  Kantz again one dimension higher; the combined exponent, an interval that holds
                  their systematic differences, or "not determined" with the reason
CONSENSUS_RTOL    how far apart (relative) the estimates may be and still count as agreeing
contradiction     the reason a member's number is contradicted by another's (intervals that
                  exclude each other), or None: what turns the default `nolds-sc lyap`
                  number into "not determined"
unsupported       the reason a Kantz or Wolf number, or the spectrum's lambda_1, rests on
                  divergence the record's curves do not show, or None
declined          contradiction or unsupported: what `nolds-sc lyap --method kantz|wolf` and
                  `nolds-sc lyapspec` check
checked           a result with `declined` applied (not determined, or unchanged)

Why. Each estimator has biases of its own that its interval does not hold: Rosenstein's curve
bends where pairs saturate, Kantz's depends on the neighbourhood radius, the local linear maps
of the spectrum see only part of the contracting directions, and all of them over-estimate
when the embedding is too small to unfold the dynamics (false neighbours separate fast: a
hyperchaotic flow seen through one coordinate in four dimensions). On the validation corpus
(docs/validation.md) a single estimator's 95 % interval held the reference exponent on far
fewer than 95 % of the records. Two checks catch most of the wrong numbers:

1. embedding: the estimate must not move when the embedding dimension grows by one (for an
   attractor that is unfolded, the exponent is a property of the dynamics, not of the
   embedding);
2. methods: Rosenstein, Kantz and the spectrum's lambda_1 measure the same number by different
   routes; when at least two of them agree within `CONSENSUS_RTOL` (the largest such group),
   their common value is trusted. (Two, not all three: the spectrum's lambda_1 is the least
   accurate of the three on the corpus and would veto most records.)

The combined exponent is the median of the agreeing estimates at the chosen dimension; its
interval is the hull of the agreeing Rosenstein and Kantz estimates' intervals and of their
dimension + 1 twins' (each with its calibrated systematic term, `nolds_sc.calibration`), and of
every agreeing value (the spectrum's lambda_1 enters as a value: its interval is the widest and
would only blur the hull), which holds both the statistical spread of each and the systematic
spread between them. When a check fails,
the exponent is NaN ("not determined") and `reason` says which check and what to try.
"""
from __future__ import annotations

import math
import warnings as _warnings

import numpy as np

from ._validation import check_int, check_positive, check_tau, n_channels, tau_param
from .results import LN2, ConsensusResult, EstimateWarning

__all__ = ["lyap_consensus", "CONSENSUS_RTOL", "MEMBERS", "contradiction", "CONTRADICTING",
           "CROSS_CHECKERS", "NO_DIVERGENCE", "unsupported", "declined", "checked", "member_row"]

#: Estimates agree when the largest is at most (1 + CONSENSUS_RTOL) times the smallest, and the
#: estimate one dimension higher is within CONSENSUS_RTOL of the estimate at the dimension.
CONSENSUS_RTOL = 0.25
#: The members, in the order they are computed and reported.
MEMBERS = ("rosenstein", "kantz", "spectrum", "rosenstein_dim+1", "kantz_dim+1")


def _member_row(name, dim, exponent, ci95, status, result):
    return dict(name=name, dim=int(dim), exponent=float(exponent),
                ci95=(float(ci95[0]), float(ci95[1])), status=status, result=result)


def member_row(result, *, name: str) -> dict:
    """`result` as a row of `ConsensusResult.members` (what `contradiction`, `unsupported`,
    `declined` and `checked` read): name, dim, exponent, ci95, status and the result itself.

    `result` is a LyapunovResult (status: its divergence verdict), a WolfResult (which has
    none: "exponential"), or, for a `name` beginning "spectrum", a SpectrumResult, whose
    lambda_1 is the row's exponent (NaN, status "spurious", when lambda_1 is flagged spurious;
    otherwise status "spectrum"). `name` is the member's name, e.g. "kantz" or
    "rosenstein_dim+1"."""
    if name.startswith("spectrum"):
        ok = not bool(result.spurious[0])
        return _member_row(name, result.params["dim"],
                           float(result.exponents[0]) if ok else math.nan, result.ci95[0],
                           "spectrum" if ok else "spurious", result)
    return _member_row(name, result.params["dim"], result.exponent, result.ci95,
                       getattr(result, "divergence", "exponential"), result)


def _run_members(x, *, dim, tau, dt, theiler, random_state, members, others_max_samples=None):
    from .kantz import lyap_kantz
    from .rosenstein import lyap_rosenstein
    from .spectrum_lyap import lyap_spectrum

    out = {}
    with _warnings.catch_warnings():
        _warnings.simplefilter("ignore", EstimateWarning)
        for name in members:
            base, _, plus = name.partition("_dim+")
            m = dim + (int(plus) if plus else 0)
            kw = dict(dim=m, tau=tau, dt=dt, theiler=theiler)
            xm = (x if name == "rosenstein" or others_max_samples is None
                  else np.asarray(x)[:others_max_samples])
            try:
                if base == "rosenstein":
                    r = lyap_rosenstein(xm, random_state=random_state, check_halves=not plus, **kw)
                elif base == "kantz":
                    r = lyap_kantz(xm, random_state=random_state, **kw)
                elif base == "spectrum":
                    r = lyap_spectrum(xm, **kw)
                out[name] = member_row(r, name=name)
            except ValueError as exc:
                if name == members[0]:
                    raise  # the series does not suit the requested embedding: say so
                out[name] = _member_row(name, m, math.nan, (math.nan, math.nan),
                                        f"failed: {exc}", None)
    return out


def _finite(row):
    return row is not None and math.isfinite(row["exponent"])


def _decide(rows, rtol):
    """(exponent, (lo, hi), reason or "", trusted member names)."""
    nan2 = (math.nan, math.nan)
    primary = [rows.get(k) for k in ("rosenstein", "kantz", "spectrum")]
    main = [r for r in primary if _finite(r)]
    if not any(_finite(rows.get(k)) for k in ("rosenstein", "kantz")):
        r = rows.get("rosenstein") or rows.get("kantz")
        why = r["status"] if r is not None else "no member ran"
        return math.nan, nan2, (f"neither Rosenstein nor Kantz finds exponential divergence "
                                f"({why}); see their warnings"), ()
    for base in ("rosenstein", "kantz"):
        a, b = rows.get(base), rows.get(base + "_dim+1")
        if not _finite(a) or b is None:
            continue
        if not _finite(b):
            return math.nan, nan2, (
                f"{base} finds an exponent at dim={a['dim']} ({a['exponent']:.4g}) but none at "
                f"dim={b['dim']} ({b['status']}): the estimate is not stable under the embedding; "
                "try a longer record or another delay"), ()
        if abs(b["exponent"] - a["exponent"]) > rtol * abs(a["exponent"]):
            return math.nan, nan2, (
                f"{base} depends on the embedding dimension: {a['exponent']:.4g} at dim={a['dim']}, "
                f"{b['exponent']:.4g} at dim={b['dim']}; the embedding does not unfold the "
                f"dynamics (a higher-dimensional or hyperchaotic system seen through one "
                f"coordinate, or noise); try dim={b['dim'] + 1} or more and a longer record"), ()
    agree = _agreeing(main, rtol)
    if not agree:
        listing = ", ".join(f"{r['name']} {r['exponent']:.4g}" for r in main)
        if len(main) < 2:
            return math.nan, nan2, (f"only one method gives an exponent ({listing}), so it "
                                    "cannot be cross-checked"), ()
        return math.nan, nan2, (f"the methods disagree ({listing}; no two within {rtol:.0%}): "
                                "the record does not determine the exponent"), ()
    est = float(np.median([r["exponent"] for r in agree]))
    members = list(agree) + [rows[f"{r['name']}_dim+1"] for r in agree
                             if _finite(rows.get(f"{r['name']}_dim+1"))]
    # the hull of the divergence-curve members' intervals and of every member's value: the
    # spectrum's interval (the widest, with its 22 % systematic term) would only blur it
    spans = [r["ci95"] for r in members if r["name"] != "spectrum"] or [(est, est)]
    lo = min(min(v[0] for v in spans if math.isfinite(v[0])), min(r["exponent"] for r in members))
    hi = max(max(v[1] for v in spans if math.isfinite(v[1])), max(r["exponent"] for r in members))
    return est, (float(lo), float(hi)), "", tuple(r["name"] for r in members)


#: The members whose numbers can contradict the default (Rosenstein) estimate.
CONTRADICTING = ("kantz", "spectrum")
#: ... and those of each method `nolds-sc lyap --method` reports (`declined`): the other methods
#: of the cross-check.
CROSS_CHECKERS = {"rosenstein": CONTRADICTING, "kantz": ("rosenstein", "spectrum"),
                  "wolf": ("rosenstein", "kantz", "spectrum"),
                  "spectrum": ("rosenstein", "kantz")}
#: The verdicts of a divergence curve that says the record shows no exponential divergence at
#: its embedding: no straight part, saturation at once, or a stall far below saturation.
NO_DIVERGENCE = ("non-exponential", "immediate", "stalled")

_LABEL = {"rosenstein": "Rosenstein", "kantz": "Kantz", "spectrum": "the spectrum's lambda_1",
          "wolf": "Wolf"}


def contradiction(members, name: str = "rosenstein", others=CONTRADICTING) -> str | None:
    """Why the number of member `name` is contradicted, or None.

    `members`: the rows of a consensus (`ConsensusResult.members`, dicts with name, dim,
    exponent, ci95). Contradicted: another member of `others` has a number whose 95 % interval
    (with its calibrated systematic term) does not overlap this one's. Two intervals that
    exclude each other cannot both hold the exponent, and nothing in one record says which
    does. A member whose curve is "bounded" (its row's `status`) is contradicted by any other
    member of `others` whose interval lies above zero: its own interval reaches only the rate
    the flat curve cannot exclude, and the other's says the curve should have risen. On the
    validation corpus (docs/validation.md) the overlap rule declines none of the noise-free
    Rosenstein numbers at 10^4 and 4x10^4 samples and one at 1 % noise, whose interval
    missed the reference; on the simulator's shipped link-5 records (docs/reproduction.md) it
    declines two of the three default numbers that missed the model's exponent (the third is
    confirmed by Kantz and one dimension higher, and no cross-check catches it)."""
    rows = {m["name"]: m for m in members}
    me = rows.get(name)
    if not _finite(me) or not all(math.isfinite(v) for v in me["ci95"]):
        return None
    lo, hi = me["ci95"]
    if me.get("status") == "bounded":
        # a flat curve's interval reaches the rate it cannot exclude (divergence.
        # bounded_resolution), so overlap says little; another method's exponent whose interval
        # lies above zero is evidence of chaos that "bounded" cannot stand against
        chaos = [rows[o] for o in others if _finite(rows.get(o)) and rows[o]["exponent"] > 0
                 and math.isfinite(rows[o]["ci95"][0]) and rows[o]["ci95"][0] > 0]
        if chaos:
            return (f"not determined: {_LABEL.get(name, name)}'s curve stays flat (bounded, "
                    f"{me['exponent']:.4g} [{lo:.4g}, {hi:.4g}]) while {_listing(chaos)} shows "
                    f"exponential divergence, so the record does not determine the exponent at "
                    f"this embedding (dim={me['dim']}). A longer record (the neighbours followed "
                    "further), more channels recorded together or a higher dimension may; "
                    "`--method consensus` shows every method's estimate")
    against = [rows[o] for o in others if _finite(rows.get(o))
               and all(math.isfinite(v) for v in rows[o]["ci95"])
               and (rows[o]["ci95"][1] < lo or rows[o]["ci95"][0] > hi)]
    if not against:
        return None
    return (f"not determined: the 95 % intervals of {_LABEL.get(name, name)}'s {me['exponent']:.4g} "
            f"[{lo:.4g}, {hi:.4g}] and of {_listing(against)} do not overlap, so the record does not "
            f"determine the exponent at this embedding (dim={me['dim']}). A longer record, more "
            "channels recorded together (the library's multichannel embedding: an (n, c) array) "
            "or a record with less noise may; "
            "`--method consensus` shows every method's estimate")


def unsupported(members, *, name: str) -> str | None:
    """Why the number of member `name` (Kantz, Wolf or the spectrum's lambda_1) rests on
    divergence the record does not show, or None (always for Rosenstein, whose own curve is the
    test).

    `members` as for `contradiction`. Kantz's number needs Rosenstein's curve at the same
    embedding (every reference point's nearest neighbour followed, the default's test) not to
    have one of the NO_DIVERGENCE verdicts: Kantz's neighbourhood average can find a short
    straight stretch in a curve that, neighbour by neighbour, has none. Wolf's stretching rate
    over one evolution time is a number on any record (noise, a quasi-periodic flow), and its
    memory test is weak, so it needs more: Rosenstein's or Kantz's curve with an exponential
    straight part, and Rosenstein's not one of NO_DIVERGENCE. On the validation corpus
    (docs/validation.md, "Kantz and Wolf as `--method` reports them") this, with
    `contradiction`, raises the share of the chaotic systems' Wolf intervals that hold the
    reference to 95-100 % per record length and noise level (90-98 % before), at the cost of 112
    of 420 numbers (89 of them right), and cuts the non-chaotic systems' positive Wolf numbers
    from 39 to 7 (Kantz: 93 -> 97 % over all, 29 of 338 declined, 12 -> 5); on the shipped
    link-5 records it declines all 15 Kantz and Wolf numbers, 14 of which missed the model's
    exponent (`benchmarks/bench_checked.py`). The spectrum's lambda_1 is held to Wolf's rule:
    on the corpus its intervals that hold the reference go from 94 to 99 % (185 of 512 numbers
    declined, 156 of them right, mostly at 5 % noise), and its positive numbers on non-chaotic
    systems from 56 to 9."""
    if name not in ("kantz", "wolf", "spectrum"):
        return None
    rows = {m["name"]: m for m in members}
    if not _finite(rows.get(name)):
        return None
    ros, kan = rows.get("rosenstein"), rows.get("kantz")
    if ros is not None and ros.get("status") in NO_DIVERGENCE:
        why = f"Rosenstein's curve at this embedding shows no exponential divergence ({ros['status']})"
    elif name in ("wolf", "spectrum") and not any(_finite(r) and r.get("status") == "exponential"
                                    for r in (ros, kan)):
        seen = ", ".join(f"{_LABEL[k]} {r['status']}" for k, r in (("rosenstein", ros), ("kantz", kan))
                         if r is not None) or "no divergence curve ran"
        why = f"neither Rosenstein's nor Kantz's curve at this embedding has a straight part ({seen})"
    else:
        return None
    me = rows[name]
    return (f"not determined: {_LABEL[name]}'s {me['exponent']:.4g} [{me['ci95'][0]:.4g}, "
            f"{me['ci95'][1]:.4g}] measures a divergence the record does not show: {why}, so the "
            f"record does not determine the exponent at this embedding (dim={me['dim']}). A "
            "longer record or more channels recorded together may; `--method consensus` shows "
            "every method's estimate, `--no-cross-check` the number without this check")


def declined(members, *, name: str) -> tuple[str, str] | None:
    """(verdict, reason) when `nolds-sc lyap --method name` reports "not determined" instead of
    member `name`'s number, or None: "contradicted" (`contradiction` by the other methods of
    CROSS_CHECKERS[name]) or "unsupported" (`unsupported`). `members` as for `contradiction`,
    `name`'s own row among them."""
    why = contradiction(members, name, CROSS_CHECKERS[name])
    if why:
        return "contradicted", why
    why = unsupported(members, name=name)
    return ("unsupported", why) if why else None


def checked(result, *, name: str, members):
    """(`result`, None), or (`result` not determined, the verdict) when `declined` declines it:
    `result` is the LyapunovResult or WolfResult of method `name`, or the SpectrumResult of
    name "spectrum" (whose lambda_1 is checked; declined, the whole spectrum is not
    determined), `members` the other methods' rows on the same embedding
    (`ConsensusResult.members`; a row of `name` is replaced by `result`'s own). What `nolds-sc
    lyap --method`, `nolds-sc lyapspec` and `nolds-sc report` report."""
    from .verdicts import not_determined, spectrum_not_determined

    out = declined([m for m in members if m["name"] != name] + [member_row(result, name=name)],
                   name=name)
    if out is None:
        return result, None
    if name == "spectrum":
        return spectrum_not_determined(result, reason=out[1]), out[0]
    return not_determined(result, out[1], out[0]), out[0]


def _listing(rows):
    """The members `rows` as "Kantz's 0.5 [0.4, 0.6] and the spectrum's lambda_1's ..."."""
    return " and ".join(f"{_LABEL.get(r['name'], r['name'])}'s {r['exponent']:.4g} "
                        f"[{r['ci95'][0]:.4g}, {r['ci95'][1]:.4g}]" for r in rows)


def _agreeing(main, rtol):
    """The largest group (at least two) of positive estimates whose largest is at most
    (1 + rtol) times its smallest; among groups of equal size the one listed first (Rosenstein,
    Kantz, spectrum order). Empty when there is none."""
    from itertools import combinations

    pos = [r for r in main if r["exponent"] > 0]
    for size in range(len(pos), 1, -1):
        for group in combinations(pos, size):
            v = [r["exponent"] for r in group]
            if max(v) <= (1 + rtol) * min(v):
                return group
    return ()


def lyap_consensus(x, *, dim: int, tau: int = 1, dt: float = 1.0, theiler: int | None = None,
                   rtol: float = CONSENSUS_RTOL, members=MEMBERS,
                   random_state=0, others_max_samples: int | None = None) -> ConsensusResult:
    """Largest Lyapunov exponent agreed by several estimators (see the module docstring).

    Parameters
    ----------
    x : array_like, shape (n,) or (n, c)
        The series, sampled every `dt`.
    dim : int
        Embedding dimension (per channel).
    tau : int or sequence of int
        Delay (samples); with several channels, one delay each may be given.
    dt : float
        Sampling interval (time units); exponents per time unit.
    theiler : int or None
        Theiler window (samples); None: `nolds_sc.theiler.default_theiler`.
    rtol : float
        Relative agreement required (`CONSENSUS_RTOL`).
    members : sequence of str
        Which estimators to run (a subset of `MEMBERS`).
    random_state : None, int or Generator
        Seeds the members' bootstraps.
    others_max_samples : int or None
        Run every member but Rosenstein at `dim` on at most this many (the first) samples; None:
        all. The default `nolds-sc lyap` cross-check uses `CROSS_CHECK_MAX_SAMPLES` so that a
        10^6-sample record is checked in seconds (the spectrum alone takes 19 s there).

    Returns
    -------
    ConsensusResult
        `exponent` (NaN when not determined), `ci95`, `determined`, `reason`, `trusted` (the
        members the value rests on), `members` (each member's dim, exponent, ci95 and status)
        and `rosenstein` (the Rosenstein result at `dim`, with its curve, for plots).

    Raises
    ------
    ValueError
        Bad parameters, or a series the first member (Rosenstein) rejects (too short for the
        embedding, NaN); a later member that rejects the series is reported as "failed: ...".
    """
    dim = check_int(dim, "dim", minimum=1)
    tau = check_tau(tau, n_channels(x))
    dt = check_positive(dt, "dt")
    if not 0 < float(rtol) < 10:
        raise ValueError(f"rtol must be a positive fraction such as 0.25, got {rtol!r}")
    for name in members:
        if name not in MEMBERS:
            raise ValueError(f"unknown member {name!r}; use some of {MEMBERS}")
    if others_max_samples is not None:
        others_max_samples = check_int(others_max_samples, "others_max_samples", minimum=1)
    rows = _run_members(x, dim=dim, tau=tau, dt=dt, theiler=theiler,
                        random_state=random_state, members=tuple(members),
                        others_max_samples=others_max_samples)
    est, ci, reason, trusted = _decide(rows, float(rtol))
    warn = []
    if reason:
        warn.append("not determined: " + reason)
        _warnings.warn(warn[-1], EstimateWarning, stacklevel=2)
    ros = rows.get("rosenstein", {}).get("result")
    theiler_used = ros.params["theiler"] if ros is not None else theiler
    table = tuple({k: v for k, v in r.items() if k != "result"} for r in rows.values())
    return ConsensusResult(
        exponent=est, exponent_per_sample=est * dt, exponent_bits=est / LN2, ci95=ci,
        determined=bool(math.isfinite(est)), reason=reason, trusted=trusted, members=table,
        rosenstein=ros,
        params=dict(dim=dim, tau=tau_param(tau), dt=dt, theiler=theiler_used, rtol=float(rtol),
                    members=list(members), others_max_samples=others_max_samples),
        warnings=tuple(warn))
