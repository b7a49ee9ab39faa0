"""sim: simulator of the flexible slider-crank hit by an elastic sphere (model-spec.md).

Index
-----
SimParams, aluminum, steel, preset    parameter sets (sim.params)
simulate(params, *, t_end, dt_out, transient)   uniformly sampled record + impact log
write_csv(record, path)               plain CSV, first column t_s (the contract with nolds_sc)
lyapunov(params, ...)                 the model's own largest Lyapunov exponent (spec 5.5)
lyapunov_spectrum(params, k=...)     its leading k exponents and Kaplan-Yorke dimension

``sim`` imports no analysis of ``nolds_sc``; the CSV schema written by ``sim.write_csv`` is the
contract. Its only imports from there are the three standard-library-only modules both packages
share: ``nolds_sc.executor`` (the sweeps' executor), ``nolds_sc.atomic`` (the file writer) and
``nolds_sc.renames`` (the renamed names and their deprecation path).
"""
from .io import CSV_COLUMNS, write_csv
from .lyapunov import lyapunov
from .params import SimParams, aluminum, preset, steel, validate
from .results import GroundTruthResult, ImpactLog, LyapunovSpectrumResult, SimRecord
from .simulate import simulate
from .spectrum import kaplan_yorke, lyapunov_spectrum

__all__ = ["SimParams", "aluminum", "steel", "preset", "validate", "simulate", "write_csv",
           "lyapunov", "lyapunov_spectrum", "kaplan_yorke",
           "CSV_COLUMNS", "ImpactLog", "SimRecord", "GroundTruthResult",
           "LyapunovSpectrumResult"]
