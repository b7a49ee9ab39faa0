"""``nolds-sc hurst`` and ``nolds-sc dfa``: long-range correlation exponents of one column."""
from __future__ import annotations

import argparse
import math
import warnings

from .args import _add_input, _add_output, _fit_range
from .common import _fmt, _read
from .output import _check_outputs, _emit, _render_fn, envelope


def _scales(text: str):
    try:
        vals = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated integers, got {text!r}") from None
    return vals


def _bias_note(res) -> str:
    """What the fGn bias term did to an R/S estimate `res`, for the headline ('' if nothing)."""
    b = res.params.get("fgn_bias_value", float("nan"))
    if not math.isfinite(b):
        return ""
    if res.params["fgn_bias"] == "subtract":
        return f"   (fitted {_fmt(res.params['hurst_fitted'])}, fGn bias {b:+.3f} subtracted)"
    return f"   (widened by the fGn bias {b:+.3f})"


def register(sub) -> None:
    for name, helptext, desc in (
        ("hurst", "Hurst exponent by rescaled range (Anis-Lloyd-Peters corrected)",
         "Hurst exponent of one column of FILE from (R/S)_n over non-overlapping windows, with "
         "the Anis-Lloyd-Peters correction (Weron 2002), an automatic fit range [64, N/10] and "
         "a 95 % jackknife interval."),
        ("dfa", "detrended fluctuation analysis exponent alpha (order 1 or 2)",
         "DFA exponent alpha of one column of FILE (Peng et al. 1994): fluctuation function of "
         "the profile after removing a polynomial trend of order 1 or 2 per window, automatic "
         "fit range [16 (order 2: 32), N/10] and a 95 % jackknife interval.")):
        p = sub.add_parser(name, help=helptext, description=desc)
        _add_input(p)
        p.add_argument("--scales", type=_scales, default=None, metavar="N1,N2,...",
                       help="window sizes in samples (default: 2^(1/4)-spaced up to N/4)")
        p.add_argument("--fit", type=_fit_range, default=None, metavar="N0:N1",
                       help="smallest and largest window fitted (default: automatic)")
        if name == "hurst":
            p.add_argument("--no-correction", action="store_true",
                           help="plain R/S slope, without the Anis-Lloyd-Peters correction")
            p.add_argument("--fgn-bias", choices=("subtract", "widen", "none"), default="subtract",
                           help="the measured bias of corrected R/S on fGn at this length, for "
                                "the default scales and fit range: subtract it from the "
                                "estimate and its interval (default), only widen the interval "
                                "by it, or ignore it (the fitted value)")
        else:
            p.add_argument("--order", type=int, default=1, help="detrending order, 1 or 2")
            p.add_argument("--no-overlap", action="store_true",
                           help="non-overlapping windows (default: half-overlapping, as nolds)")
        _add_output(p, "write a figure of the fluctuation function and the fit")
        p.set_defaults(func=_cmd_fluctuation, estimator=name)


def _cmd_fluctuation(args) -> int:
    from ..fluctuation import dfa, hurst_rs, plot_fluctuation
    from ..results import EstimateWarning

    _check_outputs(args, [args.file])
    ts = _read(args)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        if args.estimator == "hurst":
            res = hurst_rs(ts.data, scales=args.scales, fit_range=args.fit,
                           corrected=not args.no_correction, fgn_bias=args.fgn_bias)
            key, value, label = "hurst", res.hurst, "H"
        else:
            res = dfa(ts.data, order=args.order, scales=args.scales, fit_range=args.fit,
                      overlap=not args.no_overlap)
            key, value, label = "alpha", res.alpha, "alpha"
    payload = envelope(args, ts, res, warnings=list(ts.notes) + list(res.warnings))
    lo, hi = res.ci95
    f = res.fit
    what = "Hurst exponent (R/S)" if key == "hurst" else f"DFA-{res.params['order']} exponent"
    lines = [f"{what} of column {ts.columns[0]!r} in {ts.path}",
             f"  {label:<10} {_fmt(value)}   95 % interval [{_fmt(lo)}, {_fmt(hi)}]"
             + _bias_note(res),
             f"  fit        n = {f['fit_range'][0]}..{f['fit_range'][1]} samples ({f['chosen']}), "
             f"{f['n_scales']} scales, r2 {_fmt(f['r2'])}, halves {_fmt(f['halves'][0], 3)} / "
             f"{_fmt(f['halves'][1], 3)}"]
    lines += [f"  warning    {w}" for w in payload["warnings"]]
    outputs = {args.plot: _render_fn(plot_fluctuation, res)} if args.plot else {}
    return _emit(args, payload, "\n".join(lines), outputs)
