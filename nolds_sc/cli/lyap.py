"""``lyap`` (Rosenstein, Kantz, Wolf, consensus; the cross-check, surrogates, progress) and ``lyapspec``."""
from __future__ import annotations

import math
import sys
import time
import warnings

from ..consensus import CROSS_CHECKERS
from .common import CLIError, _columns_label, _fmt, _read, _tau_text
from .interrupts import check_interrupt as _check_interrupt
from .output import _check_outputs, _curve_csv, _emit, _render, envelope


def _embedding_lines(emb) -> list:
    """How the delay and the dimension were chosen (none when both were given)."""
    lines = []
    if emb.delay is not None:
        lines.append(f"  delay      tau={emb.tau} by {emb.delay.rule}")
    for j, d in enumerate(emb.delays):  # several channels, one delay each
        lines.append(f"  delay      channel {j}: tau={d.tau} by {d.rule}")
    if emb.dimension is not None:
        lines.append(f"  dimension  dim={emb.dim} by {emb.dimension.method}: {emb.dimension.rule}")
    return lines


def _lyap_text(res, ts, emb, extra=(), surr_line=None) -> str:
    p = res.params
    auto = set(p.get("auto", [])) | set(emb.auto)
    title = "Rosenstein 1993" if res.method == "rosenstein" else "Kantz 1994"
    lines = [f"Largest Lyapunov exponent ({title}) of {_columns_label(ts)} in {ts.path}"]
    if math.isfinite(res.exponent):
        lo, hi = res.ci95
        lines.append(f"  exponent   {_fmt(res.exponent)} nats per time unit   "
                     f"95 % interval [{_fmt(lo)}, {_fmt(hi)}]")
        lines.append(f"             {_fmt(res.exponent_per_sample)} nats per sample, "
                     f"{_fmt(res.exponent_bits)} bits per time unit")
    elif res.divergence == "short-record":
        lines.append("  exponent   not determined: the record is too short (for the exponent its "
                     "curve shows, or for its Theiler window); see the warnings")
    elif res.divergence == "stalled":
        lines.append("  exponent   not determined: the curve stalls far below saturation after its straight "
                     "part; see the warnings")
    elif res.divergence == "contradicted":
        lines.append("  exponent   not determined: the other methods' intervals exclude this estimate's; "
                     "see the warnings")
    elif res.divergence == "unsupported":
        lines.append("  exponent   not determined: Rosenstein's curve shows no exponential divergence "
                     "at this embedding; see the warnings")
    else:
        lines.append("  exponent   none: the divergence curve has no scaling region "
                     f"({res.divergence} divergence); see the warnings")
    if res.fit.fit_range is not None:
        a, b = res.fit.fit_range
        lines.append(f"  fit        k = {a}..{b} (t = {_fmt(a * p['dt'])}..{_fmt(b * p['dt'])}), "
                     f"r2 = {res.fit.r2:.4f}, chosen {res.fit.chosen}, "
                     f"scaling region {'yes' if res.fit.scaling_region else 'NO'}")
    else:
        lines.append("  fit        none")
    def tag(name):
        return " (auto)" if name in auto else ""
    lines.append(f"  params     dim={p['dim']}{tag('dim')} tau={_tau_text(p['tau'])}{tag('tau')} "
                 f"theiler={p['theiler']}{tag('theiler')} "
                 f"dt={_fmt(p['dt'], 6)} ({ts.dt_source}) max_steps={p['max_steps']}{tag('max_steps')} "
                 f"metric={p['metric']}")
    if "subsample" in p:  # Rosenstein: how ln d is averaged, where neighbours are followed from
        lines.append(f"  curve      {p['aggregate']} of ln d{tag('aggregate')}; neighbours followed "
                     f"from {'their closest approach' if p['subsample'] else 'the nearest sample'}"
                     f"{tag('subsample')}")
    lines.append(f"  points     {res.n_references:,} reference points from {res.n_samples:,} samples")
    for r in res.by_radius:
        lines.append(f"  radius     {r['radius']:.4g}: {_fmt(r['exponent'])} per time unit"
                     f"{'' if r['scaling_region'] else ' (no scaling region)'}")
    lines.extend(_embedding_lines(emb))
    if surr_line:
        lines.append(surr_line)
    notes = _notes(ts, emb, res, extra)
    if notes:
        lines.append("  warnings")
        lines.extend(f"    - {w}" for w in notes)
    else:
        lines.append("  warnings   none")
    return "\n".join(lines)


def _cmd_lyap(args) -> int:
    from ..consensus import checked
    from ..kantz import lyap_kantz
    from ..results import EstimateWarning
    from ..rosenstein import lyap_rosenstein
    from ..selection import choose_embedding

    _check_outputs(args, [args.file])
    options = {}  # Rosenstein's own switches
    for opt in ("aggregate", "subsample"):
        if getattr(args, opt) != "auto":
            if args.method != "rosenstein":
                raise CLIError(f"--{opt} applies to --method rosenstein only, not "
                               f"{args.method}; leave it out")
            options[opt] = {"on": True, "off": False}.get(getattr(args, opt), getattr(args, opt))
    ts = _read(args, several=True)
    if args.surrogates and ts.data.ndim == 2:
        raise CLIError("--surrogates takes one --column: the surrogates (IAAFT) are made one "
                       "channel at a time, which would break the channels' cross-correlation")
    _check_fit(args, len(ts))
    if args.method == "wolf":
        return _cmd_wolf(args, ts)
    if args.method == "consensus":
        return _cmd_consensus(args, ts)
    cross = _cross_checked(args) and not options
    check = res = skipped = declined_as = None
    stage = _progress("lyap", len(ts))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        stage(f"choosing the embedding of {len(ts):,} samples")
        emb = choose_embedding(ts.data, tau=args.tau, dim=args.dim, theiler=args.theiler)
        _check_fit(args, len(ts), emb)
        estimator = lyap_kantz if args.method == "kantz" else lyap_rosenstein
        stage(f"dim={emb.dim}, tau={_tau_text(emb.tau)}; " + (
            f"{args.method.capitalize()}, then the cross-check (" + ", ".join(
                m for m in CROSS_CHECK_OF[args.method] if m != args.method).replace(
                    "_dim+1", " one dimension higher") + ")"
            if cross else f"{args.method.capitalize()}"))
        if cross and args.method == "rosenstein":  # the same estimate, the others beside it
            from ..consensus import lyap_consensus

            check = lyap_consensus(ts.data, dim=emb.dim, tau=emb.tau, dt=ts.dt,
                                   theiler=emb.theiler, members=CROSS_CHECK_MEMBERS,
                                   others_max_samples=CROSS_CHECK_MAX_SAMPLES)
            res = check.rosenstein
        if res is None:  # Kantz, no cross-check, or Rosenstein failed in it: its error speaks
            check = None
            res = estimator(ts.data, dim=emb.dim, tau=emb.tau, dt=ts.dt, theiler=emb.theiler,
                            max_steps=args.max_steps, fit_range=args.fit, metric=args.metric,
                            **options)
            if cross and args.method != "rosenstein":
                check, skipped = _run_cross_check(ts, emb, args.method)
        if check is not None:  # a number the others contradict, or unsupported, is not reported
            res, declined_as = checked(res, name=args.method, members=check.members)
    surr = None
    if args.surrogates:
        stage(f"{args.surrogates} surrogates")
        surr = _surrogates(ts.data, args.surrogates, estimator, dim=emb.dim, tau=emb.tau,
                           dt=ts.dt, theiler=emb.theiler, max_steps=res.params["max_steps"],
                           fit_range=args.fit, metric=args.metric, n_boot=0, **options)
    stage("done")
    outputs = {}
    if args.curve:
        outputs[args.curve] = _curve_csv(res)
    if args.plot:
        outputs[args.plot] = _render(res)
    checks, extra, surr_line = {}, [skipped] if skipped else [], None
    if check is not None:
        check_line, note = (_cross_check(res, check) if args.method == "rosenstein"
                            else _other_check(res, check, args.method))
        # the consensus without its Rosenstein member, which is `result` itself
        checks["cross_check"] = {**{k: v for k, v in check.to_dict().items() if k != "rosenstein"},
                                 "agree": (note is None if args.method == "rosenstein"
                                           else declined_as is None)}
        if note:
            extra.append(note)
        surr_line = check_line
    if surr is not None:
        checks["surrogates"], line, notes = _surrogate_report(surr)
        surr_line = line if check is None else surr_line + "\n" + line
        extra.extend(notes)
    surr_line = _longer_record(ts, emb, res, args.metric, checks, surr_line)
    payload = envelope(args, ts, res, embedding=emb, checks=checks,
                       warnings=_notes(ts, emb, res, extra))
    text = _lyap_text(res, ts, emb, extra, surr_line)
    return _emit(args, payload, text, outputs)


def _longer_record(ts, emb, res, metric, checks, lines):
    """When `res` has no number: `verdicts.neighbour_gain` of the record as checks
    ["longer_record"], and its text line appended to `lines` (the text's extra lines, or None),
    which are returned. What a longer record of the same observable would give."""
    from .._results_base import _plain
    from ..verdicts import neighbour_gain

    if math.isfinite(res.exponent):
        return lines
    try:
        g = neighbour_gain(ts.data, dim=emb.dim, tau=emb.tau, theiler=emb.theiler, metric=metric)
    except ValueError:
        return lines
    checks["longer_record"] = _plain(g)  # NaN -> null
    per = g["per_decade"]
    if not per > 0:
        line = ("  longer     the nearest neighbours come no closer in longer parts of the record: "
                "a longer record of this observable will not help")
    else:
        line = (f"  longer     at this embedding a record 10x longer brings the nearest neighbours "
                f"{per:.2f} nats ({math.exp(per):.2g}x) closer: nearest-neighbour dimension "
                f"{g['dimension']:.2g} of its {g['coordinates']} coordinates")
        line += (", as noise fills them: a longer record helps least; a cleaner one or another "
                 "observable may" if g["noise_like"] else " (the finer scales of a longer record "
                 "may show more dimensions and gain less)")
    return line if lines is None else lines + "\n" + line


def _notes(ts, emb, res, extra=()) -> list:
    """Every warning of an estimate, in the order the text and --json show them: the reader's
    notes, the embedding choice's, the estimate's own, then those of its checks."""
    return list(ts.notes) + list(emb.warnings) + list(res.warnings) + list(extra)


def _surrogates(x, n, estimator, **kwargs):
    """IAAFT surrogate test of `x` with the exponent of ``estimator(v, **kwargs)`` as the
    statistic (the estimator's warnings on each surrogate silenced)."""
    from ..results import EstimateWarning
    from ..surrogates import surrogate_test

    def exponent(v):  # the statistic's name in the result is this function's
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", EstimateWarning)
            return estimator(v, **kwargs).exponent

    return surrogate_test(x, statistic=exponent, n_surrogates=n, random_state=0)


def _surrogate_report(surr):
    """(its --json entry, text line, warnings) of a surrogate test with the exponent as statistic."""
    entry = surr.to_dict()
    beaten = surr.n - (int(round(surr.p_value * (surr.n + 1))) - 1)
    verdict = (f"rejected at {surr.alpha:g}: the exponent exceeds those of {beaten} of the "
               f"{surr.n} surrogates" if surr.reject else f"not rejected at {surr.alpha:g}")
    line = (f"  surrogates {surr.n} IAAFT (linear-noise null), statistic = exponent: "
            f"p = {surr.p_value:.3g}, {verdict}")
    notes = []
    if not surr.reject:
        notes.append(f"surrogate test (n={surr.n}, p={surr.p_value:.3g}): the exponent cannot be "
                     "told apart from that of linear noise with the same spectrum and "
                     "amplitude distribution")
    notes.extend(surr.warnings)
    return entry, line, notes


def _check_fit(args, n, emb=None):
    """Refuse a --fit range the record cannot hold: up front against its length, then (given
    the embedding) against the estimator's minimum length with max_steps = K1."""
    if args.fit is None:
        return
    a, b = args.fit
    if emb is None:
        from ..curve_windows import MIN_REFERENCES

        if b > n - 2 - MIN_REFERENCES:
            raise CLIError(f"--fit {a}:{b} ends at step {b:,}, but the record has only {n:,} "
                           f"samples (a fit range must end below {n - 2 - MIN_REFERENCES:,} steps, "
                           "less the embedding and Theiler windows); lower K1")
        return
    if args.method == "kantz":
        from ..kantz import kantz_min_length as min_length
    elif args.method == "rosenstein":
        from ..rosenstein import rosenstein_min_length as min_length
    else:
        return
    need = min_length(dim=emb.dim, tau=emb.tau, theiler=emb.theiler, max_steps=b)
    if need > n:
        raise CLIError(f"--fit {a}:{b}: following neighbours for {b:,} steps with dim={emb.dim}, "
                       f"tau={_tau_text(emb.tau)}, theiler={emb.theiler} needs {need:,} samples, the record "
                       f"has {n:,}; end the fit range at step {max(b - (need - n), 0):,} or below "
                       "(or lower dim, tau or theiler)")


#: The default `lyap` (Rosenstein) runs beside it what the consensus needs, except Kantz one
#: dimension higher (the slowest member), and reports their agreement.
CROSS_CHECK_MEMBERS = ("rosenstein", "kantz", "spectrum", "rosenstein_dim+1")


#: ... and on at most this many (the first) samples: the check of a 10^6-sample record takes
#: seconds instead of half a minute; records up to 2x10^5 samples (the whole validation corpus)
#: are checked on all of them.
CROSS_CHECK_MAX_SAMPLES = 200_000


#: Records of at least this many samples get a progress line on stderr at each stage of
#: `lyap` (the fully automatic call on 10^5 samples takes a few seconds; numba kernels hold the
#: interpreter, so a timer could not print while one runs).
PROGRESS_MIN_SAMPLES = 100_000


def _progress(command: str, n: int):
    """A function stage(text) that prints "nolds-sc COMMAND: text (elapsed s)" on stderr for a
    record of n >= PROGRESS_MIN_SAMPLES samples, and does nothing for a shorter one."""
    t0 = time.perf_counter()
    if n < PROGRESS_MIN_SAMPLES:
        return lambda text: None

    def stage(text):
        _check_interrupt()
        print(f"nolds-sc {command}: {text} ({time.perf_counter() - t0:.1f} s)", file=sys.stderr,
              flush=True)
    return stage


#: The members of each method's cross-check: the methods that check it (consensus.CROSS_CHECKERS),
#: and for the default, Rosenstein, the consensus members it reuses its own estimate among (Kantz,
#: Wolf and the spectrum are estimated on the whole record and checked against these).
CROSS_CHECK_OF = {**CROSS_CHECKERS, "rosenstein": CROSS_CHECK_MEMBERS}


def _cross_checked(args) -> bool:
    """Whether `lyap` runs the cross-check: not with --no-cross-check, nor with the user's own
    --fit, --max-steps or --metric (a choice the other methods could not follow)."""
    return (not args.no_cross_check and getattr(args, "fit", None) is None
            and getattr(args, "max_steps", None) is None and args.metric == "euclidean")


def _run_cross_check(ts, emb, method):
    """(the ConsensusResult of CROSS_CHECK_OF[method], None), or (None, why it could not run)."""
    from ..consensus import lyap_consensus

    try:
        return lyap_consensus(ts.data, dim=emb.dim, tau=emb.tau, dt=ts.dt, theiler=emb.theiler,
                              members=CROSS_CHECK_OF[method],
                              others_max_samples=CROSS_CHECK_MAX_SAMPLES), None
    except ValueError as exc:
        return None, (f"cross-check not run ({exc}): the number rests on {method.capitalize()} "
                      "alone")


def _other_check(res, check, method):
    """(the text line, None) of the cross-check of --method kantz or wolf."""
    def show(m):
        return (f"{_fmt(m['exponent'])} [{_fmt(m['ci95'][0])}, {_fmt(m['ci95'][1])}]"
                if math.isfinite(m["exponent"]) else f"none ({m['status']})")

    others = ", ".join(f"{m['name'].replace('_dim+1', ' at dim+1')} {show(m)}" for m in check.members
                       if m["name"] != method)
    if math.isfinite(res.exponent):
        return f"  check      {others}: none contradicts {method.capitalize()}", None
    return f"  check      {others}", None


def _cross_check(res, check):
    """(the text line, a warning or None) of the default call's cross-check."""
    def show(m):
        return _fmt(m["exponent"]) if math.isfinite(m["exponent"]) else f"none ({m['status']})"

    others = ", ".join(f"{m['name'].replace('_dim+1', ' at dim+1')} {show(m)}"
                       for m in check.members if m["name"] != "rosenstein")
    if not math.isfinite(res.exponent):
        return f"  check      {others}", None
    if check.determined and "rosenstein" in check.trusted:
        return (f"  check      agrees with {others}: consensus {_fmt(check.exponent)} "
                f"[{_fmt(check.ci95[0])}, {_fmt(check.ci95[1])}] (--method consensus also "
                "checks Kantz one dimension higher)"), None
    if check.determined:
        return (f"  check      {others}: they agree on {_fmt(check.exponent)} without Rosenstein",
                f"cross-check: Rosenstein ({_fmt(res.exponent)}) disagrees with the other methods, "
                f"which agree on {_fmt(check.exponent)} [{_fmt(check.ci95[0])}, "
                f"{_fmt(check.ci95[1])}] ({', '.join(check.trusted)}); trust neither number alone: "
                "on the validation corpus an estimate the others contradict was often far off "
                "(docs/validation.md)")
    return (f"  check      {others}: {check.reason}",
            f"cross-check: the exponent is not confirmed by a second method: {check.reason}; "
            "the number above rests on Rosenstein alone (its 95 % interval held the reference "
            "on most but not all of the validation corpus, docs/validation.md)")


def _cmd_wolf(args, ts) -> int:
    from ..consensus import checked
    from ..results import EstimateWarning
    from ..selection import choose_embedding
    from ..wolf import lyap_wolf

    for opt in ("fit", "curve", "max_steps"):
        if getattr(args, opt):
            raise CLIError(f"--{opt.replace('_', '-')} does not apply to --method wolf (it has a "
                           "running estimate, not a divergence curve); --plot draws that")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        emb = choose_embedding(ts.data, tau=args.tau, dim=args.dim, theiler=args.theiler)
        res = lyap_wolf(ts.data, dim=emb.dim, tau=emb.tau, dt=ts.dt, theiler=emb.theiler,
                        metric=args.metric)
        check = skipped = verdict = None
        if _cross_checked(args):
            check, skipped = _run_cross_check(ts, emb, "wolf")
        if check is not None:
            res, verdict = checked(res, name="wolf", members=check.members)
    surr = None
    if args.surrogates:
        surr = _surrogates(ts.data, args.surrogates, lyap_wolf, dim=emb.dim, tau=emb.tau,
                           dt=ts.dt, theiler=emb.theiler, evolve=res.params["evolve"],
                           metric=args.metric)
    checks, notes, surr_line = {}, _notes(ts, emb, res, [skipped] if skipped else []), None
    if check is not None:
        checks["cross_check"] = {**{k: v for k, v in check.to_dict().items() if k != "rosenstein"},
                                 "agree": verdict is None}
        surr_line, _ = _other_check(res, check, "wolf")
    if surr is not None:
        checks["surrogates"], line, more = _surrogate_report(surr)
        surr_line = line if surr_line is None else surr_line + "\n" + line
        notes.extend(more)
    surr_line = _longer_record(ts, emb, res, args.metric, checks, surr_line)
    payload = envelope(args, ts, res, embedding=emb, checks=checks, warnings=notes)
    p = res.params
    lines = [f"Largest Lyapunov exponent (Wolf et al. 1985) of {_columns_label(ts)} in {ts.path}"]
    if math.isfinite(res.exponent):
        lines.append(f"  exponent   {_fmt(res.exponent)} nats per time unit   95 % interval "
                     f"[{_fmt(res.ci95[0])}, {_fmt(res.ci95[1])}]")
        lines.append(f"             {_fmt(res.exponent_bits)} bits per time unit")
    elif verdict is not None:
        lines.append(f"  exponent   not determined ({verdict}): see the warnings")
    else:
        lines.append("  exponent   none: no exponential divergence or too short a record (see the "
                     "warnings)")
    lines.append(f"  steps      {res.n_evolutions:,} evolutions of {p['evolve']} samples: "
                 f"{res.n_replacements:,} replaced, {res.n_kept:,} kept, {res.n_failed:,} failed; "
                 f"memory {res.memory:.2f}")
    lines.append(f"  fit        cumulative stretching over the run (t = 0..{_fmt(res.curve.time[-1])}): "
                 f"r2 = {res.fit.r2:.4f}, slope drift {res.fit.drift:.2f}")
    lines.append(f"  params     dim={p['dim']} tau={_tau_text(p['tau'])} theiler={p['theiler']} dt={_fmt(p['dt'], 6)} "
                 f"scales [{p['scale_min']:.3g}, {p['scale_max']:.3g}] max_angle={p['max_angle']:g}")
    if surr_line:
        lines.append(surr_line)
    notes = payload["warnings"]
    lines.append("  warnings" + ("" if notes else "   none"))
    lines.extend(f"    - {w}" for w in notes)
    outputs = {args.plot: _render(res)} if args.plot else {}
    return _emit(args, payload, "\n".join(lines), outputs)


def _cmd_consensus(args, ts) -> int:
    from ..consensus import lyap_consensus
    from ..results import EstimateWarning
    from ..selection import choose_embedding

    for opt in ("fit", "max_steps", "surrogates"):
        if getattr(args, opt):
            raise CLIError(f"--{opt.replace('_', '-')} does not apply to --method consensus (its "
                           "members choose their own); use --method rosenstein or kantz for it")
    if args.metric != "euclidean":
        raise CLIError("--metric applies to one estimator, not to --method consensus; leave it out")
    stage = _progress("lyap", len(ts))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        stage(f"choosing the embedding of {len(ts):,} samples")
        emb = choose_embedding(ts.data, tau=args.tau, dim=args.dim, theiler=args.theiler)
        stage(f"dim={emb.dim}, tau={_tau_text(emb.tau)}; the consensus members (Rosenstein, Kantz, the "
              "spectrum, each one dimension higher too)")
        res = lyap_consensus(ts.data, dim=emb.dim, tau=emb.tau, dt=ts.dt, theiler=emb.theiler)
    stage("done")
    ros = res.rosenstein
    outputs = {}
    if ros is not None and args.curve:
        outputs[args.curve] = _curve_csv(ros)
    if ros is not None and args.plot:
        outputs[args.plot] = _render(ros)
    payload = envelope(args, ts, res, embedding=emb,
                       warnings=_notes(ts, emb, res))
    lines = [f"Largest Lyapunov exponent (consensus of Rosenstein, Kantz and the spectrum) of "
             f"{_columns_label(ts)} in {ts.path}"]
    if res.determined:
        lines.append(f"  exponent   {_fmt(res.exponent)} nats per time unit   95 % interval "
                     f"[{_fmt(res.ci95[0])}, {_fmt(res.ci95[1])}]")
        lines.append(f"             {_fmt(res.exponent_per_sample)} nats per sample, "
                     f"{_fmt(res.exponent_bits)} bits per time unit")
        lines.append(f"  trusted    the median of {', '.join(n for n in res.trusted if 'dim+' not in n)}"
                     " (they agree within "
                     f"{res.params['rtol']:.0%}; the interval spans every member's)")
    else:
        lines.append(f"  exponent   not determined: {res.reason}")
    for m in res.members:
        val = (f"{_fmt(m['exponent'])} [{_fmt(m['ci95'][0])}, {_fmt(m['ci95'][1])}]"
               if math.isfinite(m["exponent"]) else "none")
        lines.append(f"  member     {m['name']:<17} dim={m['dim']}  {val}  ({m['status']})")
    lines.append(f"  params     dim={emb.dim} tau={_tau_text(emb.tau)} theiler={res.params['theiler']} "
                 f"dt={_fmt(ts.dt, 6)} ({ts.dt_source})")
    lines.extend(_embedding_lines(emb))
    notes = payload["warnings"]
    lines.append("  warnings" + ("" if notes else "   none"))
    lines.extend(f"    - {w}" for w in notes)
    return _emit(args, payload, "\n".join(lines), outputs)


def _cmd_lyapspec(args) -> int:
    from ..results import EstimateWarning
    from ..selection import choose_embedding
    from ..spectrum_lyap import kaplan_yorke_text, lyap_spectrum

    _check_outputs(args, [args.file])
    ts = _read(args, several=True)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        emb = choose_embedding(ts.data, tau=args.tau, dim=args.dim, theiler=args.theiler)
        res = lyap_spectrum(ts.data, dim=emb.dim, tau=emb.tau, dt=ts.dt, theiler=emb.theiler,
                            n_neighbors=args.neighbors, evolve=args.evolve)
        checks, skipped, verdict = {}, None, None
        if not args.no_cross_check:  # lambda_1 against the divergence curves
            from ..consensus import checked

            check, skipped = _run_cross_check(ts, emb, "spectrum")
            if check is not None:
                res, verdict = checked(res, name="spectrum", members=check.members)
                checks["cross_check"] = {**check.to_dict(), "agree": verdict is None}
    payload = envelope(args, ts, res, embedding=emb, checks=checks,
                       warnings=_notes(ts, emb, res, [skipped] if skipped else []))
    lines = [f"Lyapunov spectrum of {_columns_label(ts)} in {ts.path} "
             f"(dim={emb.dim}, tau={_tau_text(emb.tau)}, evolve={res.params['evolve']})"]
    if verdict is not None:
        lines.append(f"  exponents  not determined ({verdict}: lambda_1 against the divergence "
                     "curves): see the warnings")
    for a, (lam, (lo, hi)) in enumerate(zip(res.exponents, res.ci95) if verdict is None else ()):
        tags = []
        if res.spurious[a]:
            tags.append("SPURIOUS / not determined")
        if res.zero == a:
            tags.append("zero exponent (flow direction)")
        lines.append(f"  lambda_{a + 1}  {lam:+.4g} per time unit  [{lo:+.4g}, {hi:+.4g}]"
                     + (f"  {'; '.join(tags)}" if tags else ""))
    lines.append(f"  Kaplan-Yorke dimension {kaplan_yorke_text(res.kaplan_yorke, res.kaplan_yorke_kind)}")
    notes = payload["warnings"]
    lines.append("  warnings" + ("" if notes else "   none"))
    lines.extend(f"    - {w}" for w in notes)
    outputs = {args.plot: _render(res)} if args.plot else {}
    return _emit(args, payload, "\n".join(lines), outputs)
