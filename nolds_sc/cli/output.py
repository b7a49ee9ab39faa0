"""Output: the payload and files of a command (_emit), figures as bytes, the output-path checks made
before anything is read, and the writer that writes every file whole or not at all."""
from __future__ import annotations

import io as _io
import json
import math
import os
import tempfile

from ..atomic import write_all
from ..renames import SCHEMA
from .common import CLIError, _column_param
from .interrupts import check_interrupt as _check_interrupt


def _curve_csv(res) -> bytes:
    buf = _io.StringIO()
    buf.write("k,t,log_divergence,n_pairs,in_fit\n")
    a, b = res.fit.fit_range if res.fit.fit_range is not None else (-1, -2)
    c = res.curve
    for k, t, y, n in zip(c.steps, c.time, c.log_divergence, c.counts):
        ys = "" if not math.isfinite(y) else repr(float(y))
        buf.write(f"{int(k)},{float(t)!r},{ys},{int(n)},{int(a <= k <= b)}\n")
    return buf.getvalue().encode()


def _render(res, **kwargs) -> bytes:
    """PNG bytes of plot(res)."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    from ..plots import plot

    fig, ax = plt.subplots(figsize=(7.5, 4.8), layout="constrained")
    plot(res, ax, **kwargs)
    buf = _io.BytesIO()
    fig.savefig(buf, format=_FIG_FORMAT, dpi=120)
    plt.close(fig)
    return buf.getvalue()


def _write_all(outputs: dict[str, bytes]) -> None:
    """Write every output to a temporary file beside it, then rename them all (nolds_sc.atomic).

    A failure names the output (never the temporary file) and leaves nothing behind."""
    _check_interrupt()
    for path in outputs:
        directory = os.path.dirname(os.path.abspath(path))
        if not os.path.isdir(directory):
            raise CLIError(f"cannot write {path}: directory {directory} does not exist")
        if os.path.isdir(path):
            raise CLIError(f"cannot write {path}: it is a directory; give a file name")
    try:
        write_all(outputs, prefix=".nolds-sc-")
    except OSError as exc:
        raise CLIError(f"cannot write {exc.filename}: {exc.strerror or exc}") from None


#: What `-o` names, per command (commands not listed check their own -o).
_OUTPUT_KIND = {"report": "directory", "plot": "figure", "denoise": "file"}


#: Figure formats --plot and `plot -o` accept (matplotlib's, but pgf, which needs LaTeX).
_FIGURE_FORMATS = ("png", "pdf", "svg", "svgz", "eps", "ps", "jpg", "jpeg", "tif", "tiff",
                   "webp", "raw", "rgba")


#: The format figures are rendered in (set from the --plot / plot -o extension).
_FIG_FORMAT = "png"


def reset_figure_format() -> None:
    """Back to PNG for the next command (a --plot path's extension sets another, _check_target)."""
    global _FIG_FORMAT
    _FIG_FORMAT = "png"


def _figure_format(flag: str, path: str) -> str:
    ext = os.path.splitext(path)[1].lower().lstrip(".")
    if ext not in _FIGURE_FORMATS:
        what = f"extension .{ext}" if ext else "no extension"
        raise CLIError(f"{flag} {path}: {what} is not an image format matplotlib writes; use "
                       f"one of {', '.join('.' + e for e in _FIGURE_FORMATS)} (e.g. fig.png)")
    return "jpeg" if ext == "jpg" else "tiff" if ext == "tif" else ext


def _writable_dir(flag: str, path: str, directory: str) -> None:
    try:  # a probe file says more than os.access (root, read-only mounts, ACLs)
        fd, probe = tempfile.mkstemp(prefix=".nolds-sc-probe-", dir=directory)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise CLIError(f"{flag} {path}: cannot write in the directory {directory} "
                       f"({exc.strerror or exc}); choose another path") from None


def _check_target(flag: str, path: str, inputs, kind: str = "file") -> None:
    """Refuse an output path that cannot be written, before anything is read or computed."""
    if not path:
        raise CLIError(f"{flag}: the output path is empty")
    full = os.path.abspath(path)
    if kind == "directory":
        if os.path.exists(full) and not os.path.isdir(full):
            raise CLIError(f"{flag} {path} exists and is not a directory; give a directory")
        parent = full
        while not os.path.exists(parent):  # the nearest existing ancestor is created from
            parent = os.path.dirname(parent)
        if not os.path.isdir(parent):
            raise CLIError(f"{flag} {path}: {parent} is a file, not a directory")
        _writable_dir(flag, path, parent)
        return
    directory = os.path.dirname(full)
    if not os.path.isdir(directory):
        raise CLIError(f"{flag} {path}: the directory {directory} does not exist; create it "
                       "first or choose another path")
    if os.path.isdir(full):
        raise CLIError(f"{flag} {path} is a directory; give a file name")
    if os.path.exists(full):
        for i in inputs:
            if os.path.exists(i) and os.path.samefile(full, i):
                raise CLIError(f"{flag} {path} is the input file; choose another output path")
    if kind == "figure":
        global _FIG_FORMAT
        _FIG_FORMAT = _figure_format(flag, path)
    _writable_dir(flag, path, directory)


def _check_outputs(args, inputs):
    """Check every output path of `args` (--curve, --plot, --table, -o) against `inputs`."""
    seen = {}
    for opt in ("curve", "plot", "table"):
        path = getattr(args, opt, None)
        if path is not None:
            _check_target(f"--{opt}", path, inputs, "figure" if opt == "plot" else "file")
            seen[f"--{opt}"] = path
    kind = _OUTPUT_KIND.get(getattr(args, "command", None))
    if kind is not None and getattr(args, "output", None) is not None:
        _check_target("-o", args.output, inputs, kind)
        seen["-o"] = args.output
    flags = list(seen)
    for a in range(len(flags)):
        for b in range(a + 1, len(flags)):
            if os.path.abspath(seen[flags[a]]) == os.path.abspath(seen[flags[b]]):
                raise CLIError(f"{flags[a]} and {flags[b]} name the same file {seen[flags[a]]}; "
                               "give each output its own path")


#: The version of the --json envelope (docs/cli.md; nolds_sc.renames). Raise it when a key of
#: the envelope or of a `result` changes meaning or goes away (2: the renames of version 0.2); a
#: new key does not change it.
JSON_SCHEMA = SCHEMA

#: The keys of every command's --json object, in order.
ENVELOPE_KEYS = ("schema", "command", "file", "column", "selection", "result", "checks",
                 "warnings")


def envelope(args, ts, result, *, embedding=None, checks=None, warnings=(), selection=None) -> dict:
    """The one JSON object a command prints with --json (docs/cli.md).

    `result` is the command's result object (its ``to_dict()`` goes in) or an already plain dict
    (a command with several results: `denoise`, one per column). `embedding` is the
    EmbeddingChoice the command made (None when it embeds nothing); `checks` the plain results
    of what was run beside the estimate (the default `lyap`'s cross-check, a surrogate test);
    `warnings` every warning the text output shows, reader notes first; `selection` further
    choices made for the user (e.g. entropy's tolerance from --tolerance-sd)."""
    sel = {"dt": ts.dt, "dt_source": ts.dt_source, "n_samples": len(ts),
           "embedding": None if embedding is None else embedding.to_dict()}
    sel.update(selection or {})
    return {"schema": JSON_SCHEMA, "command": args.command, "file": ts.path,
            "column": _column_param(ts), "selection": sel,
            "result": result if isinstance(result, dict) else result.to_dict(),
            "checks": dict(checks or {}), "warnings": list(warnings)}


def _emit(args, payload: dict, text: str, outputs: dict):
    if getattr(args, "capture", False):  # one file of a batch: hand the payload back
        return payload
    out = json.dumps(payload, allow_nan=False) if args.json else text
    _write_all(outputs)
    print(out)
    return 0


def _png_of(fig) -> bytes:
    """The figure's bytes in the format of the --plot path (PNG by default)."""
    buf = _io.BytesIO()
    fig.savefig(buf, format=_FIG_FORMAT, dpi=110)
    return buf.getvalue()


def _render_fn(fn, *a, **kw) -> bytes:
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 4.8), layout="constrained")
    try:
        fn(*a, ax=ax, **kw)
        return _png_of(fig)
    finally:
        plt.close(fig)  # a batch renders many figures in one process
