"""Command-line interface: ``nolds-sc SUBCOMMAND FILE [options]``.

main        main(argv=None) -> int: parse, run, print; the only place that prints or exits
lyap        largest Lyapunov exponent (Rosenstein or Kantz) of one column, embedding chosen
            automatically
delay       the delay from the mutual information (or the autocorrelation), with its curve
dim         the embedding dimension from false nearest neighbours (or Cao's method)
lyapspec    the Lyapunov spectrum, with spurious exponents flagged
spectrum    power spectrum, peaks, broad-band class
poincare    Poincaré (plane) or stroboscopic (period, phase column) section
report      the whole analysis as figures, summary.json and index.html
plot        one figure of a record (phase portrait, series, spectrum, section)

``lyap`` and ``report`` also take several files or a quoted glob: each file gets the same
analysis, in parallel (``--workers``, or ``--scheduler`` for a Dask cluster; nolds_sc.engine),
and one row of a table; a file that fails gets an error row and the exit code becomes 2.

Errors in the input or the parameters print ``nolds-sc: error: <message>`` on stderr and return
exit code 2, with no traceback. Input files are only read. Output paths (--curve, --plot,
--table, -o) are checked before anything is read or computed (directory exists and is writable,
the path is not a directory nor an input, --plot has an image extension matplotlib writes: the
figure is written in that format). Output files are first written to temporary files beside
their targets and renamed only when everything succeeded, so they are written whole or not at
all. Ctrl-C prints ``nolds-sc: interrupted`` and returns 130 (SIGTERM during a parallel batch:
``terminated``, 143), with the worker processes ended.

``--json`` prints one envelope for every command (output.envelope, schema 1: command, file,
column, selection, the result's to_dict(), checks, warnings), documented in docs/cli.md.

Modules: parser (build_parser: every subcommand), args (argument types, shared option groups),
common (CLIError, formatting, reading the input), output (the --json envelope, the files of a
command, output-path checks, the whole-or-nothing writer), reference (docs/cli.md from the
parser), lyap, views (report, plot, spectrum,
poincare), embedding (delay, dim), batch (several files), interrupts (Ctrl-C and SIGTERM), and
one module per measure beyond the exponents (entropy, fluctuation, chaos01, corrdim, rqa,
denoise, warmup), each with register(subparsers).
"""
from __future__ import annotations

import sys

from . import output
from .batch import _run_batch
from .common import CLIError
from .interrupts import (from_interrupt as _from_interrupt, interrupted as _interrupted,
                         restore_interrupts as _restore_interrupts, seen_interrupt as _seen_interrupt,
                         watch_interrupts as _watch_interrupts)
from .output import _check_outputs, _write_all  # noqa: F401 (_write_all: imported from here by tests)
from .parser import build_parser

__all__ = ["main", "build_parser", "CLIError"]


def main(argv=None) -> int:
    """Run the CLI with `argv` (default sys.argv[1:]) and return the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse prints its own message
        return int(exc.code) if isinstance(exc.code, int) else 2
    output.reset_figure_format()
    previous = _watch_interrupts()
    try:
        files = [args.file] if isinstance(getattr(args, "file", None), str) else \
            list(getattr(args, "file", None) or [])
        if getattr(args, "batch", None) is not None:
            from ..engine import expand_paths

            files = expand_paths(args.file)
        _check_outputs(args, files)  # every output path, before anything is read
        _first_run_notice(args)
        if getattr(args, "batch", None) is not None:
            if len(files) > 1 or getattr(args, "table", None):
                return _run_batch(args, files)
            args.file = files[0]
        return args.func(args)
    except BrokenPipeError:  # output piped into e.g. `head`, which closed early
        sys.stderr.close()
        return 0
    except (CLIError, ValueError, TypeError, OSError) as exc:
        msg = str(exc) or exc.__class__.__name__
        print(f"nolds-sc: error: {msg}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:
        return _interrupted(exc)
    except SystemError as exc:  # Ctrl-C inside a numba kernel surfaces as a SystemError
        if _from_interrupt(exc) or _seen_interrupt():
            return _interrupted(exc)
        raise
    except Exception:
        # Ctrl-C while numba compiles can land in a ctypes callback, which swallows the
        # KeyboardInterrupt ("Exception ignored on calling ctypes callback") and leaves numba to
        # fail with an unrelated error (RuntimeError: no compiled object yet): it is still the
        # user's interrupt
        if _seen_interrupt():
            return _interrupted(KeyboardInterrupt())
        raise
    finally:
        _restore_interrupts(previous)


def _first_run_notice(args) -> None:
    """One line on stderr when the command's kernels are not in numba's cache yet."""
    from ..warmup import first_run_notice

    command = getattr(args, "command", None) or getattr(args, "cmd", None)
    if command is None:
        return
    msg = first_run_notice(command)
    if msg:
        print(msg, file=sys.stderr, flush=True)


def main_entry() -> None:  # console-script entry point
    sys.exit(main())
