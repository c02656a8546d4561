"""Tests for the procedural renderer, stages/render/procedural/ (and a smoke test of the sheet tool)."""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[3]
if str(REPO) not in sys.path:
    sys.path.insert(0, str(REPO))

from domain.catalog import PROMPTS_DIR, load_catalog  # noqa: E402
from stages.render.procedural import (  # noqa: E402
    REASON_NO_GEOMETRY, REASON_NO_ROOM, REASON_PART_MISMATCH, Rendered, rasterize_object,
    render_scene,
)

MATERIALS = PROMPTS_DIR / "materials.yaml"

SLAB_CATALOG = """\
version: 1
objects:
  - key: slab
    name: slab
    lvis: book
    length: [100, 100]
    attributes: [flat, plain, test]
    materials: [plastic]
    colors: true
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.0, 0.0], size: [1.0, 0.5]}
  - key: lolly
    name: lolly
    lvis: lollipop
    length: [80, 80]
    attributes: [round, sweet, test]
    materials: [plastic]
    parts:
      - name: stick
        shapes:
          - {type: rect, center: [-0.25, 0.0], size: [0.5, 0.1]}
      - name: candy
        shapes:
          - {type: ellipse, center: [0.25, 0.0], radii: [0.25, 0.25]}
"""


@pytest.fixture(scope="module")
def catalog():
    return load_catalog()


@pytest.fixture()
def slab_catalog(tmp_path):
    p = tmp_path / "catalog.yaml"
    p.write_text(SLAB_CATALOG, encoding="utf-8")
    return load_catalog(p, MATERIALS)


def spec(cat, key, **kw):
    o = cat.get(key)
    d = {"key": key, "name": o.name, "material": o.materials[0], "color": None,
         "parts": list(o.part_names)}
    d.update(kw)
    return d


# --------------------------------------------------------------------------
# rasterisation with answers worked out by hand
# --------------------------------------------------------------------------
def _bbox(mask):
    ys, xs = np.nonzero(mask)
    return xs.max() - xs.min() + 1, ys.max() - ys.min() + 1


def test_rect_area_axis_aligned(slab_catalog):
    slab = slab_catalog.get("slab")
    lab = rasterize_object(slab, {"cx": 200.25, "cy": 150.25, "angle_deg": 0.0, "length_px": 100.0},
                           416, 416)
    m = lab == 1
    assert lab.dtype == np.uint8 and lab.shape == (416, 416)
    assert set(np.unique(lab)) == {0, 1}
    w, h = _bbox(m)
    assert abs(w - 100) <= 1 and abs(h - 50) <= 1
    assert abs(int(m.sum()) - 5000) <= 100 + 50 + 1
    # centred where asked
    ys, xs = np.nonzero(m)
    assert abs(xs.mean() - 200.25) < 1.0 and abs(ys.mean() - 150.25) < 1.0


def test_rect_rotated(slab_catalog):
    slab = slab_catalog.get("slab")
    m90 = rasterize_object(slab, {"cx": 200.25, "cy": 200.25, "angle_deg": 90.0, "length_px": 100.0},
                           416, 416) == 1
    w, h = _bbox(m90)
    assert abs(w - 50) <= 1 and abs(h - 100) <= 1
    m45 = rasterize_object(slab, {"cx": 200.25, "cy": 200.25, "angle_deg": 45.0, "length_px": 100.0},
                           416, 416) == 1
    assert abs(int(m45.sum()) - 5000) <= 150
    w, h = _bbox(m45)
    expect = (100 + 50) / np.sqrt(2)
    assert abs(w - expect) <= 2 and abs(h - expect) <= 2


def test_two_part_geometry(slab_catalog):
    lolly = slab_catalog.get("lolly")
    lab = rasterize_object(lolly, {"cx": 100.5, "cy": 100.5, "angle_deg": 0.0, "length_px": 80.0},
                           200, 200)
    stick, candy = lab == 1, lab == 2
    # candy: circle of radius 20 px -> ~1257 px; it is drawn after the stick, so on top
    assert abs(int(candy.sum()) - np.pi * 20 ** 2) < 0.06 * np.pi * 20 ** 2
    # stick: 40 x 8 px, its right end hidden under the circle's left edge
    assert 250 < int(stick.sum()) <= 41 * 9
    # (OpenCV fills inclusively: an edge at x = 140.5 may cover pixel 141)
    assert np.nonzero(stick)[1].min() in (60, 61) and np.nonzero(candy)[1].max() in (140, 141)
    # flip mirrors y: same counts for this symmetric object
    labf = rasterize_object(lolly, {"cx": 100.5, "cy": 100.5, "angle_deg": 0.0, "length_px": 80.0,
                                    "flip": True}, 200, 200)
    assert abs(int((labf == 2).sum()) - int(candy.sum())) <= 2


def test_every_catalog_part_visible_at_min_length(catalog):
    for key, o in catalog.objects.items():
        for angle in (0.0, 37.0, 90.0):
            lab = rasterize_object(o, {"cx": 208.3, "cy": 208.6, "angle_deg": angle,
                                       "length_px": o.length[0]}, 416, 416)
            counts = np.bincount(lab.ravel(), minlength=len(o.parts) + 1)[1:]
            assert (counts >= 40).all(), (key, angle, dict(zip(o.part_names, counts.tolist())))


# --------------------------------------------------------------------------
# render_scene invariants
# --------------------------------------------------------------------------
def _random_specs(cat, rng, n):
    keys = list(cat.objects)
    pick = rng.choice(len(keys), size=n, replace=False)
    out = []
    for i in pick:
        o = cat.objects[keys[int(i)]]
        color = None
        if o.colors:
            words = o.color_words or tuple(cat.colors)
            color = words[int(rng.integers(len(words)))]
        out.append({"key": o.key, "name": o.name,
                    "material": o.materials[int(rng.integers(len(o.materials)))],
                    "color": color, "parts": list(o.part_names)})
    return out


def _check_invariants(r: Rendered, specs, cat, H, W, min_visible=0.6, min_part_visible=0.3):
    assert r.image.shape == (H, W, 3) and r.image.dtype == np.uint8
    assert len(r.object_masks) == len(specs) == len(r.part_masks) == len(r.poses)
    union = np.zeros((H, W), dtype=np.int32)
    for i, s in enumerate(specs):
        om = r.object_masks[i]
        assert om.shape == (H, W) and om.dtype == bool
        union += om
        o = cat.get(s.get("key")) if isinstance(s.get("key"), str) else None
        # one mask per part name the caller gave (== the catalog's parts when rendered)
        assert len(r.part_masks[i]) == len(s.get("parts") or [])
        pm_sum = np.zeros((H, W), dtype=np.int32)
        for pm in r.part_masks[i]:
            assert pm.shape == (H, W) and pm.dtype == bool
            pm_sum += pm
        assert pm_sum.max(initial=0) <= 1, "part masks overlap"
        assert np.array_equal(pm_sum.astype(bool), om), "object mask != union of part masks"
        if r.poses[i] is None:
            assert not om.any()
            continue
        # masks are exactly labels == id
        for pm, lid in zip(r.part_masks[i], r.label_ids[i]):
            assert np.array_equal(pm, r.labels == lid)
        # visibility: recompute the drawn (in-frame) area from the pose
        lab = rasterize_object(o, r.poses[i], W, H)
        drawn = lab > 0
        assert not (om & ~drawn).any(), "visible pixels outside the drawn silhouette"
        assert om.sum() >= min_visible * drawn.sum() - 1e-9
        for p, pm in enumerate(r.part_masks[i]):
            dp = (lab == p + 1).sum()
            assert dp > 0
            assert pm.sum() >= min_part_visible * dp - 1e-9
    assert union.max(initial=0) <= 1, "object masks overlap"


def test_invariants_random_scenes(catalog):
    occluded = 0
    for seed in range(12):
        rng = np.random.default_rng(seed)
        specs = _random_specs(catalog, rng, int(rng.integers(3, 6)))
        surf = catalog.surface_phrases[seed % len(catalog.surface_phrases)]
        H, W = (416, 416) if seed % 3 else (300, 480)
        r = render_scene(specs, surf, catalog, width=W, height=H, rng=rng)
        _check_invariants(r, specs, catalog, H, W)
        depths = [p["depth"] for p in r.poses if p is not None]
        assert depths == list(range(len(depths)))
        for i, p in enumerate(r.poses):
            if p is None:
                continue
            lo, hi = catalog.get(specs[i]["key"]).length
            sc = min(H, W) / 416
            assert lo * sc - 1e-6 <= p["length_px"] <= hi * sc + 1e-6
            full = (rasterize_object(catalog.get(specs[i]["key"]), p, W, H) > 0).sum()
            occluded += int(r.object_masks[i].sum() < full)
    assert occluded > 0, "no occlusion at all in 12 scenes"


def test_min_visible_parameter(catalog):
    rng = np.random.default_rng(7)
    specs = [spec(catalog, k) for k in ("plate", "frying_pan", "book", "cutting_board", "bowl")]
    r = render_scene(specs, "a wooden table", catalog, width=300, height=300, rng=rng,
                     min_visible=0.9, max_tries=40)
    _check_invariants(r, specs, catalog, 300, 300, min_visible=0.9)


def test_determinism(catalog):
    specs = _random_specs(catalog, np.random.default_rng(3), 4)
    a = render_scene(specs, "a marble countertop", catalog, rng=np.random.default_rng(11))
    b = render_scene(specs, "a marble countertop", catalog, rng=np.random.default_rng(11))
    c = render_scene(specs, "a marble countertop", catalog, rng=np.random.default_rng(12))
    assert a.image.tobytes() == b.image.tobytes()
    assert all(np.array_equal(x, y) for x, y in zip(a.object_masks, b.object_masks))
    assert a.poses == b.poses and a.unrendered == b.unrendered
    assert a.image.tobytes() != c.image.tobytes()


def test_unrendered_reasons(catalog):
    specs = [
        spec(catalog, "knife"),
        {"key": "laptop", "name": "laptop", "material": "plastic", "color": None, "parts": ["screen"]},
        spec(catalog, "mug", parts=["handle"]),
        {"key": None, "name": "thing", "material": None, "color": None, "parts": []},
        spec(catalog, "fork"),
    ]
    r = render_scene(specs, "a white desk", catalog, rng=np.random.default_rng(0))
    reasons = {i: code for i, code, _ in r.unrendered}
    assert reasons == {1: REASON_NO_GEOMETRY, 2: REASON_PART_MISMATCH, 3: REASON_NO_GEOMETRY}
    assert "laptop" in dict((i, d) for i, _, d in r.unrendered)[1]
    for i in (1, 2, 3):
        assert r.poses[i] is None and not r.object_masks[i].any()
        assert all(not m.any() for m in r.part_masks[i])
    # unrendered objects get one empty mask per part name given
    assert [len(r.part_masks[i]) for i in (1, 2, 3)] == [1, 1, 0]
    assert r.poses[0] is not None and r.poses[4] is not None
    _check_invariants(r, specs, catalog, 416, 416)


def test_no_room(catalog):
    specs = [spec(catalog, "cutting_board") for _ in range(10)]
    r = render_scene(specs, "a tiled floor", catalog, width=200, height=200,
                     rng=np.random.default_rng(1), max_tries=8)
    codes = [c for _, c, _ in r.unrendered]
    assert REASON_NO_ROOM in codes
    assert any(p is not None for p in r.poses)
    for i, code, _ in r.unrendered:
        assert code == REASON_NO_ROOM and r.poses[i] is None and not r.object_masks[i].any()
        assert len(r.part_masks[i]) == 2
    _check_invariants(r, specs, catalog, 200, 200)


def test_unknown_surface(catalog):
    with pytest.raises(ValueError, match="surface"):
        render_scene([spec(catalog, "knife")], "the surface of the moon", catalog,
                     rng=np.random.default_rng(0))


def test_colour_word_tints(slab_catalog):
    means = {}
    for word in ("red", "blue"):
        s = {"key": "slab", "name": "slab", "material": "plastic", "color": word, "parts": ["body"]}
        r = render_scene([s], "a white desk", slab_catalog, rng=np.random.default_rng(5))
        means[word] = r.image[r.object_masks[0]].mean(axis=0)
    assert means["red"][0] > means["red"][2] + 60
    assert means["blue"][2] > means["blue"][0] + 60


def test_empty_scene(catalog):
    r = render_scene([], "a grey carpet", catalog, width=64, height=48, rng=np.random.default_rng(0))
    assert r.image.shape == (48, 64, 3) and r.object_masks == [] and r.unrendered == []


def test_sheet_smoke(catalog):
    from stages.render.sheet import render_sheet
    sheet = render_sheet(catalog, n=2, seed=0, size=96)
    assert sheet.ndim == 3 and sheet.shape[2] == 3 and sheet.dtype == np.uint8
