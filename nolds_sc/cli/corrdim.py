"""``nolds-sc corrdim``: the correlation dimension (Grassberger & Procaccia 1983) of one column.

register    adds the ``corrdim`` subcommand to the CLI's subparsers
"""
from __future__ import annotations

import argparse
import math
import warnings

from ..renames import deprecated_option
from .args import _add_embedding, _add_input, _add_output
from .common import _read
from .output import _check_outputs, _emit, _render_fn, envelope

__all__ = ["register"]


def _dims(text: str):
    """'1-8' (a range), '2,4,6' (a list) or '8' (1 to 8)."""
    try:
        if "-" in text:
            a, b = text.split("-")
            dims = list(range(int(a), int(b) + 1))
        elif "," in text:
            dims = [int(v) for v in text.split(",") if v.strip()]
        else:
            dims = list(range(1, int(text) + 1))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected A-B, a comma-separated list or one integer, got {text!r}") from None
    if not dims or min(dims) < 1:
        raise argparse.ArgumentTypeError(f"dimensions must be integers >= 1, got {text!r}")
    return dims


def register(sub) -> None:
    """Add the ``corrdim`` subcommand to `sub`, the CLI's subparsers (the object
    ``argparse.ArgumentParser.add_subparsers`` returns in `nolds_sc.cli.parser.build_parser`)."""
    p = sub.add_parser(
        "corrdim", help="correlation dimension (Grassberger & Procaccia 1983, Takens-Theiler)",
        description="Correlation sums C(r) of one column of FILE over a range of embedding "
                    "dimensions (Theiler window, kd-tree pair counts), the scaling region of each "
                    "(the exponents' detector), the saturation of the slope with the dimension, "
                    "a 95 %% interval and the Takens-Theiler ML estimate. White noise and "
                    "records too short give 'not determined' with the reason.",
        epilog="defaults: --tau and --theiler are chosen as for lyap (tau = 1 for maps, else the "
               "first minimum of the mutual information; theiler = the larger of the mean period "
               "and the 1/e autocorrelation time). exit codes: 0 success, 2 bad input.")
    _add_input(p)
    p.add_argument("--dims", type=_dims, default=list(range(1, 9)), metavar="A-B",
                   help="embedding dimensions: A-B, a list 2,4,6, or N for 1-N (default 1-8)")
    _add_embedding(p, ("tau", "theiler"))
    p.add_argument("--method", choices=("gp", "takens"), default="gp",
                   help="estimate reported as the dimension: the Grassberger-Procaccia slope "
                        "(default) or the Takens-Theiler maximum-likelihood estimate")
    p.add_argument("--metric", choices=("euclidean", "chebyshev"), default="euclidean",
                   help="distance between delay vectors: euclidean (default) or chebyshev (maximum norm)")
    p.add_argument("--n-references", type=int, default=None, metavar="N",
                   help="reference points (default: all, or a seeded random subset that keeps the "
                        "pair counts near 1e7 per dimension)")
    deprecated_option(p, "--n-ref", "--n-references", type=int)
    _add_output(p, "write a figure of the local slopes d ln C / d ln r with the fits")
    p.set_defaults(func=_cmd_corrdim)


def _f(v, digits=4):
    return "n/a" if v is None or not math.isfinite(v) else f"{v:.{digits}g}"


def _cmd_corrdim(args) -> int:
    from ..corrdim import correlation_dimension, plot_corrdim
    from ..results import EstimateWarning

    _check_outputs(args, [args.file])
    ts = _read(args)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        res = correlation_dimension(ts.data, dims=args.dims, tau=args.tau, theiler=args.theiler,
                                    dt=ts.dt, method=args.method, metric=args.metric,
                                    n_references=args.n_references)
    payload = envelope(args, ts, res, warnings=list(ts.notes) + list(res.warnings))
    pr = res.params
    auto = set(pr["auto"])
    name = {"gp": "Grassberger-Procaccia", "takens": "Takens-Theiler"}[res.method]
    lines = [f"Correlation dimension of column {ts.columns[0]!r} in {ts.path} ({name}; dims "
             f"{', '.join(map(str, pr['dims']))}; tau={pr['tau']}{' (auto)' if 'tau' in auto else ''}, "
             f"theiler={pr['theiler']}{' (auto)' if 'theiler' in auto else ''}; "
             f"{res.n_references:,} reference points)"]
    if math.isfinite(res.dimension):
        lo, hi = res.ci95
        lines.append(f"  dimension  {_f(res.dimension)}  95 % [{_f(lo)}, {_f(hi)}]  saturates from "
                     f"m = {res.saturation_dim} (plateau m = "
                     f"{', '.join(map(str, res.plateau_dims.tolist()))})")
    else:
        lines.append(f"  dimension  not determined: {res.reason}")
    lines.append(f"  GP {_f(res.gp_dimension)} [{_f(res.gp_ci95[0])}, {_f(res.gp_ci95[1])}], "
                 f"Takens-Theiler {_f(res.takens_dimension)} [{_f(res.takens_ci95[0])}, "
                 f"{_f(res.takens_ci95[1])}]")
    lines.append("  m    slope   Takens   scaling region r          r2")
    for f in res.fit:
        rr = ("none" if f.radius_range is None
              else f"{f.radius_range[0]:.3g} .. {f.radius_range[1]:.3g}")
        lines.append(f"  {f.dim:<3d}  {_f(f.slope):>6}  {_f(f.takens):>6}   {rr:<24} {_f(f.r2, 5)}")
    for w in payload["warnings"]:
        lines.append(f"  warning: {w}")
    outputs = {args.plot: _png(plot_corrdim, res)} if args.plot else {}
    return _emit(args, payload, "\n".join(lines), outputs)


def _png(fn, res) -> bytes:
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    data = _render_fn(fn, res)
    plt.close("all")
    return data
