"""One name per idea (#17 item 6): the schema-2 renames of nolds_sc.renames, and the deprecation
path that keeps every old name working (with a DeprecationWarning) for code and JSON written
before them.

Each old name in `RENAMED` is exercised here the way a user of version 0.1 would meet it: a
keyword argument, a result attribute, a key of a stored JSON result, a command-line option, a
sweep's point key. The new name must give exactly the same result (same call, same numbers).
"""
from __future__ import annotations

import dataclasses
import hashlib
import inspect
import json
import warnings
from pathlib import Path

import numpy as np
import pytest

import nolds_sc
import sim
from nolds_sc import (correlation_dimension, datasets, fit_divergence, hurst_rs, lyap_kantz,
                      lyap_rosenstein, lyap_wolf)
from nolds_sc._results_base import _REGISTRY
from nolds_sc.cli import main
from nolds_sc.renames import RENAMED, SCHEMA, take_renamed
from nolds_sc.results import LyapunovResult, WolfResult
from nolds_sc.results_fluctuation import HurstResult
from nolds_sc.results_corrdim import CorrelationDimensionResult
from sim import sweep as sw
from tests.package_modules import package_modules

HERE = Path(__file__).resolve()
DATA = HERE.parents[1] / "data"
HENON = str(DATA / "henon.txt")


@pytest.fixture(scope="module")
def henon():
    return datasets.henon(3000, random_state=0)[:, 0]


def _same(a, b):
    assert json.dumps(a.to_dict(), sort_keys=True) == json.dumps(b.to_dict(), sort_keys=True)


# ---- the table and the result classes

def test_every_renamed_field_is_a_new_field_and_no_old_one_is_left():
    for cls in _REGISTRY.values():
        if not dataclasses.is_dataclass(cls):
            continue
        fields = {f.name for f in dataclasses.fields(cls)}
        for old, new in cls._renamed.items():
            assert new in fields and old not in fields, (cls.__name__, old, new)
            assert any(r.old == old and r.new == new for r in RENAMED), (cls.__name__, old)


def test_the_units_page_lists_every_rename():
    page = (HERE.parents[1] / "docs" / "units.md").read_text(encoding="utf-8")
    section = page[page.index("## Renamed in schema 2"):]
    for r in RENAMED:
        assert f"`{r.old}`" in section and f"`{r.new}`" in section, r


def test_no_public_parameter_keeps_an_old_name():
    """The old names are gone from every signature (they live on only in ``**deprecated`` and
    the decorators). Two stay where they are the idea they name: a surrogate test's
    discriminating `statistic`, and a power spectrum's taper `window` (SciPy's name)."""
    import importlib

    old = {r.old for r in RENAMED} - {"range", "n_points"}  # fields, not parameters
    keep = {"surrogate_test": {"statistic"}, "power_spectrum": {"window"}}
    for name in package_modules():
        module = importlib.import_module(name)
        for fname in getattr(module, "__all__", ()):
            fn = getattr(module, fname, None)
            if not inspect.isfunction(fn) or fn.__module__ != name:
                continue
            params = set(inspect.signature(fn).parameters)
            left = params & old - keep.get(fname, set())
            assert not left, f"{name}.{fname}: {sorted(left)}"


def test_the_data_is_the_only_positional_argument_of_sims_api():
    """Everything but the data is keyword-only in what ``sim`` exports (nolds_sc's modules:
    tests/test_contract.py). The exceptions have two pieces of data: a record and the file it
    is written to; a parameter set's material and crank speed (its identity, as SimParams)."""
    allowed = {"write_csv": ["record", "path"], "preset": ["name", "omega0_rad_s"]}
    for pkg in (sim,):
        for fname in pkg.__all__:
            fn = getattr(pkg, fname)
            if not callable(fn) or inspect.isclass(fn):
                continue
            pos = [p.name for p in inspect.signature(fn).parameters.values()
                   if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
            assert len(pos) <= 1 or pos == allowed.get(fname), (pkg.__name__, fname, pos)


# ---- result attributes and stored JSON

def _to_schema_1(d: dict, renames: dict) -> dict:
    return {renames.get(k, k): v for k, v in d.items()}


def test_old_attributes_warn_and_read_the_new_fields(henon):
    res = lyap_rosenstein(henon, dim=2, n_boot=20, check_halves=False)
    with pytest.warns(DeprecationWarning, match="'fit_range'") as rec:
        assert res.fit.range == res.fit.fit_range
    assert rec[0].filename == str(HERE)  # the warning points at the user's line
    with pytest.warns(DeprecationWarning, match="'n_references'"):
        assert res.n_points == res.n_references
    with pytest.warns(DeprecationWarning, match="'aggregate'"):
        assert res.curve.statistic == res.curve.aggregate == "mean"
    with pytest.raises(AttributeError, match="no attribute 'n_pointz'"):
        res.n_pointz  # noqa: B018


def test_schema_1_results_are_read_back_as_the_same_objects(henon):
    res = lyap_rosenstein(henon, dim=2, n_boot=20, check_halves=False)
    d = res.to_dict()
    old = _to_schema_1(d, {"n_references": "n_points"})
    old["fit"] = _to_schema_1(d["fit"], {"fit_range": "range"})
    old["curve"] = _to_schema_1(d["curve"], {"aggregate": "statistic"})
    old["params"] = _to_schema_1(d["params"], {"aggregate": "statistic"})
    old["params"]["auto"] = ["statistic" if a == "aggregate" else a for a in d["params"]["auto"]]
    assert "n_references" not in old and "range" in old["fit"]
    assert "statistic" in old["params"] and "statistic" in old["params"]["auto"]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # reading stored data is not deprecated use of code
        back = LyapunovResult.from_dict(old)
    _same(back, res)
    # refitting a result read back from schema 1 keeps its curve's aggregate
    med = lyap_rosenstein(henon, dim=2, aggregate="median", n_boot=20, check_halves=False)
    d = med.to_dict()
    old = dict(d, params=_to_schema_1(d["params"], {"aggregate": "statistic"}))
    assert fit_divergence(LyapunovResult.from_dict(old)).curve.aggregate == "median"
    # both names in one dict (hand-edited): the new one wins, the old one is dropped
    both = dict(res.to_dict(), n_points=-1)
    assert LyapunovResult.from_dict(both).n_references == res.n_references

    kz = lyap_kantz(henon, dim=2, n_boot=20, n_references=600)
    d = kz.to_dict()
    old = dict(d, params=_to_schema_1(d["params"], {"n_references": "n_refs"}))
    _same(LyapunovResult.from_dict(old), kz)

    h = hurst_rs(np.random.default_rng(0).normal(size=4096))
    d = h.to_dict()
    old = dict(d, fit=_to_schema_1(d["fit"], {"fit_range": "range"}))
    _same(HurstResult.from_dict(old), h)

    wolf = lyap_wolf(henon, dim=2)
    d = wolf.to_dict()
    old = _to_schema_1(d, {"n_evolutions": "n_points"})
    old["params"] = _to_schema_1(d["params"], {"n_neighbors": "n_candidates"})
    old["fit"] = _to_schema_1(d["fit"], {"fit_range": "range"})
    old["curve"] = _to_schema_1(d["curve"], {"aggregate": "statistic"})
    _same(WolfResult.from_dict(old), wolf)

    cd = correlation_dimension(henon, dims=range(1, 4), n_references=500, n_boot=10)
    d = cd.to_dict()
    old = _to_schema_1(d, {"n_samples": "n_points", "n_references": "n_ref"})
    old["params"] = _to_schema_1(d["params"], {"n_references": "n_ref"})
    old["fit"] = [_to_schema_1(f, {"fit_range": "range"}) for f in d["fit"]]
    _same(CorrelationDimensionResult.from_dict(old), cd)


# ---- keyword arguments

@pytest.mark.parametrize("fn, new, old, value, kw", [
    (lyap_rosenstein, "aggregate", "statistic", "median", dict(dim=2, check_halves=False)),
    (lyap_kantz, "n_references", "n_refs", 600, dict(dim=2, n_boot=20)),
    (lyap_wolf, "n_neighbors", "n_candidates", 12, dict(dim=2)),
    (correlation_dimension, "n_references", "n_ref", 400, dict(dims=range(1, 4), n_boot=10)),
])
def test_old_keywords_still_work_and_give_the_same_result(henon, fn, new, old, value, kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", nolds_sc.EstimateWarning)
        a = fn(henon, **kw, **{new: value})
        with pytest.warns(DeprecationWarning, match=f"'{old}' is now called '{new}'") as rec:
            b = fn(henon, **kw, **{old: value})
    assert [w.filename for w in rec if w.category is DeprecationWarning] == [str(HERE)]
    _same(a, b)
    with pytest.raises(TypeError, match=f"both '{old}' and '{new}'"):
        fn(henon, **kw, **{old: value, new: value + 1 if isinstance(value, int) else "mean"})
    with pytest.raises(TypeError, match="unexpected keyword argument 'n_neighbours'"):
        fn(henon, **kw, n_neighbours=3)


def test_the_estimators_warnings_still_point_at_the_callers_line():
    """The estimators take their old keywords in ``**deprecated`` (take_renamed), not through
    a wrapper, because a wrapper's frame would shift the fixed stacklevels of their own
    warnings onto nolds_sc's files."""
    x = np.random.default_rng(0).normal(size=3000)
    for fn, kw in ((lyap_rosenstein, dict(dim=3, statistic="mean")),
                   (lyap_kantz, dict(dim=3, n_refs=500)),
                   (lyap_wolf, dict(dim=3, n_candidates=20)),
                   (correlation_dimension, dict(dims=range(1, 4), n_ref=500))):
        with warnings.catch_warnings(record=True) as rec:
            warnings.simplefilter("always")
            fn(x, **kw)
        assert rec and {w.filename for w in rec} == {str(HERE)}, (fn.__name__, rec)


def test_take_renamed_on_its_own():
    assert take_renamed("f", {}, {"old": "new"}, new=(3, 1)) == 3
    with pytest.warns(DeprecationWarning):
        assert take_renamed("f", {"old": 5}, {"old": "new"}, new=(1, 1)) == 5
    assert take_renamed("f", {}, {}, a=(1, 0), b=(2, 0)) == (1, 2)
    with pytest.raises(TypeError, match="f\\(\\) got an unexpected keyword argument 'zz'"):
        take_renamed("f", {"zz": 1}, {"old": "new"}, new=(1, 1))


def test_a_sampling_interval_passed_as_nolds_tau_is_pointed_to_dt(henon):
    """nolds' `tau` is the sampling interval (docs/units.md): a non-integral tau here says
    where it goes instead of only "must be an integer"."""
    with pytest.raises(TypeError, match=r"tau is the delay in samples.*goes in dt \(dt=0.01\)"):
        lyap_rosenstein(henon, dim=2, tau=0.01)
    with pytest.raises(TypeError, match="tau must be an integer"):  # not a number at all
        lyap_rosenstein(henon, dim=2, tau="a")


# ---- the command line

def test_old_options_still_work_with_a_note(capsys):
    base = ["lyap", HENON, "--dim", "2", "--no-cross-check", "--json"]
    assert main(base + ["--aggregate", "median"]) == 0
    new = json.loads(capsys.readouterr().out)
    assert main(base + ["--statistic", "median"]) == 0
    out, err = capsys.readouterr()
    assert "--statistic is now called --aggregate" in err
    old = json.loads(out)
    assert old["schema"] == new["schema"] == SCHEMA == 2
    assert old["result"] == new["result"] and new["result"]["params"]["aggregate"] == "median"

    # the old and the new name set to different values: a usage error, as in Python
    assert main(base + ["--aggregate", "mean", "--statistic", "median"]) == 2
    assert "give only --aggregate" in capsys.readouterr().err

    assert main(["chaos01", HENON, "--seed", "3", "--json"]) == 0
    out, err = capsys.readouterr()
    assert "--seed is now called --random-state" in err
    assert main(["chaos01", HENON, "--random-state", "3", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["result"] == json.loads(out)["result"]


def test_old_options_are_hidden_from_help(capsys):
    assert main(["lyap", "--help"]) == 0
    text = capsys.readouterr().out
    assert "--aggregate" in text and "--statistic" not in text


# ---- the simulator

def test_sim_old_keywords_and_positional_k_still_work():
    p = sim.aluminum(30.0)
    kw = dict(transient_revolutions=2)
    a = sim.lyapunov(p, renormalisations=12, random_state=1, **kw)
    with pytest.warns(DeprecationWarning) as rec:
        b = sim.lyapunov(p, revolutions=12, seed=1, **kw)
    assert sorted(str(w.message).split(";")[0] for w in rec) == [
        "'revolutions' is now called 'renormalisations'", "'seed' is now called 'random_state'"]
    assert a.exponent == b.exponent and a.settings == b.settings
    assert a.settings["renormalisations"] == 12 and a.settings["random_state"] == 1

    a = sim.lyapunov_spectrum(p, k=2, renormalisations=10, substeps=1, **kw)
    with pytest.warns(DeprecationWarning, match="pass 'k' by keyword"):
        b = sim.lyapunov_spectrum(p, 2, renormalisations=10, substeps=1, **kw)
    assert np.array_equal(a.exponents, b.exponents)
    with pytest.raises(TypeError, match="takes 1 positional argument"):
        sim.lyapunov_spectrum(p, 2, 10)


def test_sweep_settings_old_names_and_unchanged_point_keys():
    """A point computed before the renames keeps its key (sweep.SweepSettings.key_fields writes
    the schema-1 names), so a resumed sweep reuses it."""
    new = sw.SweepSettings(renormalisations=30, min_renormalisations=20, random_state=2)
    with pytest.warns(DeprecationWarning):
        old = sw.SweepSettings(revolutions=30, min_revolutions=20, seed=2)
    assert new == old
    point = {"material": "aluminum", "omega0": 30.0}
    # the key as version 0.1 computed it: sha1 of the params and the settings' schema-1 fields
    settings_v1 = dict(revolutions=30, min_revolutions=20, target_spread=0.05,
                       transient_revolutions=100, delta0=1e-6, rtol=1e-9, atol=1e-11, seed=2,
                       record_columns=[], record_revolutions=500, dt_out=0.008)
    blob = json.dumps({"params": sw.params_of(point).to_dict(), "settings": settings_v1},
                      sort_keys=True, default=str)
    assert sw.point_key(point, new) == hashlib.sha1(blob.encode()).hexdigest()[:12]


def test_sc_sim_old_options_still_work(capsys):
    from sim.cli import main as sim_main

    args = ["lyap", "--omega0", "30", "--transient-revolutions", "2", "--quiet", "--json"]
    assert sim_main(args + ["--renormalisations", "12", "--random-state", "1"]) == 0
    new = json.loads(capsys.readouterr().out)
    assert sim_main(args + ["--revolutions", "12", "--seed", "1"]) == 0
    out, err = capsys.readouterr()
    assert "--revolutions is now called --renormalisations" in err
    assert "--seed is now called --random-state" in err
    old = json.loads(out)
    assert old["exponent"] == new["exponent"] and old["settings"] == new["settings"]
