"""The argument parser: every subcommand, its options and the function that runs it."""
from __future__ import annotations

import argparse
import importlib

from ..renames import deprecated_option
from .args import (_add_batch, _add_embedding, _add_input, _add_output, _column, _fit_range,
                   _int_at_least, _positive_float)
# the commands by module attribute, looked up each time the parser is built (a test or a
# wrapper may replace one)
from . import batch, embedding, lyap, views


EPILOG = """\
defaults: --dim, --tau and --theiler are chosen from the data ("auto"): tau = 1 when the
autocorrelation falls below 1/e within 2 samples (maps), else the first minimum of the mutual
information; dim = the smallest with at most 1 % false nearest neighbours at that tau (if no
dimension up to 10 has, tau is halved once and kept if one then has); theiler = the larger of
the mean period and the 1/e autocorrelation time (safe for flows). --max-steps
doubles until the divergence curve saturates; the fit range is chosen by a scaling-region
detector unless --fit is given. Give numbers to override any of them.
exit codes: 0 success, 2 bad input or parameters.
"""


# modules of this package that add subcommands: each has register(subparsers), which adds its
# parsers with set_defaults(func=...); a func returns the exit code through _emit
COMMAND_MODULES: tuple[str, ...] = (
    "entropy",
    "fluctuation",
    "chaos01",
    "corrdim",
    "rqa",
    "denoise",
    "warmup",
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="nolds-sc", description="Nonlinear time-series analysis of recorded signals.")
    from .. import __version__

    parser.add_argument("--version", action="version", version=f"nolds-sc {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    _add_lyap(sub)
    _add_lyapspec(sub)
    _add_report(sub)
    _add_plot(sub)
    _add_spectrum(sub)
    _add_poincare(sub)
    _add_delay(sub)
    _add_dim(sub)
    for name in COMMAND_MODULES:  # command families that live in modules of their own
        importlib.import_module(f"{__package__}.{name}").register(sub)
    return parser


def _add_lyap(sub) -> None:
    p = sub.add_parser(
        "lyap", help="largest Lyapunov exponent (Rosenstein et al. 1993)",
        description="Largest Lyapunov exponent of one column of FILE (or of several embedded "
                    "together, --column x,y), with its divergence curve, "
                    "an automatically chosen fit range, a 95 % interval and warnings.",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    _add_input(p, many=True, several=True)
    _add_embedding(p, several=True)
    p.add_argument("--max-steps", type=_int_at_least(2), default=None,
                   help="steps to follow neighbours (default: until the curve saturates)")
    p.add_argument("--fit", type=_fit_range, default=None, metavar="K0:K1",
                   help="fit range in steps, inclusive (default: automatic scaling region)")
    p.add_argument("--metric", choices=("euclidean", "chebyshev"), default="euclidean",
                   help="distance between delay vectors: euclidean (default) or chebyshev (maximum norm, as TISEAN)")
    p.add_argument("--method", choices=("rosenstein", "kantz", "wolf", "consensus"),
                   default="rosenstein",
                   help="Rosenstein et al. 1993 (nearest neighbour, default), Kantz 1994 "
                        "(epsilon-neighbourhoods over 5 radii), Wolf et al. 1985 (fixed "
                        "evolution time with replacement, the paper's method) or consensus "
                        "(Rosenstein, Kantz and the spectrum's lambda_1, checked one dimension "
                        "higher too: a number only where they agree; see docs/validation.md)")
    p.add_argument("--aggregate", choices=("auto", "mean", "median"), default="auto",
                   help="Rosenstein: the curve as the mean of ln d (Rosenstein 1993, nolds, "
                        "TISEAN) or its median (not bent by the pairs that saturate first); "
                        "auto (default): the mean, or the median on a noisy record (noise "
                        "estimate at least 1 %%) with at least 500 reference points per Theiler "
                        "window; a mean curve whose straight part lies within the embedding "
                        "window is tried again as the median")
    deprecated_option(p, "--statistic", "--aggregate", choices=("auto", "mean", "median"))
    p.add_argument("--subsample", choices=("auto", "on", "off"), default="auto",
                   help="Rosenstein: follow each neighbour from its closest approach between "
                        "samples (on) or from the nearest sample (off, as nolds and TISEAN); "
                        "auto (default): on for smooth (finely sampled flow) records")
    p.add_argument("--surrogates", type=_int_at_least(0), default=0, metavar="N",
                   help="also test against N IAAFT surrogates (linear-noise null; 19 for 5 %%; "
                        "rosenstein, kantz and wolf)")
    p.add_argument("--no-cross-check", action="store_true",
                   help="skip the cross-check that the default call (Rosenstein, against Kantz "
                        "and the spectrum's lambda_1; about half of its time) and --method kantz "
                        "and wolf (against the other methods and Rosenstein's curve) run, and "
                        "report the method's number unchecked")
    p.add_argument("--curve", metavar="OUT.csv", default=None,
                   help="write the divergence curve (k, t, log divergence, pairs, in_fit)")
    _add_output(p, "write a figure of the curve and fit")
    _add_batch(p)
    p.set_defaults(func=lyap._cmd_lyap, batch=batch._lyap_row)


def _add_lyapspec(sub) -> None:
    p = sub.add_parser(
        "lyapspec", help="the Lyapunov spectrum (local linear maps, QR), spurious ones flagged",
        description="All exponents of an m-dimensional delay embedding from local linear maps "
                    "(Eckmann et al. 1986, Sano & Sawada 1985), each with a 95 % interval, a "
                    "spurious-exponent screen (time reversal and regularisation), the zero "
                    "exponent of a flow and the Kaplan-Yorke dimension.")
    _add_input(p, several=True)
    _add_embedding(p, several=True)
    p.add_argument("--neighbors", type=_int_at_least(1), default=None,
                   help="neighbours per local fit")
    p.add_argument("--evolve", type=_int_at_least(1), default=None,
                   help="samples per local map (default tau)")
    p.add_argument("--no-cross-check", action="store_true",
                   help="skip the check of lambda_1 against Rosenstein's and Kantz's curves at "
                        "the same embedding (lambda_1 not determined when neither shows "
                        "exponential divergence or their intervals exclude it)")
    _add_output(p, "write a figure of the spectrum with its intervals")
    p.set_defaults(func=lyap._cmd_lyapspec)


def _add_report(sub) -> None:
    p = sub.add_parser(
        "report", help="the whole analysis: figures, summary.json and index.html in a directory",
        description="Embedding choice, Rosenstein, Kantz and Wolf exponents with intervals, the "
                    "Lyapunov spectrum, a surrogate test, the power spectrum, a Poincaré section "
                    "and the phase portrait of one column, written to DIR as PNG figures, "
                    "summary.json and index.html. Progress goes to stderr. With several "
                    "files, each gets DIR/<name>/ and DIR gets summary.csv and index.html.")
    _add_input(p, many=True)
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="output directory")
    sec = p.add_mutually_exclusive_group()
    sec.add_argument("--phase-column", type=_column, default=None,
                     help="angle column (radians) for a stroboscopic section, e.g. the crank angle")
    sec.add_argument("--period", type=float, default=None,
                     help="forcing period (time units) for a stroboscopic section")
    p.add_argument("--surrogates", type=_int_at_least(0), default=19, metavar="N",
                   help="IAAFT surrogates for the nonlinearity test (0 to skip; default 19)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    _add_batch(p, table=False)
    p.set_defaults(func=views._cmd_report, batch=batch._report_row)


def _add_plot(sub) -> None:
    p = sub.add_parser(
        "plot", help="a figure of a record: phase portrait, time series, spectrum, section",
        description="Draw one figure of FILE: a 3-D or 2-D phase portrait (delay coordinates of "
                    "--column, or up to three --columns), the time series, its power spectrum "
                    "or a Poincaré section through the mean of the first coordinate.")
    p.add_argument("file", metavar="FILE", help="CSV, whitespace text (.txt/.dat) or .npy record")
    p.add_argument("--kind", choices=("phase3d", "phase2d", "series", "spectrum", "section"),
                   default="phase3d",
                   help="phase3d (default) / phase2d: phase portrait; series: the record against "
                        "time; spectrum: power spectral density; section: Poincaré section")
    p.add_argument("--column", type=_column, default=None,
                   help="column name or 0-based index (default: first non-time column)")
    p.add_argument("--columns", default=None, help="comma-separated columns for a phase portrait")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--time-column", type=_column, default=None,
                   help="time column (default: one named t, time, time_s or t_s, if any)")
    g.add_argument("--dt", type=float, default=None,
                   help="sampling interval in time units (default: from the time column, else 1)")
    _add_embedding(p, ("tau",))
    p.add_argument("-o", "--output", required=True, metavar="OUT.png",
                   help="figure file (.png, .pdf or .svg)")
    p.set_defaults(func=views._cmd_plot)


def _add_spectrum(sub) -> None:
    p = sub.add_parser(
        "spectrum", help="power spectrum with peaks and a broad-band measure",
        description="One-sided power spectral density of one column (Welch or periodogram), its "
                    "largest peaks, and whether it is periodic, quasi-periodic or broad-band.")
    _add_input(p)
    p.add_argument("--method", choices=("welch", "periodogram"), default="welch",
                   help="welch (default: averaged over overlapping segments, less variance) or "
                        "periodogram (one segment, finest resolution)")
    p.add_argument("--nperseg", type=_int_at_least(2), default=None,
                   help="Welch segment length (samples, at most the record's length)")
    p.add_argument("--peaks", type=_int_at_least(0), default=10,
                   help="number of peaks listed (default 10)")
    _add_output(p, "write a figure of the spectrum with its peaks")
    p.set_defaults(func=views._cmd_spectrum)


def _add_poincare(sub) -> None:
    p = sub.add_parser(
        "poincare", help="Poincaré or stroboscopic section",
        description="Points where the trajectory of the chosen columns crosses a section: a "
                    "plane through one coordinate (--plane J:VALUE), once per period "
                    "(--period P), or at the crossings of an angle column (--phase-column C).")
    p.add_argument("file", metavar="FILE", help="CSV, whitespace text (.txt/.dat) or .npy record")
    p.add_argument("--columns", default=None,
                   help="comma-separated state columns (default: every non-time column)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--time-column", type=_column, default=None,
                   help="time column (default: one named t, time, time_s or t_s, if any)")
    g.add_argument("--dt", type=float, default=None,
                   help="sampling interval in time units (default: from the time column, else 1)")
    how = p.add_mutually_exclusive_group(required=True)
    how.add_argument("--plane", default=None, metavar="J:VALUE",
                     help="section p_J = VALUE (J = 0-based index into --columns)")
    how.add_argument("--period", type=float, default=None, help="stroboscopic, every P time units")
    how.add_argument("--phase-column", type=_column, default=None,
                     help="stroboscopic, where this angle column (radians) passes --phase0 + 2 pi k")
    p.add_argument("--phase0", type=float, default=0.0,
                   help="with --period: the first sample time after the record's start (time "
                        "units); with --phase-column: the section angle (radians); default 0")
    p.add_argument("--direction", type=int, choices=(1, -1, 0), default=1,
                   help="--plane: keep crossings upwards (1, default), downwards (-1) or both (0)")
    p.add_argument("--interpolation", choices=("cubic", "linear"), default="cubic",
                   help="how the state at a crossing is interpolated between samples (default cubic)")
    _add_output(p, "write a figure of the section")
    p.set_defaults(func=views._cmd_poincare)


def _add_delay(sub) -> None:
    p = sub.add_parser(
        "delay", help="choose the delay (mutual information or autocorrelation)",
        description="Average mutual information (Fraser & Swinney 1986) or autocorrelation of one "
                    "column against the lag, and the delay a rule chooses from it.")
    _add_input(p)
    p.add_argument("--method", choices=("mi", "acf"), default="mi",
                   help="mutual information (default) or autocorrelation")
    p.add_argument("--rule", default=None,
                   help="mi: first_minimum (default); acf: first_zero (default) or 1/e")
    p.add_argument("--max-lag", type=_int_at_least(1), default=None,
                   help="largest lag in samples (default: max(50, 2 x mean period))")
    p.add_argument("--bins", type=_int_at_least(2), default=16,
                   help="histogram bins for the mutual information")
    _add_output(p, "write a figure of the curve with the chosen delay")
    p.set_defaults(func=embedding._cmd_delay)


def _add_dim(sub) -> None:
    p = sub.add_parser(
        "dim", help="choose the embedding dimension (false nearest neighbours or Cao)",
        description="False nearest neighbours (Kennel et al. 1992) or Cao's E1/E2 (1997) of one "
                    "column against the embedding dimension, and the dimension chosen.")
    _add_input(p)
    p.add_argument("--method", choices=("fnn", "cao"), default="fnn",
                   help="fnn: false nearest neighbours, Kennel et al. 1992 (default); cao: Cao 1997")
    _add_embedding(p, ("tau", "theiler"))
    p.add_argument("--max-dim", type=_int_at_least(1), default=10,
                   help="largest dimension tested (default 10)")
    p.add_argument("--rtol", type=_positive_float, default=10.0,
                   help="FNN criterion 1, a distance ratio > 0 (default 10)")
    p.add_argument("--atol", type=_positive_float, default=2.0,
                   help="FNN criterion 2, in attractor sizes > 0 (default 2)")
    _add_output(p, "write a figure of the curve with the chosen dimension")
    p.set_defaults(func=embedding._cmd_dim)
