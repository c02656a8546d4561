import pytest

from stages.split import SplitConfig, assign_sides, sample_split


def test_seventy_percent_most_frequent_are_base():
    counts = {f"c{i:02d}": 100 - i for i in range(10)}  # c00 most frequent
    sides = assign_sides(counts, 0.7)
    assert [c for c in sorted(sides) if sides[c] == "base"] == [f"c{i:02d}" for i in range(7)]
    assert sum(s == "new" for s in sides.values()) == 3


def test_ties_break_by_name_and_half_rounds_up():
    assert assign_sides({"a": 5, "b": 3, "c": 3, "d": 1}, 0.7) == {"a": "base", "b": "base", "c": "base", "d": "new"}
    assert assign_sides({"z": 2, "y": 2, "x": 2}, 0.5) == {"x": "base", "y": "base", "z": "new"}  # 1.5 -> 2
    assert assign_sides({"only": 1}, 0.7) == {"only": "base"}
    assert assign_sides({}, 0.7) == {}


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
