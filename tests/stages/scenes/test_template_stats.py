"""Statistics and grammar of the template scenes backend (stages/scenes/template.py) over thousands of scenes.

The checks read the generated text only (and the catalog / templates as data); they do not call the
generator's own text helpers, so a slip in those helpers shows up here.
"""

import re
from collections import Counter

import numpy as np
import pytest
import yaml

from domain.catalog import PROMPTS_DIR, catalog_sides, load_catalog
from pipeline.ids import rng_for, sample_id
from stages.scenes import MAX_OBJECTS, BalanceParams, ScenesConfig, validate_scene
from stages.scenes.template import TemplateBackend, article

N_SCENES = 2500
TEMPLATES = yaml.safe_load((PROMPTS_DIR / "templates.yaml").read_text())

# materials whose name already says the colour: a colour word must never stand right before them
COLOUR_FIXING = ("black plastic", "white plastic", "clear plastic", "tinted glass", "stainless steel", "silver",
                 "gold", "golden", "brass", "bronze", "copper", "chrome", "cast iron", "walnut", "oak", "bamboo")
SINGULAR_VERBS = {"is", "was", "has", "rests", "lies", "sits", "points", "overlaps", "leans", "casts", "looks",
                  "appears", "catches", "shows", "seems", "stands"}
PLURAL_VERBS = {"are", "were", "have", "rest", "lie", "sit", "point", "overlap", "lean", "cast", "look", "appear",
                "catch", "show", "seem", "stand"}


def expected_article(word: str) -> str:
    """How English picks a / an for the sound of the next word (a small table of exceptions)."""
    head = re.split(r"[\s-]", word)[0]
    if (len(head) > 1 and head.isupper()) or re.match(r"^[A-Za-z]-", word):  # letter names: an LED, a TV, an X-ray
        return "an" if head[0].lower() in "aefhilmnorsx" else "a"
    w = word.lower()
    if w.startswith(("hour", "honest", "honour", "honor", "heir")):
        return "an"
    if w.startswith(("uni", "use", "usu", "usa", "usb", "uk", "eu", "one", "once", "ubiq", "ure", "uti", "ute")):
        return "a"
    return "an" if w[0] in "aeiou" else "a"


def whole(term: str) -> re.Pattern:
    return re.compile(rf"(?<![\w-]){re.escape(term)}(?![\w-])", re.IGNORECASE)


@pytest.fixture(scope="module")
def catalog():
    return load_catalog()


@pytest.fixture(scope="module")
def scenes():
    backend = TemplateBackend.from_config(ScenesConfig())
    return [backend.generate(i, np.random.default_rng(i)) for i in range(N_SCENES)]


@pytest.fixture(scope="module")
def odd_scenes():
    """Scenes of one to ten objects (single-object openers, long lists)."""
    backend = TemplateBackend.from_config(ScenesConfig(min_objects=1, max_objects=MAX_OBJECTS))
    return [backend.generate(i, np.random.default_rng(10_000 + i)) for i in range(600)]


# --- the catalog -----------------------------------------------------------------------------------------
def test_catalog_counts(catalog):
    objects = list(catalog.objects.values())
    cats = Counter(o.lvis for o in objects)
    assert len(objects) >= 150
    assert len(cats) >= 100
    assert sum(n > 1 for n in cats.values()) >= 10  # several types share an LVIS category (knives, spoons)
    names = [o.name for o in objects] + [o.plural for o in objects if o.plural != o.name]
    assert len(set(names)) == len(names), [n for n, k in Counter(names).items() if k > 1]
    for o in objects:
        assert len(o.parts) >= 2, o.key  # a part-level instruction needs a part that is not the whole object


def test_catalog_words_do_not_name_other_objects(catalog):
    """A part, attribute or material that names a catalog object would make the texts ambiguous ("hold the
    laptop by the keys" next to a key), as the LLM reply checker sees them."""
    terms = {t: o.key for o in catalog.objects.values() for t in (o.name, o.plural)}
    colours = set(catalog.colors)
    for o in catalog.objects.values():
        assert o.name not in colours and not set(o.name.split()) & {"a", "an", "the"}, o.key
        for word in o.part_names + o.attributes + o.materials:
            clash = [t for t, k in terms.items() if k != o.key and whole(t).search(word)]
            assert not clash, (o.key, word, clash)
        for p in o.part_names:
            assert p != o.name and not set(p.split()) & set(o.name.split()), (o.key, p)


def test_template_text_names_no_object(catalog):
    """Detail, lighting and background sentences must not mention a catalog object the scene may not hold."""
    terms = sorted({t for o in catalog.objects.values() for t in (o.name, o.plural)}, key=len, reverse=True)

    def texts(node):
        if isinstance(node, str):
            yield node
        elif isinstance(node, dict):
            for v in node.values():
                yield from texts(v)
        elif isinstance(node, list):
            for v in node:
                yield from texts(v)

    for text in texts(TEMPLATES["description"]):
        bare = re.sub(r"\{\w+\}", " ", text)
        hits = [t for t in terms if whole(t).search(bare)]
        assert not hits, (text, hits)


def test_article_helper_by_sound():
    cases = {"umbrella": "an", "usb": "a", "hour": "an", "honest": "an", "unicorn": "a", "European": "a",
             "one-off": "a", "egg": "an", "LED": "an", "TV": "a", "X-ray": "an", "ukulele": "a", "heavy": "a",
             "old": "an", "utility": "a", "unopened": "an"}
    assert {w: article(w) for w in cases} == cases
    assert all(expected_article(w) == a for w, a in cases.items())


# --- lengths ------------------------------------------------------------------------------------------------
def test_description_lengths_spread_like_the_paper(scenes):
    """Fig. 2b of the paper: descriptions of about 10 to 100 words, 54 on average. Both tails must be real
    (at least a tenth of the scenes below 30 words and above 75), not a narrow band around the mean."""
    n = np.array([len(s["description"].split()) for s in scenes[:2000]])
    assert n.min() >= 8 and n.max() <= 110
    assert 48 <= n.mean() <= 60
    assert (n < 30).mean() >= 0.10 and (n > 75).mean() >= 0.10
    # and spread over the whole range, not two clumps
    hist = np.histogram(n, bins=[0, 20, 30, 40, 50, 60, 70, 80, 90, 111])[0]
    assert (hist[1:] >= 40).all(), hist


# --- grammar -------------------------------------------------------------------------------------------------
def tokens(text: str) -> list[str]:
    return re.findall(r"[A-Za-z][A-Za-z'-]*|[.,;:!?]", text)


def sentences(text: str) -> list[str]:
    return re.split(r"(?<=[.?!])\s+", text)


def grammar_slips(scene: dict, catalog) -> list[str]:
    desc = scene["description"]
    colours = set(catalog.colors)
    slips = []
    if "  " in desc or re.search(r"\s[.,]|[.,]{2}|\bthe the\b", desc, re.IGNORECASE):
        slips.append("spacing or punctuation")
    for s in sentences(desc):
        if not (s[:1].isupper() and s.endswith((".", "?"))):
            slips.append(f"sentence case / end: {s!r}")
    toks = tokens(desc)
    for a, b in zip(toks, toks[1:]):
        if a.lower() == b.lower() and a.isalpha():
            slips.append(f"repeated word {a!r}")
        if a.lower() in colours and b.lower() in colours:
            slips.append(f"two colour words {a} {b}")
        if a.lower() in ("a", "an") and b[0].isalpha() and a.lower() != expected_article(b):
            slips.append(f"article {a} {b}")
    fixing = "|".join(re.escape(m) for m in COLOUR_FIXING)
    for m in re.finditer(rf"\b({'|'.join(colours)}) ({fixing})\b", desc):
        slips.append(f"colour before a colour-fixing material: {m.group()!r}")
    # a material word goes after the colour ("a red ceramic mug"); condition words go before it ("a ripe red apple")
    material_words = ({w for m in catalog.materials for w in m.split()} - colours
                      - set(TEMPLATES["grammar"]["condition_materials"]))
    for m in re.finditer(rf"\b({'|'.join(sorted(material_words))}) ({'|'.join(colours)})\b", desc):
        slips.append(f"material before colour: {m.group()!r}")
    purposes = set(TEMPLATES["grammar"]["purpose_adjectives"])
    origins = set(TEMPLATES["grammar"]["origin_adjectives"])
    for o in scene["objects"]:
        entry = catalog.get(o["key"])
        phrase_words = o["phrase"].split()
        words = [a for a in o["attributes"] if a not in phrase_words] + phrase_words
        if len(words) != len(set(words)):
            slips.append(f"a word repeats in {o['attributes']} {o['phrase']!r}")
        phrase = phrase_words
        if o["color"] is not None and o["color"] not in phrase:
            slips.append(f"colour {o['color']} not in the phrase {o['phrase']!r}")
        for a in o["attributes"]:
            if a in purposes and phrase[-len(entry.name.split()) - 1] != a:
                slips.append(f"purpose word {a!r} not next to the noun in {o['phrase']!r}")
            if a not in purposes | origins and a in phrase:
                slips.append(f"lead adjective {a!r} inside the phrase {o['phrase']!r}")
        plural_only = entry.plural == entry.name
        if plural_only:
            if not re.search(rf"\b[Aa] pair of (?:[\w'-]+ )*?{re.escape(o['phrase'])}\b", desc):
                slips.append(f"plural-only noun {o['name']!r} without 'a pair of'")
            if re.search(rf"\ban? (?!pair\b)(?:(?!the\b|of\b|and\b)[\w'-]+ ){{0,4}}{re.escape(o['name'])}\b", desc):
                slips.append(f"'a' before the plural-only noun {o['name']!r}")
        # "the NAME <verb>" where NAME is the subject (not "part of the NAME is", "the mug and the NAME are")
        subject = re.compile(rf"(?<!of )(?<!and )(?<!between )\b[Tt]he {re.escape(o['name'])} (\w+)")
        for s in sentences(desc):
            for m in subject.finditer(s):
                verb = m.group(1).lower()
                if (plural_only and verb in SINGULAR_VERBS) or (not plural_only and verb in PLURAL_VERBS):
                    slips.append(f"verb agreement: {s!r}")
            if s.startswith(f"The {o['name']} ") and (" its " if plural_only else " their ") in s:
                slips.append(f"pronoun agreement: {s!r}")
    for ins in scene["instructions"]:
        entry = catalog.get(scene["objects"][ins["object_index"]]["key"])
        wrong = (" its ", " it up") if entry.plural == entry.name else (" their ", " them up")
        if any(w in ins["text"] for w in wrong):
            slips.append(f"pronoun agreement: {ins['text']!r}")
    return slips


def test_no_grammar_slips(scenes, odd_scenes, catalog):
    slips = Counter()
    examples = {}
    for s in scenes + odd_scenes:
        for slip in grammar_slips(s, catalog):
            key = slip.split(":")[0].split("'")[0]
            slips[key] += 1
            examples.setdefault(key, (slip, s["description"], [o["phrase"] for o in s["objects"]]))
    assert not slips, examples


def test_the_checker_finds_the_old_slips(catalog):
    """The slips the old template made are caught by the checks above."""
    base = {"objects": [], "instructions": []}
    for text in ("A cracked red black plastic cell phone on a white desk.",  # colour + colour-fixing material
                 "A red stainless steel fork and a knife on a white desk.",
                 "A ceramic red mug on a white desk.",
                 "A umbrella and a fork on the the desk.",
                 "An usb stick on a desk."):
        assert grammar_slips(base | {"description": text}, catalog), text
    shades = {"key": "sunglasses", "name": "sunglasses", "phrase": "sunglasses", "attributes": [], "color": None,
              "material": "plastic", "parts": ["frame", "lenses"]}
    assert grammar_slips({"description": "A sunglasses on a white desk.", "objects": [shades], "instructions": []},
                         catalog)
    mug = {"key": "mug", "name": "mug", "phrase": "red ceramic mug", "attributes": ["coffee"], "color": "red",
           "material": "ceramic", "parts": ["handle", "body"]}
    assert grammar_slips({"description": "A coffee red ceramic mug on a white desk.", "objects": [mug],
                          "instructions": []}, catalog)
    scissors = {"key": "scissors", "name": "scissors", "phrase": "scissors", "attributes": [], "color": None,
                "material": "plastic", "parts": ["handles", "blades"]}
    scene = {"description": "A pair of scissors on a white desk. The scissors is tilted at an angle.",
             "objects": [scissors],
             "instructions": [{"text": "Pick up the scissors by its handles.", "level": "part", "object_index": 0,
                               "part": "handles"}]}
    found = grammar_slips(scene, catalog)
    assert any("verb agreement" in f for f in found) and any("pronoun" in f for f in found)


def test_texts_name_their_objects_and_parts(scenes, catalog):
    """What the strict LLM-reply checker asks of every scene, checked on the template's own output."""
    for s in scenes[:800]:
        assert validate_scene(s) is None
        names = [o["name"] for o in s["objects"]]
        for o in s["objects"]:
            assert whole(o["name"]).search(s["description"]), (o["name"], s["description"])
            assert whole(o["name"]).search(o["phrase"]) and o["phrase"] in s["description"]
        for ins in s["instructions"]:
            o = s["objects"][ins["object_index"]]
            assert whole(o["name"]).search(ins["text"])
            others = [n for n in names if n != o["name"] and not whole(n).search(o["name"])]
            assert not any(whole(n).search(ins["text"]) for n in others), (ins["text"], others)
            if ins["level"] == "part":
                assert whole(ins["part"]).search(ins["text"])
            else:
                assert not any(whole(p).search(ins["text"]) for p in o["parts"]), ins["text"]


# --- determinism and balance ----------------------------------------------------------------------------------
def test_same_index_and_seed_give_the_same_scene():
    a = TemplateBackend.from_config(ScenesConfig())
    b = TemplateBackend.from_config(ScenesConfig())  # a fresh backend: no state carried between scenes
    seed = 20261213
    for i in (0, 1, 17, 999):
        rng = lambda: rng_for(seed, sample_id(seed, i), "scenes")  # noqa: E731
        first = a.generate(i, rng())
        a.generate(i + 1, rng_for(seed, sample_id(seed, i + 1), "scenes"))
        assert first == a.generate(i, rng()) == b.generate(i, rng())
    other = a.generate(0, rng_for(seed + 1, sample_id(seed + 1, 0), "scenes"))
    assert other != a.generate(0, rng_for(seed, sample_id(seed, 0), "scenes"))


def test_balance_new_scenes_hold_exactly_one_new_object(catalog):
    backend = TemplateBackend.from_config(ScenesConfig())
    new = catalog_sides(0.7).new_catalog_categories  # the split rule's new side: 172 - 120 categories
    assert len(new) == 52
    assert backend.new_categories == new
    per_scene, seen_new = [], Counter()
    for i in range(3000):
        s = backend.generate(i, np.random.default_rng(i))
        lv = [catalog.objects[o["key"]].lvis for o in s["objects"]]
        k = sum(c in new for c in lv)
        assert k <= 1, lv
        per_scene.append(k)
        seen_new.update(c for c in lv if c in new)
    share = np.mean(per_scene)
    assert abs(share - 0.3) < 0.035  # base_scenes = 0.7; binomial sd 0.008
    # a new scene draws its category first: every new category shows up, and the counts scatter like a uniform
    # draw (dispersion index var / mean about 1; 2 is five standard errors away for 50 categories)
    assert set(seen_new) == new
    counts = np.array([seen_new[c] for c in sorted(new)])
    assert counts.var(ddof=1) / counts.mean() < 2.0


def test_balance_off_mixes_categories():
    b = TemplateBackend.from_config(ScenesConfig(balance=BalanceParams(enabled=False)))
    cats = load_catalog()
    new = catalog_sides(0.7).new_catalog_categories
    mixed = 0
    for i in range(300):
        lv = [cats.objects[o["key"]].lvis for o in b.generate(i, np.random.default_rng(i))["objects"]]
        mixed += sum(c in new for c in lv) >= 2
    assert mixed > 0
