"""The offline ``template`` scenes backend: seeded scenes from the object catalog and text templates.

Every draw comes from the generator it is given (derived from run seed, sample id and stage), so a scene
depends only on its id. Objects are drawn from base categories only (base scenes) or hold one
new-category object among base ones (new scenes), the sides being the base/new rule's
(:mod:`domain.catalog.sides`), see :class:`stages.scenes.BalanceParams`.
Objects in one scene are distinct catalog types with distinct names, so every instruction names one
object unambiguously. The object-level instruction targets the object's first part (its most graspable
one, as the catalog orders them); part-level instructions name their part.

Text (``prompts/templates.yaml``):

* an object is mentioned as ``article [pair of] [attribute] phrase``; the *phrase* is the identifying part
  ``[condition] [colour] [origin] [material] [purpose] name`` ("ripe red apple", "black plastic wireless
  computer mouse"), so adjectives keep the English order opinion/size/age/shape/condition, colour, origin,
  material, purpose. A colour word is only drawn for a material that does not fix the colour
  (``grammar.fixed_colour_materials``), and no attribute or material repeats a word of the name or names a
  part of the object.
* a description is an opening sentence that lists every object, then detail sentences (placement, object
  and part states, surface, lighting, camera and background, ...) drawn in random order while they fit a
  word budget ``min_words + (max_words - min_words) * Beta(a, b)`` (``length``), which spreads the lengths
  like the paper's Fig. 2b (about 10 to 100 words, mean about 54).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

import numpy as np
import yaml

from domain.catalog import DEFAULT_BASE_FRACTION, PROMPTS_DIR, Catalog, CatalogObject, catalog_sides, load_catalog

DEFAULT_TEMPLATES = PROMPTS_DIR / "templates.yaml"

NUMBER_WORDS = ("zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten")
# words that start with a vowel letter but a consonant sound, and the reverse
_A_PREFIXES = ("uni", "use", "usa", "usb", "usu", "uti", "ute", "uk", "ure", "uro", "eu", "ewe", "one", "once", "ubiq")
_AN_PREFIXES = ("hour", "honest", "honor", "honour", "heir")
_AN_LETTERS = set("aefhilmnorsx")  # letters whose names start with a vowel sound: "an LED", "an X-ray"
_MAY_BE_EMPTY = frozenset({"origin_adjectives", "plain_parts", "material_words"})
_AGREE = re.compile(r"\[([^|\]]*)\|([^\]]*)\]")


def article(word: str) -> str:
    """'a' or 'an' for the word that follows, by its sound: "an apple", "a usb", "an hour", "an LED"."""
    w = word.strip()
    head = re.split(r"[\s-]", w, maxsplit=1)[0]
    if (len(head) >= 2 and head.isupper()) or (len(head) == 1 and w[1:2] == "-"):  # read letter by letter
        return "an" if head[0].lower() in _AN_LETTERS else "a"  # "an LED", "a TV", "an X-ray", "a T-shirt"
    low = w.lower()
    if low.startswith(_AN_PREFIXES):
        return "an"
    if low.startswith(_A_PREFIXES):
        return "a"
    return "an" if low[:1] in "aeiou" else "a"


def join_list(items: list[str]) -> str:
    """'x', 'x and y', 'x, y and z'."""
    if len(items) == 1:
        return items[0]
    return ", ".join(items[:-1]) + " and " + items[-1]


def definite(phrase: str) -> str:
    """A surface phrase with a definite article: 'a wooden table' -> 'the wooden table'."""
    for a in ("a ", "an "):
        if phrase.startswith(a):
            return "the " + phrase[len(a):]
    return phrase


def agree(text: str, plural: bool) -> str:
    """Resolve the template's "[singular|plural]" choices."""
    return _AGREE.sub(lambda m: m.group(2 if plural else 1), text)


def capitalize(text: str) -> str:
    return text[:1].upper() + text[1:]


def _tuple(d: Mapping, key: str) -> tuple[str, ...]:
    return tuple(d[key])


@dataclass(frozen=True)
class Templates:
    # description
    forms: Mapping[str, tuple[str, ...]]         # view ("any", "top_down", "angled") -> openers, >= 2 objects
    single_forms: Mapping[str, tuple[str, ...]]  # the same for one object
    settings: tuple[str, ...]
    setting_clause: float
    setting_sentences: tuple[str, ...]
    count_sentences: tuple[str, ...]
    pair_details: tuple[str, ...]
    group_details: tuple[str, ...]
    single_details: tuple[str, ...]
    part_details: tuple[str, ...]
    part_states: Mapping[str, tuple[str, ...]]
    surface_details: tuple[str, ...]
    lighting: tuple[str, ...]
    views: Mapping[str, Mapping[str, tuple[str, ...]]]  # view -> {camera, background}
    closing: tuple[str, ...]
    # instructions
    object_instructions: tuple[str, ...]
    part_instructions: tuple[str, ...]
    # grammar and length
    purpose_adjectives: frozenset[str]
    origin_adjectives: frozenset[str]
    condition_materials: frozenset[str]
    fixed_colour_materials: frozenset[str]
    plain_parts: frozenset[str]
    material_words: Mapping[str, str]
    min_words: int
    max_words: int
    beta: tuple[float, float]

    @classmethod
    def load(cls, path: str | Path = DEFAULT_TEMPLATES) -> "Templates":
        path = Path(path)
        data = yaml.safe_load(path.read_text())
        try:
            d, ins, g, n = data["description"], data["instructions"], data["grammar"], data["length"]
            views = {v: {k: tuple(s) for k, s in parts.items()} for v, parts in d["views"].items()}
            t = cls(
                forms={k: tuple(v) for k, v in d["forms"].items()},
                single_forms={k: tuple(v) for k, v in d["single_forms"].items()},
                settings=_tuple(d, "settings"),
                setting_clause=float(d["setting_clause"]),
                setting_sentences=_tuple(d, "setting_sentences"),
                count_sentences=_tuple(d, "count_sentences"),
                pair_details=_tuple(d, "pair_details"),
                group_details=_tuple(d, "group_details"),
                single_details=_tuple(d, "single_details"),
                part_details=_tuple(d, "part_details"),
                part_states={k: tuple(v) for k, v in d["part_states"].items()},
                surface_details=_tuple(d, "surface_details"),
                lighting=_tuple(d, "lighting"),
                views=views,
                closing=_tuple(d, "closing"),
                object_instructions=_tuple(ins, "object"),
                part_instructions=_tuple(ins, "part"),
                purpose_adjectives=frozenset(g["purpose_adjectives"]),
                origin_adjectives=frozenset(g["origin_adjectives"]),
                condition_materials=frozenset(g["condition_materials"]),
                fixed_colour_materials=frozenset(g["fixed_colour_materials"]),
                plain_parts=frozenset(g["plain_parts"]),
                material_words=dict(g["material_words"]),
                min_words=int(n["min_words"]),
                max_words=int(n["max_words"]),
                beta=(float(n["beta"][0]), float(n["beta"][1])),
            )
        except (KeyError, TypeError, IndexError, ValueError) as exc:
            raise ValueError(f"{path}: missing or malformed template section {exc}") from None
        for name, group in vars(t).items():
            if isinstance(group, (tuple, frozenset, dict)) and not group and name not in _MAY_BE_EMPTY:
                raise ValueError(f"{path}: template group '{name}' is empty")
        for group in ("forms", "single_forms"):
            if not getattr(t, group).get("any"):
                raise ValueError(f"{path}: description.{group} needs an 'any' list")
        if set(t.views) != {"top_down", "angled"} or any(set(v) != {"camera", "background"} for v in views.values()):
            raise ValueError(f"{path}: description.views needs top_down and angled, each with camera and background")
        if not 0 < t.min_words < t.max_words or not min(t.beta) > 0 or not 0.0 <= t.setting_clause <= 1.0:
            raise ValueError(f"{path}: length needs 0 < min_words < max_words and beta > 0")
        return t


def _pick(rng: np.random.Generator, seq):
    return seq[int(rng.integers(len(seq)))]


def _words(text: str) -> set[str]:
    return set(re.split(r"[\s-]+", text.lower()))


def _names_word(text: str, term: str) -> bool:
    """Whether ``text`` holds ``term`` as a whole word (a hyphen joins words, as in the LLM reply checker)."""
    return re.search(rf"(?<![\w-]){re.escape(term)}(?![\w-])", text) is not None


class TemplateBackend:
    name = "template"
    model = None

    def __init__(self, catalog: Catalog, templates: Templates, min_objects: int, max_objects: int,
                 extra_part_instruction: float, balance=None, base_fraction: float = DEFAULT_BASE_FRACTION):
        self.catalog = catalog
        self.templates = templates
        self.keys = sorted(catalog.objects)
        if max_objects > len(self.keys):
            raise ValueError(f"scenes.max_objects={max_objects} exceeds the {len(self.keys)} catalog objects")
        self.balance = balance if balance is not None and balance.enabled else None
        self.new_categories: frozenset[str] = frozenset()
        if self.balance is not None:
            self.new_categories = catalog_sides(base_fraction, catalog).new_catalog_categories  # the split's sides
            self.base_keys = [k for k in self.keys if catalog.objects[k].lvis not in self.new_categories]
            self.new_keys = [k for k in self.keys if catalog.objects[k].lvis in self.new_categories]
            # a new scene draws its new category first, then a type of it, so categories with several types
            # are not drawn more often
            by_cat: dict[str, list[str]] = {}
            for k in self.new_keys:
                by_cat.setdefault(catalog.objects[k].lvis, []).append(k)
            self.new_by_category = [by_cat[c] for c in sorted(by_cat)]
            if max_objects > len(self.base_keys) or not self.new_keys:
                raise ValueError(f"scenes.balance, split.base_fraction={base_fraction}: {len(self.base_keys)} base / "
                                 f"{len(self.new_keys)} new catalog objects "
                                 f"cannot fill scenes of up to {max_objects} objects")
        self.min_objects = min_objects
        self.max_objects = max_objects
        self.extra_part_instruction = extra_part_instruction
        self.color_words = sorted(catalog.colors)
        # adjectives that name a material or colour would contradict the drawn material ("a plastic steel knife")
        self._reserved = set(catalog.colors) | {w for m in catalog.materials for w in m.split()}
        self._object_names = {n for o in catalog.objects.values() for n in (o.name, o.plural)}

    @classmethod
    def from_config(cls, config, base_fraction: float = DEFAULT_BASE_FRACTION) -> "TemplateBackend":
        """The backend of a scenes config; ``base_fraction`` is ``split.base_fraction`` (the sides it balances by)."""
        catalog = load_catalog()  # the catalog in prompts/, which render and split read as well
        templates = Templates.load(DEFAULT_TEMPLATES)
        return cls(catalog, templates, config.min_objects, config.max_objects, config.extra_part_instruction,
                   config.balance, base_fraction)

    # -------------------------------------------------------------------------------------------------
    @staticmethod
    def is_pair_noun(obj: CatalogObject) -> bool:
        """A plural-only noun (scissors, tongs, headphones): "a pair of ..." and plural verbs."""
        return obj.plural == obj.name

    def _fits(self, word: str, obj: CatalogObject) -> bool:
        """Whether an attribute or material word may stand in the object's text: it repeats no word of the
        name ("a wooden wooden spoon"), names no part ("a wax tea light" with a part "wax") and is not itself
        a catalog object ("a mason jar" next to a mason jar)."""
        if _words(word) & _words(obj.name) or word in self._object_names:
            return False
        return not any(_names_word(word, p) for p in obj.part_names)

    def _object(self, obj: CatalogObject, rng: np.random.Generator) -> tuple[dict[str, Any], str]:
        """The object's record and its mention in the opening sentence ("a large red ceramic coffee mug")."""
        t = self.templates
        material = _pick(rng, obj.materials)
        color = None
        if obj.colors and material not in t.fixed_colour_materials and rng.random() < 0.6:
            color = _pick(rng, obj.color_words or self.color_words)
        usable = [a for a in obj.attributes if not set(a.split()) & self._reserved and self._fits(a, obj)]
        kinds = [a for a in usable if a in t.purpose_adjectives or a in t.origin_adjectives]
        leads = [a for a in usable if a not in kinds]
        lead = _pick(rng, leads) if leads and rng.random() < 0.6 else None
        kind = _pick(rng, kinds) if kinds and rng.random() < 0.35 else None
        word = t.material_words.get(material, material)
        shown = word if self._fits(word, obj) and (rng.random() < 0.7 or not color) else None
        condition = shown if shown in t.condition_materials else None
        if condition:
            shown = None
        origin = kind if kind in t.origin_adjectives else None
        purpose = kind if kind in t.purpose_adjectives else None
        phrase = " ".join(w for w in (condition, color, origin, shown, purpose, obj.name) if w)
        lead_words = " ".join(w for w in (lead, phrase) if w)
        mention = (f"a pair of {lead_words}" if self.is_pair_noun(obj)
                   else f"{article(lead_words)} {lead_words}")
        record = {
            "key": obj.key,
            "name": obj.name,
            "phrase": phrase,
            "attributes": [a for a in (lead, kind) if a],
            "material": material,
            "color": color,
            "parts": list(obj.part_names),
        }
        return record, mention

    def _detail_parts(self, obj: CatalogObject) -> list[str]:
        return [p for p in obj.part_names if p not in self.templates.plain_parts and not _words(p) & _words(obj.name)]

    def _describe(self, objects: list[dict], entries: list[CatalogObject], mentions: list[str], surface: str,
                  rng: np.random.Generator) -> str:
        t = self.templates
        n = len(objects)
        view = "top_down" if rng.random() < 0.5 else "angled"
        setting = _pick(rng, t.settings)
        clause = rng.random() < t.setting_clause
        listing = join_list(mentions)
        slots = {"surface": surface, "setting": f" {setting}" if clause else "",
                 "Objects": capitalize(listing), "objects": listing, "Object": capitalize(listing), "object": listing}
        forms = t.forms if n >= 2 else t.single_forms
        opener = capitalize(_pick(rng, forms["any"] + forms.get(view, ())).format(**slots))
        budget = t.min_words + (t.max_words - t.min_words) * float(rng.beta(*t.beta))

        the_surface = definite(surface)
        place = {"surface": the_surface, "Surface": capitalize(the_surface)}
        pool: list[tuple[int, str]] = []  # (rank in the text, sentence)
        decks: dict[tuple[str, ...], list[str]] = {}

        def draw(group: tuple[str, ...]) -> str:
            """The group's templates in a random order, each used at most once per scene while it lasts."""
            deck = decks.get(group)
            if not deck:
                deck = decks[group] = [group[int(k)] for k in rng.permutation(len(group))]
            return deck.pop()

        def add(rank: int, template: str, plural: bool = False, **kw) -> None:
            pool.append((rank, agree(template, plural).format(**place, **kw)))

        if not clause:
            add(1, _pick(rng, t.setting_sentences), setting=setting)
        if n >= 2:
            add(1, _pick(rng, t.count_sentences), n=NUMBER_WORDS[n], N=capitalize(NUMBER_WORDS[n]))
        names = [o["name"] for o in objects]
        plural = [self.is_pair_noun(e) for e in entries]
        pairs = [(i, j) for i in range(n) for j in range(i + 1, n)]
        for k in rng.permutation(len(pairs))[:3]:
            i, j = pairs[int(k)]
            if rng.random() < 0.5:
                i, j = j, i
            add(2, draw(t.pair_details), plural[i], a=names[i], b=names[j])
        if n >= 3:
            i, j, k = (int(x) for x in rng.choice(n, size=3, replace=False))
            add(2, draw(t.group_details), plural[i], a=names[i], b=names[j], c=names[k])
        part_details = tuple(s for s in t.part_details if n >= 2 or "{b}" not in s)
        for i, e in enumerate(entries):
            add(2, draw(t.single_details), plural[i], a=names[i])
            parts = self._detail_parts(e)
            if not parts:
                continue
            part = _pick(rng, parts)
            states = t.part_states.get(part)
            if states and rng.random() < 0.5:
                add(2, draw(states), a=names[i])
            else:
                j = (i + 1 + int(rng.integers(n - 1))) % n if n >= 2 else i
                add(2, draw(part_details), plural[i], a=names[i], b=names[j], part=part)
        add(3, _pick(rng, t.surface_details))
        add(4, _pick(rng, t.lighting))
        add(5, _pick(rng, t.views[view]["camera"]))
        add(5, _pick(rng, t.views[view]["background"]))
        add(6, _pick(rng, t.closing))

        words = len(opener.split())
        chosen: list[tuple[int, int, str]] = []
        seen = {opener}
        for order, k in enumerate(rng.permutation(len(pool))):
            rank, sentence = pool[int(k)]
            w = len(sentence.split())
            if sentence not in seen and words + w <= budget:
                seen.add(sentence)
                chosen.append((rank, order, sentence))
                words += w
        return " ".join([opener] + [s for _, _, s in sorted(chosen)])

    def _instructions(self, objects: list[dict], entries: list[CatalogObject], rng: np.random.Generator) -> list[dict]:
        t = self.templates
        out = []
        for i, (o, e) in enumerate(zip(objects, entries)):
            plural = self.is_pair_noun(e)
            first = o["parts"][0]
            out.append({"text": _pick(rng, t.object_instructions).format(phrase=o["phrase"]),
                        "level": "object", "object_index": i, "part": first})
            out.append({"text": agree(_pick(rng, t.part_instructions), plural).format(name=o["name"], part=first),
                        "level": "part", "object_index": i, "part": first})
            others = o["parts"][1:]
            if others and rng.random() < self.extra_part_instruction:
                part = _pick(rng, others)
                out.append({"text": agree(_pick(rng, t.part_instructions), plural).format(name=o["name"], part=part),
                            "level": "part", "object_index": i, "part": part})
        return out

    def _keys(self, rng: np.random.Generator) -> list[str]:
        n = int(rng.integers(self.min_objects, self.max_objects + 1))
        if self.balance is None:
            return [self.keys[int(j)] for j in rng.choice(len(self.keys), size=n, replace=False)]
        if rng.random() < self.balance.base_scenes:
            return [self.base_keys[int(j)] for j in rng.choice(len(self.base_keys), size=n, replace=False)]
        # a new scene: one new-category object among base ones, at a random place in the list
        keys = [self.base_keys[int(j)] for j in rng.choice(len(self.base_keys), size=n - 1, replace=False)]
        keys.insert(int(rng.integers(n)), _pick(rng, _pick(rng, self.new_by_category)))
        return keys

    def generate(self, index: int, rng: np.random.Generator) -> dict[str, Any]:
        entries = [self.catalog.objects[k] for k in self._keys(rng)]
        drawn = [self._object(e, rng) for e in entries]
        objects = [record for record, _ in drawn]
        surface = _pick(rng, self.catalog.surfaces).phrase
        return {
            "description": self._describe(objects, entries, [m for _, m in drawn], surface, rng),
            "surface": surface,
            "objects": objects,
            "instructions": self._instructions(objects, entries, rng),
        }
