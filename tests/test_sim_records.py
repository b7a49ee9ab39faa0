"""The shipped slider-crank records (data/sim_*.csv) analysed as data, against the model's own
exponent (issue #15): `nolds-sc lyap` (the default, and --method kantz and wolf) reports no
number whose 95 % interval excludes the model's exponent. Either it gives a number that holds the truth or it says "not
determined" / "none" with the reason.

The model's exponents are the long ground-truth runs of docs/reproduction/ground_truth_8000.csv
(`sc-sim lyap --revolutions 8000`, impact-synchronised renormalisation of the model itself;
docs/reproduction.md "The model's own exponent"), with their run-to-run spread.
"""
from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import pytest

from nolds_sc.cli import main

ROOT = Path(__file__).resolve().parents[1]


def _truths():
    out = {}
    with open(ROOT / "docs" / "reproduction" / "ground_truth_8000.csv", encoding="utf-8") as fh:
        for r in csv.DictReader(fh):
            key = (r["material"], int(float(r["omega0_rad_s"])))
            if int(r["revolutions"]) >= out.get(key, (0, 0, 0))[0]:  # the longest run
                out[key] = (int(r["revolutions"]), float(r["exponent_nats_s"]), float(r["spread_rel"]))
    return out


@pytest.mark.slow
@pytest.mark.parametrize("method", ["rosenstein", "kantz", "wolf"])
@pytest.mark.parametrize("column", ["x_c5_m", "y_c5_m"])
def test_lyap_reports_no_number_that_excludes_the_models_exponent(column, method, capsys):
    """The default call (Rosenstein) and --method kantz and wolf, each with its cross-check
    (`consensus.declined`; without it Kantz gave 3 numbers here and Wolf 12, and all but one
    of them missed the model's exponent)."""
    truths = _truths()
    files = sorted(str(p) for p in (ROOT / "data").glob("sim_*.csv"))
    assert len(files) == 6
    main(["lyap", *files, "--column", column, "--method", method, "--json", "--workers", "1"])
    out = json.loads(capsys.readouterr().out)
    results = out["files"]
    assert len(results) == 6
    wrong = []
    for res in results:
        name = Path(res["file"]).stem  # sim_<material>_w<omega0>
        _, material, w = name.split("_")
        _, truth, spread = truths[(material, int(w[1:]))]
        lam, (lo, hi) = res["result"]["exponent"], res["result"]["ci95"]
        if lam is None or not math.isfinite(lam):
            assert res["warnings"], f"{name}: no number and no reason"
            continue
        # the truth with its own spread (two spreads) must touch the interval
        if hi < truth * (1 - 2 * spread) or lo > truth * (1 + 2 * spread):
            wrong.append((name, lam, lo, hi, truth))
    assert not wrong, f"numbers whose interval excludes the model's exponent: {wrong}"


@pytest.mark.slow
@pytest.mark.parametrize("column", ["x_c5_m", "y_c5_m"])
def test_lyapspec_reports_no_lambda1_that_excludes_the_models_exponent(column, capsys):
    """`nolds-sc lyapspec` with its cross-check (lambda_1 against Rosenstein's and Kantz's
    curves at the spectrum's embedding, `consensus.checked`): without it lambda_1 from y_C5
    excluded the model's exponent on 4 of the 6 records (16.5, 6.6, 7.2 and 5.3 nats/s at
    aluminium 25, 30, 35 and steel 25; up to 15x it), unflagged."""
    truths = _truths()
    files = sorted(str(p) for p in (ROOT / "data").glob("sim_*.csv"))
    wrong = []
    for f in files:
        assert main(["lyapspec", f, "--column", column, "--json"]) == 0
        env = json.loads(capsys.readouterr().out)
        _, material, w = Path(f).stem.split("_")
        _, truth, spread = truths[(material, int(w[1:]))]
        lam, (lo, hi) = env["result"]["exponents"][0], env["result"]["ci95"][0]
        if lam is None or env["result"]["spurious"][0]:
            assert env["warnings"], f"{f}: no lambda_1 and no reason"
            continue
        if hi < truth * (1 - 2 * spread) or lo > truth * (1 + 2 * spread):
            wrong.append((Path(f).stem, lam, lo, hi, truth))
    assert not wrong, f"lambda_1 whose interval excludes the model's exponent: {wrong}"
