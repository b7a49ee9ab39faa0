"""Figures of results (reads results, never recomputes; matplotlib is imported lazily).

plot      plot(result, ax=None) -> Axes for every result object
plot_divergence   the divergence curve of a LyapunovResult with the fit, its range and interval
"""
from __future__ import annotations

import numpy as np

__all__ = ["plot", "plot_divergence"]


def _axes(ax):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(7.0, 4.5), layout="constrained")
    return ax


def plot_divergence(result, ax=None, *, time_unit: str = "time units"):
    """Mean log-divergence against time, with the fitted region shaded and the 95 % interval.

    The fitted line is drawn over the fit range; two thinner lines through its midpoint have the
    slopes of the interval's ends. The dashed line is the saturation level (random pairs).
    """
    ax = _axes(ax)
    curve = result.curve
    dt = result.params["dt"]
    t = curve.time
    y = curve.mean_log_divergence
    ax.plot(t, y, color="C0", lw=1.5, label=r"$\langle \ln d(k) \rangle$")
    fit = result.fit
    if fit.range is not None:
        a, b = fit.range
        ax.axvspan(a * dt, b * dt, color="C1", alpha=0.15, label=f"fit range k = {a}..{b}")
        tt = np.array([a, b], float)
        ax.plot(tt * dt, fit.intercept + fit.slope * tt, color="C1", lw=2.0,
                label=f"slope {result.exponent:.4g} per {time_unit}")
        lo, hi = result.ci95
        if np.isfinite(lo) and np.isfinite(hi):
            km = 0.5 * (a + b)
            ym = fit.intercept + fit.slope * km
            for s, style in ((lo * dt, ":"), (hi * dt, ":")):
                ax.plot(tt * dt, ym + s * (tt - km), color="C3", lw=1.0, ls=style)
            ax.plot([], [], color="C3", ls=":", label=f"95 % interval [{lo:.4g}, {hi:.4g}]")
    if np.isfinite(curve.saturation_level):
        ax.axhline(curve.saturation_level, color="0.5", ls="--", lw=1.0,
                   label="saturation (random pairs)")
    ax.set_xlabel(f"time along trajectory, k dt ({time_unit})")
    ax.set_ylabel("mean log divergence (nats)")
    title = f"{result.method.capitalize()}: "
    if np.isfinite(result.exponent):
        title += f"λ = {result.exponent:.4g} per {time_unit} ({result.divergence})"
    else:
        title += f"no exponent ({result.divergence} divergence)"
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right", fontsize="small")
    return ax


def plot(result, ax=None, **kwargs):
    """Plot any result object on `ax` (a new figure when None) and return the Axes."""
    from .results import LyapunovResult

    if isinstance(result, LyapunovResult):
        return plot_divergence(result, ax, **kwargs)
    raise TypeError(f"no plot is defined for {type(result).__name__}")
