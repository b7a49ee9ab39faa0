"""Tier 5: one contract over every public estimator (extend ESTIMATORS as estimators arrive).

Every estimator: returns its result dataclass, rejects NaN, text, a 3-D array and a series too
short for its parameters with a message that says so, is deterministic for a given seed,
records its parameters and its warnings, and (where the result keeps everything it reports)
round-trips through to_dict / from_dict."""
import json
import warnings

import numpy as np
import pytest

from nolds_sc import (approximate_entropy, chaos01, correlation_dimension, datasets, dfa, hurst_rs,
                      lyap_kantz, lyap_rosenstein, lyap_spectrum, lyap_wolf, permutation_entropy,
                      rqa, sample_entropy)
from nolds_sc.results import EstimateWarning, LyapunovResult, WolfResult

X = datasets.henon(3000, random_state=0)[:, 0]

# name -> (callable taking the series, result class or its name, looked up in the modules)
ESTIMATORS = {
    "rosenstein": (lambda x, **kw: lyap_rosenstein(x, dim=2, theiler=3, max_steps=20, **kw),
                   LyapunovResult),
    "kantz": (lambda x, **kw: lyap_kantz(x, dim=2, theiler=3, max_steps=20, **kw),
              LyapunovResult),
    "wolf": (lambda x, random_state=None: lyap_wolf(x, dim=2, theiler=3), WolfResult),
    "spectrum": (lambda x, random_state=None: lyap_spectrum(x, dim=2, theiler=3), "SpectrumResult"),
    "corrdim": (lambda x, random_state=None: correlation_dimension(x, dims=range(1, 4), tau=1,
                                                                   theiler=3),
                "CorrelationDimensionResult"),
    "chaos01": (lambda x, random_state=0: chaos01(x, random_state=random_state), "Chaos01Result"),
    "sample_entropy": (lambda x, random_state=None: sample_entropy(x), "EntropyResult"),
    "approximate_entropy": (lambda x, random_state=None: approximate_entropy(x), "EntropyResult"),
    "permutation_entropy": (lambda x, random_state=None: permutation_entropy(x), "EntropyResult"),
    "hurst": (lambda x, random_state=None: hurst_rs(x), "HurstResult"),
    "dfa": (lambda x, random_state=None: dfa(x), "DFAResult"),
    "rqa": (lambda x, random_state=None: rqa(x, rate=0.05, dim=2, theiler=3), "RQAResult"),
}
#: a length below each estimator's minimum for the parameters above (30 samples are enough for
#: the entropies and the recurrence quantification, which then warn instead)
TOO_SHORT = {"sample_entropy": 3, "approximate_entropy": 2, "permutation_entropy": 2, "rqa": 4}
#: parameters each result records (the embedding estimators: dim, tau, theiler, dt)
PARAMS = {"chaos01": {"n_freq", "n_samples"}, "sample_entropy": {"dim", "tau", "tolerance"},
          "approximate_entropy": {"dim", "tau", "tolerance"},
          "permutation_entropy": {"dim", "tau"}, "hurst": {"scales", "n_samples"},
          "dfa": {"order", "scales", "n_samples"}, "corrdim": {"dims", "dt", "metric"},
          "rqa": {"dim", "tau", "theiler", "metric"}}
#: results that leave something out of to_dict (the recurrence plot's picture)
NO_ROUND_TRIP = {"rqa"}


@pytest.fixture(params=sorted(ESTIMATORS))
def estimator(request):
    fn, cls = ESTIMATORS[request.param]
    if isinstance(cls, str):
        cls = _find_class(cls)
    return fn, cls, request.param


def _find_class(name):
    import importlib

    for mod in ("corrdim", "zero_one", "entropy", "fluctuation", "recurrence", "results"):
        try:
            m = importlib.import_module(f"nolds_sc.{mod}")
        except ImportError:
            continue
        if hasattr(m, name):
            return getattr(m, name)
    raise LookupError(name)


def test_returns_its_dataclass(estimator):
    fn, cls, name = estimator
    assert isinstance(fn(X), cls)


def test_rejects_nan(estimator):
    fn, _, name = estimator
    x = X.copy()
    x[100] = np.nan
    with pytest.raises(ValueError, match="NaN or infinite value.*index 100"):
        fn(x)


def test_rejects_arrays_of_more_than_two_dimensions_with_a_clear_message(estimator):
    fn, _, name = estimator
    with pytest.raises(ValueError, match="shape|dimensional"):
        fn(np.zeros((10, 10, 2)))


def test_rejects_too_short(estimator):
    fn, _, name = estimator
    with pytest.raises(ValueError, match="needs at least|leave no pair"):
        fn(X[:TOO_SHORT.get(name, 30)])


def test_rejects_text(estimator):
    fn, _, name = estimator
    with pytest.raises(TypeError, match="numeric"):
        fn(np.array(["a", "b", "c"]))


def test_deterministic(estimator):
    fn, _, name = estimator
    a, b = fn(X, random_state=3), fn(X, random_state=3)
    assert a.to_dict() == b.to_dict()


def test_to_dict_round_trips(estimator):
    fn, cls, name = estimator
    if name in NO_ROUND_TRIP:
        pytest.skip(f"{name}: to_dict leaves the picture out by design")
    for data in (X, NOISE):  # NOISE: NaN exponents, no fit range (null in JSON)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res = fn(data)
        d = json.loads(json.dumps(res.to_dict(), allow_nan=False))
        assert cls.from_dict(d).to_dict() == res.to_dict()


def test_repr_is_one_short_line_and_html_a_table(estimator):
    """The default dataclass repr printed every array (4-30 KB for one exponent); the result
    base prints arrays by shape and nested results by name (issue #17)."""
    fn, cls, name = estimator
    res = fn(X)
    text = repr(res)
    assert "\n" not in text and len(text) < 600, text
    assert text.startswith(type(res).__name__ + "(")
    if hasattr(res, "_repr_html_"):
        assert res._repr_html_().count("<tr>") >= 3


#: white noise as long as X: the exponent estimators warn on it (no exponential divergence)
NOISE = np.random.default_rng(7).standard_normal(X.size)


@pytest.mark.parametrize("data", ["henon", "noise"])
def test_records_parameters_and_warnings(estimator, data):
    fn, _, name = estimator
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = fn(X if data == "henon" else NOISE)
    assert PARAMS.get(name, {"dim", "tau", "theiler", "dt"}) <= set(res.params)
    # what the result records is what the call emitted, each once, no more and no less
    emitted = [str(w.message) for w in caught if issubclass(w.category, EstimateWarning)]
    assert sorted(emitted) == sorted(res.warnings)


def test_every_package_directory_is_installed():
    """pyproject lists its packages by name: a new subpackage left out of the list imports
    from a clone (or an editable install) and is missing from `pip install .`."""
    from pathlib import Path

    tomllib = pytest.importorskip("tomllib")  # Python 3.11+

    root = Path(__file__).resolve().parents[1]
    listed = set(tomllib.loads((root / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    found = {".".join(p.parent.relative_to(root).parts)
             for top in ("nolds_sc", "sim") for p in (root / top).rglob("__init__.py")}
    assert found == listed


def test_no_two_public_classes_share_a_name():
    """One name per idea: sim's ground-truth result was a second `LyapunovResult` (issue #17)."""
    import importlib
    import inspect
    import pkgutil

    import sim

    seen = {}
    for pkg in (importlib.import_module("nolds_sc"), sim):
        for info in pkgutil.walk_packages(pkg.__path__, pkg.__name__ + "."):
            if info.name.rsplit(".", 1)[-1].startswith("_") or ".cli." in info.name + ".":
                continue
            module = importlib.import_module(info.name)
            for name, obj in vars(module).items():
                if inspect.isclass(obj) and obj.__module__ == info.name and not name.startswith("_"):
                    seen.setdefault(name, set()).add(info.name)
    shared = {n: m for n, m in seen.items() if len(m) > 1}
    # sim.executor and nolds_sc.engine re-export nolds_sc.executor's one `Terminated` (#17 item 5)
    assert shared == {}, shared


#: Public functions that take more than one argument positionally, each with its reason. Any
#: other public function takes its data positionally and everything else by keyword (issue
#: #17), so that a parameter carried over from another tool in the wrong place fails at once.
POSITIONAL_OK = {
    # figures: the result and the matplotlib axes it is drawn into, as matplotlib's own
    **{f"{m}.{f}": "result, ax" for m, f in [
        ("plots", "plot"), ("plots", "plot_delay"), ("plots", "plot_dimension"),
        ("plots", "plot_divergence"), ("plots", "plot_power_spectrum"), ("plots", "plot_running"),
        ("plots", "plot_section"), ("plots", "plot_spacetime"), ("plots", "plot_spectrum_lyap"),
        ("plots", "plot_surrogates"), ("plots_corrdim", "plot_corrdim"),
        ("corrdim", "plot_corrdim"), ("entropy", "plot_entropy"),
        ("fluctuation", "plot_fluctuation"), ("noise_reduction", "plot_denoise"),
        ("recurrence", "plot_recurrence"), ("zero_one", "plot_chaos01")]},
    # two data arrays
    "plots.plot_series": "t, x", "poincare.stroboscopic_section": "t, points",
    "corrdim.correlation_sums": "points, radii", "corrdim.takens_theiler": "radii, csum",
    "corrdim_decision.takens_theiler": "radii, csum", "fit.linear_fit": "k, y",
    "spectrum_lyap.kaplan_yorke_estimate": "exponents, spurious",
    # a range, like range()
    "fluctuation.scale_grid": "lo, hi",
    # the label of a result
    "plots.section_coordinates": "result, labels", "spectrum_lyap.kaplan_yorke_text": "value, kind",
    # the core layer's internal machinery (used by the estimators, documented, not user API)
    **{f"divergence.{f}": "internal" for f in ("assemble_result", "classify_curve",
                                                 "half_slopes", "saturation_level",
                                                 "still_rising")},
    **{f"curve_windows.{f}": "internal" for f in ("auto_steps_cap", "check_fit_range",
                                                    "default_windows", "fit_windows",
                                                    "follow_until_saturated")},
    **{f"verdicts.{f}": "internal" for f in ("lyapunov_times", "not_determined",
                                               "short_record_message", "too_short_for_windows")},
    **{f"neighbors.{f}": "internal" for f in ("build_tree", "nearest_theiler", "knn_theiler")},
    **{f"fit.{f}": "internal" for f in ("combine_interval", "window_sensitivity", "window_stats")},
    **{f"calibration.{f}": "internal" for f in ("record_noise", "systematic", "widen",
                                                  "widen_by")},
    "consensus.contradiction": "internal",
    "embed.embedding_length": "internal", "embed.min_length_for_embedding": "internal",
    "engine.map_ordered": "fn, items", "engine.open_executor": "internal",
    "executor.map_ordered": "fn, items", "executor.open_executor": "internal",
    "executor.executing": "internal",
    # the file writer's (path, write callback), as open(path, mode)
    "atomic.atomic_write": "path, write",
    # R/S's bias term, beside calibration's (an estimate, its interval, the record length)
    "rs_bias.rs_bias": "internal", "rs_bias.widen_for_bias": "internal",
    # the deprecation helpers (nolds_sc.renames): what was renamed, to what
    **{f"renames.{f}": "internal" for f in ("take_renamed", "warn_renamed",
                                              "deprecated_option")},
}


def test_data_positional_everything_else_keyword_only():
    import importlib
    import inspect
    import pkgutil

    import nolds_sc

    found = set()
    for info in pkgutil.walk_packages(nolds_sc.__path__, "nolds_sc."):
        if "._" in info.name or ".cli" in info.name:
            continue
        module = importlib.import_module(info.name)
        for name in getattr(module, "__all__", []):
            fn = getattr(module, name, None)
            if not inspect.isfunction(fn):
                continue
            positional = [p for p in inspect.signature(fn).parameters.values()
                          if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
            if len(positional) > 1:
                found.add(f"{info.name.removeprefix('nolds_sc.')}.{name}")
    assert found - set(POSITIONAL_OK) == set(), sorted(found - set(POSITIONAL_OK))
    assert set(POSITIONAL_OK) - found == set(), sorted(set(POSITIONAL_OK) - found)


def test_every_result_class_is_on_the_one_base():
    """#17 item 3: every result dataclass of nolds_sc (anything with a to_dict) derives from
    nolds_sc._results_base.Result, so conversion, JSON, from_dict and repr are one code."""
    import dataclasses
    import importlib
    import inspect

    import nolds_sc
    from nolds_sc._results_base import Result
    from tests.package_modules import package_modules

    off = []
    for mod_name in package_modules(nolds_sc):
        mod = importlib.import_module(mod_name)
        for name, cls in inspect.getmembers(mod, inspect.isclass):
            if (cls.__module__ == mod_name and dataclasses.is_dataclass(cls)
                    and hasattr(cls, "to_dict") and not issubclass(cls, Result)):
                off.append(f"{mod_name}.{name}")
    assert off == [], off
    from nolds_sc.results_corrdim import CorrelationDimensionResult
    from nolds_sc.selection import EmbeddingChoice

    assert issubclass(CorrelationDimensionResult, Result) and issubclass(EmbeddingChoice, Result)
