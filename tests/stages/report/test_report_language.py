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


def test_language_counts_of_consecutive_chunks_merge_to_one_pass():
    from stages.report import LanguageCounts

    scenes = [
        {"description": "A red mug sits on a table.", "objects": [{"name": "mug", "parts": ["handle", "body"]}],
         "instructions": [{"level": "object", "text": "Give me the mug."}]},
        {"description": "A chef's knife, well-worn.", "objects": [{"name": "knife", "parts": ["handle", "blade"]},
                                                              {"name": "mug", "parts": ["handle"]}],
         "instructions": [{"level": "part", "text": "Hold the knife by its handle."}]},
        {"description": "Two mugs.", "objects": [], "instructions": []},
    ]
    merged = LanguageCounts()
    for part in (scenes[:1], scenes[1:]):
        counts = LanguageCounts()
        for s in part:
            counts.add(s)
        merged.merge(counts)
    stats = merged.stats()
    assert stats == language_stats(scenes)
    assert stats["description_words"]["histogram"]["0-9"] == 3 and stats["vocabulary_words"] == 11
    assert stats["object_names"]["top"] == {"mug": 2, "knife": 1} and stats["part_names"]["top"]["handle"] == 3


def test_grasps_of_consecutive_chunks_count_their_samples_after_the_earlier_ones():
    import numpy as np

    from stages.report import Grasps

    def part(keys, n_samples):
        keys = np.array(keys, np.int64).reshape(-1, 3)
        return Grasps(np.ones(len(keys)), np.ones(len(keys), bool), np.array([None] * len(keys), object), keys,
                      np.ones(n_samples))

    g = Grasps.concat([part([[0, 0, 0], [0, 0, 0], [1, 0, 0]], 2), part([[0, 0, 0]], 1)])
    assert g.keys[:, 0].tolist() == [0, 0, 1, 2]  # the second chunk's sample 0 is the run's sample 2
    n, pos = g.per_group("part")
    assert n.tolist() == [2, 1, 1] and pos.tolist() == [2, 1, 1]
