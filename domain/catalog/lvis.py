"""The LVIS v1 vocabulary (``prompts/lvis_v1_categories.tsv``: id, name, text, tab-separated): the
:class:`LvisCategory` type and :func:`load_lvis`, cached on the file's resolved path and mtime
(:func:`file_sig`, which the catalog loader's cache uses too)."""
from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

from domain.catalog.fields import CatalogError
from domain.catalog.paths import DEFAULT_LVIS


@dataclass(frozen=True)
class LvisCategory:
    id: int
    name: str
    text: str


def file_sig(path: Path) -> tuple[str, int]:
    p = Path(path).expanduser().resolve()
    try:
        return str(p), p.stat().st_mtime_ns
    except OSError:
        return str(p), -1


@functools.lru_cache(maxsize=8)
def load_lvis_cached(path: str, _mtime: int) -> tuple[LvisCategory, ...]:
    p = Path(path)
    try:
        lines = p.read_text(encoding="utf-8").splitlines()
    except OSError as e:
        raise CatalogError(f"{p}: cannot read: {e}") from e
    if not lines or lines[0].split("\t") != ["id", "name", "text"]:
        raise CatalogError(f"{p}: line 1: expected header 'id\\tname\\ttext'")
    cats: list[LvisCategory] = []
    seen_ids: set[int] = set()
    seen_names: set[str] = set()
    for n, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        cols = line.split("\t")
        if len(cols) != 3 or not cols[0].isdigit() or not cols[1] or not cols[2]:
            raise CatalogError(f"{p}: line {n}: expected 'id<TAB>name<TAB>text', got {line!r}")
        cid, name, text = int(cols[0]), cols[1], cols[2]
        if cid in seen_ids or name in seen_names:
            raise CatalogError(f"{p}: line {n}: duplicate id or name ({cid}, {name!r})")
        seen_ids.add(cid)
        seen_names.add(name)
        cats.append(LvisCategory(id=cid, name=name, text=text))
    return tuple(cats)


def load_lvis(path: str | Path | None = None) -> tuple[LvisCategory, ...]:
    """The LVIS v1 vocabulary table (default ``prompts/lvis_v1_categories.tsv``)."""
    return load_lvis_cached(*file_sig(Path(path) if path is not None else DEFAULT_LVIS))
