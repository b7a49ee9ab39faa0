"""Figure of a correlation-dimension result (reads the result, never recomputes).

plot_corrdim   local slopes d ln C / d ln r (or ln C) against r for every embedding dimension,
               the fitted ranges and the estimate with its interval
"""
from __future__ import annotations

import numpy as np

__all__ = ["plot_corrdim"]


def plot_corrdim(result, ax=None, *, kind: str = "slopes"):
    """Local slopes d ln C / d ln r (``kind="slopes"``) or ln C (``"sums"``) against r.

    One line per dimension (darker for higher m); the fitted range of each is drawn thicker;
    with slopes, the estimate and its 95 % interval are a horizontal line and band. Reads the
    result only; matplotlib is imported here. `result` is a CorrelationDimensionResult
    (`correlation_dimension`); `ax` the matplotlib Axes to draw on (None makes a new 7 x 4.5
    inch figure).
    """
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(7.0, 4.5), layout="constrained")
    if kind not in ("slopes", "sums"):
        raise ValueError(f"kind must be 'slopes' or 'sums', got {kind!r}")
    import matplotlib

    cmap = matplotlib.colormaps["viridis"]
    n_d = result.dims.size
    for q, m in enumerate(result.dims):
        col = cmap(0.1 + 0.8 * q / max(1, n_d - 1))
        r = result.radii[q]
        yv = result.local_slopes[q] if kind == "slopes" else np.log(
            np.where(result.correlation_sum[q] > 0, result.correlation_sum[q], np.nan))
        ax.plot(r, yv, color=col, lw=1.0, label=f"m = {m}")
        f = result.fit[q]
        if f.fit_range is not None:
            a, b = f.fit_range
            yy = (np.full(b - a + 1, f.slope) if kind == "slopes"
                  else f.intercept + f.slope * np.log(r[a:b + 1]))
            ax.plot(r[a:b + 1], yy, color=col, lw=3.0, alpha=0.8)
    ax.set_xscale("log")
    ax.set_xlabel("r")
    if kind == "slopes":
        ax.set_ylabel("d ln C / d ln r")
        d = result.dimension
        if np.isfinite(d):
            lo, hi = result.ci95
            ax.axhspan(lo, hi, color="C3", alpha=0.15)
            ax.axhline(d, color="C3", lw=1.2,
                       label=f"{result.method} D = {d:.3f} [{lo:.3f}, {hi:.3f}]")
        else:
            ax.set_title("dimension not determined", fontsize=9)
        top = np.nanmax(result.local_slopes) if np.isfinite(result.local_slopes).any() else 1.0
        ax.set_ylim(0, min(top * 1.1, result.dims.max() + 1))
    else:
        ax.set_ylabel("ln C(r)")
    ax.legend(fontsize=7, ncol=2)
    return ax
