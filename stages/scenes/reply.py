"""Turn the raw text of an LLM's scene reply into a scene record, or refuse it with a reason.

The reply form is fixed by ``schemas/scene_reply.schema.json`` (JSON Schema draft 2020-12; LLM backends send the
same file as their structured-output schema)::

    {"description": str, "surface": str,
     "objects": [{"name": str, "phrase": str, "parts": [str, ...],   # most graspable part first
                  "material": str | null, "color": str | null, "attributes": [str, ...]}],  # last three optional
     "instructions": [{"text": str, "object_index": int, "part": str | null, "level": "object" | "part"}]}

:func:`parse_reply` goes through four steps and raises :class:`stages.scenes.record.SceneError` at the first problem:

1. *decode*: the first balanced ``{...}`` of the text is decoded as JSON, so a code fence or chatter around one
   object is tolerated, a second object is not;
2. *schema*: the object must validate against the schema (types, required fields, sizes);
3. *normalise*: whitespace collapsed everywhere; names, phrases, parts, materials, colours and attributes
   lower-cased and stripped of a leading article ("a", "an", "the"); description, surface and instruction texts
   keep their case. An object's ``key`` is the catalog key whose name or plural equals its name, else None.
   An object-level instruction without a part targets the object's first part;
4. *meaning*: the checks listed in :data:`REASONS` (objects, parts, instructions and how the texts name them).

Text matching is case-insensitive and word-bounded, a hyphen counting as part of a word ("non-stick" does not
name a "stick"). An object is named by its name or plural ("knives"; outside the catalog, a regular English
plural). Where names overlap the longest wins: "measuring cup" names the measuring cup, not the cup. A part is
named only outside the objects' names and phrases, longest first too: "the pump soap dispenser" names no pump,
"the bottle cap" names a bottle's part "bottle cap", and "lid knob" names that part, not also a part "lid".

The record has the fields the template backend produces: ``{description, surface, objects: [{key, name, phrase,
attributes, material, color, parts}], instructions: [{text, level, object_index, part}]}``.
:func:`reply_errors` lists every problem instead of raising the first (for a repair message).
"""

from __future__ import annotations

import copy
import functools
import json
import re
import unicodedata
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import jsonschema

import schemas
from domain.catalog import Catalog, load_catalog
from stages.scenes.record import SceneError, validate_scene

__all__ = ["REASONS", "SCHEMA_PATH", "ReplyLimits", "parse_reply", "reply_errors", "reply_schema"]

SCHEMA_PATH = Path(schemas.__file__).with_name("scene_reply.schema.json")

REASONS: dict[str, str] = {
    # decoding the text
    "empty": "the reply is empty or only whitespace",
    "prompt_echo": "the reply repeats the prompt (no JSON and prompt wording) or a text field does",
    "not_json": "the reply holds no JSON object",
    "not_object": "the reply is JSON but not an object (a string, list or number)",
    "truncated": "a JSON object opens but never closes (the reply was cut off)",
    "bad_json": "the object's text is not valid JSON",
    "multiple_objects": "the reply holds more than one JSON object",
    # the schema
    "schema": "the object does not follow schemas/scene_reply.schema.json (type, required field, size)",
    # text hygiene
    "control_chars": "a text field holds control or invisible format characters",
    "markup": "a text field holds markup: HTML tags, markdown emphasis/headers/links, backticks or URLs",
    "description_length": "the description's word count is out of bounds",
    "instruction_length": "an instruction's word count is out of bounds",
    # objects
    "bad_name": "an object or part name is not a short plain noun (letters/digits, spaces, hyphens, apostrophes)",
    "duplicate_object": "two objects share a name (or catalog object)",
    "phrase_missing_name": "an object's phrase does not contain its name",
    "phrase_names_other": "an object's phrase names another object of the scene",
    "part_is_object": "a part is the object's own name",
    "duplicate_part": "an object lists the same part twice",
    "part_names_object": "a part is the name of another object of the scene",
    "description_missing_object": "an object is not named in the description",
    # instructions
    "bad_index": "an instruction's object_index is past the object list",
    "missing_part": "a part-level instruction gives no part",
    "unknown_part": "an instruction's part is not one of its object's parts",
    "instruction_missing_object": "an instruction's text names no object of the scene",
    "instruction_names_other": "an instruction's text names another object of the scene, not its own",
    "instruction_missing_part": "a part-level instruction's text does not name its part",
    "level_mismatch": "an object-level instruction's text names a part of its object",
    "uninstructed_object": "an object has no instruction",
    "invalid_scene": "the record fails stages.scenes.validate_scene (should not happen after the checks above)",
}


@dataclass(frozen=True)
class ReplyLimits:
    """Bounds checked in code (the schema file bounds characters and list sizes)."""

    description_words: tuple[int, int] = (5, 150)
    instruction_words: tuple[int, int] = (2, 40)
    name_words: int = 4  # an object name: "pepper grinder", "usb cable"
    part_words: int = 3  # a part name: "handle", "pull tab"


# Prompt wording a scene never needs (prompts/llm/*/1-scene.md ... 4-output.md).
_ECHO = re.compile(
    r"\bjson\b|\byou write\b|\bdataset\b|\bscene descriptions?\b|\bmost graspable\b|\b(object|part)-level\b"
    r"|\bgrasp(ing)? instructions?\b|\binstructions?\s*:|\bfit the theme\b|\b\d+ to \d+ (\w+ )?objects\b",
    re.IGNORECASE,
)
_MARKUP = re.compile(
    r"</?[A-Za-z][^<>]*>"  # HTML / XML tags, special tokens like <start_of_image>
    r"|[*`]|__|~~"  # markdown emphasis, code
    r"|(^|\s)#{1,6}\s"  # markdown headers
    r"|\[[^\]]*\]\("  # markdown links
    r"|\bhttps?://|\bwww\.",
)
_ARTICLE = re.compile(r"^(a|an|the)\s+")
_NOUN = re.compile(r"[^\W_]+(?:[ '-][^\W_]+)*")  # words of letters/digits joined by one space, hyphen or apostrophe
_ALLOWED_CONTROLS = frozenset("\t\n\r")
_JSON_KINDS = {str: "string", list: "list", bool: "boolean", type(None): "null"}


def reply_schema() -> dict[str, Any]:
    """The reply's JSON Schema (a fresh copy), to send as an LLM's structured-output schema."""
    return copy.deepcopy(_schema())


def parse_reply(text: str, catalog: Catalog | None = None, limits: ReplyLimits | None = None) -> dict[str, Any]:
    """The scene record of a raw LLM reply; raises ``SceneError(reason, detail)`` at the first problem.

    ``reason`` is a key of :data:`REASONS`; ``detail`` says where and what, in words an LLM can act on.
    ``catalog`` (default: the shipped one) supplies the object keys and catalog plurals.
    """
    record = _parse(text, catalog or load_catalog(), limits or ReplyLimits(), _Problems(first_only=True))
    assert record is not None  # with first_only, any problem has raised
    return record


def reply_errors(text: str, catalog: Catalog | None = None, limits: ReplyLimits | None = None) -> list[SceneError]:
    """Every problem of a raw reply, in check order ([] for a good one).

    A decoding problem is the only one reported; schema problems are all reported, and stop the meaning checks.
    """
    problems = _Problems(first_only=False)
    try:
        _parse(text, catalog or load_catalog(), limits or ReplyLimits(), problems)
    except SceneError as exc:  # decoding failed: nothing else can be checked
        return [exc]
    return problems.errors


# ---------------------------------------------------------------------------------------------------------
class _Problems:
    """Collects problems; with ``first_only`` the first one raises at once."""

    def __init__(self, first_only: bool):
        self.first_only = first_only
        self.errors: list[SceneError] = []

    def add(self, reason: str, detail: str) -> None:
        error = SceneError(reason, detail)
        if self.first_only:
            raise error
        self.errors.append(error)


def _parse(text: str, catalog: Catalog, limits: ReplyLimits, problems: _Problems) -> dict[str, Any] | None:
    data = _decode(text)
    for error in sorted(_validator().iter_errors(data), key=lambda e: list(map(str, e.absolute_path))):
        problems.add("schema", f"at {_where(error.absolute_path)}: {_short(error.message)}")
    if problems.errors:
        return None
    _check_text(data, limits, problems)
    objects, terms, phrases = _objects(data["objects"], catalog, limits, problems)
    description = _clean(data["description"])
    named, _ = _mentions(description, terms)
    for i, obj in enumerate(objects):
        if i not in named:
            problems.add("description_missing_object",
                         f"objects[{i}] {obj['name']!r} is not named in the description; name every object there")
    instructions = _instructions(data["instructions"], objects, terms, phrases, problems)
    record = {"description": description, "surface": _clean(data["surface"]),
              "objects": objects, "instructions": instructions}
    if not problems.errors:
        why = validate_scene(record)
        if why is not None:
            problems.add("invalid_scene", why)
    return record


# --- step 1: decode ---------------------------------------------------------------------------------------
def _decode(text: str) -> Any:
    """The one JSON object in ``text``; raises SceneError (empty, prompt_echo, not_json, ...) otherwise."""
    if not text.strip():
        raise SceneError("empty", "the reply is empty; reply with one JSON object")
    try:
        whole = json.loads(text)
    except json.JSONDecodeError:
        pass
    else:
        if isinstance(whole, dict):
            return whole
        kind = _JSON_KINDS.get(type(whole), "number")
        raise SceneError("not_object", f"the reply is a JSON {kind}, not one JSON object")
    start = text.find("{")
    if start < 0:
        if _ECHO.search(text):
            raise SceneError("prompt_echo", "the reply repeats the instructions instead of writing a scene as JSON")
        raise SceneError("not_json", "the reply holds no JSON object; reply with one JSON object")
    end = _object_end(text, start)
    if end is None:
        raise SceneError("truncated", f"the JSON object opened at character {start} never closes")
    try:
        data = json.loads(text[start:end])
    except json.JSONDecodeError as exc:
        raise SceneError("bad_json", f"invalid JSON at character {start + exc.pos}: {exc.msg}") from None
    pos = text.find("{", end)
    while pos >= 0:
        stop = _object_end(text, pos)
        if stop is None:
            break
        if _is_json(text[pos:stop]):
            raise SceneError("multiple_objects", f"a second JSON object starts at character {pos}; reply with one")
        pos = text.find("{", pos + 1)
    return data


def _is_json(s: str) -> bool:
    try:
        json.loads(s)
    except json.JSONDecodeError:
        return False
    return True


def _object_end(text: str, start: int) -> int | None:
    """One past the ``}`` that closes the ``{`` at ``start`` (braces inside JSON strings ignored), or None."""
    depth, in_string, escaped = 0, False, False
    for i in range(start, len(text)):
        c = text[i]
        if in_string:
            if escaped:
                escaped = False
            elif c == "\\":
                escaped = True
            elif c == '"':
                in_string = False
        elif c == '"':
            in_string = True
        elif c == "{":
            depth += 1
        elif c == "}":
            depth -= 1
            if depth == 0:
                return i + 1
    return None


# --- step 2: schema ---------------------------------------------------------------------------------------
@functools.cache
def _schema() -> dict[str, Any]:
    return json.loads(SCHEMA_PATH.read_text(encoding="utf-8"))


@functools.cache
def _validator() -> jsonschema.Draft202012Validator:
    return jsonschema.Draft202012Validator(_schema())


def _where(path) -> str:
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out or "the top level"


def _short(message: str, limit: int = 200) -> str:
    return message if len(message) <= limit else message[: limit - 3] + "..."


# --- step 3: normalise ------------------------------------------------------------------------------------
def _clean(s: str) -> str:
    """Whitespace runs collapsed to one space, ends trimmed."""
    return " ".join(s.split())


def _noun(s: str) -> str:
    """A name, phrase or part as stored: cleaned, lower-cased, without a leading article."""
    return _ARTICLE.sub("", _clean(s).lower())


def _plural(name: str) -> str:
    """A regular English plural of a (possibly multi-word) name: 'tea bag' -> 'tea bags', 'brush' -> 'brushes'."""
    if re.search(r"(s|x|z|ch|sh)$", name):
        return name + "es"
    if re.search(r"[^aeiou]y$", name):
        return name[:-1] + "ies"
    return name + "s"


# --- step 4: meaning --------------------------------------------------------------------------------------
def _strings(value: Any, path: tuple = ()):
    """(path, string) for every string in the decoded reply."""
    if isinstance(value, str):
        yield path, value
    elif isinstance(value, dict):
        for k, v in value.items():
            yield from _strings(v, path + (k,))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from _strings(v, path + (i,))


def _check_text(data: dict, limits: ReplyLimits, problems: _Problems) -> None:
    """Control characters, markup and prompt wording in any field; description and instruction lengths."""
    for path, s in _strings(data):
        bad = sorted({f"U+{ord(c):04X}" for c in s
                      if unicodedata.category(c)[0] == "C" and c not in _ALLOWED_CONTROLS})
        if bad:
            problems.add("control_chars", f"{_where(path)} holds control characters {', '.join(bad)}")
        m = _MARKUP.search(s)
        if m:
            problems.add("markup", f"{_where(path)} holds markup {m.group().strip()!r}; write plain text")
        m = _ECHO.search(s)
        if m:
            problems.add("prompt_echo", f"{_where(path)} repeats prompt wording {m.group()!r}; describe the scene")
    lo, hi = limits.description_words
    n = len(data["description"].split())
    if not lo <= n <= hi:
        problems.add("description_length", f"the description has {n} words, it needs {lo} to {hi}")
    lo, hi = limits.instruction_words
    for k, ins in enumerate(data["instructions"]):
        n = len(ins["text"].split())
        if not lo <= n <= hi:
            problems.add("instruction_length", f"instructions[{k}].text has {n} words, it needs {lo} to {hi}")


@functools.lru_cache(maxsize=4096)
def _term_regex(term: str) -> re.Pattern:
    words = r"\s+".join(re.escape(w) for w in term.split())
    return re.compile(rf"(?<![\w-]){words}(?![\w-])", re.IGNORECASE)


def _mentions(text: str, terms: list[tuple[str, int]]) -> tuple[set[int], str]:
    """The indices of the objects ``text`` names, and ``text`` with those names blanked out.

    ``terms`` are (name or plural, object index); the longest are matched first and blanked, so a shorter name
    inside a longer one ("cup" in "measuring cup") does not count.
    """
    owners: dict[str, set[int]] = {}
    for term, index in terms:
        owners.setdefault(term, set()).add(index)
    found: set[int] = set()
    for term in sorted(owners, key=len, reverse=True):
        text, n = _term_regex(term).subn(lambda m: "\0" * len(m.group()), text)
        if n:
            found |= owners[term]
    return found, text


def _objects(raw: list[dict], catalog: Catalog, limits: ReplyLimits,
             problems: _Problems) -> tuple[list[dict], list[tuple[str, int]], list[tuple[str, int]]]:
    """Normalised objects, their naming terms (name, plural) and their phrases (with the plural form where
    the phrase ends in the name); adds the object-level problems."""
    by_name: dict[str, tuple[str, str]] = {}  # name or plural -> (key, plural)
    for key, entry in catalog.objects.items():
        by_name.setdefault(entry.plural, (key, entry.plural))
        by_name[entry.name] = (key, entry.plural)
    objects, terms, plurals, phrases = [], [], [], []
    for i, r in enumerate(raw):
        name = _noun(r["name"])
        key, plural = by_name.get(name, (None, _plural(name)))
        objects.append({
            "key": key,
            "name": name,
            "phrase": _noun(r["phrase"]),
            "attributes": [_noun(a) for a in r.get("attributes", [])],
            "material": None if r.get("material") is None else _noun(r["material"]),
            "color": None if r.get("color") is None else _noun(r["color"]),
            "parts": [_noun(p) for p in r["parts"]],
        })
        plurals.append(plural)
        terms += [(name, i), (plural, i)]
        phrase = objects[-1]["phrase"]
        phrases.append((phrase, i))
        if phrase.endswith(" " + name):
            phrases.append((phrase[: -len(name)] + plural, i))
    for i, obj in enumerate(objects):
        where = f"objects[{i}]"
        name = obj["name"]
        if not _is_noun(name, limits.name_words):
            problems.add("bad_name", f"{where}.name {name!r} is not a plain noun of at most {limits.name_words} words")
        own = {name, plurals[i]}
        for j in range(i):
            if own & {objects[j]["name"], plurals[j]} or (obj["key"] and obj["key"] == objects[j]["key"]):
                problems.add("duplicate_object", f"{where} {name!r} repeats objects[{j}] {objects[j]['name']!r}; "
                                                 "list every object once")
                break
        named, _ = _mentions(obj["phrase"], terms)
        others = sorted({objects[j]["name"] for j in named} - own)
        if others:
            problems.add("phrase_names_other", f"{where}.phrase {obj['phrase']!r} names another object {others[0]!r}")
        elif i not in named:
            problems.add("phrase_missing_name", f"{where}.phrase {obj['phrase']!r} does not contain the name {name!r}")
        other_names = {t for t, j in terms if j != i} - own
        for k, part in enumerate(obj["parts"]):
            pwhere = f"{where}.parts[{k}]"
            if not _is_noun(part, limits.part_words):
                problems.add("bad_name", f"{pwhere} {part!r} is not a plain noun of at most {limits.part_words} words")
            if part in own:
                problems.add("part_is_object", f"{pwhere} {part!r} is the object itself; list the parts of {name!r}")
            if part in obj["parts"][:k]:
                problems.add("duplicate_part", f"{pwhere} {part!r} is listed twice for {name!r}")
            if part in other_names:
                problems.add("part_names_object", f"{pwhere} {part!r} of {name!r} is the name of another object "
                                                  "in the scene")
    return objects, terms, phrases


def _parts_named(text: str, parts: list[str], blank: list[tuple[str, int]]) -> list[str]:
    """The ``parts`` of one object that ``text`` names, in list order.

    The parts' names and plurals are matched together with ``blank`` (every object's names, plurals and
    phrases), longest first, each match blanked before shorter terms are tried, an object's term first at
    equal length. So a part word inside a name or phrase names no part ("pump" in "the pump soap dispenser",
    "handle" in "the mug with a handle"), a part that holds its object's name still names itself ("bottle cap"
    of a bottle), and "lid knob" does not name "lid" too.
    """
    owner: dict[str, str | None] = {term: None for term, _ in blank}
    for part in parts:
        for term in (part, _plural(part)):
            owner.setdefault(term, part)
    found: set[str] = set()
    for term in sorted(owner, key=lambda t: (-len(t), owner[t] is not None)):
        text, n = _term_regex(term).subn(lambda m: "\0" * len(m.group()), text)
        if n and owner[term] is not None:
            found.add(owner[term])
    return [p for p in parts if p in found]


def _is_noun(s: str, max_words: int) -> bool:
    return _NOUN.fullmatch(s) is not None and len(s.split()) <= max_words


def _instructions(raw: list[dict], objects: list[dict], terms: list[tuple[str, int]],
                  phrases: list[tuple[str, int]], problems: _Problems) -> list[dict]:
    """Normalised instructions; adds the instruction problems, and one per object left without instruction."""
    out = []
    for k, r in enumerate(raw):
        where = f"instructions[{k}]"
        text, level, j = _clean(r["text"]), r["level"], int(r["object_index"])
        if not 0 <= j < len(objects):
            problems.add("bad_index", f"{where}.object_index is {j}, the scene has objects 0 to {len(objects) - 1}")
            continue
        obj = objects[j]
        part = None if r.get("part") is None else _noun(r["part"])
        if part is None:
            if level == "part":
                problems.add("missing_part", f"{where} is part-level but gives no part of {obj['name']!r}")
                continue
            part = obj["parts"][0]
        elif part not in obj["parts"]:
            problems.add("unknown_part", f"{where}.part {part!r} is not a part of objects[{j}] {obj['name']!r} "
                                         f"(its parts: {', '.join(obj['parts'])})")
            continue
        out.append({"text": text, "level": level, "object_index": j, "part": part})
        named, _ = _mentions(text, terms)
        if j not in named:
            if named:
                other = objects[min(named)]["name"]
                problems.add("instruction_names_other", f"{where}.text {text!r} names {other!r}, but its object_index "
                                                        f"{j} is {obj['name']!r}")
            else:
                problems.add("instruction_missing_object", f"{where}.text {text!r} does not name its object "
                                                           f"{obj['name']!r}")
            continue
        parts_named = _parts_named(text, obj["parts"], terms + phrases)
        if level == "part" and part not in parts_named:
            problems.add("instruction_missing_part", f"{where}.text {text!r} is part-level but does not name the "
                                                     f"part {part!r}")
        if level == "object" and parts_named:
            problems.add("level_mismatch", f"{where}.text {text!r} names the part {parts_named[0]!r}; make it "
                                           "level 'part' or name only the object")
    instructed = {ins["object_index"] for ins in out}
    for i, obj in enumerate(objects):
        if i not in instructed:
            problems.add("uninstructed_object", f"objects[{i}] {obj['name']!r} has no instruction; give it at least "
                                                "an object-level one")
    return out
