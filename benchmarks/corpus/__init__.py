"""Validation corpus: published chaotic flows and maps, their reference exponents computed from
their equations, and records made from them as a user would record them.

systems.py    System, all_systems(): equations (flows.py, maps.py), time scales, records
reference.py  Benettin/QR reference spectra from the equations, with a convergence check
evaluate.py   the estimators run on the records, as `nolds-sc lyap` runs them
page.py       docs/validation.md from the results: tables, calibration, what moved
reference.json  the stored reference of every system (regenerate: bench_corpus.py reference)

Only the dysts flows at even 0-based positions of the alphabetically sorted names are used; the
odd positions are held out for an independent check (issue #14).
"""
