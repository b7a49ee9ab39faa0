"""The file formats behind nolds_sc.io.read_series: text tables (compression by the first bytes,
encoding, separator, header, comment lines) and the check that a ``.npy`` file is one.

_read_table(path, notes) -> (DataFrame, has_header)   the table, with notes on what was guessed
_check_npy(path)                                      refuse a text file named .npy, with a hint
_file_line_of_row(path, row)                          the line of the file of a data row (messages)

The only module besides nolds_sc.io that imports pandas (lazily, in _read_table).
"""
from __future__ import annotations

import codecs
import os
import re
from dataclasses import dataclass


def _parses_as_float(token: str) -> bool:
    try:
        float(token.replace(",", "."))
        return True
    except ValueError:
        return False


_COMPRESSION = ((b"\x1f\x8b", "gzip"), (b"BZh", "bz2"), (b"\xfd7zXZ\x00", "xz"))
_NPY_MAGIC = b"\x93NUMPY"
_SNIFF_BYTES = 1 << 16


@dataclass(frozen=True, slots=True)
class _Format:
    """How a text table is stored: compression (None, "gzip", "bz2", "xz") and encoding."""

    compression: str | None
    encoding: str
    note: str | None = None


def _open_raw(path: str, compression: str | None):
    if compression == "gzip":
        import gzip

        return gzip.open(path, "rb")
    if compression == "bz2":
        import bz2

        return bz2.open(path, "rb")
    if compression == "xz":
        import lzma

        return lzma.open(path, "rb")
    return open(path, "rb")


def _sniff_format(path: str) -> _Format:
    """Compression and text encoding of a table, from its first bytes; ValueError for binary."""
    with open(path, "rb") as fh:
        head = fh.read(_SNIFF_BYTES)
    compression = next((name for magic, name in _COMPRESSION if head.startswith(magic)), None)
    if compression is not None:
        try:
            with _open_raw(path, compression) as fh:
                head = fh.read(_SNIFF_BYTES)
        except (OSError, EOFError, ValueError) as exc:
            raise ValueError(f"{path}: {compression}-compressed data that cannot be decompressed "
                             f"({exc}); check that the file is complete") from None
        if not head:
            raise ValueError(f"{path}: the file is empty ({compression}-compressed, no data)")
    if head.startswith(_NPY_MAGIC):
        raise ValueError(f"{path}: this is a NumPy .npy array, not a text table; name it "
                         f"{os.path.splitext(path)[0]}.npy")
    if head.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
        return _Format(compression, "utf-16")
    if head.startswith(b"PK\x03\x04"):
        raise ValueError(f"{path}: this is a zip archive, not a text table; extract the table "
                         "from it first")
    nul = head.find(b"\x00")
    control = sum(head.count(bytes([c])) for c in range(32) if c not in (9, 10, 12, 13))
    if nul >= 0 or control > 0.01 * len(head):
        where = f"a NUL byte at offset {nul}" if nul >= 0 else f"{control} control bytes"
        raise ValueError(f"{path}: not a text table: the file holds binary data ({where} in the "
                         "first 64 KiB); give a CSV or whitespace-separated text file, or a .npy "
                         "array")
    try:
        codecs.getincrementaldecoder("utf-8")().decode(head, final=False)
    except UnicodeDecodeError as exc:
        return _Format(compression, "latin-1",
                       f"the file is not UTF-8 (byte 0x{head[exc.start]:02x} at offset "
                       f"{exc.start}): read as Latin-1; save it as UTF-8 if names look wrong")
    return _Format(compression, "utf-8-sig")


def _open_text(path: str, fmt: _Format):
    return codecs.getreader(fmt.encoding)(_open_raw(path, fmt.compression), errors="replace")


def _first_data_lines(path: str, n: int = 5, fmt: _Format | None = None):
    """First `n` non-empty, non-comment lines with their 1-based line numbers."""
    out = []
    with _open_text(path, fmt or _sniff_format(path)) as fh:
        for lineno, line in enumerate(fh, 1):
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            out.append((lineno, s))
            if len(out) >= n:
                break
    return out


def _file_line_of_row(path: str, header: bool, row: int) -> int | None:
    """File line (1-based) of data row `row` (1-based), skipping comments, blanks and the header."""
    seen = -1 if header else 0
    try:
        fmt = _sniff_format(path)
    except ValueError:
        return None
    with _open_text(path, fmt) as fh:
        for lineno, line in enumerate(fh, 1):
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            seen += 1
            if seen == row:
                return lineno
    return None


def _separator(first: str, ext: str) -> str:
    """The field separator of a table from its first data line (and its extension)."""
    counts = {sep: first.count(sep) for sep in ("\t", ";", ",")}
    sep, n = max(counts.items(), key=lambda kv: kv[1])  # ties: tab, then semicolon
    if n:
        return sep
    if ext == ".csv" and not first.split(maxsplit=1)[1:]:
        return ","  # one column
    return r"\s+"


def _read_table(path: str, notes: list | None = None):
    """Return (DataFrame, has_header) for a text file; the frame's columns are strings."""
    import pandas as pd

    fmt = _sniff_format(path)
    lines = _first_data_lines(path, fmt=fmt)
    if not lines:
        raise ValueError(f"{path}: the file is empty (no data rows); check that it is the right file")
    first = lines[0][1]
    sep = _separator(first, os.path.splitext(path)[1].lower())
    tokens = re.split(sep, first) if sep != r"\s+" else first.split()
    tokens = [t.strip().strip('"').strip("'") for t in tokens]
    header = not all(_parses_as_float(t) for t in tokens if t != "")
    decimal = "."
    if sep in (";", "\t"):
        probe = lines[1][1] if header and len(lines) > 1 else first
        if "," in probe and "." not in probe:
            decimal = ","
    encoding = fmt.encoding
    for attempt in (0, 1):
        try:
            df = pd.read_csv(
                path, sep=sep, header=0 if header else None, comment="#", decimal=decimal,
                skipinitialspace=True, engine="c",
                skip_blank_lines=True, compression=fmt.compression, encoding=encoding,
            )
            break
        except UnicodeDecodeError as exc:  # a non-UTF-8 byte after the sniffed head
            if attempt or encoding == "latin-1":
                raise ValueError(f"{path}: the file is not valid {encoding} text ({exc}); save it "
                                 "as UTF-8") from None
            encoding = "latin-1"
            fmt = _Format(fmt.compression, encoding,
                          f"the file is not UTF-8 ({exc.reason} at byte {exc.start} of a block): "
                          "read as Latin-1; save it as UTF-8 if names look wrong")
        except pd.errors.EmptyDataError:
            raise ValueError(f"{path}: the file is empty (no data rows)") from None
        except pd.errors.ParserError as exc:
            raise ValueError(f"{path}: could not parse the file as a table ({exc}); check the "
                             "separator and that every row has the same number of fields") from None
    if len(df) == 0:
        raise ValueError(f"{path}: the file has a header but no data rows")
    df.columns = [str(c).strip() for c in df.columns]
    if notes is not None and fmt.note:
        notes.append(fmt.note)
    return df, header


def _check_npy(path: str) -> None:
    """Refuse a file named .npy that is not a NumPy array, saying what it looks like."""
    with open(path, "rb") as fh:
        head = fh.read(_SNIFF_BYTES)
    if head.startswith(_NPY_MAGIC):
        return
    stem = os.path.splitext(path)[0]
    try:
        _sniff_format(path)
    except ValueError:
        raise ValueError(f"{path}: not a NumPy .npy file (it does not start with the .npy "
                         "header); save the array with numpy.save") from None
    raise ValueError(f"{path}: not a NumPy .npy file but a text file; rename it to "
                     f"{stem}.csv (or .txt) to read it as a table")
