"""First-run compilation of the numba kernels: detect a cold cache, say so, compile ahead.

cold_kernels   the cached kernels of some kernel modules whose compiled code numba's cache lacks
first_run_notice   the one-line message the CLI prints on stderr before a command that will
               compile (None when the cache is warm)
warmup         compile every kernel the commands use, by running each analysis once on a small
               record; returns (step, seconds) pairs
COMMAND_KERNELS    which cached kernels each CLI command may compile (command_kernels)

Why. Every kernel is compiled by numba on its first call and cached on disk (`cache=True`, in
the package's `__pycache__` or NUMBA_CACHE_DIR). On a fresh install the first `nolds-sc lyap`
therefore spends most of its time compiling, silently: 50 s on the idle 2-core machine against
4.3 s warm, 94 s on a loaded one (issue #18). `nolds-sc warmup` compiles all 34 cached entry
kernels in 101 s (idle machine, empty NUMBA_CACHE_DIR; docs/performance.md). The CLI now prints one line before such a run, and `nolds-sc
warmup` compiles everything at once (e.g. right after `pip install`), so that no later command
waits.

A kernel counts as cold when numba's index file for it is missing or holds no compiled
signature for the current source (numba keys the index by the source file's stamp, so an
edited or reinstalled module is cold again). The check reads only the small index files.
"""
from __future__ import annotations

import importlib
import time

__all__ = ["cold_kernels", "first_run_notice", "warmup", "command_kernels", "COMMAND_KERNELS",
           "KERNEL_MODULES"]

#: The modules whose cached kernels `cold_kernels` and `nolds-sc warmup` look at: the package's
#: own (its re-exported kernels, which every exponent needs) and those a command imports alone.
KERNEL_MODULES = ("_kernels", "_kernels.corrdim", "_kernels.zero_one", "_kernels.entropy",
                  "_kernels.fluctuation", "_kernels.recurrence", "_kernels.noise_reduction")
_KDTREE = ("_kernels.kdtree_build", "_kernels.kdtree_nearest_theiler",
           "_kernels.kdtree_knn_theiler", "_kernels.knn_query")
_MI = ("_kernels.mutual_information_lags",)  # the automatic delay
#: The cached kernels each CLI command may call ("module.*": all of that module's), so that the
#: notice counts only what the command will compile. Measured by running each command and
#: listing the kernels loaded (`tests/test_warmup.py::test_each_command_loads_only_the_kernels_it_lists`);
#: a command missing here compiles nothing with numba (spectrum, poincare, plot).
COMMAND_KERNELS = {
    "lyap": ("_kernels.*",),  # every method and the cross-check
    # ... and its cross-check (Rosenstein's and Kantz's curves)
    "lyapspec": _KDTREE + _MI + ("_kernels.local_jacobians", "_kernels.qr_chain",
                                 "_kernels.closest_approach", "_kernels.divergence_blocks",
                                 "_kernels.kantz_blocks", "_kernels.window_scan"),
    "delay": _MI,
    "dim": _KDTREE + _MI,
    "corrdim": ("_kernels.corrdim.*", "_kernels.window_scan") + _KDTREE + _MI,
    "chaos01": ("_kernels.zero_one.*",) + _MI,
    "entropy": ("_kernels.entropy.*",) + _KDTREE,
    "hurst": ("_kernels.fluctuation.rs_windows",),
    "dfa": ("_kernels.fluctuation.dfa_windows",),
    "rqa": ("_kernels.recurrence.*",) + _KDTREE + _MI,
    "denoise": ("_kernels.noise_reduction.*",) + _KDTREE,
    "report": ("_kernels.*", "_kernels.corrdim.*", "_kernels.zero_one.*", "_kernels.recurrence.*"),
}
#: Compile time per kernel on the idle 2-core machine: `nolds-sc warmup` compiled 34 in 101 s,
#: the first `nolds-sc lyap` its 14 in about 50 s (docs/performance.md); a loaded machine takes
#: about twice as long (94 s for that `lyap`, issue #18).
KERNEL_SECONDS = 3.5


def command_kernels(command: str) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """(modules, patterns) of the kernels `command` may compile (see COMMAND_KERNELS)."""
    patterns = COMMAND_KERNELS.get(command, ())
    modules = tuple(dict.fromkeys(p[:-2] if p.endswith(".*") else p.rsplit(".", 1)[0]
                                  for p in patterns))
    return modules, patterns


def _selected(name: str, patterns) -> bool:
    return any(name == p or (p.endswith(".*") and name.rsplit(".", 1)[0] == p[:-2])
               for p in patterns)


def _dispatchers(module):
    """The module's cached entry-point kernels. Private helpers (a leading underscore) are
    compiled into the kernels that call them and never get a cache entry of their own."""
    for name in dir(module):
        obj = getattr(module, name)
        if not name.startswith("_") and hasattr(obj, "_cache") and hasattr(obj, "py_func"):
            yield name, obj


def cold_kernels(modules=("_kernels",)) -> list[str]:
    """Names (module.function) of the cached kernels in `modules` (names inside nolds_sc) that
    numba's cache cannot serve: no index file, or no signature for the current source."""
    cold = []
    for mod_name in modules:
        module = importlib.import_module(f"nolds_sc.{mod_name}")
        for name, disp in _dispatchers(module):
            if disp.signatures:  # compiled in this process already
                continue
            try:
                cache_file = disp._cache._cache_file  # numba internals; see below
                if not cache_file._load_index():
                    cold.append(f"{mod_name}.{name}")
            except AttributeError:  # caching off (NUMBA_DISABLE_JIT, another numba layout)
                continue
            except Exception:  # unreadable or missing index: numba will compile
                cold.append(f"{mod_name}.{name}")
    return cold


def first_run_notice(command: str) -> str | None:
    """The stderr line for a command about to compile its kernels, or None (a warm cache, or a
    command that compiles nothing)."""
    modules, patterns = command_kernels(command)
    if not patterns:
        return None
    try:
        cold = [k for k in cold_kernels(modules) if _selected(k, patterns)]
    except Exception:  # never let the check itself stop a command
        return None
    if not cold:
        return None
    secs = max(5, 5 * round(KERNEL_SECONDS * len(cold) / 5))
    return (f"nolds-sc: compiling {len(cold)} numerical kernel{'s' if len(cold) > 1 else ''} "
            f"(first run after installing, about {secs} s on an idle 2-core machine; later runs "
            "load them from the cache; `nolds-sc warmup` compiles all of them at once)")


def warmup(progress=None) -> list[tuple[str, float]]:
    """Compile the kernels of every analysis by running each once on small records.

    `progress(step)` is called before each step. Returns [(step, seconds)]."""
    import warnings

    import numpy as np

    from . import (approximate_entropy, chaos01, choose_embedding, correlation_dimension, datasets, denoise, dfa,
                   hurst_rs, lyap_kantz, lyap_rosenstein, lyap_spectrum, lyap_wolf,
                   permutation_entropy, power_spectrum, rqa, sample_entropy)

    flow = datasets.lorenz(3000, random_state=0)
    x = np.ascontiguousarray(flow[:, 0])
    henon = np.ascontiguousarray(datasets.henon(3000, random_state=0)[:, 0])
    steps = [
        ("embedding (delay, false nearest neighbours)", lambda: choose_embedding(x)),
        ("Rosenstein (flow, median and mean)", lambda: (
            lyap_rosenstein(x, dim=3, tau=10, dt=0.01, aggregate="median"),
            lyap_rosenstein(x, dim=3, tau=10, dt=0.01, aggregate="mean"))),
        ("Rosenstein (map, multichannel)", lambda: (
            lyap_rosenstein(henon, dim=2), lyap_rosenstein(np.ascontiguousarray(flow[:, :2]),
                                                           dim=2, tau=10, dt=0.01))),
        ("Kantz", lambda: lyap_kantz(x, dim=3, tau=10, dt=0.01)),
        ("Wolf", lambda: lyap_wolf(x, dim=3, tau=10, dt=0.01, evolve=20)),
        ("Lyapunov spectrum", lambda: lyap_spectrum(henon, dim=2)),
        ("power spectrum", lambda: power_spectrum(x, dt=0.01)),
        ("correlation dimension", lambda: correlation_dimension(henon, dims=(1, 2))),
        ("0-1 test", lambda: chaos01(henon)),
        # 1, 2 and 3 template dimensions take three different counting kernels
        ("entropies", lambda: [f(henon[:1000], dim=d) for d in (1, 2, 3)
                               for f in (sample_entropy, approximate_entropy)]
         + [permutation_entropy(henon)]),
        ("Hurst exponent, DFA", lambda: (hurst_rs(henon), dfa(henon))),
        ("recurrence quantification", lambda: rqa(henon[:1000], rate=0.05)),
        ("noise reduction", lambda: (denoise(henon, method="ghkss"), denoise(henon, method="lazy"))),
    ]
    out = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for name, run in steps:
            if progress is not None:
                progress(name)
            t0 = time.perf_counter()
            try:
                run()
            except ValueError:  # an analysis refusing the small record still compiled its kernels
                pass
            out.append((name, time.perf_counter() - t0))
    return out
