"""The :class:`Catalog` (objects, materials, colour words and surfaces, all immutable) and
:func:`load_catalog`, which parses and cross-checks the three files and caches the result on their
resolved paths and mtimes."""
from __future__ import annotations

import functools
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

from domain.catalog.fields import RGB
from domain.catalog.lvis import file_sig, load_lvis_cached
from domain.catalog.materials import Material, Surface, parse_materials
from domain.catalog.objects import CatalogObject, parse_catalog
from domain.catalog.paths import DEFAULT_CATALOG, DEFAULT_LVIS, DEFAULT_MATERIALS


@dataclass(frozen=True)
class Catalog:
    objects: Mapping[str, CatalogObject]
    materials: Mapping[str, Material]
    colors: Mapping[str, RGB]
    surfaces: tuple[Surface, ...]
    _surface_index: Mapping[str, Surface] = field(default_factory=lambda: MappingProxyType({}),
                                                 repr=False, compare=False)

    def get(self, key: str | None, default: CatalogObject | None = None) -> CatalogObject | None:
        """The object with this key, or ``default`` (None) when there is none."""
        if key is None:
            return default
        return self.objects.get(key, default)

    def __contains__(self, key: object) -> bool:
        return key in self.objects

    def __len__(self) -> int:
        return len(self.objects)

    def keys(self) -> tuple[str, ...]:
        return tuple(self.objects)

    @property
    def surface_phrases(self) -> tuple[str, ...]:
        return tuple(s.phrase for s in self.surfaces)

    def get_surface(self, phrase: str) -> Surface | None:
        if self._surface_index:
            return self._surface_index.get(phrase)
        for s in self.surfaces:
            if s.phrase == phrase:
                return s
        return None


@functools.lru_cache(maxsize=16)
def _load_catalog_cached(cpath: str, _cm: int, mpath: str, _mm: int, lpath: str, _lm: int) -> Catalog:
    materials, colors, surfaces = parse_materials(Path(mpath))
    lvis_names = frozenset(c.name for c in load_lvis_cached(lpath, _lm))
    objects = parse_catalog(Path(cpath), materials, colors, lvis_names)
    return Catalog(
        objects=MappingProxyType(objects),
        materials=MappingProxyType(materials),
        colors=MappingProxyType(colors),
        surfaces=surfaces,
        _surface_index=MappingProxyType({s.phrase: s for s in surfaces}),
    )


def load_catalog(catalog_path: str | Path | None = None,
                 materials_path: str | Path | None = None,
                 lvis_path: str | Path | None = None) -> Catalog:
    """Load and validate the catalog.  Defaults: ``prompts/catalog.yaml``,
    ``prompts/materials.yaml`` and ``prompts/lvis_v1_categories.tsv`` of this
    repository.  Results are cached on the resolved paths (and their mtimes),
    so repeated calls are cheap and return the same immutable object.

    Raises :class:`CatalogError` on any problem."""
    c = file_sig(Path(catalog_path) if catalog_path is not None else DEFAULT_CATALOG)
    m = file_sig(Path(materials_path) if materials_path is not None else DEFAULT_MATERIALS)
    lv = file_sig(Path(lvis_path) if lvis_path is not None else DEFAULT_LVIS)
    return _load_catalog_cached(*c, *m, *lv)
