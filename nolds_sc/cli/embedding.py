"""``delay`` and ``dim``: the embedding choices with their curves."""
from __future__ import annotations

import warnings

from .common import CLIError, _fmt, _read
from .output import _check_outputs, _emit, _render, envelope


def _cmd_delay(args) -> int:
    from ..delay import autocorrelation, mutual_information, select_delay
    from ..results import EstimateWarning
    from ..selection import default_max_lag

    _check_outputs(args, [args.file])
    ts = _read(args)
    if args.max_lag is not None and args.max_lag >= len(ts) // 2:
        raise CLIError(f"--max-lag {args.max_lag:,} needs a record of more than twice as many "
                       f"samples, this one has {len(ts):,}; give at most {len(ts) // 2 - 1:,}")
    max_lag = default_max_lag(ts.data) if args.max_lag is None else args.max_lag
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        if args.method == "mi":
            curve = mutual_information(ts.data, max_lag=max_lag, bins=args.bins)
        else:
            curve = autocorrelation(ts.data, max_lag=max_lag)
        choice = select_delay(curve, rule=args.rule)
    payload = envelope(args, ts, choice, warnings=list(ts.notes) + list(choice.warnings))
    unit = "nats" if curve.kind == "mutual_information" else ""
    text = "\n".join(
        [f"Delay for column {ts.columns[0]!r} in {ts.path} ({curve.kind.replace('_', ' ')})",
         f"  tau        {choice.tau} samples = {_fmt(choice.tau * ts.dt, 6)} time units",
         f"  rule       {choice.rule}",
         f"  curve      lag 0..{curve.lags[-1]}: {_fmt(curve.values[0])} {unit} at lag 0, "
         f"{_fmt(curve.values[choice.tau])} {unit} at tau"]
        + [f"  warning    {w}" for w in payload["warnings"]])
    outputs = {args.plot: _render(choice, dt=ts.dt)} if args.plot else {}
    return _emit(args, payload, text, outputs)


def _cmd_dim(args) -> int:
    from ..results import EstimateWarning
    from ..selection import choose_embedding

    _check_outputs(args, [args.file])
    ts = _read(args)
    from ..fnn import cao, false_nearest_neighbors, select_dimension

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        dims = range(1, args.max_dim + 1)
        # an automatic delay is the one `lyap` uses: halved once when the criterion never holds
        # at the mutual-information delay (nolds_sc.selection); the curve is then drawn there
        emb = choose_embedding(ts.data, tau=args.tau, dim=1 if args.tau is not None else None,
                               theiler=args.theiler, dims=dims, method=args.method)
        if args.method == "fnn":
            res = false_nearest_neighbors(ts.data, tau=emb.tau, dims=dims, rtol=args.rtol,
                                          atol=args.atol, theiler=emb.theiler)
        else:
            res = cao(ts.data, tau=emb.tau, dims=dims, theiler=emb.theiler)
        choice = select_dimension(res)
    # the dimension's own warnings come from the curve drawn here, not from the choice `emb` made
    notes = list(ts.notes) + [w for w in emb.warnings if emb.dimension is None
                              or w not in emb.dimension.warnings] + list(choice.warnings)
    # the choice, and under "curve" the FNN or Cao result it was read from
    payload = envelope(args, ts, {**choice.to_dict(), "curve": res.to_dict()}, embedding=emb,
                       warnings=notes)
    vals = ", ".join(f"{d}:{v:.3g}" for d, v in zip(res.dims, choice.values))
    text = "\n".join(
        [f"Embedding dimension for column {ts.columns[0]!r} in {ts.path} ({args.method})",
         f"  dim        {choice.dim}   ({choice.rule})",
         f"  tau        {emb.tau}{' (auto)' if 'tau' in emb.auto else ''}   theiler {emb.theiler}"
         f"{' (auto)' if 'theiler' in emb.auto else ''}",
         f"  curve      {vals}"]
        + [f"  warning    {w}" for w in payload["warnings"]])
    outputs = {args.plot: _render(res)} if args.plot else {}
    return _emit(args, payload, text, outputs)
