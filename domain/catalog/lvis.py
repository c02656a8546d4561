"""The LVIS v1 vocabulary (``prompts/lvis_v1_categories.tsv``: id, name, text, image_count,
tab-separated): the :class:`LvisCategory` type and :func:`load_lvis`, cached on the file's resolved path
and mtime (:func:`file_sig`, which the catalog loader's cache uses too). Where the names and counts come
from: ``prompts/ATTRIBUTION.md``."""
from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

from domain.catalog.fields import CatalogError
from domain.catalog.paths import DEFAULT_LVIS

COLUMNS = ("id", "name", "text", "image_count")


@dataclass(frozen=True)
class LvisCategory:
    id: int  # the LVIS v1 category id, 1..1203
    name: str  # as LVIS spells it, e.g. "bow_(weapon)"
    text: str  # readable, for text embedding: "bow (weapon)"
    image_count: int  # LVIS v1 train images that hold the category (>= 1): the reference of the base/new rule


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
    if not lines or lines[0].split("\t") != list(COLUMNS):
        raise CatalogError(f"{p}: line 1: expected header {'<TAB>'.join(COLUMNS)!r}")
    cats: list[LvisCategory] = []
    seen_ids: set[int] = set()
    seen_names: set[str] = set()
    for n, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        cols = line.split("\t")
        if (len(cols) != len(COLUMNS) or not cols[0].isdigit() or not cols[1] or not cols[2]
                or not cols[3].isdigit() or int(cols[3]) < 1):
            raise CatalogError(f"{p}: line {n}: expected {'<TAB>'.join(COLUMNS)!r} (image_count >= 1), got {line!r}")
        cid, name, text, image_count = int(cols[0]), cols[1], cols[2], int(cols[3])
        if cid in seen_ids or name in seen_names:
            raise CatalogError(f"{p}: line {n}: duplicate id or name ({cid}, {name!r})")
        seen_ids.add(cid)
        seen_names.add(name)
        cats.append(LvisCategory(id=cid, name=name, text=text, image_count=image_count))
    return tuple(cats)


def load_lvis(path: str | Path | None = None) -> tuple[LvisCategory, ...]:
    """The LVIS v1 vocabulary table (default ``prompts/lvis_v1_categories.tsv``)."""
    return load_lvis_cached(*file_sig(Path(path) if path is not None else DEFAULT_LVIS))
