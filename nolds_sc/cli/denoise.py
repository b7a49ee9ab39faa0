"""``nolds-sc denoise FILE -o clean.csv``: nonlinear noise reduction (GHKSS or Schreiber's lazy)."""
from __future__ import annotations

import io as _io
import os
import warnings

from .args import _column
from .common import CLIError, _fmt
from .output import _check_outputs, _emit, envelope


def register(sub) -> None:
    p = sub.add_parser(
        "denoise", help="nonlinear noise reduction (GHKSS projective, or Schreiber's simple filter)",
        description="Reduce the noise of one or several columns of FILE with the locally "
                    "projective method of Grassberger et al. (1993, TISEAN ghkss) or Schreiber's "
                    "simple nonlinear filter (1993, TISEAN lazy), and write a CSV with the same "
                    "columns: the time column and the other columns kept, the filtered ones "
                    "replaced. The input file is never overwritten.")
    p.add_argument("file", metavar="FILE", help="CSV, whitespace text (.txt/.dat) or .npy record")
    p.add_argument("-o", "--output", required=True, metavar="OUT.csv", help="cleaned CSV")
    p.add_argument("--column", type=_column, action="append", default=None,
                   help="column to filter (repeat for several; default: every non-time column)")
    p.add_argument("--method", choices=("ghkss", "lazy"), default="ghkss",
                   help="ghkss: local projection (Grassberger et al. 1993, default); lazy: simple "
                        "nonlinear noise reduction (Schreiber 1993, TISEAN's lazy)")
    p.add_argument("--dim", type=int, default=7, help="embedding dimension (default 7)")
    p.add_argument("--tau", type=int, default=1, help="delay in samples (default 1)")
    p.add_argument("--q", type=int, default=3, help="ghkss: local manifold dimension (default 3)")
    p.add_argument("--radius", type=float, default=None,
                   help="neighbourhood radius, maximum norm (default 3 x the noise estimate)")
    p.add_argument("--iterations", type=int, default=3, help="passes (default 3)")
    p.add_argument("--theiler", type=int, default=0,
                   help="leave out neighbours within this many samples (default 0)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    p.set_defaults(func=_cmd_denoise)


def _csv(names, data) -> bytes:
    buf = _io.StringIO()
    buf.write(",".join(names) + "\n")
    for row in data:
        buf.write(",".join(repr(float(v)) for v in row) + "\n")
    return buf.getvalue().encode()


def _cmd_denoise(args) -> int:
    import numpy as np

    from ..noise_reduction import denoise
    from ..io import list_columns, read_series
    from ..results import EstimateWarning

    _check_outputs(args, [args.file])  # -o checked (directory, writable, not the input) first
    if os.path.exists(args.output) and os.path.exists(args.file) and \
            os.path.samefile(args.output, args.file):
        raise CLIError(f"-o {args.output} is the input file; choose another output path")
    names, tcol = list_columns(args.file)
    if args.column:
        targets = []
        for spec in args.column:
            ts = read_series(args.file, column=spec)  # validates the name or index
            targets.append(ts.columns[0])
    else:
        targets = [n for n in names if n != tcol]
    if tcol is not None and tcol in targets:
        raise CLIError(f"column {tcol!r} is the time column; it is kept, not filtered")
    full = read_series(args.file, column=list(names))
    table = full.data.reshape(-1, len(names)).copy()
    results, notes = {}, []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        for name in targets:
            k = names.index(name)
            res = denoise(table[:, k], method=args.method, dim=args.dim, tau=args.tau, q=args.q,
                          radius=args.radius, iterations=args.iterations, theiler=args.theiler)
            results[name] = res
            notes += [f"{name}: {w}" for w in res.warnings]
    for name, res in results.items():
        table[:, names.index(name)] = res.cleaned
    # one result per filtered column; the time column (kept as it is) in the selection
    payload = envelope(args, full, {n: r.to_dict() for n, r in results.items()}, warnings=notes,
                       selection={"time_column": tcol})
    payload["column"] = targets
    lines = [f"Noise reduction ({args.method}) of {', '.join(targets)} in {args.file} -> "
             f"{args.output}"]
    for n, r in results.items():
        lines.append(f"  {n:10s} radius {_fmt(r.radius)} (noise estimate {_fmt(r.noise_estimate)}), "
                     f"rms correction {_fmt(float(np.sqrt(np.mean(r.correction ** 2))))}, per "
                     f"iteration {', '.join(_fmt(v) for v in r.correction_rms)}")
    lines += [f"  warning    {w}" for w in notes]
    return _emit(args, payload, "\n".join(lines), {args.output: _csv(names, table)})
