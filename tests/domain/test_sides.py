"""The base/new rule (domain/catalog/sides.py): by hand on a made-up table, then on the shipped catalog."""
from __future__ import annotations

import pytest

from domain.catalog import LvisCategory, catalog_sides, category_sides, load_catalog

# a made-up LVIS table (name: train images); in the rule's order, ties by name:
# mug 100, knife 80, bowl 60, cup 60, fork 40, spoon 40, tongs 40, lid 30, pan 30, whisk 10, zester 5
COUNTS = {"knife": 80, "cup": 60, "bowl": 60, "spoon": 40, "fork": 40, "tongs": 40, "pan": 30, "lid": 30,
          "whisk": 10, "zester": 5, "mug": 100}
TABLE = [LvisCategory(i, n, n, c) for i, (n, c) in enumerate(COUNTS.items(), start=1)]
CATALOG = ["whisk", "pan", "spoon", "cup", "bowl", "knife", "cup"]  # six categories, one named twice


def test_rule_by_hand():
    sides = category_sides(CATALOG, TABLE, 0.7)
    # catalog in order: knife, bowl, cup, spoon, pan, whisk; 0.7 * 6 = 4.2 -> the first 4 are base
    assert [c.name for c in sides.catalog] == ["knife", "bowl", "cup", "spoon", "pan", "whisk"]
    assert sides.n_catalog_base == 4 and sides.cut.name == "spoon" and sides.cut.image_count == 40
    assert sides.base_catalog_categories == {"knife", "bowl", "cup", "spoon"}
    assert sides.new_catalog_categories == {"pan", "whisk"}
    # every table category up to spoon (place 5 of 0..10) is base: mug and fork though not in the catalog
    assert sides.n_base == 6
    assert {n: sides.side(n) for n in COUNTS} == {
        "mug": "base", "knife": "base", "bowl": "base", "cup": "base", "fork": "base", "spoon": "base",
        "tongs": "new", "lid": "new", "pan": "new", "whisk": "new", "zester": "new"}
    # bowl before cup and fork before spoon (equal counts, by name); tongs ties the cut's count but sorts
    # after spoon, so it is new
    assert [c.name for c in sides.order] == ["mug", "knife", "bowl", "cup", "fork", "spoon", "tongs", "lid",
                                             "pan", "whisk", "zester"]


def test_rounding_moves_the_cut():
    half_up = category_sides(CATALOG, TABLE, 0.75)  # 4.5 -> 5: pan is base, and tongs and lid before it
    assert half_up.cut.name == "pan" and half_up.n_base == 9
    assert [half_up.side(n) for n in ("tongs", "lid", "pan", "whisk")] == ["base", "base", "base", "new"]
    half = category_sides(CATALOG, TABLE, 0.5)  # 3: the cut is cup; fork (40) is now new
    assert half.cut.name == "cup" and half.side("fork") == "new" and half.side("bowl") == "base"
    none = category_sides(CATALOG, TABLE, 0.05)  # 0.3 -> 0: nothing is base
    assert none.cut is None and none.n_base == 0 and all(none.side(n) == "new" for n in COUNTS)


def test_rule_refuses_what_it_cannot_place():
    with pytest.raises(ValueError, match="lightsaber"):
        category_sides(["knife", "lightsaber"], TABLE, 0.7)
    with pytest.raises(ValueError, match="base_fraction"):
        category_sides(CATALOG, TABLE, 1.0)
    with pytest.raises(KeyError):
        category_sides(CATALOG, TABLE, 0.7).side("lightsaber")


def test_describe_names_the_rule_the_reference_and_the_cut():
    d = category_sides(CATALOG, TABLE, 0.7).describe()
    assert d["reference"] == "LVIS v1 train image counts" and "round_half_up" in d["rule"]
    assert d["cut"] == {"category_id": 4, "category": "spoon", "image_count": 40}
    assert d["catalog_categories"] == {"base": 4, "new": 2} and d["lvis_categories"] == {"base": 6, "new": 5}


def test_the_shipped_catalog_splits_120_52_between_39_and_37_train_images():
    sides = catalog_sides(0.7)
    assert len(sides.catalog) == len({o.lvis for o in load_catalog().objects.values()}) == 172
    assert (sides.n_catalog_base, len(sides.new_catalog_categories)) == (120, 52)  # 0.7 * 172 = 120.4
    # from the TSV by hand: eggbeater 39 is the least frequent base catalog category, flashlight 37 the
    # most frequent new one; no catalog category has 38
    assert (sides.cut.name, sides.cut.image_count) == ("eggbeater", 39)
    assert sides.catalog[120].name == "flashlight" and sides.catalog[120].image_count == 37
    for name in ("flashlight", "thermos_bottle", "racket", "wrench", "pliers", "steak_knife", "crowbar"):
        assert sides.side(name) == "new", name
    for name in ("tennis_racket", "knife", "apple", "mug", "teacup", "eggbeater"):
        assert sides.side(name) == "base", name
    # outside the catalog: 596 LVIS categories have more than 39 train images, so with eggbeater 597 are
    # base; seashell and mashed_potato (39, after eggbeater by name) and cornet (38) are new
    assert sides.n_base == 597
    assert [sides.side(n) for n in ("seashell", "mashed_potato", "cornet", "short_pants")] == ["new", "new", "new",
                                                                                                "base"]
    # a catalog of another base fraction keeps the order and moves the cut only
    assert catalog_sides(0.5).cut.image_count >= 39 and catalog_sides(0.5).n_catalog_base == 86
