import re

import numpy as np
import pytest

from domain.catalog import load_catalog
from pipeline.config import RunParams
from pipeline.runner import run_stage
from stages.scenes import BACKENDS, ScenesConfig, ScenesStage, SceneError, validate_scene
from stages.scenes.template import TemplateBackend, article, join_list


@pytest.fixture(scope="module")
def backend():
    return TemplateBackend.from_config(ScenesConfig())


def test_text_helpers():
    assert join_list(["a knife"]) == "a knife"
    assert join_list(["a knife", "a fork"]) == "a knife and a fork"
    assert join_list(["a", "b", "c"]) == "a, b and c"
    assert (article("apple"), article("steel")) == ("an", "a")


def test_scenes_are_seeded_valid_and_consistent(backend):
    catalog = load_catalog()
    for i in range(200):
        scene = backend.generate(i, np.random.default_rng(i))
        assert scene == backend.generate(i, np.random.default_rng(i))
        assert validate_scene(scene) is None
        objs = scene["objects"]
        assert 2 <= len(objs) <= 5
        assert len({o["key"] for o in objs}) == len(objs)
        for o in objs:
            entry = catalog.objects[o["key"]]
            assert o["parts"] == list(entry.part_names)
            assert o["phrase"].endswith(o["name"])
            assert o["material"] in entry.materials
            # every object is mentioned in the description with its phrase
            assert o["phrase"] in scene["description"]
        assert scene["surface"] in scene["description"]
        assert scene["description"][0].isupper() and scene["description"].endswith((".", "?"))
        levels = [(ins["object_index"], ins["level"], ins["part"]) for ins in scene["instructions"]]
        for j, o in enumerate(objs):
            # an object-level instruction targets the most graspable (first) part; a part-level one names it
            assert (j, "object", o["parts"][0]) in levels
            assert (j, "part", o["parts"][0]) in levels
        for ins in scene["instructions"]:
            o = objs[ins["object_index"]]
            if ins["level"] == "object":
                assert o["phrase"] in ins["text"]
            else:
                assert o["name"] in ins["text"] and ins["part"] in ins["text"]


def test_paper_table1_form_is_produced(backend):
    # "A steel knife, a polished fork and a pristine ceramic plate on a wooden table."
    form = re.compile(r"^An? [a-z -]+(, an? [a-z -]+)* and an? [a-z -]+ on an? [a-z -]+\.")
    texts = [backend.generate(i, np.random.default_rng(i))["description"] for i in range(300)]
    assert any(form.match(t) for t in texts)
    assert len(set(texts)) == len(texts)


def test_descriptions_do_not_stack_material_words(backend):
    catalog = load_catalog()
    words = set(catalog.colors) | {w for m in catalog.materials for w in m.split()}
    for i in range(200):
        for o in backend.generate(i, np.random.default_rng(i))["objects"]:
            assert not any(set(a.split()) & words for a in o["attributes"]), o


@pytest.mark.parametrize(
    "patch, why",
    [
        ({"description": " "}, "empty description"),
        ({"objects": []}, "no objects"),
        ({"instructions": []}, "no grasp instructions"),
        ({"instructions": [{"text": "x", "level": "object", "object_index": 5, "part": "handle"}]}, "targets object 5"),
        ({"instructions": [{"text": "x", "level": "part", "object_index": 0, "part": "wing"}]}, "targets part 'wing'"),
    ],
)
def test_validate_scene_reasons(backend, patch, why):
    scene = backend.generate(0, np.random.default_rng(0)) | patch
    assert why in validate_scene(scene)


class _Flaky:
    """A fake LLM backend: malformed output for every third scene, a refusal for every fifth."""

    name, model = "flaky", "fake-llm-1"

    def __init__(self, config):
        self.real = TemplateBackend.from_config(config)

    def generate(self, index, rng):
        if index % 5 == 4:
            raise SceneError("llm_refused", "the model declined to answer")
        scene = self.real.generate(index, rng)
        if index % 3 == 2:
            scene["objects"][0]["parts"] = []
        return scene


def test_bad_backend_output_becomes_rejects_not_crashes(tmp_path):
    if "flaky" not in BACKENDS.names():
        BACKENDS.register("flaky")(_Flaky)
    stage = ScenesStage(ScenesConfig(backend="flaky", num_scenes=15), RunParams(seed=3, chunk_size=4))
    s = run_stage(stage, data_dir=tmp_path, progress=False)
    # index % 5 == 4 -> 4, 9, 14 refused; index % 3 == 2 (and not refused) -> 2, 5, 8, 11 invalid
    assert s.reasons == {"llm_refused": 3, "invalid_scene": 4}
    assert (s.n_in, s.n_out, s.n_rejected) == (15, 8, 7)


def test_split_balance_partition_gives_mostly_base_images_without_leaks(backend):
    """A seeded run of 2000 template scenes: the frequency rule recovers the fixed partition, at least 60%
    of the images are base, and no image mixes in a second new-category object. (With about 170 LVIS
    categories a run needs some 2000 scenes before every new category is seen and every base category is
    clearly more frequent than any new one; 300 scenes leave new categories unseen.)"""
    from collections import Counter

    from pipeline.ids import rng_for, sample_id
    from stages.scenes.template import category_partition
    from stages.split import assign_sides, sample_split

    catalog = load_catalog()
    new = category_partition(catalog, 0.3, 0)
    cats = sorted({o.lvis for o in catalog.objects.values()})
    assert len(new) == len(cats) - int(np.floor(0.7 * len(cats) + 0.5))  # the split stage's rounding
    assert category_partition(catalog, 0.3, 0) == new != category_partition(catalog, 0.3, 1)
    seed = 11
    n = 2000
    scenes = [backend.generate(i, rng_for(seed, sample_id(seed, i), "scenes")) for i in range(n)]
    lvis = [[catalog.objects[o["key"]].lvis for o in s["objects"]] for s in scenes]
    assert all(sum(c in new for c in cs) <= 1 for cs in lvis)
    counts = Counter(c for cs in lvis for c in cs)
    sides = assign_sides(counts, 0.7)
    assert set(counts) == set(cats)
    assert {c for c, side in sides.items() if side == "new"} == new
    splits = Counter(sample_split(sides[c] for c in cs) for cs in lvis)
    assert splits["base"] / n >= 0.6
    assert abs(splits["base"] / n - 0.7) < 0.04  # base_scenes = 0.7, binomial sd 0.010


def test_balance_off_draws_from_the_whole_catalog():
    from stages.scenes import BalanceParams

    b = TemplateBackend.from_config(ScenesConfig(balance=BalanceParams(enabled=False)))
    assert b.balance is None and b.new_categories == frozenset()
    assert validate_scene(b.generate(0, np.random.default_rng(0))) is None
