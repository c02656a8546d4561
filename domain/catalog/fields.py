"""The error type and the field checks that the parsers of every catalog file share.

:class:`CatalogError` is the one exception the loaders raise; :class:`Ctx` builds its messages
(``FILE: object 'KEY': field 'FIELD': problem``). The ``as_*`` functions check one field's value and
return it converted (a float, a pair of floats, an ``RGB`` triple, a stripped string or a tuple of
them); :func:`check_keys` checks a mapping's field names; :func:`read_yaml` reads a YAML file with
libyaml's safe loader where PyYAML has it.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Mapping

import yaml


class CatalogError(ValueError):
    """A catalog / materials / LVIS file is malformed.  The message names the
    file, the object key (where there is one) and the field."""


RGB = tuple[int, int, int]


class Ctx:
    """Builds error messages: ``FILE: object 'KEY': field 'FIELD': problem``."""

    def __init__(self, file: Path, key: str | None = None, prefix: str = ""):
        self.file = file
        self.key = key
        self.prefix = prefix

    def sub(self, name: str) -> "Ctx":
        return Ctx(self.file, self.key, f"{self.prefix}.{name}" if self.prefix else name)

    def with_key(self, key: str | None) -> "Ctx":
        return Ctx(self.file, key, "")

    def error(self, problem: str, fld: str | None = None) -> CatalogError:
        where = [str(self.file)]
        if self.key is not None:
            where.append(f"object '{self.key}'")
        f = ".".join(x for x in (self.prefix, fld) if x)
        if f:
            where.append(f"field '{f}'")
        return CatalogError(": ".join(where) + ": " + problem)


def _is_num(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def as_num(ctx: Ctx, v: Any, fld: str, *, positive: bool = False, nonneg: bool = False) -> float:
    if not _is_num(v):
        raise ctx.error(f"expected a number, got {v!r}", fld)
    if positive and v <= 0:
        raise ctx.error(f"must be > 0, got {v!r}", fld)
    if nonneg and v < 0:
        raise ctx.error(f"must be >= 0, got {v!r}", fld)
    return float(v)


def as_pair(ctx: Ctx, v: Any, fld: str, *, positive: bool = False) -> tuple[float, float]:
    if not isinstance(v, (list, tuple)) or len(v) != 2 or not all(_is_num(x) for x in v):
        raise ctx.error(f"expected [number, number], got {v!r}", fld)
    if positive and not all(x > 0 for x in v):
        raise ctx.error(f"values must be > 0, got {v!r}", fld)
    return (float(v[0]), float(v[1]))


def as_rgb(ctx: Ctx, v: Any, fld: str) -> RGB:
    if (not isinstance(v, (list, tuple)) or len(v) != 3
            or not all(isinstance(x, int) and not isinstance(x, bool) and 0 <= x <= 255 for x in v)):
        raise ctx.error(f"expected [r, g, b] with integers 0..255, got {v!r}", fld)
    return (int(v[0]), int(v[1]), int(v[2]))


def as_str(ctx: Ctx, v: Any, fld: str) -> str:
    if not isinstance(v, str) or not v.strip():
        raise ctx.error(f"expected a non-empty string, got {v!r}", fld)
    return v.strip()


def as_str_list(ctx: Ctx, v: Any, fld: str, *, min_len: int = 0) -> tuple[str, ...]:
    if not isinstance(v, list) or not all(isinstance(x, str) and x.strip() for x in v):
        raise ctx.error(f"expected a list of strings, got {v!r}", fld)
    if len(v) < min_len:
        raise ctx.error(f"needs at least {min_len} entries, got {len(v)}", fld)
    out = tuple(x.strip() for x in v)
    if len(set(out)) != len(out):
        raise ctx.error(f"duplicate entries in {list(out)!r}", fld)
    return out


def check_keys(ctx: Ctx, d: Mapping, allowed: set[str], required: set[str], what: str) -> None:
    for k in d:
        if k not in allowed:
            raise ctx.error(f"unknown field in {what} (allowed: {sorted(allowed)})", str(k))
    for k in required:
        if k not in d:
            raise ctx.error(f"missing required field in {what}", k)


def read_yaml(path: Path) -> Any:
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise CatalogError(f"{path}: cannot read: {e}") from e
    try:
        return yaml.load(text, Loader=_YAML_LOADER)
    except yaml.YAMLError as e:
        raise CatalogError(f"{path}: invalid YAML: {e}") from e


# libyaml's safe loader when PyYAML has it (10x faster on the 4,000-line catalog); the same documents
_YAML_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
