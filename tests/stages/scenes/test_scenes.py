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

    def __init__(self, config, split=None):  # a scenes factory takes the split section too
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


def test_balance_draws_by_the_split_rule_and_gives_mostly_base_images_without_leaks(backend):
    """A seeded run of 1000 template scenes. The backend's new categories are the base/new rule's
    (domain/catalog/sides.py), not a partition drawn by a seed that the split stage had to recover from the
    run's frequencies (which it did only statistically: on the default 300-scene run 13 trained-on
    categories landed on new and 4 held-out ones on base). No image mixes in a second new-category object,
    and about base_scenes = 0.7 of the images are base under the split's image rule."""
    from collections import Counter

    from domain.catalog import catalog_sides
    from pipeline.ids import rng_for, sample_id
    from stages.split import sample_split

    catalog = load_catalog()
    sides = catalog_sides(0.7)
    assert backend.new_categories == sides.new_catalog_categories
    assert len(backend.new_categories) == 52 and {"flashlight", "wrench", "pliers"} <= backend.new_categories
    assert not {"knife", "apple", "eggbeater"} & backend.new_categories
    seed = 11
    n = 1000
    scenes = [backend.generate(i, rng_for(seed, sample_id(seed, i), "scenes")) for i in range(n)]
    lvis = [[catalog.objects[o["key"]].lvis for o in s["objects"]] for s in scenes]
    assert all(sum(c in backend.new_categories for c in cs) <= 1 for cs in lvis)
    splits = Counter(sample_split(sides.side(c) for c in cs) for cs in lvis)
    assert abs(splits["base"] / n - 0.7) < 0.05  # base_scenes = 0.7, binomial sd 0.015


def test_the_stage_balances_by_the_split_sections_base_fraction():
    """scenes reads split.base_fraction (sections_read): 0.6 of 172 catalog categories -> 103 base, 69 new."""
    from domain.catalog import catalog_sides
    from pipeline.runner import make_stage
    from stages import get_stage

    stage = make_stage(get_stage("scenes"), {"split": {"base_fraction": 0.6}})
    stage.ensure_setup()
    assert len(stage.backend.new_categories) == 69
    assert stage.backend.new_categories == catalog_sides(0.6).new_catalog_categories
    assert make_stage(get_stage("scenes"), {}).sections["split"].base_fraction == 0.7  # the section's default


def test_balance_off_draws_from_the_whole_catalog():
    from stages.scenes import BalanceParams

    b = TemplateBackend.from_config(ScenesConfig(balance=BalanceParams(enabled=False)))
    assert b.balance is None and b.new_categories == frozenset()
    assert validate_scene(b.generate(0, np.random.default_rng(0))) is None
