"""The offline ``template`` scenes backend: seeded scenes from the object catalog and text templates.

Every draw comes from the generator it is given (derived from run seed, sample id and stage), so a scene
depends only on its id. Objects are drawn from one side of a fixed category partition (base scenes) or
hold one new-category object among base ones (new scenes), see :class:`stages.scenes.BalanceParams`. Objects in one scene are distinct catalog types, so every instruction names one
object unambiguously. The object-level instruction targets the object's first part (its most graspable
one, as the catalog orders them); part-level instructions name their part.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from pipeline.catalog import PROMPTS_DIR, Catalog, CatalogObject, load_catalog

DEFAULT_TEMPLATES = PROMPTS_DIR / "templates.yaml"


def article(word: str) -> str:
    """'a' or 'an' for the word that follows (by its first letter; good enough for the lexicon)."""
    return "an" if word[:1].lower() in "aeiou" else "a"


def join_list(items: list[str]) -> str:
    """'x', 'x and y', 'x, y and z'."""
    if len(items) == 1:
        return items[0]
    return ", ".join(items[:-1]) + " and " + items[-1]


@dataclass(frozen=True)
class Templates:
    forms: tuple[str, ...]
    settings: tuple[str, ...]
    lighting: tuple[str, ...]
    details: tuple[str, ...]
    single_details: tuple[str, ...]
    object_instructions: tuple[str, ...]
    part_instructions: tuple[str, ...]

    @classmethod
    def load(cls, path: str | Path = DEFAULT_TEMPLATES) -> "Templates":
        path = Path(path)
        data = yaml.safe_load(path.read_text())
        try:
            d, ins = data["description"], data["instructions"]
            t = cls(
                forms=tuple(d["forms"]),
                settings=tuple(d["settings"]),
                lighting=tuple(d["lighting"]),
                details=tuple(d["details"]),
                single_details=tuple(d["single_details"]),
                object_instructions=tuple(ins["object"]),
                part_instructions=tuple(ins["part"]),
            )
        except (KeyError, TypeError) as exc:
            raise ValueError(f"{path}: missing template section {exc}") from None
        for name, group in vars(t).items():
            if not group:
                raise ValueError(f"{path}: template group '{name}' is empty")
        return t


def category_partition(catalog: Catalog, new_share: float, seed: int) -> frozenset[str]:
    """The LVIS categories of the catalog set aside as *new*: ``n - floor((1 - new_share) * n + 0.5)`` of
    the ``n`` categories (the split stage's rounding), drawn by ``seed`` alone (not the run seed)."""
    cats = sorted({o.lvis for o in catalog.objects.values()})
    n_new = len(cats) - int(np.floor((1.0 - new_share) * len(cats) + 0.5))
    order = np.random.default_rng(seed).permutation(len(cats))
    return frozenset(cats[int(i)] for i in order[:n_new])


def _pick(rng: np.random.Generator, seq):
    return seq[int(rng.integers(len(seq)))]


class TemplateBackend:
    name = "template"
    model = None

    def __init__(self, catalog: Catalog, templates: Templates, min_objects: int, max_objects: int,
                 extra_part_instruction: float, balance=None):
        self.catalog = catalog
        self.templates = templates
        self.keys = sorted(catalog.objects)
        if max_objects > len(self.keys):
            raise ValueError(f"scenes.max_objects={max_objects} exceeds the {len(self.keys)} catalog objects")
        self.balance = balance if balance is not None and balance.enabled else None
        self.new_categories: frozenset[str] = frozenset()
        if self.balance is not None:
            self.new_categories = category_partition(catalog, self.balance.new_categories, self.balance.partition_seed)
            self.base_keys = [k for k in self.keys if catalog.objects[k].lvis not in self.new_categories]
            self.new_keys = [k for k in self.keys if catalog.objects[k].lvis in self.new_categories]
            if max_objects > len(self.base_keys) or not self.new_keys:
                raise ValueError(f"scenes.balance: {len(self.base_keys)} base / {len(self.new_keys)} new catalog objects "
                                 f"cannot fill scenes of up to {max_objects} objects")
        self.min_objects = min_objects
        self.max_objects = max_objects
        self.extra_part_instruction = extra_part_instruction
        self.color_words = sorted(catalog.colors)
        # adjectives that name a material or colour would contradict the drawn material ("a plastic steel knife")
        self._reserved = set(catalog.colors) | {w for m in catalog.materials for w in m.split()}

    @classmethod
    def from_config(cls, config) -> "TemplateBackend":
        catalog = load_catalog()  # the catalog in prompts/, which render and split read as well
        templates = Templates.load(DEFAULT_TEMPLATES)
        return cls(catalog, templates, config.min_objects, config.max_objects, config.extra_part_instruction,
                   config.balance)

    # -------------------------------------------------------------------------------------------------
    def _object(self, obj: CatalogObject, rng: np.random.Generator) -> dict[str, Any]:
        material = _pick(rng, obj.materials)
        color = _pick(rng, self.color_words) if obj.colors and rng.random() < 0.6 else None
        adjectives = [a for a in obj.attributes if not set(a.split()) & self._reserved]
        attribute = _pick(rng, adjectives) if adjectives and rng.random() < 0.75 else None
        # identifying phrase: colour and/or material + noun ("red plastic mug", "steel knife")
        words = []
        if color:
            words.append(color)
        if material and (rng.random() < 0.7 or not color):
            words.append(material)
        phrase = " ".join(words + [obj.name])
        return {
            "key": obj.key,
            "name": obj.name,
            "phrase": phrase,
            "attributes": [attribute] if attribute else [],
            "material": material,
            "color": color,
            "parts": list(obj.part_names),
        }

    def _describe(self, objects: list[dict], surface: str, rng: np.random.Generator) -> str:
        t = self.templates
        mentions = []
        for o in objects:
            words = " ".join(o["attributes"] + [o["phrase"]])
            mentions.append(f"{article(words)} {words}")
        listing = join_list(mentions)
        form = _pick(rng, t.forms)
        setting = _pick(rng, t.settings) if rng.random() < 0.5 else ""
        text = form.format(Objects=listing[:1].upper() + listing[1:], objects=listing, surface=surface, setting=setting)
        text = text[:1].upper() + text[1:]
        sentences = [text]
        if len(objects) >= 2:
            for _ in range(int(rng.integers(0, 3))):
                a, b = rng.choice(len(objects), size=2, replace=False)
                sentences.append(_pick(rng, t.details).format(a=objects[a]["name"], b=objects[b]["name"]))
        elif rng.random() < 0.5:
            sentences.append(_pick(rng, t.single_details).format(a=objects[0]["name"]))
        if rng.random() < 0.5:
            sentences.append(_pick(rng, t.lighting))
        # drop repeated detail sentences (same pair drawn twice)
        seen, out = set(), []
        for s in sentences:
            if s not in seen:
                seen.add(s)
                out.append(s)
        return " ".join(out)

    def _instructions(self, objects: list[dict], rng: np.random.Generator) -> list[dict]:
        t = self.templates
        out = []
        for i, o in enumerate(objects):
            first = o["parts"][0]
            out.append({"text": _pick(rng, t.object_instructions).format(phrase=o["phrase"]),
                        "level": "object", "object_index": i, "part": first})
            out.append({"text": _pick(rng, t.part_instructions).format(name=o["name"], part=first),
                        "level": "part", "object_index": i, "part": first})
            others = o["parts"][1:]
            if others and rng.random() < self.extra_part_instruction:
                part = _pick(rng, others)
                out.append({"text": _pick(rng, t.part_instructions).format(name=o["name"], part=part),
                            "level": "part", "object_index": i, "part": part})
        return out

    def generate(self, index: int, rng: np.random.Generator) -> dict[str, Any]:
        n = int(rng.integers(self.min_objects, self.max_objects + 1))
        if self.balance is None:
            keys = [self.keys[int(j)] for j in rng.choice(len(self.keys), size=n, replace=False)]
        elif rng.random() < self.balance.base_scenes:
            keys = [self.base_keys[int(j)] for j in rng.choice(len(self.base_keys), size=n, replace=False)]
        else:  # a new scene: one new-category object among base ones, at a random place in the list
            keys = [self.base_keys[int(j)] for j in rng.choice(len(self.base_keys), size=n - 1, replace=False)]
            keys.insert(int(rng.integers(n)), _pick(rng, self.new_keys))
        objects = [self._object(self.catalog.objects[k], rng) for k in keys]
        surface = _pick(rng, self.catalog.surfaces).phrase
        return {
            "description": self._describe(objects, surface, rng),
            "surface": surface,
            "objects": objects,
            "instructions": self._instructions(objects, rng),
        }
