"""Typed loader for the offline object catalog (``prompts/catalog.yaml``),
the material / colour / surface table (``prompts/materials.yaml``) and the
LVIS v1 vocabulary (``prompts/lvis_v1_categories.tsv``).

Only PyYAML and the standard library are used. One idea a module:

* :mod:`domain.catalog.paths`: where the three shipped files are (the defaults);
* :mod:`domain.catalog.fields`: :class:`CatalogError` and the field checks every parser shares;
* :mod:`domain.catalog.shapes`: part geometry, its conventions and :class:`Shape`;
* :mod:`domain.catalog.materials`: ``materials.yaml``, :class:`Material` and :class:`Surface`;
* :mod:`domain.catalog.objects`: ``catalog.yaml``, :class:`CatalogObject`, :class:`Part` and the
  colour rules the renderer follows;
* :mod:`domain.catalog.lvis`: the LVIS table, :class:`LvisCategory` and :func:`load_lvis`;
* :mod:`domain.catalog.loader`: :class:`Catalog` and :func:`load_catalog`, which joins the three;
* :mod:`domain.catalog.sides`: the base/new rule (:func:`catalog_sides`): a category's side from the
  catalog, a base fraction and LVIS's own train image counts, the same for every run.

This package re-exports the names the rest of the project imports.
"""
from __future__ import annotations

from domain.catalog.fields import CatalogError
from domain.catalog.loader import Catalog, load_catalog
from domain.catalog.lvis import LvisCategory, load_lvis
from domain.catalog.materials import MATERIAL_TEXTURES, SURFACE_TEXTURES, Material, Surface
from domain.catalog.objects import CatalogObject, Part
from domain.catalog.paths import PROMPTS_DIR
from domain.catalog.shapes import SHAPE_TYPES, Shape
from domain.catalog.sides import DEFAULT_BASE_FRACTION, Sides, catalog_sides, category_sides

__all__ = [
    "PROMPTS_DIR",
    "SHAPE_TYPES",
    "MATERIAL_TEXTURES",
    "SURFACE_TEXTURES",
    "CatalogError",
    "Shape",
    "Part",
    "CatalogObject",
    "Material",
    "Surface",
    "LvisCategory",
    "Catalog",
    "load_catalog",
    "load_lvis",
    "DEFAULT_BASE_FRACTION",
    "Sides",
    "catalog_sides",
    "category_sides",
]
