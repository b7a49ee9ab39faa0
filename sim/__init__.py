"""sim: simulator of the flexible slider-crank hit by an elastic sphere (filled by a later issue).

``sim`` never imports ``nolds_sc``; the CSV schema written by ``sim.write_csv`` is the contract.
"""
