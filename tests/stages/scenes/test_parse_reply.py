"""Tests for stages/scenes/reply.py: raw LLM scene replies -> scene records, or a refusal with a reason."""

from __future__ import annotations

import copy
import json
from collections import Counter
from pathlib import Path

import jsonschema
import numpy as np
import pytest

import stages.scenes.reply as reply_mod
from stages.scenes import MAX_OBJECTS, SceneError, ScenesConfig, validate_scene
from stages.scenes.reply import REASONS, SCHEMA_PATH, ReplyLimits, parse_reply, reply_errors, reply_schema
from stages.scenes.template import TemplateBackend

DATA = Path(__file__).resolve().parents[2] / "data" / "replies"
SMALL_MODELS = Path(__file__).resolve().parents[3].parent / "shared" / "llm-replies" / "small-models.jsonl"

GOOD = [json.loads(line) for line in (DATA / "good.jsonl").read_text().splitlines() if line.strip()]
SMALL = ([json.loads(line) for line in SMALL_MODELS.read_text().splitlines() if line.strip()]
         if SMALL_MODELS.exists() else [])
# the first good scene as a dict: the base of the one-mutation bad cases below
BASE = json.loads(GOOD[0]["reply"])


def refusal(text: str, **kw) -> SceneError:
    with pytest.raises(SceneError) as info:
        parse_reply(text, **kw)
    return info.value


# --- the schema file ----------------------------------------------------------------------------------------
SERVER_KEYWORDS = {"$schema", "title", "description", "type", "properties", "required", "items", "enum",
                   "minItems", "maxItems", "minLength", "maxLength", "minimum", "maximum", "additionalProperties"}


def _keywords(node):
    """The keywords a schema uses (property names under ``properties`` are not keywords)."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield k
            if k == "properties":
                for sub in v.values():
                    yield from _keywords(sub)
            elif isinstance(v, dict):
                yield from _keywords(v)


def test_schema_is_valid_2020_12_and_server_friendly():
    schema = json.loads(SCHEMA_PATH.read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    assert schema["$schema"].endswith("/draft/2020-12/schema")
    assert set(_keywords(schema)) <= SERVER_KEYWORDS
    objects = schema["properties"]["objects"]
    assert objects["maxItems"] == MAX_OBJECTS
    index = schema["properties"]["instructions"]["items"]["properties"]["object_index"]
    assert (index["minimum"], index["maximum"]) == (0, MAX_OBJECTS - 1)
    assert reply_schema() == schema and reply_schema() is not reply_schema()


# --- good scenes ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("case", GOOD, ids=[f"good{i}" for i in range(len(GOOD))])
def test_good_replies_pass(case):
    assert reply_errors(case["reply"]) == []
    scene = parse_reply(case["reply"])
    assert validate_scene(scene) is None
    assert set(scene) == {"description", "surface", "objects", "instructions"}
    for obj in scene["objects"]:
        assert set(obj) == {"key", "name", "phrase", "attributes", "material", "color", "parts"}


def test_good_set_covers_what_it_claims():
    scenes = [parse_reply(c["reply"]) for c in GOOD]
    assert len(scenes) >= 12
    assert {len(s["objects"]) for s in scenes} >= {1, 2, 3, 4, 5}
    names = {o["name"] for s in scenes for o in s["objects"]}
    assert {"tea bag", "pepper grinder", "usb cable", "ice-cream scoop"} <= names
    assert {ins["level"] for s in scenes for ins in s["instructions"]} == {"object", "part"}
    assert any(c["reply"].startswith("```json") for c in GOOD)
    assert any(not c["reply"].lstrip().startswith(("{", "`")) for c in GOOD)  # chatter before the JSON


def test_exact_output_tea_bag():
    # GOOD[0]: mixed case and doubled spaces, "the" before a phrase, a part omitted and a part null
    assert parse_reply(GOOD[0]["reply"]) == {
        "description": "A Tea Bag rests on the saucer beside a white ceramic mug on a wooden serving tray.",
        "surface": "a wooden serving tray",
        "objects": [
            {"key": "tea_bag", "name": "tea bag", "phrase": "tea bag", "attributes": [], "material": None,
             "color": None, "parts": ["tag", "string", "pouch"]},
            {"key": "mug", "name": "mug", "phrase": "white ceramic mug", "attributes": ["glossy"],
             "material": "ceramic", "color": "white", "parts": ["handle", "body"]},
        ],
        "instructions": [
            {"text": "Pass me the tea bag.", "level": "object", "object_index": 0, "part": "tag"},
            {"text": "Pick up the tea bag by its tag.", "level": "part", "object_index": 0, "part": "tag"},
            {"text": "Give me the white ceramic mug.", "level": "object", "object_index": 1, "part": "handle"},
            {"text": "Grab the handle of the mug.", "level": "part", "object_index": 1, "part": "handle"},
        ],
    }


def test_exact_output_code_fenced():
    # GOOD[1]: a ```json fence; two catalog names (salt shaker, plate) and one outside it (pepper grinder)
    assert parse_reply(GOOD[1]["reply"]) == {
        "description": "A pepper grinder, a glass salt shaker and a round porcelain plate on a marble countertop. "
                       "The pepper grinder stands behind the plate.",
        "surface": "a marble countertop",
        "objects": [
            {"key": None, "name": "pepper grinder", "phrase": "wooden pepper grinder", "attributes": [],
             "material": "wood", "color": None, "parts": ["body", "knob"]},
            {"key": "salt_shaker", "name": "salt shaker", "phrase": "glass salt shaker", "attributes": [],
             "material": "glass", "color": None, "parts": ["body", "cap"]},
            {"key": "plate", "name": "plate", "phrase": "round porcelain plate", "attributes": ["round"],
             "material": "porcelain", "color": None, "parts": ["rim", "base"]},
        ],
        "instructions": [
            {"text": "Hand me the wooden pepper grinder.", "level": "object", "object_index": 0, "part": "body"},
            {"text": "Hold the pepper grinder by the knob.", "level": "part", "object_index": 0, "part": "knob"},
            {"text": "Pick up the glass salt shaker.", "level": "object", "object_index": 1, "part": "body"},
            {"text": "Lift the plate by its rim.", "level": "part", "object_index": 2, "part": "rim"},
        ],
    }


def test_catalog_key_by_name_or_plural():
    reply = copy.deepcopy(BASE)
    reply["description"] = "Two knives lie beside a white ceramic mug on a wooden serving tray."
    reply["objects"][0] = {"name": "knives", "phrase": "steel knives", "parts": ["handle", "blade"]}
    reply["instructions"][:2] = [{"text": "Hand me the knives.", "object_index": 0, "level": "object"}]
    scene = parse_reply(json.dumps(reply))
    assert [o["key"] for o in scene["objects"]] == ["knife", "mug"]
    assert scene["objects"][0]["name"] == "knives"


def test_limits_are_parameters():
    e = refusal(GOOD[3]["reply"], limits=ReplyLimits(description_words=(20, 100)))
    assert e.reason == "description_length" and "14 words" in e.detail


# --- the 52 replies of small models -------------------------------------------------------------------------
@pytest.mark.skipif(not SMALL_MODELS.exists(), reason=f"{SMALL_MODELS} is absent")
@pytest.mark.parametrize("line", range(len(SMALL)))
def test_small_model_reply_is_refused(line):
    e = refusal(SMALL[line]["reply"])
    assert e.reason in REASONS and e.detail
    assert reply_errors(SMALL[line]["reply"])[0].reason == e.reason


@pytest.mark.skipif(not SMALL_MODELS.exists(), reason=f"{SMALL_MODELS} is absent")
def test_small_model_reasons():
    reasons = []
    for case in SMALL:
        try:
            parse_reply(case["reply"])
        except SceneError as e:
            reasons.append(e.reason)
    assert len(reasons) == len(SMALL) == 52
    seen = Counter(reasons)
    # prompt echoes, broken JSON and content errors all occur; the content errors are the largest group
    assert {"prompt_echo", "bad_json", "truncated", "empty", "not_json", "not_object", "schema",
            "phrase_missing_name", "description_missing_object", "part_names_object"} <= set(seen)
    assert seen["prompt_echo"] == 10  # lines 0-9: the system prompt repeated, no JSON
    spot = {0: "prompt_echo", 21: "bad_json", 23: "not_json", 25: "schema", 36: "bad_name", 38: "not_object",
            48: "part_names_object", 50: "truncated", 51: "empty"}
    for line, reason in spot.items():
        assert reasons[line] == reason, line


# --- one targeted bad case per reason ----------------------------------------------------------------------
def _mutate(change):
    reply = copy.deepcopy(BASE)
    change(reply)
    return json.dumps(reply)


def _set(path, value):
    def change(reply):
        node = reply
        for p in path[:-1]:
            node = node[p]
        node[path[-1]] = value
    return change


def _delete(path):
    def change(reply):
        node = reply
        for p in path[:-1]:
            node = node[p]
        del node[path[-1]]
    return change


BASE_TEXT = json.dumps(BASE)
BAD = {
    "empty": " \n\t",
    "prompt_echo": "You write scene descriptions for a robotic grasping dataset as one line of JSON.",
    "not_json": "A tea bag and a white ceramic mug on a wooden serving tray.",
    "not_object": json.dumps([BASE]),
    "truncated": BASE_TEXT[:-10],
    "bad_json": BASE_TEXT.replace('", "surface"', '" "surface"', 1),
    "multiple_objects": BASE_TEXT + "\n" + BASE_TEXT,
    "schema": _mutate(_delete(["objects", 0, "parts"])),
    "control_chars": _mutate(_set(["objects", 1, "phrase"], "white ceramic\u0007 mug")),
    "markup": _mutate(_set(["description"], "A tea bag rests beside a **white** ceramic mug on a wooden tray.")),
    "description_length": _mutate(_set(["description"], "A tea bag, mug.")),
    "instruction_length": _mutate(_set(["instructions", 2, "text"], "Mug!")),
    "bad_name": _mutate(_set(["objects", 0, "name"], "tea_bag")),
    "duplicate_object": _mutate(_set(["objects", 1], dict(BASE["objects"][0]))),
    "phrase_missing_name": _mutate(_set(["objects", 1, "phrase"], "white ceramic cup")),
    "phrase_names_other": _mutate(_set(["objects", 1, "phrase"], "white ceramic mug with the tea bag")),
    "part_is_object": _mutate(_set(["objects", 1, "parts"], ["handle", "mug"])),
    "duplicate_part": _mutate(_set(["objects", 1, "parts"], ["handle", "body", "handle"])),
    "part_names_object": _mutate(_set(["objects", 1, "parts"], ["handle", "tea bag"])),
    "description_missing_object": _mutate(_set(["description"], "A tea bag rests on the saucer on a wooden tray.")),
    "bad_index": _mutate(_set(["instructions", 3, "object_index"], 2)),
    "missing_part": _mutate(_delete(["instructions", 1, "part"])),
    "unknown_part": _mutate(_set(["instructions", 3, "part"], "spout")),
    "instruction_missing_object": _mutate(_set(["instructions", 2, "text"], "Give me the white cup.")),
    "instruction_names_other": _mutate(_set(["instructions", 2, "text"], "Pass me the tea bag.")),
    "instruction_missing_part": _mutate(_set(["instructions", 3, "text"], "Pick up the mug.")),
    "level_mismatch": _mutate(_set(["instructions", 2, "text"], "Give me the white ceramic mug by its handle.")),
    "uninstructed_object": _mutate(_set(["instructions"], BASE["instructions"][:2])),
}


def test_every_reason_has_a_bad_case():
    assert set(BAD) | {"invalid_scene"} == set(REASONS)
    assert all(isinstance(v, str) and v for v in REASONS.values())


@pytest.mark.parametrize("reason", sorted(BAD))
def test_bad_case_raises_its_reason(reason):
    e = refusal(BAD[reason])
    assert e.reason == reason, e
    assert str(e) == f"{reason}: {e.detail}"


def test_details_say_where_and_what():
    assert "objects[0]" in refusal(BAD["schema"]).detail and "'parts'" in refusal(BAD["schema"]).detail
    assert "U+0007" in refusal(BAD["control_chars"]).detail
    assert "'spout'" in refusal(BAD["unknown_part"]).detail and "handle, body" in refusal(BAD["unknown_part"]).detail
    assert "instructions[2]" in refusal(BAD["instruction_names_other"]).detail


def test_more_markup_and_echo_signals():
    for text in ("A tea bag <b>beside</b> a white ceramic mug on a wooden tray.",
                 "A tea bag beside a white ceramic mug, see https://example.com for more.",
                 "A tea bag beside a `white ceramic mug` on a wooden serving tray."):
        assert refusal(_mutate(_set(["description"], text))).reason == "markup"
    for text in ("Instructions: a tea bag beside a white ceramic mug on a tray.",
                 "Each scene has 2 to 4 objects: a tea bag and a white ceramic mug."):
        assert refusal(_mutate(_set(["description"], text))).reason == "prompt_echo"


def test_hyphenated_words_do_not_name_objects():
    # "tea-bag" is one word, not the object "tea bag"
    e = refusal(_mutate(_set(["description"], "A tea-bag holder beside a white ceramic mug on a wooden tray.")))
    assert e.reason == "description_missing_object" and "'tea bag'" in e.detail


def test_invalid_scene_is_the_last_guard(monkeypatch):
    monkeypatch.setattr(reply_mod, "validate_scene", lambda scene: "some later stage would trip")
    e = refusal(GOOD[0]["reply"])
    assert (e.reason, e.detail) == ("invalid_scene", "some later stage would trip")


def test_reply_errors_lists_every_problem():
    reply = copy.deepcopy(BASE)
    reply["objects"][1]["phrase"] = "white ceramic cup"
    reply["instructions"][3]["part"] = "spout"
    reply["instructions"][0]["text"] = "Pass me the mug."
    assert [e.reason for e in reply_errors(json.dumps(reply))] == [
        "phrase_missing_name", "instruction_names_other", "unknown_part"]
    assert [e.reason for e in reply_errors(BAD["truncated"])] == ["truncated"]
    reply = copy.deepcopy(BASE)
    del reply["surface"]
    reply["objects"][0]["parts"] = []
    assert [e.reason for e in reply_errors(json.dumps(reply))] == ["schema", "schema"]


# --- template scenes pass the strict checks ------------------------------------------------------------------
def to_reply(scene: dict) -> str:
    """A template scene record in the reply form (what an LLM would write for it)."""
    return json.dumps({
        "description": scene["description"],
        "surface": scene["surface"],
        "objects": [{k: o[k] for k in ("name", "phrase", "parts", "material", "color", "attributes")}
                    for o in scene["objects"]],
        "instructions": [{k: ins[k] for k in ("text", "object_index", "part", "level")}
                         for ins in scene["instructions"]],
    })


@pytest.mark.parametrize("config", [ScenesConfig(), ScenesConfig(min_objects=1, max_objects=MAX_OBJECTS)],
                         ids=["default", "1-10-objects"])
def test_template_scenes_round_trip(config):
    """Template scenes pass the strict checks unchanged (the catalog has no part named like an object)."""
    backend = TemplateBackend.from_config(config)
    for i in range(120):
        scene = backend.generate(i, np.random.default_rng(i))
        assert parse_reply(to_reply(scene)) == scene


# --- part words inside names and phrases (issue 16) -------------------------------------------------------------
def _scene(objects: list[dict], description: str, instructions: list[dict]) -> str:
    return json.dumps({"description": description, "surface": "a bathroom counter", "objects": objects,
                       "instructions": instructions})


def _ins(text: str, index: int, level: str = "object", part: str | None = None) -> dict:
    return {"text": text, "object_index": index, "level": level, "part": part}


# catalog objects whose own attribute is also one of their parts: an LLM may well write "a pump soap dispenser"
DISPENSER = {"name": "soap dispenser", "phrase": "pump soap dispenser", "parts": ["body", "pump"], "attributes": ["pump"]}
SPRAYER = {"name": "spray bottle", "phrase": "trigger spray bottle", "parts": ["body", "trigger", "head"],
           "attributes": ["trigger"]}
TWO = "A pump soap dispenser stands beside a trigger spray bottle on the bathroom counter."


def test_a_part_word_in_the_objects_own_phrase_is_no_part_named():
    reply = _scene([DISPENSER, SPRAYER], TWO, [_ins("Hand me the pump soap dispenser.", 0),
                                               _ins("Pass me the trigger spray bottle.", 1)])
    scene = parse_reply(reply)  # was level_mismatch: "names the part 'pump'"
    assert [(i["level"], i["part"]) for i in scene["instructions"]] == [("object", "body"), ("object", "body")]
    assert [o["key"] for o in scene["objects"]] == ["soap_dispenser", "spray_bottle"]
    plural = _scene([DISPENSER, SPRAYER], TWO, [_ins("Hand me one of the pump soap dispensers.", 0),
                                                _ins("Pass me the trigger spray bottle.", 1)])
    assert reply_errors(plural) == []  # the phrase with the object's plural


def test_the_phrase_still_lets_a_part_be_named_beside_it():
    for text in ("Press the pump of the pump soap dispenser.", "Pick up the soap dispenser by its pump."):
        reply = _scene([DISPENSER, SPRAYER], TWO, [_ins(text, 0, "part", "pump"), _ins("Pass me the spray bottle.", 1)])
        assert parse_reply(reply)["instructions"][0]["part"] == "pump"
    mismatch = _scene([DISPENSER, SPRAYER], TWO, [_ins("Hand me the pump soap dispenser by its pump.", 0),
                                                  _ins("Pass me the spray bottle.", 1)])
    assert refusal(mismatch).reason == "level_mismatch"
    # a part-level instruction whose part word is only the phrase's attribute names no part (accepted before)
    only_phrase = _scene([DISPENSER, SPRAYER], TWO, [_ins("Pick up the pump soap dispenser.", 0, "part", "pump"),
                                                     _ins("Pass me the spray bottle.", 1)])
    e = refusal(only_phrase)
    assert e.reason == "instruction_missing_part" and "'pump'" in e.detail


def test_a_part_word_in_another_objects_phrase_is_no_part_named():
    kettle = {"name": "kettle", "phrase": "steel kettle", "parts": ["handle", "body", "spout", "lid"]}
    mug = {"name": "mug", "phrase": "mug with a handle", "parts": ["handle", "body"]}
    reply = _scene([kettle, mug], "A steel kettle stands beside a mug with a handle on the bathroom counter.",
                   [_ins("Hand me the steel kettle beside the mug with a handle.", 0),
                    _ins("Pass me the mug with a handle.", 1)])
    assert reply_errors(reply) == []  # was level_mismatch twice: the mug's "handle" for the kettle and the mug


def test_a_part_that_holds_its_objects_name_is_named_by_it():
    bottle = {"name": "bottle", "phrase": "green glass bottle", "parts": ["body", "neck", "bottle cap"]}
    mug = {"name": "mug", "phrase": "white ceramic mug", "parts": ["handle", "body"]}
    description = "A green glass bottle stands beside a white ceramic mug on the bathroom counter."
    reply = _scene([bottle, mug], description, [_ins("Twist off the bottle cap.", 0, "part", "bottle cap"),
                                                _ins("Hand me the green glass bottle.", 0),
                                                _ins("Pass me the white ceramic mug.", 1)])
    assert reply_errors(reply) == []  # was instruction_missing_part: "bottle" was blanked inside "bottle cap"
    caps = _scene([bottle, mug], description, [_ins("Hand me the bottle by its bottle cap.", 0),
                                               _ins("Pass me the white ceramic mug.", 1)])
    e = refusal(caps)
    assert e.reason == "level_mismatch" and "'bottle cap'" in e.detail


def test_a_longer_part_is_matched_before_a_part_inside_it():
    pot = {"name": "cooking pot", "phrase": "cooking pot", "parts": ["handle", "lid", "lid knob", "body"]}
    mug = {"name": "mug", "phrase": "white ceramic mug", "parts": ["handle", "body"]}
    description = "A cooking pot stands beside a white ceramic mug on the bathroom counter."

    def with_first(ins: dict) -> str:
        return _scene([pot, mug], description, [ins, _ins("Pass me the white ceramic mug.", 1)])

    assert reply_errors(with_first(_ins("Lift the cooking pot by the lid knob.", 0, "part", "lid knob"))) == []
    assert reply_errors(with_first(_ins("Lift the lid of the cooking pot.", 0, "part", "lid"))) == []
    e = refusal(with_first(_ins("Lift the cooking pot by the lid knob.", 0, "part", "lid")))
    assert e.reason == "instruction_missing_part"  # the text names "lid knob", not the lid (accepted before)
