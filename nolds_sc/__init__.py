"""nolds-sc: nonlinear time-series analysis with honest uncertainty.

Main entry points
-----------------
read_series        read a CSV / whitespace text / .npy record (nolds_sc.io)
delay_embed        delay-coordinate embedding (nolds_sc.embed)
embed_multivariate several channels side by side (nolds_sc.embed)
nearest_neighbors  exact nearest neighbours with a Theiler window (nolds_sc.neighbors)
lyap_rosenstein    largest Lyapunov exponent, Rosenstein et al. 1993 (nolds_sc.rosenstein)
lyap_kantz         largest Lyapunov exponent, Kantz 1994 (nolds_sc.kantz)
lyap_wolf          largest Lyapunov exponent, Wolf et al. 1985 (nolds_sc.wolf)
lyap_spectrum      all exponents from local linear maps, spurious ones flagged (nolds_sc.spectrum_lyap)
lyap_consensus     Rosenstein, Kantz and the spectrum cross-checked: a number only where they agree
divergence_curve, fit_divergence   the curve alone, and the exponent read from a curve (nolds_sc.divergence)
mutual_information, autocorrelation, select_delay     choosing the delay (nolds_sc.delay)
false_nearest_neighbors, cao, select_dimension        choosing the dimension (nolds_sc.fnn)
choose_embedding   delay, dimension and Theiler window at once (nolds_sc.selection)
default_theiler, space_time_separation                the Theiler window (nolds_sc.theiler)
surrogate_test, iaaft, prediction_error   is it distinguishable from linear noise? (nolds_sc.surrogates)
power_spectrum, harmonics                 power spectra, peaks, broad-band class (nolds_sc.spectrum)
poincare_section, stroboscopic_section, return_map   sections (nolds_sc.poincare)
correlation_dimension  Grassberger-Procaccia and Takens-Theiler dimensions, saturation checked (nolds_sc.corrdim)
chaos01            Gottwald & Melbourne's 0-1 test for chaos, oversampling diagnosed (nolds_sc.zero_one)
sample_entropy, approximate_entropy, permutation_entropy   entropies in nats (nolds_sc.entropy)
hurst_rs, dfa      Hurst exponent (R/S, Anis-Lloyd-Peters) and DFA-1/2 with intervals (nolds_sc.fluctuation)
rqa, radius_for_rate   recurrence quantification (RR, DET, L, ...) from sparse neighbour lists (nolds_sc.recurrence)
denoise, noise_level   GHKSS locally projective and Schreiber's simple noise reduction (nolds_sc.noise_reduction)
datasets           seeded Hénon, logistic, Lorenz, Rössler and AR(1) generators
"""
#: public name -> the submodule that defines it; imported on first use (PEP 562), so that
#: `import nolds_sc` and the CLI's start-up load only what a command needs
_LAZY = {
    'delay_embed': 'embed',
    'embed_multivariate': 'embed',
    'nearest_neighbors': 'neighbors',
    'EstimateWarning': 'results',
    'LyapunovResult': 'results',
    'NoScalingRegionWarning': 'results',
    'autocorrelation': 'delay',
    'mutual_information': 'delay',
    'select_delay': 'delay',
    'cao': 'fnn',
    'false_nearest_neighbors': 'fnn',
    'select_dimension': 'fnn',
    'lyap_kantz': 'kantz',
    'lyap_consensus': 'consensus',
    'poincare_section': 'poincare',
    'return_map': 'poincare',
    'stroboscopic_section': 'poincare',
    'harmonics': 'spectrum',
    'power_spectrum': 'spectrum',
    'kaplan_yorke': 'spectrum_lyap',
    'lyap_spectrum': 'spectrum_lyap',
    'lyap_wolf': 'wolf',
    'lyap_rosenstein': 'rosenstein',
    'refit_rosenstein': 'rosenstein',
    'divergence_curve': 'divergence',
    'fit_divergence': 'divergence',
    'rosenstein_min_length': 'rosenstein',
    'kantz_min_length': 'kantz',
    'wolf_min_length': 'wolf',
    'spectrum_min_length': 'spectrum_lyap',
    'fnn_min_length': 'fnn',
    'choose_embedding': 'selection',
    'iaaft': 'surrogates',
    'prediction_error': 'surrogates',
    'surrogate_test': 'surrogates',
    'default_theiler': 'theiler',
    'space_time_separation': 'theiler',
    'correlation_dimension': 'corrdim',
    'chaos01': 'zero_one',
    'approximate_entropy': 'entropy',
    'permutation_entropy': 'entropy',
    'sample_entropy': 'entropy',
    'dfa': 'fluctuation',
    'hurst_rs': 'fluctuation',
    'radius_for_rate': 'recurrence',
    'rqa': 'recurrence',
    'denoise': 'noise_reduction',
    'noise_level': 'noise_reduction',
    'read_series': 'io',
    'TimeSeries': 'io',
}
_SUBMODULES = ('datasets',)

__version__ = "0.2.0"


def __getattr__(name):
    if name in _LAZY:
        from importlib import import_module

        value = getattr(import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    if name in _SUBMODULES:
        from importlib import import_module

        return import_module(f".{name}", __name__)
    raise AttributeError(f"module 'nolds_sc' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_LAZY) | set(_SUBMODULES))


__all__ = [
    "rqa",
    "radius_for_rate",
    "denoise",
    "noise_level",
    "read_series",
    "TimeSeries",
    "delay_embed",
    "embed_multivariate",
    "nearest_neighbors",
    "lyap_rosenstein",
    "lyap_kantz",
    "lyap_wolf",
    "lyap_spectrum",
    "lyap_consensus",
    "kaplan_yorke",
    "refit_rosenstein",
    "divergence_curve",
    "fit_divergence",
    "autocorrelation",
    "mutual_information",
    "select_delay",
    "false_nearest_neighbors",
    "cao",
    "select_dimension",
    "choose_embedding",
    "space_time_separation",
    "surrogate_test",
    "power_spectrum",
    "harmonics",
    "poincare_section",
    "stroboscopic_section",
    "return_map",
    "iaaft",
    "prediction_error",
    "rosenstein_min_length",
    "kantz_min_length",
    "wolf_min_length",
    "spectrum_min_length",
    "fnn_min_length",
    "correlation_dimension",
    "default_theiler",
    "datasets",
    "LyapunovResult",
    "EstimateWarning",
    "NoScalingRegionWarning",
    "chaos01",
    "sample_entropy",
    "approximate_entropy",
    "permutation_entropy",
    "hurst_rs",
    "dfa",
]
