"""Base and new categories: a property of the category, fixed before any run.

The paper (Sec. 5.1) puts the 70% most frequent categories on the *base* side and the rest on the *new*
side. Ranked by a run's own object counts, a category's side would move with the seed, the scene backend
and the number of scenes; here the frequencies are a reference no run changes, **LVIS v1's own training
image counts** (``image_count`` of ``prompts/lvis_v1_categories.tsv``, see ``prompts/ATTRIBUTION.md``):

1. order every LVIS v1 category by (image_count descending, name ascending; names compare by code point);
2. take the catalog's categories (the LVIS categories of ``prompts/catalog.yaml``'s objects) in that
   order; the first ``round_half_up(base_fraction * n)`` of the ``n`` are base;
3. every LVIS category at or before the last base catalog category in the order of step 1 (the *cut*)
   is base, every one after it is new.

So the side of any LVIS category, a template object's or one an LLM's free-text name maps to, is decided
by the catalog, ``base_fraction`` and the LVIS counts alone: the same for every run, seed and backend.
The split stage and the template scenes backend both call :func:`catalog_sides`.
"""
from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

from domain.catalog.loader import Catalog, load_catalog
from domain.catalog.lvis import LvisCategory, load_lvis

DEFAULT_BASE_FRACTION = 0.7  # the paper's 70/30 (split.base_fraction)
REFERENCE = "LVIS v1 train image counts"
RULE = ("order every LVIS v1 category by LVIS v1 train image count (descending), ties by name (ascending); "
        "of the catalog's categories in that order the first round_half_up(base_fraction * n) are base; every "
        "LVIS category at or before the last base catalog category in that order is base, every one after it new")


def reference_order(lvis: Iterable[LvisCategory]) -> tuple[LvisCategory, ...]:
    """Every category of the table, most train images first; equal counts by name."""
    return tuple(sorted(lvis, key=lambda c: (-c.image_count, c.name)))


def round_half_up(x: float) -> int:
    return math.floor(x + 0.5)


@dataclass(frozen=True)
class Sides:
    """The sides the rule gives. ``order`` is every LVIS category in the reference order, the first
    ``n_base`` of it base (``ranks``: each name's place in it). ``catalog`` holds the catalog's categories
    in the same order, the first ``n_catalog_base`` of them base; ``cut`` is the last base catalog
    category (None when none is base)."""

    base_fraction: float
    order: tuple[LvisCategory, ...]
    catalog: tuple[LvisCategory, ...]
    n_catalog_base: int
    n_base: int
    ranks: dict[str, int] = field(repr=False, compare=False)  # name -> place in ``order`` (read only)

    @property
    def cut(self) -> LvisCategory | None:
        return self.catalog[self.n_catalog_base - 1] if self.n_catalog_base else None

    def side(self, name: str) -> str:
        """``"base"`` or ``"new"`` for an LVIS category name (KeyError for a name not in the table)."""
        return "base" if self.ranks[name] < self.n_base else "new"

    @property
    def new_catalog_categories(self) -> frozenset[str]:
        return frozenset(c.name for c in self.catalog[self.n_catalog_base:])

    @property
    def base_catalog_categories(self) -> frozenset[str]:
        return frozenset(c.name for c in self.catalog[:self.n_catalog_base])

    def describe(self) -> dict[str, Any]:
        """What made the split, as JSON-ready data: rule, reference, base_fraction, the cut and the sizes."""
        cut = self.cut
        return {
            "rule": RULE,
            "reference": REFERENCE,
            "base_fraction": self.base_fraction,
            "cut": None if cut is None else {"category_id": cut.id, "category": cut.name,
                                             "image_count": cut.image_count},
            "catalog_categories": {"base": self.n_catalog_base, "new": len(self.catalog) - self.n_catalog_base},
            "lvis_categories": {"base": self.n_base, "new": len(self.order) - self.n_base},
        }


def category_sides(catalog_categories: Iterable[str], lvis: Sequence[LvisCategory], base_fraction: float) -> Sides:
    """The rule (module docstring) for these catalog category names over this LVIS table."""
    if not 0.0 < base_fraction < 1.0:
        raise ValueError(f"base_fraction must be in (0, 1), got {base_fraction}")
    order = reference_order(lvis)
    rank = {c.name: r for r, c in enumerate(order)}
    names = set(catalog_categories)
    unknown = sorted(names - rank.keys())
    if unknown:
        raise ValueError(f"catalog categories not in the LVIS table: {', '.join(unknown)}")
    catalog = tuple(sorted((order[rank[n]] for n in names), key=lambda c: rank[c.name]))
    n_catalog_base = round_half_up(base_fraction * len(catalog))
    n_base = rank[catalog[n_catalog_base - 1].name] + 1 if n_catalog_base else 0
    return Sides(base_fraction, order, catalog, n_catalog_base, n_base, rank)


def catalog_sides(base_fraction: float = DEFAULT_BASE_FRACTION, catalog: Catalog | None = None,
                  lvis: Sequence[LvisCategory] | None = None) -> Sides:
    """The rule for a catalog (default: the shipped one) over the LVIS table (default: the shipped one)."""
    catalog = catalog if catalog is not None else load_catalog()
    lvis = lvis if lvis is not None else load_lvis()
    return category_sides((o.lvis for o in catalog.objects.values()), lvis, base_fraction)
