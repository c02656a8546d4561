import pytest

from domain.catalog import LvisCategory, category_sides
from stages.split import SplitConfig, category_table, run_frequency_sides, sample_split


def _run_sides(counts, fraction):
    return {c: side for c, (_, side) in run_frequency_sides(counts, fraction).items()}


# the run's own ranking is reported for information only (the split's sides are domain/catalog/sides.py's)
def test_run_ranking_puts_its_seventy_percent_most_frequent_on_base():
    counts = {f"c{i:02d}": 100 - i for i in range(10)}  # c00 most frequent
    sides = _run_sides(counts, 0.7)
    assert [c for c in sorted(sides) if sides[c] == "base"] == [f"c{i:02d}" for i in range(7)]
    assert sum(s == "new" for s in sides.values()) == 3
    assert run_frequency_sides(counts, 0.7)["c09"] == (9, "new")


def test_run_ranking_ties_break_by_name_and_half_rounds_up():
    assert _run_sides({"a": 5, "b": 3, "c": 3, "d": 1}, 0.7) == {"a": "base", "b": "base", "c": "base", "d": "new"}
    assert _run_sides({"z": 2, "y": 2, "x": 2}, 0.5) == {"x": "base", "y": "base", "z": "new"}  # 1.5 -> 2
    assert _run_sides({"only": 1}, 0.7) == {"only": "base"}
    assert _run_sides({}, 0.7) == {}


def test_category_table_lists_the_catalog_and_the_run_with_the_rule_and_the_run_ranking():
    # LVIS table: mug 100, knife 80, cup 60, spoon 40, pan 30, lid 20; catalog knife, cup, spoon, pan
    table = [LvisCategory(i, n, n, c) for i, (n, c) in
             enumerate([("knife", 80), ("cup", 60), ("spoon", 40), ("pan", 30), ("lid", 20), ("mug", 100)], start=1)]
    sides = category_sides(["knife", "cup", "spoon", "pan"], table, 0.5)  # 2 of 4 base: knife, cup; cut cup
    # this run: pan most frequent, then spoon, knife; mug (not in the catalog: an LLM's free-text object) once;
    # cup never drawn; lid never drawn and not in the catalog, so not listed
    out = category_table(sides, {"pan": 9, "spoon": 7, "knife": 3, "mug": 1})
    assert out["reference"] == "LVIS v1 train image counts" and out["base_fraction"] == 0.5
    assert out["cut"] == {"category_id": 2, "category": "cup", "image_count": 60}
    assert out["image_rule"].startswith("an image is base iff all its objects")
    rows = {c["category"]: c for c in out["categories"]}
    assert [c["category"] for c in out["categories"]] == ["mug", "knife", "cup", "spoon", "pan"]  # the rule's order
    assert {n: r["side"] for n, r in rows.items()} == {"mug": "base", "knife": "base", "cup": "base",
                                                       "spoon": "new", "pan": "new"}
    assert rows["mug"] == {"category_id": 6, "category": "mug", "image_count": 100, "lvis_rank": 0, "catalog": False,
                           "side": "base", "objects": 1, "run_rank": 3, "run_side": "new"}
    # the run's ranking over the 4 counted categories: pan, spoon base (round_half_up(2.0) = 2), knife, mug new
    assert [(rows[n]["run_rank"], rows[n]["run_side"]) for n in ("pan", "spoon", "knife", "mug")] == [
        (0, "base"), (1, "base"), (2, "new"), (3, "new")]
    assert rows["cup"]["objects"] == 0 and rows["cup"]["run_side"] is None
    assert out["run_frequency"]["categories"] == 4
    assert out["run_frequency"]["disagreeing"] == ["mug", "knife", "spoon", "pan"]  # every counted one
    assert out["run_frequency"]["disagree"] == 4


def test_leakage_rule():
    assert sample_split(["base", "base"]) == "base"
    assert sample_split(["base", "new"]) == "new"
    assert sample_split(["new"]) == "new"


def test_config_range():
    with pytest.raises(ValueError, match="base_fraction"):
        SplitConfig(base_fraction=1.0)


@pytest.mark.slow
def test_free_text_names_match_lvis_by_embedding_or_are_unmatched():
    from stages.split import LvisMatcher

    m = LvisMatcher(threshold=0.6)
    assert m.match({"key": "knife", "name": "whatever"})[1:3] == ("knife", "catalog")
    cid, name, how, score = m.match({"key": None, "name": "coffee mug"})
    assert (name, how) == ("mug", "embedding") and score >= 0.6
    assert m.match({"key": None, "name": "xqzv plorbt"}) is None
    assert "nearest LVIS name" in m.explain({"name": "xqzv plorbt"})
