"""The one base of every result dataclass: conversion, serialisation and a short repr, driven by
the fields' declared types.

Result       base class: __post_init__, to_dict, from_dict, __repr__, _repr_html_
EstimateWarning, NoScalingRegionWarning   the warnings the estimators emit (and record)

A result is a frozen, slotted, keyword-only dataclass whose fields are declared with one of
these types; the type says how the field is stored, written to JSON and read back:

    np.ndarray             a read-only float array (int or bool when the class names the field
                           in `_int_arrays` / `_bool_arrays`); NaN <-> null
    float                  NaN <-> null
    tuple[float, float]    two floats (an interval); NaN <-> null
    tuple[int, int] | None two ints (a fit range) or None
    tuple[str, ...]        a tuple of strings (warnings)
    tuple[dict, ...]       a tuple of dicts (rows: Kantz's radii, consensus members, peaks);
                           the keys named in `_row_floats` hold floats or float pairs
    tuple[AResult, ...]    a tuple of nested results (the correlation dimension's fits)
    dict                   a dict (params), copied
    AResult, AResult | None  a nested result, through its own to_dict / from_dict
    int, str, bool, X | None  as they are

Subclasses declare fields and, where needed, `_int_arrays`, `_bool_arrays`, `_row_floats`;
they write no __post_init__, to_dict or from_dict of their own unless a field needs more.
A field renamed since schema 1 (`nolds_sc.renames`) is named in `_renamed` (old -> new):
``result.old`` still reads the field (with a DeprecationWarning) and ``from_dict`` accepts the
old key; keys renamed inside a dict field (``params``, a ``fit`` dict) are named in
`_renamed_keys`, and ``from_dict`` renames them too.
"""
from __future__ import annotations

import dataclasses
import html
import math
from typing import Any

import numpy as np

__all__ = ["Result", "EstimateWarning", "NoScalingRegionWarning"]


class EstimateWarning(UserWarning):
    """An estimate was produced, but something about it needs the user's attention."""


class NoScalingRegionWarning(EstimateWarning):
    """The divergence curve has no region of exponential growth: no exponent can be read off it."""


def _readonly(arr, dtype=float) -> np.ndarray:
    a = np.array(arr, dtype=dtype, copy=True)
    a.setflags(write=False)
    return a


def _plain(value: Any) -> Any:
    """Convert numpy scalars/arrays and NaN to JSON-friendly Python values."""
    if isinstance(value, np.ndarray):
        return [_plain(v) for v in value.tolist()]
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (np.floating, float)):
        v = float(value)
        return v if math.isfinite(v) else None
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    if dataclasses.is_dataclass(value):
        return value.to_dict()
    return value


def _nan(v):
    return float("nan") if v is None else v


def _nan_deep(v):
    """None -> NaN inside nested lists (a float array read from JSON)."""
    if isinstance(v, (list, tuple)):
        return [_nan_deep(u) for u in v]
    return _nan(v)


#: Result classes by name, for the nested-result fields (filled by Result.__init_subclass__).
_REGISTRY: dict[str, type] = {}


def _kind(annotation: str) -> tuple[str, str | None, bool]:
    """(kind, nested class name or None, whether None is allowed) of a field from its
    annotation string."""
    a = annotation.replace(" ", "")
    optional = a.endswith("|None")
    core = a[:-5] if optional else a
    kinds = {"np.ndarray": "array", "float": "float", "tuple[float,float]": "pair",
             "tuple[int,int]": "int_pair", "tuple[str,...]": "strings", "tuple[dict,...]": "rows",
             "tuple": "rows", "dict": "dict"}
    if core in kinds:
        return kinds[core], None, optional
    if core.startswith("tuple[") and core.endswith(",...]") and core[6:7].isupper():
        return "results", core[6:-5], optional
    if core[:1].isupper() and core.isidentifier():
        return "result", core, optional
    return "plain", None, optional


class Result:
    """Base of the result dataclasses (see the module docstring for the field types)."""

    __slots__ = ()
    #: ndarray fields that hold integers / booleans (the others hold floats)
    _int_arrays: tuple[str, ...] = ()
    _bool_arrays: tuple[str, ...] = ()
    #: keys of the dicts in tuple[dict, ...] fields that hold a float or a list of floats
    _row_floats: tuple[str, ...] = ()
    #: old field name -> new (renamed since schema 1; see nolds_sc.renames)
    _renamed: dict[str, str] = {}
    #: dict field -> {old key -> new key} inside it (``params``, a ``fit`` dict); the names
    #: listed in ``params["auto"]`` are renamed with the keys
    _renamed_keys: dict[str, dict[str, str]] = {}

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        _REGISTRY[cls.__name__] = cls

    @classmethod
    def _kinds(cls):
        cached = cls.__dict__.get("_kinds_cache")
        if cached is None:
            cached = tuple((f.name, *_kind(str(f.type))) for f in dataclasses.fields(cls))
            type.__setattr__(cls, "_kinds_cache", cached)
        return cached

    def __post_init__(self):
        for name, kind, _, optional in self._kinds():
            v = getattr(self, name)
            if v is None and optional:
                continue
            if kind == "array":
                dtype = (int if name in self._int_arrays else
                         bool if name in self._bool_arrays else float)
                v = _readonly(v, dtype)
            elif kind == "pair":
                v = (float(v[0]), float(v[1]))
            elif kind == "int_pair":
                v = (int(v[0]), int(v[1]))
            elif kind == "strings":
                v = tuple(v)
            elif kind == "rows":
                v = tuple(dict(r) for r in v)
            elif kind == "results":
                v = tuple(v)
            elif kind == "dict":
                v = dict(v)
            else:
                continue
            object.__setattr__(self, name, v)

    def __getattr__(self, name):
        # only reached when normal lookup fails: an old (schema-1) name of a renamed field
        new = type(self)._renamed.get(name)
        if new is None:
            raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")
        from .renames import warn_renamed

        warn_renamed(f"{type(self).__name__}.{name}", new)
        return getattr(self, new)

    def to_dict(self) -> dict:
        """Plain Python types (lists, floats, None for NaN), ready for ``json.dumps``."""
        return {f.name: _plain(getattr(self, f.name)) for f in dataclasses.fields(self)}

    @classmethod
    def from_dict(cls, d: dict):
        """The result back from its ``to_dict()`` (or its JSON; schema-1 keys are read as the
        fields they were renamed to)."""
        d = dict(d)
        for old, new in cls._renamed.items():
            if old in d:
                value = d.pop(old)
                d.setdefault(new, value)
        for name, keys in cls._renamed_keys.items():
            inner = d.get(name)
            if isinstance(inner, dict):
                inner = dict(inner)
                for old, new in keys.items():
                    if old in inner:
                        value = inner.pop(old)
                        inner.setdefault(new, value)
                if isinstance(inner.get("auto"), list):
                    inner["auto"] = [keys.get(a, a) for a in inner["auto"]]
                d[name] = inner
        for name, kind, nested, optional in cls._kinds():
            if name not in d or (d[name] is None and optional):
                continue
            v = d[name]
            if kind == "float":
                v = _nan(v)
            elif kind == "pair":
                v = tuple(_nan(u) for u in v)
            elif kind == "array" and name not in cls._int_arrays + cls._bool_arrays:
                v = np.array(_nan_deep(v), float)
            elif kind == "rows":
                v = tuple({k: (_nan_deep(x) if k in cls._row_floats else x) for k, x in r.items()}
                          for r in v)
            elif kind == "int_pair":
                v = tuple(v)
            elif kind == "result":
                v = _REGISTRY[nested].from_dict(v)
            elif kind == "results":
                v = tuple(_REGISTRY[nested].from_dict(u) for u in v)
            d[name] = v
        return cls(**d)

    def __repr__(self) -> str:
        parts = []
        for f in dataclasses.fields(self):
            text = _short(f.name, getattr(self, f.name))
            if text is not None:
                parts.append(f"{f.name}={text}")
        return f"{type(self).__name__}({', '.join(parts)})"

    def _repr_html_(self) -> str:
        rows = "".join(f"<tr><th style='text-align:left'>{html.escape(f.name)}</th>"
                       f"<td style='text-align:left'>{html.escape(_short(f.name, getattr(self, f.name), 200) or '')}</td></tr>"
                       for f in dataclasses.fields(self))
        return f"<b>{type(self).__name__}</b><table>{rows}</table>"


def _short(name: str, v, width: int = 60) -> str | None:
    """A few characters for field `name` in a repr: arrays by shape, nested results by class,
    warnings by count, long texts cut; None for what would only clutter (empty tuples and
    dicts)."""
    if isinstance(v, np.ndarray):
        return f"array({'x'.join(map(str, v.shape))}, {v.dtype})"
    if isinstance(v, Result):
        return f"{type(v).__name__}(...)"
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, tuple) and len(v) == 2 and all(isinstance(u, float) for u in v):
        return f"({v[0]:.6g}, {v[1]:.6g})"
    if isinstance(v, (tuple, list, dict)):
        if not v:
            return None
        if name == "warnings":
            return f"<{len(v)} warning{'s' if len(v) != 1 else ''}>"
        text = repr(v)
        if len(text) <= width:
            return text
        return f"<{len(v)} {'keys' if isinstance(v, dict) else 'items'}>"
    text = repr(v)
    return text if len(text) <= width else text[: width - 3] + "..."
