"""First-run compilation of the numba kernels: detect a cold cache, say so, compile ahead.

cold_kernels   the cached kernels of some kernel modules whose compiled code numba's cache lacks
first_run_notice   the one-line message the CLI prints on stderr before a command that will
               compile (None when the cache is warm)
warmup         compile every kernel the commands use, by running each analysis once on a small
               record; returns (step, seconds) pairs
COMMAND_KERNELS    which kernel modules each CLI command needs beyond `_kernels`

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

__all__ = ["cold_kernels", "first_run_notice", "warmup", "COMMAND_KERNELS"]

#: Kernel modules a command needs beyond `nolds_sc._kernels` (which every analysis uses).
COMMAND_KERNELS = {
    "corrdim": ("_kernels.corrdim",),
    "chaos01": ("_kernels.zero_one",),
    "entropy": ("_kernels.entropy",),
    "hurst": ("_kernels.fluctuation",),
    "dfa": ("_kernels.fluctuation",),
    "rqa": ("_kernels.recurrence",),
    "denoise": ("_kernels.noise_reduction",),
    "report": ("_kernels.corrdim", "_kernels.zero_one", "_kernels.recurrence"),
}
#: Commands that compute nothing with numba (no notice).
NO_KERNELS = ("plot", "warmup")
#: The cold-cache time of the first `nolds-sc lyap data/lorenz.csv --column x`, measured on the
#: idle 2-core machine (50 s; 4.3 s warm) and on a loaded one (94 s, issue #18).
FIRST_RUN_SECONDS = "50-100"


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
    """The stderr line for a command about to compile its kernels, or None."""
    if command in NO_KERNELS:
        return None
    modules = ("_kernels",) + COMMAND_KERNELS.get(command, ())
    try:
        cold = cold_kernels(modules)
    except Exception:  # never let the check itself stop a command
        return None
    if not cold:
        return None
    return (f"nolds-sc: compiling {len(cold)} numerical kernels (first run after installing, "
            f"about {FIRST_RUN_SECONDS} s; later runs load them from the cache; `nolds-sc "
            "warmup` compiles all of them at once)")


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
