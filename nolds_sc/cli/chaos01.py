"""``nolds-sc chaos01``: the 0-1 test for chaos of one column."""
from __future__ import annotations

import argparse
import warnings

from ..renames import deprecated_option
from .args import _add_input, _add_output
from .common import _fmt, _read
from .output import _check_outputs, _emit, _render_fn, envelope


def _subsample(text: str):
    if text in ("check", "auto"):
        return text
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, 'check' or 'auto', got {text!r}") from None


def register(sub) -> None:
    p = sub.add_parser(
        "chaos01", help="0-1 test for chaos (Gottwald & Melbourne): K near 1 chaotic, 0 regular",
        description="Gottwald & Melbourne's 0-1 test of one column of FILE: the correlation "
                    "method on the modified mean square displacement, K the median over random "
                    "frequencies. Warns when the record is oversampled (a finely sampled flow "
                    "looks regular to the test) and suggests the subsampling factor.")
    _add_input(p)
    p.add_argument("--n-freq", type=int, default=100, help="random frequencies c (default 100)")
    p.add_argument("--n-cut", type=int, default=None,
                   help="largest lag of the displacement, in tested samples (default N/10)")
    p.add_argument("--subsample", type=_subsample, default="check", metavar="K|check|auto",
                   help="use every K-th sample; check (default): every sample, warn if "
                        "oversampled; auto: subsample as the diagnosis suggests")
    p.add_argument("--random-state", type=int, default=0,
                   help="seed of the frequencies (default 0)")
    deprecated_option(p, "--seed", "--random-state", type=int)
    _add_output(p, "write a figure of K_c against c")
    p.set_defaults(func=_cmd_chaos01)


def _cmd_chaos01(args) -> int:
    from ..zero_one import chaos01, plot_chaos01
    from ..results import EstimateWarning

    _check_outputs(args, [args.file])
    ts = _read(args)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        res = chaos01(ts.data, n_freq=args.n_freq, n_cut=args.n_cut, subsample=args.subsample,
                      random_state=args.random_state)
    payload = envelope(args, ts, res, warnings=list(ts.notes) + list(res.warnings))
    verdict = "chaotic" if res.K > 0.9 else "regular" if res.K < 0.1 else "undecided"
    lines = [f"0-1 test for chaos of column {ts.columns[0]!r} in {ts.path}",
             f"  K          {_fmt(res.K)} ({verdict}); K_c quartiles {_fmt(res.spread[0], 3)} .. "
             f"{_fmt(res.spread[1], 3)} over {res.params['n_freq']} frequencies",
             f"  samples    {res.params['n_tested']:,} tested of {res.params['n_samples']:,} "
             f"(subsample {res.subsample}); suggested subsample {res.suggested_subsample} "
             f"({res.params['oversampling']})"]
    lines += [f"  warning    {w}" for w in payload["warnings"]]
    outputs = {args.plot: _render_fn(plot_chaos01, res)} if args.plot else {}
    return _emit(args, payload, "\n".join(lines), outputs)
