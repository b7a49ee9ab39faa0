"""``nolds-sc entropy``: sample, approximate or permutation entropy of one column."""
from __future__ import annotations

import warnings

from .args import _add_input, _add_output
from .common import _fmt, _read
from .output import _check_outputs, _emit, _render_fn, envelope


def register(sub) -> None:
    p = sub.add_parser(
        "entropy", help="sample, approximate or permutation entropy (nats)",
        description="Sample entropy (Richman & Moorman 2000, or nolds' variant with "
                    "--definition nolds), approximate entropy (Pincus 1991) or permutation "
                    "entropy (Bandt & Pompe 2002) of one column of FILE, in nats.")
    _add_input(p)
    p.add_argument("--kind", choices=("sample", "approximate", "permutation"), default="sample",
                   help="sample (Richman & Moorman 2000, default), approximate (Pincus 1991) or "
                        "permutation entropy (Bandt & Pompe 2002)")
    p.add_argument("--dim", type=int, default=None,
                   help="template length / pattern order (default 2; permutation 3)")
    p.add_argument("--tau", type=int, default=1, help="delay in samples (default 1)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--tolerance", type=float, default=None, metavar="R",
                   help="sample/approximate: r in the units of the column (default 0.2 SD)")
    g.add_argument("--tolerance-sd", type=float, default=None, metavar="F",
                   help="sample/approximate: r = F times the standard deviation")
    p.add_argument("--definition", choices=("richman-moorman", "nolds"), default="richman-moorman",
                   help="sample: match when d <= r (Richman & Moorman, default) or d < r with "
                        "nolds' default r (nolds)")
    p.add_argument("--normalize", action="store_true",
                   help="permutation: report H / ln(dim!) (between 0 and 1)")
    _add_output(p, "write a figure of the match fractions or pattern frequencies")
    p.set_defaults(func=_cmd_entropy)


def _cmd_entropy(args) -> int:
    import numpy as np

    from ..entropy import (approximate_entropy, permutation_entropy, plot_entropy,
                           sample_entropy)
    from ..results import EstimateWarning

    _check_outputs(args, [args.file])
    ts = _read(args)
    if args.kind == "permutation" and (args.tolerance is not None or args.tolerance_sd is not None):
        raise ValueError("--tolerance applies to sample and approximate entropy; drop it for "
                         "--kind permutation")
    tol = args.tolerance
    if args.tolerance_sd is not None:
        if not args.tolerance_sd > 0:
            raise ValueError(f"--tolerance-sd must be positive, got {args.tolerance_sd}")
        tol = args.tolerance_sd * float(np.std(ts.data, ddof=1))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        if args.kind == "sample":
            res = sample_entropy(ts.data, dim=2 if args.dim is None else args.dim, tau=args.tau,
                                 tolerance=tol, definition=args.definition)
        elif args.kind == "approximate":
            res = approximate_entropy(ts.data, dim=2 if args.dim is None else args.dim,
                                      tau=args.tau, tolerance=tol)
        else:
            res = permutation_entropy(ts.data, dim=3 if args.dim is None else args.dim,
                                      tau=args.tau, normalize=args.normalize)
    p = dict(res.params)
    selection = {}
    if args.tolerance_sd is not None:  # the library saw a number: say where it came from
        p["tolerance_rule"] = f"{args.tolerance_sd:g} SD (--tolerance-sd)"
        selection["tolerance"] = {"sd": args.tolerance_sd, "value": tol}
    payload = envelope(args, ts, res, warnings=list(ts.notes) + list(res.warnings),
                       selection=selection)
    unit = "(normalised)" if res.kind == "permutation" and p["normalize"] else "nats"
    lines = [f"{res.kind.capitalize()} entropy of column {ts.columns[0]!r} in {ts.path}",
             f"  value      {_fmt(res.value, 6)} {unit}",
             f"  params     dim={p['dim']}, tau={p['tau']}"
             + (f", r={_fmt(p['tolerance'])} ({p['tolerance_rule']})" if "tolerance" in p else "")]
    lines += ["  counts     " + ", ".join(f"{k}={_fmt(v, 8)}" for k, v in res.counts.items())]
    lines += [f"  warning    {w}" for w in payload["warnings"]]
    outputs = {args.plot: _render_fn(plot_entropy, res)} if args.plot else {}
    return _emit(args, payload, "\n".join(lines), outputs)
