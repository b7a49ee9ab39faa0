"""Figures of results (reads results, never recomputes; matplotlib is imported lazily).

plot              plot(result, ax=None) -> Axes for every estimator's result (the measures beyond
                  the exponents through their own modules' plot functions)
plot_divergence   the divergence curve of a LyapunovResult with the fit, its range and interval
plot_delay        mutual information or autocorrelation against the lag, chosen delay marked
plot_dimension    false nearest neighbours or Cao's E1/E2 against the dimension
plot_spacetime    space-time separation contours
plot_running      running estimate of Wolf's algorithm
plot_spectrum_lyap  the Lyapunov spectrum with intervals, spurious exponents marked
plot_power_spectrum the PSD with its peaks
plot_section      Poincaré / stroboscopic section points, or a first-return map
section_coordinates  the in-plane coordinates of a section
plot_phase_portrait  2-D / 3-D phase portrait from delay coordinates or columns
plot_series       the record against time, with optional markers
plot_surrogates   surrogate statistics against the data's
"""
from __future__ import annotations

import numpy as np

__all__ = ["plot", "plot_divergence", "plot_delay", "plot_dimension", "plot_spacetime", "plot_running",
           "plot_spectrum_lyap", "plot_power_spectrum", "plot_section", "section_coordinates",
           "plot_phase_portrait", "plot_series", "plot_surrogates"]


def _axes(ax):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(7.0, 4.5), layout="constrained")
    return ax


def plot_divergence(result, ax=None, *, time_unit: str = "time units"):
    """The log-divergence curve (mean or median of ln d, as the curve says) against time, with
    the fitted region shaded and the 95 % interval.

    The fitted line is drawn over the fit range; two thinner lines through its midpoint have the
    slopes of the interval's ends. The dashed line is the saturation level (random pairs).

    `result` is a LyapunovResult (`lyap_rosenstein`, `lyap_kantz`, `fit_divergence`); `ax` the
    matplotlib Axes to draw on (None makes a new 7 x 4.5 inch figure); `time_unit` the name of
    the time unit in the labels (the axis is k * dt in the unit of the result's dt: the label
    converts nothing).
    """
    ax = _axes(ax)
    curve = result.curve
    dt = result.params["dt"]
    t = curve.time
    y = curve.log_divergence
    stat = getattr(curve, "aggregate", "mean")
    ax.plot(t, y, color="C0", lw=1.5, label=f"{stat} of ln d(k) over {int(curve.counts[0]):,} pairs")
    fit = result.fit
    if fit.fit_range is not None:
        a, b = fit.fit_range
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
    ax.set_ylabel(f"{stat} log divergence (nats)")
    title = f"{result.method.capitalize()}: "
    if np.isfinite(result.exponent):
        title += f"λ = {result.exponent:.4g} per {time_unit} ({result.divergence})"
    else:
        title += f"no exponent ({result.divergence} divergence)"
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right", fontsize="small")
    return ax


def plot_running(result, ax=None, *, time_unit: str = "time units"):
    """Running estimate of a WolfResult against time, with its final value and interval.

    `result` is what `lyap_wolf` returned; `ax` the matplotlib Axes to draw on (None makes a
    new 7 x 4.5 inch figure); `time_unit` the name of the time unit in the axis labels (a label
    only: the values are not converted).
    """
    ax = _axes(ax)
    ax.plot(result.times, result.running, color="C0", lw=1.2, label="running estimate")
    if np.isfinite(result.exponent):
        ax.axhline(result.exponent, color="C1", lw=1.5, label=f"final {result.exponent:.4g}")
        ax.axhspan(*result.ci95, color="C1", alpha=0.15, label="95 % interval")
    ax.set_xlabel(f"time ({time_unit})")
    ax.set_ylabel(f"exponent (nats per {time_unit})")
    ax.set_title(f"Wolf et al. (1985): {result.n_replacements} replacements, {result.n_failed} failed")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax


def plot_spectrum_lyap(result, ax=None, *, time_unit: str = "time units"):
    """Bar chart of a SpectrumResult: each exponent with its interval; spurious ones hatched.

    `result` is what `lyap_spectrum` returned; `ax` the matplotlib Axes to draw on (None makes
    a new 7 x 4.5 inch figure); `time_unit` the name of the time unit in the axis label (a
    label only: the exponents are not converted).
    """
    ax = _axes(ax)
    idx = np.arange(1, result.exponents.size + 1)
    lo = result.exponents - result.ci95[:, 0]
    hi = result.ci95[:, 1] - result.exponents
    colors = ["0.75" if s else "C0" for s in result.spurious]
    bars = ax.bar(idx, result.exponents, color=colors, yerr=np.vstack([lo, hi]), capsize=4)
    for bar, s in zip(bars, result.spurious):
        if s:
            bar.set_hatch("//")
    if result.zero is not None:
        ax.annotate("zero exponent", (result.zero + 1, 0), textcoords="offset points",
                    xytext=(0, 12), ha="center", fontsize="small")
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xticks(idx, [f"λ{i}" for i in idx])
    ax.set_xlabel("exponent index")
    ax.set_ylabel(f"exponent (nats per {time_unit})")
    from .spectrum_lyap import kaplan_yorke_text

    ky = kaplan_yorke_text(result.kaplan_yorke, result.kaplan_yorke_kind).split(" (")[0]
    ax.set_title(f"Lyapunov spectrum (grey: spurious); Kaplan-Yorke dimension {ky}")
    ax.grid(True, axis="y", alpha=0.3)
    return ax


def _label_without_overlap(ax, points, fontsize="x-small"):
    """Annotate (x, y, text) points, each label raised above the ones it would overprint."""
    ax.figure.draw_without_rendering()  # the transforms and text extents need a laid-out figure
    placed = []
    for x, y, text in points:
        dy = 4
        while True:
            t = ax.annotate(text, (x, y), textcoords="offset points", xytext=(4, dy),
                            fontsize=fontsize)
            box = t.get_window_extent().expanded(1.05, 1.1)  # (any backend's renderer)
            if not any(box.overlaps(o) for o in placed) or dy > 200:
                placed.append(box)
                break
            t.remove()
            dy += 9


def plot_power_spectrum(result, ax=None, *, freq_unit: str = "cycles per time unit",
                        n_marked: int = 5):
    """PSD on a log scale with the strongest peaks marked (lines filled, bumps open).

    `result` is a PowerSpectrum (`power_spectrum`); `ax` the matplotlib Axes to draw on (None
    makes a new 7 x 4.5 inch figure); `freq_unit` the name of the frequency unit in the axis
    label (a label only); `n_marked` the number of the strongest peaks (the first of
    ``result.peaks``) marked and labelled with their frequency.
    """
    ax = _axes(ax)
    f, p = result.frequency[1:], result.power[1:]
    ax.semilogy(f, np.maximum(p, np.finfo(float).tiny), color="C0", lw=1.0, label="PSD")
    marked = sorted(result.peaks[:n_marked], key=lambda q: q["frequency"])
    for q in marked:
        ax.plot(q["frequency"], q["power"], "v" if q["line"] else "o", color="C3",
                mfc="C3" if q["line"] else "none", ms=7)
    _label_without_overlap(ax, [(q["frequency"], q["power"], f"{q['frequency']:.4g}") for q in marked])
    b = result.broadband
    ax.set_title(f"Power spectrum ({result.method}): {b['class']}, "
                 f"{100 * b['fraction_outside_lines']:.0f} % outside lines, flatness {b['flatness']:.2g}")
    ax.set_xlabel(f"frequency ({freq_unit})")
    ax.set_ylabel("power spectral density")
    ax.grid(True, which="both", alpha=0.3)
    return ax


def section_coordinates(result, labels=None):
    """(values, labels) of the in-plane coordinates of a section: for a plane section the
    coordinate the plane fixes is left out (p_j = value for a plane normal to axis j; otherwise
    an orthonormal basis of the plane, "in-plane 1", "in-plane 2", ...); a stroboscopic section
    keeps every coordinate. `result` is a PoincareResult (`poincare_section`,
    `stroboscopic_section`); `labels` names the state's coordinates (default "coordinate j")."""
    pts = np.asarray(result.points, dtype=float).reshape(len(result.points), -1)
    d = pts.shape[1]
    labels = list(labels) if labels is not None else []
    labels = labels[:d] + [f"coordinate {j}" for j in range(len(labels), d)]
    if result.kind != "plane" or d < 2:
        return pts, labels
    normal = np.asarray(result.params["normal"], dtype=float)
    axis = np.flatnonzero(normal)
    if axis.size == 1:
        keep = [j for j in range(d) if j != axis[0]]
        return pts[:, keep], [labels[j] for j in keep]
    # the plane's own orthonormal basis: the last d-1 right singular vectors of the normal
    basis = np.linalg.svd(normal[None, :])[2][1:]
    return pts @ basis.T, [f"in-plane {k + 1}" for k in range(d - 1)]


def plot_section(result, ax=None, *, labels=None):
    """Points of a Poincaré or stroboscopic section in the section's own coordinates: the first
    two in-plane coordinates (`section_coordinates`), or the first-return map of the only one.
    `result` is a PoincareResult (`poincare_section`, `stroboscopic_section`); `labels` names
    the coordinates of the state (one per column of `result.points`); `ax` the matplotlib Axes
    to draw on (None makes a new 7 x 4.5 inch figure)."""
    ax = _axes(ax)
    pts, names = section_coordinates(result, labels)
    if pts.shape[1] >= 2:
        ax.plot(pts[:, 0], pts[:, 1], ".", ms=3, color="C0")
        ax.set_xlabel(names[0])
        ax.set_ylabel(names[1])
    else:
        ax.plot(pts[:-1, 0], pts[1:, 0], ".", ms=3, color="C0")
        ax.set_xlabel(f"{names[0]} at crossing n")
        ax.set_ylabel(f"{names[0]} at crossing n + 1 (first-return map)")
    ax.set_title(f"{result.kind.capitalize()} section: {result.n_points} points")
    ax.grid(True, alpha=0.3)
    return ax


def plot_phase_portrait(x, *, dim: int = 3, tau: int = 1, ax=None, labels=None,
                        max_points: int = 50_000, title: str | None = None):
    """2-D or 3-D phase portrait: delay coordinates of a series (n,), or up to three columns
    of an (n, c) array (then `tau` is ignored). Long records are thinned to `max_points`.

    `x` is the series or the array; `dim` the number of delay coordinates (delay `tau` in
    samples), or of leading columns, taken: with three or more the portrait is 3-D (the first
    three), else 2-D. `ax` is the matplotlib Axes to draw on, a 3-D one for a 3-D portrait
    (None makes a new figure); `labels` the axis labels (default "x(t)", then "x(t + m dt)"
    with the lag m in samples for delays, "column k" for columns); `title` the title (default
    "Phase portrait").
    """
    import matplotlib.pyplot as plt

    x = np.asarray(x, float)
    if x.ndim == 1:
        from .embed import delay_embed

        pts = np.asarray(delay_embed(x, dim=dim, tau=tau))
        labels = labels or [f"x(t + {k * tau} dt)" if k else "x(t)" for k in range(dim)]
    else:
        pts = x[:, :dim]
        labels = labels or [f"column {k}" for k in range(pts.shape[1])]
    if pts.shape[1] < 2:
        raise ValueError(f"a phase portrait needs at least 2 coordinates, got {pts.shape[1]}: "
                         "give dim >= 2 (or an array of two or more columns)")
    step = max(1, pts.shape[0] // max_points)
    pts = pts[::step]
    if pts.shape[1] >= 3:
        if ax is None:
            fig = plt.figure(figsize=(6.5, 5.5), layout="constrained")
            ax = fig.add_subplot(projection="3d")
        ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], lw=0.3, color="C0")
        ax.set_zlabel(labels[2])
    else:
        ax = _axes(ax)
        ax.plot(pts[:, 0], pts[:, 1], lw=0.3, color="C0")
    ax.set_xlabel(labels[0])
    ax.set_ylabel(labels[1])
    ax.set_title(title or "Phase portrait")
    return ax


def plot_series(t, x, *, ax=None, markers=None, marker_label="markers", ylabel="x",
                time_unit: str = "time units", title: str | None = None):
    """The record against time, with optional vertical markers (impacts, section times).

    `t` are the sample times and `x` the values; `ax` the matplotlib Axes to draw on (None
    makes a new 7 x 4.5 inch figure). `markers` are the times of the vertical lines (None or
    empty: none), named `marker_label` in the legend; `ylabel` is the label of the value axis,
    `time_unit` the name of the time unit in the time axis's label, `title` the title (default
    "Time series").
    """
    ax = _axes(ax)
    ax.plot(t, x, lw=0.6, color="C0")
    if markers is not None and len(markers):
        for i, m in enumerate(np.asarray(markers)):
            ax.axvline(m, color="C3", lw=0.5, alpha=0.5, label=marker_label if i == 0 else None)
        ax.legend(fontsize="small")
    ax.set_xlabel(f"time ({time_unit})")
    ax.set_ylabel(ylabel)
    ax.set_title(title or "Time series")
    ax.grid(True, alpha=0.3)
    return ax


def plot_surrogates(result, ax=None):
    """Statistic of the surrogates (histogram) against that of the data (line), with p.
    `result` is a SurrogateResult (`surrogate_test`); `ax` the matplotlib Axes to draw on (None
    makes a new 7 x 4.5 inch figure)."""
    ax = _axes(ax)
    vals = result.statistic_surrogates[np.isfinite(result.statistic_surrogates)]
    if vals.size:
        ax.hist(vals, bins=max(5, vals.size // 3), color="0.7", label=f"{result.n} surrogates")
    if np.isfinite(result.statistic_data):
        ax.axvline(result.statistic_data, color="C3", lw=2, label="data")
    ax.set_xlabel(result.statistic.replace("_", " "))
    ax.set_ylabel("count")
    verdict = "rejected" if result.reject else "not rejected"
    ax.set_title(f"Surrogate test ({result.kind}): p = {result.p_value:.3g}, linear null {verdict}")
    ax.legend(fontsize="small")
    return ax


#: Results drawn by a plot function of their own module (imported only when one is plotted).
_OTHER_PLOTS = {
    "CorrelationDimensionResult": ("plots_corrdim", "plot_corrdim"),
    "EntropyResult": ("entropy", "plot_entropy"),
    "HurstResult": ("fluctuation", "plot_fluctuation"),
    "DFAResult": ("fluctuation", "plot_fluctuation"),
    "Chaos01Result": ("zero_one", "plot_chaos01"),
    "RQAResult": ("recurrence", "plot_recurrence"),
    "DenoiseResult": ("noise_reduction", "plot_denoise"),
}


def plot(result, ax=None, **kwargs):
    """Plot a result object on `ax` (a new figure when None) and return the Axes.

    `result` is dispatched by its type to `plot_divergence`, `plot_delay`, `plot_dimension`,
    `plot_spacetime`, `plot_running`, `plot_spectrum_lyap`, `plot_power_spectrum`,
    `plot_section` or `plot_surrogates`, or to the plot function of its own module
    (`plot_corrdim`, `plot_entropy`, `plot_fluctuation`, `plot_chaos01`, `plot_recurrence`,
    `plot_denoise`), which get `kwargs` (for example ``time_unit``); any other type raises
    TypeError.
    """
    import importlib

    from . import results as r

    if isinstance(result, r.LyapunovResult):
        return plot_divergence(result, ax, **kwargs)
    if isinstance(result, (r.DelayCurve, r.DelayChoice)):
        return plot_delay(result, ax, **kwargs)
    if isinstance(result, (r.FNNResult, r.CaoResult, r.DimensionChoice)):
        return plot_dimension(result, ax, **kwargs)
    if isinstance(result, r.SpaceTimeResult):
        return plot_spacetime(result, ax, **kwargs)
    if isinstance(result, r.WolfResult):
        return plot_running(result, ax, **kwargs)
    if isinstance(result, r.SpectrumResult):
        return plot_spectrum_lyap(result, ax, **kwargs)
    if isinstance(result, r.PowerSpectrum):
        return plot_power_spectrum(result, ax, **kwargs)
    if isinstance(result, r.PoincareResult):
        return plot_section(result, ax, **kwargs)
    if isinstance(result, r.SurrogateResult):
        return plot_surrogates(result, ax, **kwargs)
    cls = type(result)
    other = _OTHER_PLOTS.get(cls.__name__) if cls.__module__.startswith("nolds_sc.") else None
    if other is not None:
        fn = getattr(importlib.import_module(f"nolds_sc.{other[0]}"), other[1])
        return fn(result, ax, **kwargs)
    raise TypeError(f"no plot is defined for {type(result).__name__}")


def plot_delay(result, ax=None, *, dt: float | None = None):
    """A DelayCurve or DelayChoice: the curve against the lag, the chosen delay marked.

    `result` is what `mutual_information`, `autocorrelation` or `select_delay` returned; `ax`
    the matplotlib Axes to draw on (None makes a new 7 x 4.5 inch figure); `dt`, the sampling
    interval, puts the lags in time units (None: in samples).
    """
    from .results_embedding import DelayChoice

    ax = _axes(ax)
    choice = result if isinstance(result, DelayChoice) else None
    curve = choice.curve if choice else result
    scale = 1.0 if dt is None else dt
    unit = "samples" if dt is None else "time units"
    label = "average mutual information (nats)" if curve.kind == "mutual_information" else "autocorrelation"
    ax.plot(curve.lags * scale, curve.values, color="C0", lw=1.5, label=label)
    if choice is not None:
        when = "" if dt is None else f" = {choice.tau * dt:.4g} time units"
        ax.axvline(choice.tau * scale, color="C3", ls="--",
                   label=f"tau = {choice.tau} samples{when} ({choice.rule})")
    if curve.kind == "autocorrelation":
        ax.axhline(0.0, color="0.5", lw=0.8)
        ax.axhline(np.exp(-1.0), color="0.5", lw=0.8, ls=":", label="1/e")
    ax.set_xlabel(f"lag ({unit})")
    ax.set_ylabel(label)
    ax.set_title("Choosing the delay")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize="small")
    return ax


def plot_dimension(result, ax=None):
    """An FNNResult, CaoResult or DimensionChoice against the embedding dimension.

    `result` is what `false_nearest_neighbors`, `cao` or `select_dimension` returned; `ax` the
    matplotlib Axes to draw on (None makes a new 7 x 4.5 inch figure).
    """
    from .results_embedding import CaoResult, DimensionChoice, FNNResult

    ax = _axes(ax)
    if isinstance(result, FNNResult):
        ax.plot(result.dims, 100 * result.fraction, "o-", label="false neighbours, combined")
        ax.plot(result.dims, 100 * result.fraction_rtol, "s--", ms=4, label="criterion 1 (rtol)")
        ax.plot(result.dims, 100 * result.fraction_atol, "^--", ms=4, label="criterion 2 (atol)")
        ax.axhline(1.0, color="C3", lw=0.8, ls=":", label="1 % (selection threshold)")
        ax.set_yscale("symlog", linthresh=0.1)
        ax.set_ylabel("false nearest neighbours (%)")
    elif isinstance(result, CaoResult):
        ax.plot(result.dims, result.E1, "o-", label="E1")
        ax.plot(result.dims, result.E2, "s--", label="E2 (about 1 everywhere: noise)")
        ax.axhline(1.0, color="0.5", lw=0.8)
        ax.set_ylabel("Cao's E1, E2")
    elif isinstance(result, DimensionChoice):
        ylabel = "false nearest neighbours (fraction)" if result.method == "fnn" else "Cao's E1"
        ax.plot(result.dims, result.values, "o-", label=ylabel)
        ax.axvline(result.dim, color="C3", ls="--", label=f"dim = {result.dim} ({result.rule})")
        ax.set_ylabel(ylabel)
    else:
        raise TypeError(f"plot_dimension cannot draw {type(result).__name__}")
    ax.set_xlabel("embedding dimension")
    ax.set_title("Choosing the embedding dimension")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax


def plot_spacetime(result, ax=None, *, dt: float | None = None):
    """Space-time separation contours against the time separation.

    `result` is what `space_time_separation` returned; `ax` the matplotlib Axes to draw on
    (None makes a new 7 x 4.5 inch figure); `dt`, the sampling interval, puts the time
    separations in time units (None: in samples).
    """
    ax = _axes(ax)
    scale = 1.0 if dt is None else dt
    for p, d in zip(result.fractions, result.distances):
        ax.plot(result.time_lags * scale, d, label=f"{100 * p:g} % of pairs closer")
    ax.set_xlabel(f"time separation ({'samples' if dt is None else 'time units'})")
    ax.set_ylabel("distance in the embedding")
    ax.set_title("Space-time separation (Provenzale et al. 1992)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax
