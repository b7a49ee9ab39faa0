"""The modules of nolds_sc and sim that the whole-package tests walk (doctests, documented
parameters, the result base): every module but the numba kernels and ``__main__``."""
from __future__ import annotations

import pkgutil


def package_modules(*packages) -> list[str]:
    """Sorted dotted names of the modules of `packages` (default: nolds_sc and sim)."""
    if not packages:
        import nolds_sc
        import sim

        packages = (nolds_sc, sim)
    return sorted(info.name for pkg in packages
                  for info in pkgutil.walk_packages(pkg.__path__, pkg.__name__ + ".")
                  if "._kernels" not in info.name and not info.name.endswith("__main__"))
