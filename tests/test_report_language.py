"""The report's language figures (paper Fig. 2b/2c) on scenes whose counts are worked out by hand."""

from stages.report import language_stats, words


def scene(description, objects, levels):
    return {"description": description,
            "objects": [{"name": n, "parts": p} for n, p in objects],
            "instructions": [{"level": lv, "text": t} for lv, t in levels]}


def test_words_counts_hyphenated_and_possessive_words_once():
    assert words("A chef's knife, well-worn.") == 4
    assert words("  ") == 0


def test_language_stats_by_hand():
    scenes = [
        scene("A steel knife and a fork on a table.",  # 9 words
              [("knife", ["handle", "blade"]), ("fork", ["handle", "neck", "tines"])],
              [("object", "Give me the steel knife."), ("part", "Grasp the fork at its handle.")]),
        scene(" ".join(["word"] * 23) + " tea bag",  # 25 words
              [("tea bag", ["tag", "bag body"])],
              [("object", "Hand me the tea bag.")]),
        scene(" ".join(["long"] * 120), [("mug", ["handle"])], [("part", "Hold the mug by the handle.")]),
    ]
    s = language_stats(scenes)
    d = s["description_words"]
    assert s["scenes"] == 3 and (d["min"], d["max"]) == (9, 120) and d["mean"] == (9 + 25 + 120) / 3
    assert d["median"] == 25
    hist = d["histogram"]
    assert hist["0-9"] == 1 and hist["20-29"] == 1 and hist[">=100"] == 1 and sum(hist.values()) == 3
    assert s["object_names"] == {"distinct": 4, "mentions": 4,
                                 "top": {"fork": 1, "knife": 1, "mug": 1, "tea bag": 1}}
    assert s["part_names"]["distinct"] == 6 and s["part_names"]["mentions"] == 8
    assert list(s["part_names"]["top"].items())[0] == ("handle", 3)
    assert s["parts_per_object"]["mean"] == 8 / 4 and s["objects_per_scene"]["mean"] == 4 / 3
    assert s["instructions"]["object_level"] == 2 and s["instructions"]["part_level"] == 2
    # vocabulary: {a, steel, knife, and, fork, on, table} + {word, tea, bag} + {long}
    assert s["vocabulary_words"] == 7 + 3 + 1


def test_no_scenes():
    assert language_stats([]) == {"scenes": 0}
