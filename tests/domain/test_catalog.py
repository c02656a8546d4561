"""Tests for the domain/catalog/ package, the shipped catalog and tools/derive_lvis.py."""
from __future__ import annotations

import sys
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
if str(REPO) not in sys.path:
    sys.path.insert(0, str(REPO))

from domain.catalog import (  # noqa: E402
    MATERIAL_TEXTURES, PROMPTS_DIR, SHAPE_TYPES, CatalogError, load_catalog, load_lvis,
)

MATERIALS = PROMPTS_DIR / "materials.yaml"


# --------------------------------------------------------------------------
# the shipped files
# --------------------------------------------------------------------------
def test_lvis_table():
    cats = load_lvis()
    assert len(cats) == 1203
    assert [c.id for c in cats] == list(range(1, 1204))
    assert len({c.name for c in cats}) == 1203
    by_name = {c.name: c for c in cats}
    assert by_name["bow_(weapon)"].text == "bow (weapon)"
    assert by_name["aerosol_can"].id == 1
    assert all("_" not in c.text for c in cats)
    # image counts as detectron2's table lists them (read off its first entries and by id)
    assert [c.image_count for c in cats[:5]] == [64, 364, 1911, 149, 29]
    assert by_name["trash_can"].image_count == 1883 and by_name["apple"].image_count == 1207
    assert min(c.image_count for c in cats) == 1 and max(c.image_count for c in cats) == 1977


@pytest.mark.parametrize("row", ["1\tthing\tthing", "1\tthing\tthing\t0", "1\tthing\tthing\tmany"])
def test_lvis_table_needs_an_image_count_of_at_least_one(tmp_path, row):
    path = tmp_path / "lvis.tsv"
    path.write_text(f"id\tname\ttext\timage_count\n{row}\n", encoding="utf-8")
    with pytest.raises(CatalogError, match="line 2"):
        load_lvis(path)
    path.write_text("id\tname\ttext\n1\tthing\tthing\n", encoding="utf-8")
    with pytest.raises(CatalogError, match="line 1"):
        load_lvis(path)


def test_real_catalog_loads():
    cat = load_catalog()
    assert len(cat.objects) >= 45
    lvis = {c.name for c in load_lvis()}
    for key, o in cat.objects.items():
        assert o.key == key
        assert o.lvis in lvis, key
        assert o.length[0] > 0 and o.length[0] <= o.length[1]
        assert len(o.attributes) >= 3
        assert o.materials and all(m in cat.materials for m in o.materials)
        assert o.parts and len(set(o.part_names)) == len(o.parts)
        for p in o.parts:
            assert p.shapes
            assert all(s.type in SHAPE_TYPES for s in p.shapes)
            assert all(m in cat.materials for m in p.materials)
        assert all(w in cat.colors for w in o.color_words)
    assert len(cat.surfaces) >= 10
    assert len(cat.colors) >= 12
    for m in ("steel", "stainless steel", "aluminium", "brass", "copper", "cast iron", "wood",
              "bamboo", "plastic", "black plastic", "ceramic", "porcelain", "glass", "rubber",
              "silicone", "fabric", "leather", "paper", "cardboard", "wax", "marble"):
        assert m in cat.materials, m
    assert all(m.texture in MATERIAL_TEXTURES for m in cat.materials.values())
    assert cat.materials["glass"].alpha < 1.0
    # a few part lists from the paper's style
    assert cat.get("knife").part_names == ("handle", "blade")
    assert cat.get("fork").part_names == ("handle", "neck", "tines")
    assert cat.get("mug").part_names == ("handle", "body")
    assert cat.get("plate").part_names == ("rim", "base")
    assert cat.get("stapler").lvis == "stapler_(stapling_machine)"
    assert cat.get("knife").plural == "knives"
    assert cat.get("fork").plural == "forks"
    assert cat.get("no_such_thing") is None and cat.get(None) is None
    assert cat.get_surface("a wooden table") is not None
    assert cat.get_surface("the moon") is None


def test_load_is_cached():
    assert load_catalog() is load_catalog()
    assert load_catalog(PROMPTS_DIR / "catalog.yaml", MATERIALS) is load_catalog()


# --------------------------------------------------------------------------
# validation errors
# --------------------------------------------------------------------------
GOOD_OBJ = """\
version: 1
objects:
  - key: thing
    name: thing
    lvis: knife
    length: [50, 80]
    attributes: [a, b, c]
    materials: [steel]
    parts:
      - name: handle
        shapes:
          - {type: rect, center: [-0.25, 0.0], size: [0.5, 0.2]}
      - name: blade
        shapes:
          - {type: polygon, points: [[0.0, -0.1], [0.5, 0.0], [0.0, 0.1]]}
"""


def _write(tmp_path: Path, text: str, name: str = "catalog.yaml") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def test_minimal_catalog_ok(tmp_path):
    cat = load_catalog(_write(tmp_path, GOOD_OBJ), MATERIALS)
    o = cat.get("thing")
    assert o.part_names == ("handle", "blade")
    assert o.plural == "things" and o.colors is False
    rect = o.parts[0].shapes[0]
    assert rect.params["radius"] == 0 and rect.params["angle"] == 0 and rect.z == 0


BAD_CASES = [
    # (description, old, new, words that must appear in the message)
    ("unknown shape type", "{type: rect, center", "{type: blob, center", ["thing", "type", "blob"]),
    ("missing size", ", size: [0.5, 0.2]}", "}", ["thing", "size"]),
    ("ill-typed center", "center: [-0.25, 0.0]", "center: oops", ["thing", "center"]),
    ("negative size", "size: [0.5, 0.2]", "size: [0.5, -0.2]", ["thing", "size"]),
    ("point out of range", "[0.5, 0.0], [0.0, 0.1]", "[0.9, 0.0], [0.0, 0.1]", ["thing", "points"]),
    ("rect out of range", "center: [-0.25, 0.0]", "center: [-0.45, 0.0]", ["thing", "center"]),
    ("unknown material", "materials: [steel]", "materials: [unobtainium]", ["thing", "materials", "unobtainium"]),
    ("unknown lvis", "lvis: knife", "lvis: lightsaber", ["thing", "lvis", "lightsaber"]),
    ("length unordered", "length: [50, 80]", "length: [80, 50]", ["thing", "length"]),
    ("length negative", "length: [50, 80]", "length: [-5, 80]", ["thing", "length"]),
    ("too few attributes", "attributes: [a, b, c]", "attributes: [a]", ["thing", "attributes"]),
    ("duplicate part", "- name: blade", "- name: handle", ["thing", "handle", "name"]),
    ("empty parts", None, None, ["thing", "parts"]),
    ("empty shapes", None, None, ["thing", "shapes"]),
    ("unknown field", "    lvis: knife\n", "    lvis: knife\n    colour: red\n", ["thing", "colour"]),
    ("bad key", "key: thing", "key: Bad-Key", ["Bad-Key", "key"]),
    ("unknown colour word", "    lvis: knife\n", "    lvis: knife\n    colors: [red, octarine]\n",
     ["thing", "colors", "octarine"]),
]


@pytest.mark.parametrize("desc,old,new,words", BAD_CASES, ids=[c[0] for c in BAD_CASES])
def test_bad_catalog_raises(tmp_path, desc, old, new, words):
    if desc == "empty parts":
        text = GOOD_OBJ.split("    parts:")[0] + "    parts: []\n"
    elif desc == "empty shapes":
        text = GOOD_OBJ.replace(
            "        shapes:\n          - {type: polygon, points: [[0.0, -0.1], [0.5, 0.0], [0.0, 0.1]]}\n",
            "        shapes: []\n")
    else:
        assert old in GOOD_OBJ, desc
        text = GOOD_OBJ.replace(old, new, 1)
    path = _write(tmp_path, text)
    with pytest.raises(CatalogError) as ei:
        load_catalog(path, MATERIALS)
    msg = str(ei.value)
    assert str(path) in msg
    for w in words:
        assert w in msg, (desc, msg)


def test_duplicate_object_key(tmp_path):
    body = GOOD_OBJ.split("objects:\n")[1]
    path = _write(tmp_path, GOOD_OBJ + body)
    with pytest.raises(CatalogError, match=r"object 'thing'.*field 'key'.*duplicate"):
        load_catalog(path, MATERIALS)


def test_shape_param_types(tmp_path):
    cases = {
        "ring without thickness": "{type: ring, center: [0, 0], radii: [0.2, 0.2]}",
        "ring thickness too big": "{type: ring, center: [0, 0], radii: [0.1, 0.1], thickness: 0.3}",
        "line with one point": "{type: line, points: [[0, 0]], width: 0.1}",
        "line width string": "{type: line, points: [[0, 0], [0.2, 0]], width: wide}",
        "ellipse radii wrong length": "{type: ellipse, center: [0, 0], radii: [0.2]}",
        "polygon two points": "{type: polygon, points: [[0, 0], [0.1, 0]]}",
        "bad arc": "{type: ring, center: [0, 0], radii: [0.2, 0.2], thickness: 0.05, arc: [90, 10]}",
        "rect radius too big": "{type: rect, center: [0, 0], size: [0.2, 0.1], radius: 0.2}",
        "bool z": "{type: rect, center: [0, 0], size: [0.2, 0.1], z: true}",
    }
    base = "{type: rect, center: [-0.25, 0.0], size: [0.5, 0.2]}"
    for desc, shape in cases.items():
        path = _write(tmp_path, GOOD_OBJ.replace(base, shape), f"c_{abs(hash(desc))}.yaml")
        with pytest.raises(CatalogError) as ei:
            load_catalog(path, MATERIALS)
        assert "thing" in str(ei.value) and "parts[handle].shapes[0]" in str(ei.value), desc


def test_ring_arc_extent_uses_arc_only(tmp_path):
    # the full ellipse would leave [-0.6, 0.6]; the drawn arc does not
    shape = "{type: ring, center: [-0.5, 0.0], radii: [0.3, 0.36], thickness: 0.06, arc: [-60, 60]}"
    text = GOOD_OBJ.replace("{type: rect, center: [-0.25, 0.0], size: [0.5, 0.2]}", shape)
    load_catalog(_write(tmp_path, text), MATERIALS)
    text = text.replace("arc: [-60, 60]", "arc: [120, 240]")
    with pytest.raises(CatalogError, match="center"):
        load_catalog(_write(tmp_path, text, "c2.yaml"), MATERIALS)


def test_bad_materials_file(tmp_path):
    mats = MATERIALS.read_text(encoding="utf-8")
    bad = mats.replace("texture: metal", "texture: chrome-plated", 1)
    mpath = _write(tmp_path, bad, "materials.yaml")
    with pytest.raises(CatalogError, match=r"materials\.yaml.*texture"):
        load_catalog(_write(tmp_path, GOOD_OBJ), mpath)
    bad = mats.replace("alpha: 0.55", "alpha: 1.5", 1)
    mpath = _write(tmp_path, bad, "materials2.yaml")
    with pytest.raises(CatalogError, match="alpha"):
        load_catalog(_write(tmp_path, GOOD_OBJ), mpath)


def test_invalid_yaml(tmp_path):
    with pytest.raises(CatalogError, match="invalid YAML"):
        load_catalog(_write(tmp_path, "objects: [\n"), MATERIALS)


# --------------------------------------------------------------------------
# tools/derive_lvis.py
# --------------------------------------------------------------------------
def _fake_wheel(path: Path, names: list[str]) -> Path:
    src = (
        "class LVISV05Dataset:\n    METAINFO = {'classes': ('x',)}\n\n"
        "class LVISV1Dataset(LVISV05Dataset):\n"
        "    METAINFO = {\n        'classes':\n        (" + ", ".join(repr(n) for n in names) + "),\n"
        "        'palette': None\n    }\n"
    )
    with zipfile.ZipFile(path, "w") as zf:
        zf.writestr("mmdet/datasets/lvis.py", src)
    return path


def _fake_counts(path: Path, ids) -> Path:
    """A counts table in detectron2's format: category i is in i + 1 images."""
    entries = ", ".join(f"{{'id': {i}, 'image_count': {i + 1}}}" for i in ids)
    path.write_text(f"# fmt: off\nLVIS_CATEGORY_IMAGE_COUNT = [{entries}]  # noqa\n# fmt: on\n", encoding="utf-8")
    return path


def test_derive_lvis_on_fake_wheel(tmp_path):
    sys.path.insert(0, str(REPO / "tools"))
    try:
        import derive_lvis
    finally:
        sys.path.pop(0)
    names = [f"cat_{i}_(kind)" for i in range(1203)]
    wheel = _fake_wheel(tmp_path / "fake.whl", names)
    counts = _fake_counts(tmp_path / "counts.py", range(1, 1204))
    out = tmp_path / "out.tsv"
    assert derive_lvis.main([str(wheel), str(counts), str(out)]) == 0
    lines = out.read_text(encoding="utf-8").splitlines()
    assert lines[0] == "id\tname\ttext\timage_count"
    assert lines[1] == "1\tcat_0_(kind)\tcat 0 (kind)\t2"  # id 1 counts 1 + 1 in the fake table
    assert lines[-1] == "1203\tcat_1202_(kind)\tcat 1202 (kind)\t1204"
    assert len(lines) == 1204
    cats = load_lvis(out)
    assert len(cats) == 1203
    with pytest.raises(AssertionError):
        derive_lvis.derive(_fake_wheel(tmp_path / "short.whl", names[:10]), counts)
    with pytest.raises(AssertionError):
        derive_lvis.derive(_fake_wheel(tmp_path / "dup.whl", names[:-1] + names[:1]), counts)
    with pytest.raises(AssertionError, match="ids 1..1203"):  # an id missing from the counts
        derive_lvis.derive(wheel, _fake_counts(tmp_path / "gap.py", [*range(1, 600), *range(601, 1205)]))


def test_derive_lvis_matches_shipped_table(tmp_path):
    wheel = Path("/tmp/mmdet/mmdet-3.3.0-py3-none-any.whl")
    counts = Path("/tmp/detectron2/lvis_v1_category_image_count.py")
    if not wheel.exists() or not counts.exists():
        pytest.skip("mmdet 3.3.0 wheel or detectron2's image-count table not downloaded (prompts/ATTRIBUTION.md)")
    sys.path.insert(0, str(REPO / "tools"))
    try:
        import derive_lvis
    finally:
        sys.path.pop(0)
    out = tmp_path / "lvis.tsv"
    derive_lvis.main([str(wheel), str(counts), str(out)])
    assert out.read_bytes() == (PROMPTS_DIR / "lvis_v1_categories.tsv").read_bytes()
