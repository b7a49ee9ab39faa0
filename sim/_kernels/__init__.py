"""numba kernels of the simulator (private; no validation inside), one module per topic.

Index
-----
rhs(y, ...)              constrained equations of motion (index-1 DAE, multiplier eliminated)
project(y, ...)          position (Gauss-Newton) and M-orthogonal velocity projection
sphere_gap(...)          event function g = y_P - y_rod(x_P) - h_c for one sphere
impact(...)              generalized-impulse restitution map (Newton, optional Coulomb friction)
integrate(...)           DOP853 with dense output, event location and impacts, the whole loop

State y = (q[N], qdot[N], W_motor, W_damp): angles (rad), rates (rad/s), motor and damping work (J).
The DOP853 coefficients and the step-size controller are those of Hairer, Norsett & Wanner,
*Solving ODEs I* (as in scipy.integrate.DOP853, whose coefficient table is written out in tableau).

Size tag. The kernels that loop over the N coordinates take a last argument ``nt``, a tuple of N
zeros (``size_tag(N)``). Its length is part of its numba type, so N is a compile-time constant:
each N gets its own (cached) machine code with the short loops unrolled. With the pair loop and
the fused solves of ``rhs`` this made a DOP853 step 27 % cheaper (8.3 against 11.3 us, aluminium
at 30 rad/s, rtol 1e-8) with the same operations in the same order, so the trajectories are bit
for bit those of the run-time-N code (checked on 20 s records of three parameter sets).

Modules: layout (array indices, size_tag), tableau (the DOP853 coefficients, written out),
mechanics (rhs, project, sphere_gap), impact, events (dense output, event functions, the root
finder), integrate (the loop).
"""
from .events import _add_sphere  # noqa: F401 (used by sim.simulate's tests)
from .impact import impact
from .integrate import integrate
from .layout import *  # noqa: F401,F403
from .layout import LOG_NAMES, size_tag
from .mechanics import project, rhs, sphere_gap

__all__ = ["rhs", "project", "sphere_gap", "impact", "integrate", "size_tag", "LOG_NAMES"]
