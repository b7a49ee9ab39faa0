"""Names that changed, and the deprecation path that keeps the old ones working for a while.

One name per idea (#17 item 6): in schema 1 (the JSON envelope of version 0.1) a few names
meant two or more things (``n_points``: reference points, evolution steps and points of a
set; ``statistic``: how a curve averages its pairs and a surrogate test's statistic) or
said something else than what they count (``FitInfo.range`` shadowed a builtin;
``sim.lyapunov(revolutions=)`` counts renormalisations, one per impact, not revolutions).
Schema 2 renames them; `RENAMED` lists every change, and ``docs/units.md`` shows it.

How the old names still work (each use warns with a `DeprecationWarning` that names the new
one; they will be removed in a later schema):

- keyword arguments: functions decorated with `renamed_keywords` accept the old keyword;
- result attributes: ``result.old`` reads ``result.new`` (`nolds_sc._results_base.Result`
  looks names up in its class's ``_renamed``);
- results read back from JSON: ``from_dict`` accepts a schema-1 dictionary (old keys, without
  a warning: it is data written by an earlier version, not code to change);
- command-line options: the old option is accepted (hidden from ``--help``) with a note on
  stderr (`deprecated_option`).

Standard library only: ``sim`` imports it too (with ``nolds_sc.executor`` and
``nolds_sc.atomic``).
"""
from __future__ import annotations

import argparse
import functools
import sys
import warnings

__all__ = ["RENAMED", "Rename", "SCHEMA", "take_renamed", "renamed_keywords", "warn_renamed",
           "deprecated_option"]

#: The JSON envelope's schema (``nolds-sc ... --json``): 2 since the renames below.
SCHEMA = 2


class Rename(tuple):
    """(old, new, where, why) of one renamed name."""

    __slots__ = ()

    def __new__(cls, old: str, new: str, where: str, why: str):
        return super().__new__(cls, (old, new, where, why))

    old = property(lambda self: self[0])
    new = property(lambda self: self[1])
    where = property(lambda self: self[2])
    why = property(lambda self: self[3])


#: Every rename of schema 2, in the order of docs/units.md.
RENAMED: tuple[Rename, ...] = (
    Rename("range", "fit_range", "FitInfo, CorrelationFit",
           "the same name as the fit_range argument that sets it; `range` shadowed a builtin"),
    Rename("n_points", "n_references", "LyapunovResult (Rosenstein, Kantz)",
           "reference points whose neighbours were followed (Kantz's by_radius rows already "
           "said n_references)"),
    Rename("n_ref", "n_references", "correlation_dimension(), CorrelationDimensionResult, "
           "nolds-sc corrdim --n-ref", "the same idea"),
    Rename("n_refs", "n_references", "lyap_kantz(), its params", "the same idea"),
    Rename("n_points", "n_samples", "CorrelationDimensionResult",
           "the samples of the series, as every other result calls them"),
    Rename("n_candidates", "n_neighbors", "lyap_wolf(), its params",
           "the k nearest points searched, as lyap_spectrum's and surrogates' n_neighbors"),
    Rename("n_points", "n_evolutions", "WolfResult, SpectrumResult",
           "evolution steps of the run (renormalisations / QR steps), not points"),
    Rename("window", "embedding_window", "divergence.classify_curve()",
           "`window` meant three things: this, the fit window's slopes and a spectrum's taper"),
    Rename("window", "window_slopes", "fit.combine_interval()",
           "the slopes of the fit-window sensitivity, as FitInfo.window_slopes"),
    Rename("statistic", "aggregate", "lyap_rosenstein(), DivergenceCurve, params, "
           "--statistic", "how ln d(k) is aggregated over the pairs (mean, median; Wolf's sum); "
           "a surrogate test's `statistic` is the quantity it compares"),
    Rename("seed", "random_state", "sim.lyapunov(), sim.lyapunov_spectrum(), SweepSettings, "
           "sc-sim --seed, nolds-sc chaos01 --seed",
           "the name of every other random argument of the package"),
    Rename("revolutions", "renormalisations", "sim.lyapunov(), sim.lyapunov_spectrum(), "
           "SweepSettings, sc-sim --revolutions",
           "it counts renormalisations (one per impact), not crank revolutions"),
    Rename("min_revolutions", "min_renormalisations", "sim.lyapunov(), SweepSettings, "
           "sc-sim --min-revolutions", "as renormalisations"),
)


def warn_renamed(old: str, new: str, *, stacklevel: int = 3) -> None:
    """Warn (DeprecationWarning) that `old` is now called `new`, `stacklevel` frames up (3:
    the caller of the function that calls this)."""
    warnings.warn(f"{old!r} is now called {new!r}; the old name still works but will be "
                  "removed (see docs/units.md)", DeprecationWarning, stacklevel=stacklevel)


def take_renamed(fn: str, deprecated: dict, renames: dict[str, str], **given):
    """The values of renamed arguments of the function named `fn`, which takes its old names
    in ``**deprecated`` (an estimator whose own warnings carry a fixed stacklevel, which a
    wrapper's extra frame would shift). `renames` maps old names to new; `given` maps each new
    name to ``(value, default)``; an old keyword in `deprecated` replaces the default with a
    DeprecationWarning. Returns the new names' values, in `given`'s order (one value alone if
    there is one). TypeError for an unknown keyword, or for an old name given with the new one
    set to another value than its default (the new one given at its default value cannot be
    told from not given: the old one's value is taken)."""
    out = {}
    for new, (value, default) in given.items():
        olds = [o for o, n in renames.items() if n == new and o in deprecated]
        for old in olds:
            if value is not default and value != default:
                raise TypeError(f"{fn}() got both {old!r} and {new!r}; {old!r} is the old name "
                                f"of {new!r}, give only {new!r}")
            warn_renamed(old, new, stacklevel=4)
            value = deprecated.pop(old)
        out[new] = value
    if deprecated:
        raise TypeError(f"{fn}() got an unexpected keyword argument {next(iter(deprecated))!r}")
    values = tuple(out.values())
    return values[0] if len(values) == 1 else values


def renamed_keywords(*, formerly_positional: tuple[str, ...] = (), **old_to_new: str):
    """Decorator: the function also accepts each old keyword, with a DeprecationWarning, as
    the new one; both at once is a TypeError. `formerly_positional` names the keyword-only
    parameters that schema 1 took by position after the data: given by position, they are
    still taken, with a DeprecationWarning. For functions that emit no warnings of their own
    (the wrapper adds a frame; see `take_renamed` for those that do). `old_to_new` maps each
    old keyword to its new name."""
    def decorate(fn):
        @functools.wraps(fn)
        def wrapper(*args, **kwargs):
            if len(args) > 1 and formerly_positional:
                extra, args = args[1:], args[:1]
                if len(extra) > len(formerly_positional):
                    raise TypeError(f"{fn.__name__}() takes 1 positional argument (the data) "
                                    f"but {len(extra) + 1} were given")
                for name, value in zip(formerly_positional, extra):
                    if name in kwargs:
                        raise TypeError(f"{fn.__name__}() got multiple values for {name!r}")
                    warnings.warn(f"{fn.__name__}(): pass {name!r} by keyword ({name}=...); "
                                  "by position it still works but will be removed",
                                  DeprecationWarning, stacklevel=2)
                    kwargs[name] = value
            for old, new in old_to_new.items():
                if old in kwargs:
                    if new in kwargs:
                        raise TypeError(f"{fn.__name__}() got both {old!r} and {new!r}; "
                                        f"{old!r} is the old name of {new!r}, give only {new!r}")
                    warn_renamed(old, new)
                    kwargs[new] = kwargs.pop(old)
            return fn(*args, **kwargs)

        wrapper.__renamed__ = dict(old_to_new)
        return wrapper

    return decorate


class _DeprecatedOption(argparse.Action):
    def __init__(self, option_strings, dest, new_option=None, **kwargs):
        self.new_option = new_option
        super().__init__(option_strings, dest, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None):
        current, default = getattr(namespace, self.dest, None), parser.get_default(self.dest)
        if current is not None and current != default and current != values:
            parser.error(f"{option_string} is the old name of {self.new_option}; give only "
                         f"{self.new_option}")
        print(f"{parser.prog}: note: {option_string} is now called {self.new_option}; the "
              "old name still works but will be removed", file=sys.stderr)
        setattr(namespace, self.dest, values)


def deprecated_option(parser, old: str, new: str, **kwargs) -> None:
    """Add `old` to `parser` as a hidden alias of the option `new` (same destination, same
    `type`/`choices` given in kwargs); using it prints a note on stderr, and giving it after
    `new` set to another value is a usage error (as take_renamed: `new` at its default, or
    given after `old`, cannot be told apart from the alias alone)."""
    dest = new.lstrip("-").replace("-", "_")
    parser.add_argument(old, dest=dest, action=_DeprecatedOption, new_option=new,
                        help=argparse.SUPPRESS, default=argparse.SUPPRESS, **kwargs)
