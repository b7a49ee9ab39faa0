"""numba kernels (private; callers validate and pass float64 C-contiguous arrays), by topic.

kdtree          kd-tree build, nearest neighbour and k nearest neighbours with a Theiler window
divergence      Rosenstein's closest approach and ln d(k) along neighbour pairs
scan            straight-line diagnostics of every window of a curve (fit.py)
information     mutual information against the lag (delay.py)
kantz           Kantz's epsilon-neighbourhood divergence
wolf            Wolf's fixed-evolution-time search
jacobians       local linear maps and the QR chain (the Lyapunov spectrum)

The entry kernels of these seven are also names of this package (`_kernels.kdtree_build`), the
ones every exponent needs. The measures beyond the exponents keep theirs in their own modules,
imported only by the command that uses them (start-up time): corrdim, entropy, fluctuation,
noise_reduction, recurrence, zero_one.

Metric codes: 0 = Euclidean (squared distances internally), 1 = Chebyshev (maximum norm).
Ties are broken towards the smaller index, so results equal a brute-force argmin exactly.
Parallel loops run over independent chunks of reference points and write disjoint outputs,
so results are identical for any number of threads.

Editing a helper that kernels of other modules call (the metric helpers of kdtree.py, divergence's
_pair_acc): numba's on-disk cache checks only the stamp of a kernel's own file, so those kernels
can keep the old helper's compiled code. Clear the cache (`find nolds_sc -name '*.nbi' -delete`,
or a fresh NUMBA_CACHE_DIR) before measuring such a change; fresh installs are not affected.
"""
from .divergence import (LOG_GROUP, closest_approach, divergence_blocks, divergence_histograms,
                         histogram_medians)
from .information import mutual_information_lags
from .jacobians import local_jacobians, qr_chain
from .kantz import kantz_blocks
from .kdtree import (CHEBYSHEV, EUCLIDEAN, kdtree_build, kdtree_knn_theiler, kdtree_nearest_theiler,
                     knn_query)
from .scan import window_scan
from .wolf import wolf_fet

__all__ = [
    "EUCLIDEAN", "CHEBYSHEV", "kdtree_build", "kdtree_nearest_theiler", "kdtree_knn_theiler",
    "knn_query", "closest_approach", "LOG_GROUP", "divergence_blocks", "divergence_histograms",
    "histogram_medians", "window_scan", "mutual_information_lags", "kantz_blocks", "wolf_fet",
    "local_jacobians", "qr_chain",
]
