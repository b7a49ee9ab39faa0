"""Every public function's docstring documents its parameters (issue #17 item 7).

For every module of nolds_sc and sim (the numba kernels and ``__main__`` aside), every function
that the module's ``__all__`` names and that the module itself defines must document each
parameter of its signature (``self`` and ``*args`` / ``**kwargs`` aside). "Documented" follows
the house style:

- a docstring with a numpydoc ``Parameters`` section (or ``Other Parameters``) must have an entry
  for the parameter there: a line at the section's indentation ``name : type``, ``name1, name2 :
  type`` or a bare ``name``; a mention elsewhere in the docstring does not count;
- a short docstring without such a section (a helper described in a sentence or two) must name
  the parameter as a word of its text (`name` in backticks or plainly); a word that is an
  attribute (``obj.name``), or that occurs only in a doctest example or an Examples section,
  does not count.

A failure names the module, and each function with the parameters it leaves out.
"""
from __future__ import annotations

import importlib
import inspect
import re

import pytest

from tests.package_modules import package_modules

#: the numpydoc sections whose entries document parameters
PARAMETER_SECTIONS = ("Parameters", "Other Parameters")
#: an entry line of such a section: one name or several separated by commas, then optionally
#: " : type" (the names may carry the * of *args / **kwargs)
ENTRY = re.compile(r"^(?P<names>\*{0,2}\w+(?:\s*,\s*\*{0,2}\w+)*)\s*(?::.*)?$")
SKIPPED_KINDS = (inspect.Parameter.VAR_POSITIONAL, inspect.Parameter.VAR_KEYWORD)


MODULES = package_modules()


def _sections(doc: str) -> dict[str, list[str]]:
    """The numpydoc sections of a cleaned docstring: header -> its lines (the text before the
    first header under ""). A header is a line followed by a line of dashes."""
    lines = doc.splitlines()
    sections: dict[str, list[str]] = {"": []}
    current, i = "", 0
    while i < len(lines):
        if (i + 1 < len(lines) and lines[i].strip()
                and re.fullmatch(r"\s*-{3,}\s*", lines[i + 1])):
            current = lines[i].strip()
            sections.setdefault(current, [])
            i += 2
            continue
        sections[current].append(lines[i])
        i += 1
    return sections


def _entries(lines: list[str]) -> set[str]:
    """The names a Parameters section documents: those of its entry lines (the lines at the
    section's own indentation; the descriptions are indented below them)."""
    body = [line for line in lines if line.strip()]
    if not body:
        return set()
    indent = min(len(line) - len(line.lstrip()) for line in body)
    names = set()
    for line in body:
        if len(line) - len(line.lstrip()) == indent:
            match = ENTRY.match(line.strip())
            if match:
                names.update(n.strip().lstrip("*") for n in match["names"].split(","))
    return names


def _prose(sections: dict[str, list[str]]) -> str:
    """The text of a docstring without its Examples section and its doctest lines."""
    return "\n".join(line for header, lines in sections.items() if header != "Examples"
                     for line in lines if not line.lstrip().startswith((">>>", "...")))


def missing_parameters(func) -> list[str]:
    """The parameters of `func` that its docstring does not document (by the rule above)."""
    doc = inspect.cleandoc(func.__doc__ or "")
    sections = _sections(doc)
    params = [p.name for p in inspect.signature(func).parameters.values()
              if p.name != "self" and p.kind not in SKIPPED_KINDS]
    if any(s in sections for s in PARAMETER_SECTIONS):
        documented = set().union(*(_entries(sections[s]) for s in PARAMETER_SECTIONS
                                   if s in sections))
        return [p for p in params if p not in documented]
    prose = _prose(sections)
    # a whole word, not the attribute of something (``result.curve`` is not `curve`; ``1..n`` is n)
    return [p for p in params
            if not re.search(r"(?<!\w)(?<!\w\.)" + re.escape(p) + r"(?!\w)", prose)]


def public_functions(module):
    for name in getattr(module, "__all__", ()):
        obj = getattr(module, name, None)
        if inspect.isfunction(obj) and obj.__module__ == module.__name__:
            yield name, obj


def test_the_functions_are_found():
    found = sum(len(list(public_functions(importlib.import_module(m)))) for m in MODULES)
    assert found >= 150


def test_the_rule():
    def sectioned(x, dim, tau, *args, metric="euclidean", **kwargs):
        """Something of `x`, `metric` and tau.

        Parameters
        ----------
        x : array_like
            The series; `dim` is used too.
        dim, tau : int
        """

    def short(points, k, theiler, n, code):
        """The k nearest neighbours of `points`, |i - j| > theiler excluded, for 1..n.

        >>> short(points, k, theiler, n, code)
        """

    def dotted(curve):
        """A plot of result.curve."""

    assert missing_parameters(sectioned) == ["metric"]
    assert missing_parameters(short) == ["code"]
    assert missing_parameters(dotted) == ["curve"]


@pytest.mark.parametrize("name", MODULES)
def test_parameters_are_documented(name):
    module = importlib.import_module(name)
    bad = {f"{name}.{fname}": missing for fname, func in public_functions(module)
           if (missing := missing_parameters(func))}
    assert not bad, "parameters missing from the docstrings:\n" + "\n".join(
        f"  {where}: {', '.join(missing)}" for where, missing in bad.items())
