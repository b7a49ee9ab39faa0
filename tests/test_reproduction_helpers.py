"""The reproduction script's analysis of a simulated record (docs/reproduction/reproduce.py,
where "simulate then analyse" lives since sim runs no analysis, issue #17 item 5)."""
from __future__ import annotations

import importlib.util
import os

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _reproduce():
    spec = importlib.util.spec_from_file_location(
        "reproduce", os.path.join(ROOT, "docs", "reproduction", "reproduce.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_analyse_record_reads_the_nolds_sc_json_envelope():
    """`nolds-sc lyap --json` on a record, read from its envelope (docs/cli.md); here on the
    shipped Lorenz record (x, dt = 0.01), whose exponent is 0.9056 per time unit (Sprott 2003)."""
    row = _reproduce().analyse_record(os.path.join(ROOT, "data", "lorenz.csv"), "x", "rosenstein")
    assert row["x_rosenstein_error"] == "", row
    lam, lo, hi = (row[f"x_rosenstein_{k}"] for k in ("exponent_nats_s", "ci_low", "ci_high"))
    assert lo <= lam <= hi and abs(lam / 0.9056 - 1) < 0.10
    assert row["x_rosenstein_dim"] == 3 and row["x_rosenstein_divergence"] == "exponential"


def test_a_missing_column_is_an_error_row_not_an_exception():
    row = _reproduce().analyse_record(os.path.join(ROOT, "data", "lorenz.csv"), "nope", "kantz")
    assert "nope" in row["nope_kantz_error"]
