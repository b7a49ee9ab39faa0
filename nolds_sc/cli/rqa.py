"""``nolds-sc rqa``: recurrence quantification (RR, DET, L, Lmax, ENTR, LAM, TT) and the plot."""
from __future__ import annotations

import argparse
import warnings

from .args import _add_embedding, _add_input, _add_output
from .common import _fmt, _read
from .output import _check_outputs, _emit, _png_of, envelope


def register(sub) -> None:
    p = sub.add_parser(
        "rqa", help="recurrence plot and its quantification (Marwan et al. 2007)",
        description="Recurrence quantification of one column of FILE, delay-embedded: "
                    "recurrence rate RR, determinism DET, mean and longest diagonal line L and "
                    "Lmax, line-length entropy ENTR (nats), laminarity LAM and trapping time "
                    "TT, from kd-tree neighbour lists (no N x N matrix). The main diagonal and "
                    "the Theiler window |i - j| <= W are excluded; lines are counted in both "
                    "triangles; --lmin/--vmin set the shortest line.",
        epilog="default: --rate 0.01 (the radius giving 1 %% recurrences); --dim, --tau and "
               "--theiler as in 'lyap' (auto: false nearest neighbours, mutual information, "
               "mean period). exit codes: 0 success, 2 bad input or parameters.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    _add_input(p)
    how = p.add_mutually_exclusive_group()
    how.add_argument("--radius", type=float, default=None, metavar="R",
                     help="recurrence threshold in units of the column")
    how.add_argument("--rate", type=float, default=None, metavar="RR",
                     help="target recurrence rate in (0, 1) (default 0.01)")
    _add_embedding(p)
    p.add_argument("--metric", choices=("euclidean", "chebyshev"), default="euclidean",
                   help="distance between delay vectors: euclidean (default) or chebyshev (maximum norm)")
    p.add_argument("--lmin", type=int, default=2, help="shortest diagonal line (default 2)")
    p.add_argument("--vmin", type=int, default=2, help="shortest vertical line (default 2)")
    _add_output(p, "write the recurrence plot (block-averaged for long records)")
    p.set_defaults(func=_cmd_rqa)


def _cmd_rqa(args) -> int:
    from ..results import EstimateWarning
    from ..recurrence import plot_recurrence, rqa
    from ..selection import choose_embedding

    _check_outputs(args, [args.file])
    if args.radius is None and args.rate is None:
        args.rate = 0.01
    ts = _read(args)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        emb = choose_embedding(ts.data, tau=args.tau, dim=args.dim, theiler=args.theiler)
        res = rqa(ts.data, radius=args.radius, rate=args.rate, dim=emb.dim, tau=emb.tau,
                  theiler=emb.theiler, metric=args.metric, lmin=args.lmin, vmin=args.vmin)
    payload = envelope(args, ts, res, embedding=emb,
                       warnings=list(ts.notes) + list(emb.warnings) + list(res.warnings))
    lines = [f"Recurrence quantification of column {ts.columns[0]!r} in {ts.path} "
             f"(dim={emb.dim}, tau={emb.tau}, theiler={emb.theiler}, {args.metric})",
             f"  radius     {_fmt(res.radius)} ({res.params['radius_source']})",
             f"  RR         {_fmt(res.RR)}   recurrences {res.n_recurrences:,} of "
             f"{res.n_points:,} points",
             f"  DET        {_fmt(res.DET)}   L {_fmt(res.L)}   Lmax {res.Lmax}   "
             f"ENTR {_fmt(res.ENTR)} nats   (lmin {args.lmin})",
             f"  LAM        {_fmt(res.LAM)}   TT {_fmt(res.TT)}   Vmax {res.Vmax}   "
             f"(vmin {args.vmin})"]
    lines += [f"  warning    {w}" for w in payload["warnings"]]
    outputs = {}
    if args.plot:
        import matplotlib

        matplotlib.use("Agg", force=True)
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6.0, 5.2), layout="constrained")
        plot_recurrence(res, ax=ax)
        outputs[args.plot] = _png_of(fig)
        plt.close(fig)
    return _emit(args, payload, "\n".join(lines), outputs)
