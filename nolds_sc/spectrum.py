"""Power spectra of a record (on scipy.signal).

power_spectrum   one-sided PSD (Welch or periodogram), peaks, and a broad-band measure
harmonics        power at the harmonics k f0 of a fundamental (e.g. the crank frequency)

Scaling: the PSD is one-sided, in (units of x)^2 per (cycle per time unit), so that its
integral over frequency equals the variance of x (mean removed): Parseval's identity, exact for
the periodogram with ``window="boxcar"`` and true on average for tapered windows and Welch's
method (the tests check both). Frequencies are in cycles per time unit (Hz when dt is in seconds).

Broad-band measure. Periodic motion puts its power into a fundamental and its harmonics,
quasi-periodic motion into a few incommensurate lines and their combinations; chaos spreads it
over a continuum. Of the `n_peaks` largest peaks, a peak is a *line* when it stands at least
`LINE_CONTRAST` (100, i.e. 20 dB) times above the median PSD of its surroundings (+-25 bins
outside its core of +- `peak_width` bins); the broad bumps of a chaotic spectrum are not lines.
Reported: the spectral flatness (geometric over arithmetic mean of the PSD; about 0 for lines, 1
for white noise) and the fraction of the power outside the lines. The class is "periodic" when
at least 95 % of the power is in lines that are all harmonics of the strongest one (within 1
bin, plus half a bin per harmonic order), "quasi-periodic" when at least 95 % is in lines but
not all harmonics, and "broadband" otherwise. A fraction outside lines does not depend on the resolution the way a fraction outside
fixed-width peaks does.
"""
from __future__ import annotations

import numpy as np

from ._validation import as_series, check_int, check_positive
from .results import PowerSpectrum

__all__ = ["power_spectrum", "harmonics"]

#: Share of the power that spectral lines must hold for a periodic or quasi-periodic class.
PEAK_POWER_SHARE = 0.95
#: A peak is a line when it stands this many times above the median of its surroundings.
LINE_CONTRAST = 100.0
#: Half-width (bins) of the surroundings a peak is compared with.
BACKGROUND_BINS = 25


def power_spectrum(x, *, dt: float = 1.0, method: str = "welch", nperseg: int | None = None,
                   window: str = "hann", detrend: str = "constant", n_peaks: int = 10,
                   peak_width: int = 2) -> PowerSpectrum:
    """One-sided power spectral density with peaks and a broad-band measure.

    Parameters
    ----------
    x : array_like, shape (n,)
    dt : float
        Sampling interval (time units).
    method : {"welch", "periodogram"}
        Welch's averaged, windowed periodogram (lower variance), or one periodogram of the whole
        record (finest resolution).
    nperseg : int or None
        Welch segment length (default: n // 8, at least 256, at most n).
    window, detrend : str
        Passed to scipy.signal.
    n_peaks : int
        Number of peaks listed and counted for the broad-band measure.
    peak_width : int
        Half-width (bins) of a peak for its power share (window leakage spreads a line over
        a few bins).

    Returns
    -------
    PowerSpectrum
    """
    from scipy import signal

    x = as_series(x)
    dt = check_positive(dt, "dt")
    if x.size < 16:
        raise ValueError(f"series has {x.size} samples; a spectrum needs at least 16")
    if np.ptp(x) == 0:
        raise ValueError("the series is constant: its spectrum is empty; check the column")
    fs = 1.0 / dt
    if method == "welch":
        seg = min(x.size, max(256, x.size // 8)) if nperseg is None else check_int(nperseg, "nperseg", minimum=16)
        seg = min(seg, x.size)
        f, p = signal.welch(x, fs=fs, window=window, nperseg=seg, detrend=detrend,
                            scaling="density")
    elif method == "periodogram":
        seg = x.size
        f, p = signal.periodogram(x, fs=fs, window=window, detrend=detrend, scaling="density")
    else:
        raise ValueError(f"unknown method {method!r}; use 'welch' or 'periodogram'")
    df = f[1] - f[0]
    total = float(p.sum() * df)
    peaks_idx, _ = signal.find_peaks(p)  # the zero-frequency bin is never a peak (mean removed)
    order = peaks_idx[np.argsort(p[peaks_idx])[::-1]][:n_peaks]
    covered = np.zeros(p.size, bool)
    peaks = []
    in_lines = 0.0
    for i in order:
        lo, hi = max(0, i - peak_width), min(p.size, i + peak_width + 1)
        share = float(p[lo:hi][~covered[lo:hi]].sum() * df / total) if total > 0 else 0.0
        covered[lo:hi] = True
        # contrast against the background: median PSD over +-BACKGROUND bins outside the core
        blo, bhi = max(0, i - BACKGROUND_BINS), min(p.size, i + BACKGROUND_BINS + 1)
        ring = np.r_[p[blo:lo], p[hi:bhi]]
        contrast = float(p[i] / np.median(ring)) if ring.size and np.median(ring) > 0 else np.inf
        line = contrast >= LINE_CONTRAST
        in_lines += share if line else 0.0
        peaks.append(dict(frequency=float(f[i]), power=float(p[i]), fraction=share,
                          contrast=contrast, line=bool(line)))
    outside = max(0.0, 1.0 - in_lines)
    positive = p[1:][p[1:] > 0]
    flatness = float(np.exp(np.mean(np.log(positive))) / np.mean(positive)) if positive.size else 0.0
    lines = [q for q in peaks if q["line"]]
    if lines and outside <= 1 - PEAK_POWER_SHARE:
        f0 = lines[0]["frequency"]
        strong = [q for q in lines if q["fraction"] > 0.005]
        # k f0 inherits k times the half-bin uncertainty of f0
        harmonic = f0 > 0 and all(
            abs(q["frequency"] - round(q["frequency"] / f0) * f0)
            <= (1.0 + 0.5 * round(q["frequency"] / f0)) * df for q in strong)
        cls = "periodic" if harmonic else "quasi-periodic"
    else:
        cls = "broadband"
    # listed by their share of the power, strongest first; a maximum whose whole window was
    # already counted in a stronger peak's (share 0) is not a separate peak at this resolution
    peaks = sorted((q for q in peaks if q["fraction"] > 0), key=lambda q: -q["fraction"])
    return PowerSpectrum(
        frequency=f, power=p, method=method, peaks=tuple(peaks),
        broadband=dict(flatness=flatness, fraction_outside_lines=outside, **{"class": cls}),
        params=dict(dt=dt, method=method, nperseg=int(seg), window=window, detrend=detrend,
                    n_peaks=n_peaks, peak_width=peak_width, resolution=float(df),
                    variance=float(total)))


def harmonics(spectrum: PowerSpectrum, *, fundamental: float, n: int = 10) -> list[dict]:
    """Power at k * fundamental, k = 1..n: the largest PSD value within one bin of each.

    `spectrum` is a PowerSpectrum (`power_spectrum`), `fundamental` in its frequency unit; the
    harmonics above the highest frequency of the spectrum are left out. Returns a list of
    ``{"k", "frequency", "power"}`` (frequency of the bin found).
    """
    fundamental = check_positive(fundamental, "fundamental")
    f = np.asarray(spectrum.frequency)
    p = np.asarray(spectrum.power)
    df = f[1] - f[0]
    out = []
    for k in range(1, check_int(n, "n", minimum=1) + 1):
        target = k * fundamental
        if target > f[-1]:
            break
        sel = np.flatnonzero(np.abs(f - target) <= df)
        i = sel[np.argmax(p[sel])] if sel.size else int(np.argmin(np.abs(f - target)))
        out.append(dict(k=k, frequency=float(f[i]), power=float(p[i])))
    return out
