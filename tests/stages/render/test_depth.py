"""Depth images (stages/render/depth.py): heights and depths worked out by hand on tiny catalog objects,
stacking against the renderer's label map, the PNG codec, and depth through the render stage, the shards
and the exports."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

import schemas
from domain.catalog import PROMPTS_DIR, load_catalog
from pipeline.config import ConfigError, RunParams, build
from domain.images import ImageDecodeError, encode_png
from domain.masks import decode_mask, encode_mask
from pipeline.runner import run_stage
from pipeline.store import ChunkStore
from stages.render import RenderConfig, RenderStage
from domain.images import decode_depth_png, encode_depth_png
from stages.render.depth import DepthParams, depth_map, height_map, part_kind, surface_depth
from stages.render.procedural import rasterize_object, render_scene

# Three test objects, each 100 px long at length_px = 100.
CATALOG = """\
version: 1
objects:
  - key: slab
    name: slab
    lvis: book
    length: [100, 100]
    attributes: [flat, plain, test]
    materials: [plastic]
    parts:
      - name: body
        shapes:
          - {type: rect, center: [0.0, 0.0], size: [1.0, 0.5]}
  - key: disc
    name: disc
    lvis: plate
    length: [100, 100]
    attributes: [round, plain, test]
    materials: [plastic]
    parts:
      - name: body
        shapes:
          - {type: ellipse, center: [0.0, 0.0], radii: [0.5, 0.5]}
  - key: pan
    name: pan
    lvis: frying_pan
    length: [100, 100]
    attributes: [flat, plain, test]
    materials: [plastic]
    parts:
      - name: handle
        shapes:
          - {type: rect, center: [-0.3, 0.0], size: [0.4, 0.1]}
      - name: body
        shapes:
          - {type: rect, center: [0.2, 0.0], size: [0.6, 0.6]}
"""
# 1 mm per pixel at 416 px, a level surface and no noise: heights and depths are exact.
EXACT = DepthParams(mm_per_px=1.0, tilt_deg=0.0, noise_mm=0.0)
D = EXACT.camera_distance_mm  # 700 mm


@pytest.fixture(scope="module")
def cat(tmp_path_factory):
    p = tmp_path_factory.mktemp("depth") / "catalog.yaml"
    p.write_text(CATALOG, encoding="utf-8")
    return load_catalog(p, PROMPTS_DIR / "materials.yaml")


def pose(cx, cy, depth=0, angle=0.0, length=100.0):
    return {"cx": cx, "cy": cy, "angle_deg": angle, "length_px": length, "flip": False, "depth": depth}


def test_flat_part_is_a_slab_of_thickness_t(cat):
    # The slab is 100 x 50 px at cy = 208.5. OpenCV fills inclusively: rows 184..234 (51 rows), so the
    # centre row is 26 px from the nearest row outside: dmax = 26 px, width = 2 * 26 * 1 mm = 52 mm,
    # T = clip(0.5 * 52, 2, 60) = 26 mm.
    objs, poses = [{"key": "slab"}], [pose(208.0, 208.5)]
    foot = rasterize_object(cat.get("slab"), poses[0], 416, 416) == 1
    assert np.nonzero(foot)[0].min() == 184 and np.nonzero(foot)[0].max() == 234
    heights, owner = height_map(objs, poses, cat, 416, 416, EXACT)
    assert heights.dtype == np.float32 and heights.shape == (416, 416)
    assert np.all(heights[foot] == 26.0) and np.all(heights[~foot] == 0.0)
    assert np.array_equal(owner, np.where(foot, 0, -1))
    depth = depth_map(objs, poses, cat, width=416, height=416, params=EXACT, rng=np.random.default_rng(0))
    assert depth.dtype == np.float32
    assert np.all(depth[foot] == D - 26.0) and np.all(depth[~foot] == D)
    # the same physical slab at half the resolution: 2 mm per pixel, 50 x 25 px covering 26 rows ->
    # dmax 13 px, width = 2 * 13 * 2 mm = 52 mm, T = 26 mm again
    small = height_map(objs, [pose(104.0, 104.5, length=50.0)], cat, 208, 208, EXACT)[0]
    assert set(np.unique(small).tolist()) == {0.0, 26.0}
    # thickness clipping: ratio 2 -> 104 mm, clipped to max 60 mm
    clipped = height_map(objs, poses, cat, 416, 416, DepthParams(mm_per_px=1.0, thickness_ratio=2.0))[0]
    assert clipped.max() == 60.0


def test_handle_parts_are_lifted(cat):
    pan = cat.get("pan")
    assert part_kind(pan, 0) == (False, True) and part_kind(pan, 1) == (False, False)
    assert part_kind(cat.get("disc"), 0) == (True, False)
    # handle: 40 x 10 px at cy 208.5 -> rows 204..214 (11): dmax 6 px, T = 0.5 * 12 = 6 mm, + 8 mm lift;
    # body: 60 x 60 px -> 61 x 61 pixels: dmax 31 px, T = 0.5 * 62 = 31 mm (no lift)
    p = pose(208.0, 208.5)
    lab = rasterize_object(pan, p, 416, 416)
    heights, _ = height_map([{"key": "pan"}], [p], cat, 416, 416, EXACT)
    assert np.all(heights[lab == 1] == 6.0 + 8.0) and np.all(heights[lab == 2] == 31.0)


def test_round_part_is_domed(cat):
    # A disc of radius 50 px (width ~100 mm): with max_thickness 40 mm, T = 40 mm whatever dmax is.
    params = DepthParams(mm_per_px=1.0, tilt_deg=0.0, noise_mm=0.0, max_thickness_mm=40.0)
    p = pose(208.0, 208.0)
    foot = rasterize_object(cat.get("disc"), p, 416, 416) == 1
    heights, _ = height_map([{"key": "disc"}], [p], cat, 416, 416, params)
    row = heights[208]
    cols = np.nonzero(foot[208])[0]
    assert heights.max() == pytest.approx(40.0) and row[208] == pytest.approx(40.0)  # peak T at the centre
    left = row[cols[0]:209]
    assert np.all(np.diff(left) >= -1e-4)  # rises from the border to the centre
    # the border pixel is 1 px from the outside: T * sqrt(1 - (1 - 1/dmax)^2) with dmax ~ 50 -> ~0.2 T
    assert row[cols[0]] == pytest.approx(40.0 * math.sqrt(1 - (1 - 1 / 50) ** 2), abs=0.5)
    assert row[cols[0]] < 0.21 * 40.0 and row[cols[0] - 1] == 0.0
    # 10 px in from the border, d ~ 11 px: T * sqrt(1 - (39/50)^2) ~ 25 mm
    assert row[cols[0] + 10] == pytest.approx(40.0 * math.sqrt(1 - (39 / 50) ** 2), abs=1.0)


def test_one_object_on_another(cat):
    params = DepthParams(mm_per_px=1.0, tilt_deg=0.0, noise_mm=0.0, max_thickness_mm=40.0)
    objs = [{"key": "slab"}, {"key": "disc"}]
    slab_p, disc_p = pose(208.0, 208.5), pose(258.0, 208.0)
    slab = rasterize_object(cat.get("slab"), slab_p, 416, 416) > 0   # columns 158..258
    disc = rasterize_object(cat.get("disc"), disc_p, 416, 416) > 0   # columns 208..308, overlaps the slab
    assert (slab & disc).any() and (disc & ~slab).any()

    # disc on top (draw order 1): its base is the slab's 26 mm, also where it overhangs the bare surface
    heights, owner = height_map(objs, [{**slab_p, "depth": 0}, {**disc_p, "depth": 1}], cat, 416, 416, params)
    assert np.array_equal(owner, np.where(disc, 1, np.where(slab, 0, -1)))  # the renderer's composition
    assert np.all(heights[slab & ~disc] == 26.0)
    assert heights[208, 258] == pytest.approx(26.0 + 40.0)  # disc centre: base + T
    assert np.all(heights[disc] > 26.0) and np.all(heights[disc] <= 66.0 + 1e-4)
    overhang = disc & ~slab
    assert np.all(heights[overhang] > 26.0)
    disc_alone = height_map([objs[1]], [disc_p], cat, 416, 416, params)[0]
    np.testing.assert_allclose(heights[disc], 26.0 + disc_alone[disc], atol=1e-4)

    # slab on top: its base is the highest disc height under its footprint, the disc's 40 mm peak
    # (column 258, row 208 is under the slab)
    heights, owner = height_map(objs, [{**slab_p, "depth": 1}, {**disc_p, "depth": 0}], cat, 416, 416, params)
    assert np.array_equal(owner, np.where(slab, 0, np.where(disc, 1, -1)))
    assert np.all(heights[slab] == pytest.approx(40.0 + 26.0))
    np.testing.assert_allclose(heights[disc & ~slab], disc_alone[disc & ~slab], atol=1e-4)


def test_visible_owner_agrees_with_the_renderers_label_map():
    catalog = load_catalog()
    keys = sorted(catalog.objects)
    rng = np.random.default_rng(7)
    for seed in range(4):
        objs = [{"key": k, "name": k, "material": None, "color": None, "parts": list(catalog.get(k).part_names)}
                for k in rng.choice(keys, size=5, replace=False)]
        out = render_scene(objs, catalog.surface_phrases[seed], catalog, rng=np.random.default_rng(seed))
        heights, owner = height_map(objs, out.poses, catalog, 416, 416, DepthParams())
        expect = np.full((416, 416), -1)
        for i, ids in enumerate(out.label_ids):
            expect[np.isin(out.labels, ids)] = i
        assert np.array_equal(owner, expect)
        assert np.all((heights > 0) == (owner >= 0))
        # a later object stands at least as high as anything drawn before it, wherever it is seen
        for i, p in enumerate(out.poses):
            if p is None:
                continue
            mine = owner == i
            below = [j for j, q in enumerate(out.poses) if q is not None and q["depth"] < p["depth"]]
            under = height_map([objs[j] for j in below], [out.poses[j] for j in below], catalog, 416, 416,
                               DepthParams())[0]
            assert np.all(heights[mine] >= under[mine])


def test_surface_tilt_and_noise(cat):
    # a 3 degree tilt towards +x: z = D / (1 + tan(3 deg) * x), x = (u - 207.5) * 1 mm / 700 mm
    params = DepthParams(mm_per_px=1.0, tilt_deg=3.0, noise_mm=0.0)
    s = surface_depth(416, 416, params, tilt_deg=3.0, tilt_dir_deg=0.0)
    assert s[0, -1] == pytest.approx(700.0 / (1 + math.tan(math.radians(3.0)) * 207.5 / 700.0))  # 689.29 mm
    assert s[0, -1] == pytest.approx(689.29, abs=0.01)
    assert np.allclose(s, s[0:1])  # constant along y
    assert (s[:, 207] + s[:, 208]).mean() / 2 == pytest.approx(700.0, abs=0.01)
    # depth_map draws tilt ~ U(0, tilt_deg), direction ~ U(0, 360), then one normal per pixel
    noisy = DepthParams(mm_per_px=1.0, tilt_deg=3.0, noise_mm=0.5)
    depth = depth_map([], [], cat, width=416, height=416, params=noisy, rng=np.random.default_rng(3))
    r = np.random.default_rng(3)
    t, a = r.uniform(0, 3.0), r.uniform(0, 360.0)
    resid = depth - surface_depth(416, 416, noisy, t, a)
    assert abs(resid.mean()) < 0.01 and resid.std() == pytest.approx(0.5, rel=0.02)
    again = depth_map([], [], cat, width=416, height=416, params=noisy, rng=np.random.default_rng(3))
    assert np.array_equal(depth, again)


def test_png_round_trip_in_millimetres():
    d = np.array([[700.0, 699.4, 699.6, 0.3], [np.nan, -5.0, 0.0, 70000.0]], np.float32)
    png = encode_depth_png(d)
    raw = cv2.imdecode(np.frombuffer(png, np.uint8), cv2.IMREAD_UNCHANGED)
    assert raw.dtype == np.uint16 and raw.shape == (2, 4)
    back = decode_depth_png(png)
    assert back.dtype == np.float32
    # rounded to 1 mm; positive values clipped to 1..65535; non-finite / non-positive -> 0 (no depth)
    assert back.tolist() == [[700.0, 699.0, 700.0, 1.0], [0.0, 0.0, 0.0, 65535.0]]
    assert encode_depth_png(d) == png
    with pytest.raises(ImageDecodeError):
        decode_depth_png(encode_png(np.zeros((4, 4, 3), np.uint8)))
    with pytest.raises(ImageDecodeError):
        decode_depth_png(b"not a png")


def test_config_keys_are_checked():
    cfg = build(RenderConfig, {"depth": {"tilt_deg": 1.0, "enabled": False}}, "render")
    assert cfg.depth == DepthParams(tilt_deg=1.0, enabled=False)
    with pytest.raises(ConfigError, match=r"render\.depth\.tilt_deg"):
        build(RenderConfig, {"depth": {"tilt_deg": 45.0}}, "render")
    with pytest.raises(ConfigError, match=r"render\.depth\.noise"):
        build(RenderConfig, {"depth": {"noise": 1.0}}, "render")
    with pytest.raises(ConfigError, match=r"render\.depth\.max_thickness_mm"):
        build(RenderConfig, {"depth": {"max_thickness_mm": 1.0}}, "render")


# --------------------------------------------------------------------------
# the render stage, the shards, the exports
# --------------------------------------------------------------------------
def _scenes():
    catalog = load_catalog()
    keys = sorted(catalog.objects)[:6]

    def obj(k):
        return {"key": k, "name": k, "phrase": k, "attributes": [], "material": None, "color": None,
                "parts": list(catalog.get(k).part_names)}

    return [{"id": f"000000{i}-test", "index": i, "description": "d", "surface": catalog.surface_phrases[i],
             "objects": [obj(k) for k in keys[2 * i:2 * i + 2]], "instructions": [], "backend": "hand",
             "model": None, "nearest_id": None, "nearest_score": None} for i in range(3)]


def _render(tmp_path, name, config):
    data = tmp_path / name
    ChunkStore(data / "dedup").write(0, pa.Table.from_pylist(_scenes(), schema=schemas.DEDUP),
                                     schemas.REJECTS.empty_table(),
                                     {"fingerprint": "hand", "n_in": 3, "n_out": 3, "n_rejected": 0})
    s = run_stage(RenderStage(config, RunParams(seed=0, chunk_size=8)), data, progress=False)
    assert (s.n_in, s.n_out) == (3, 3)
    return data / "render" / "chunk-00000.parquet"


def test_render_stage_writes_depth_without_touching_the_image(tmp_path):
    on = _render(tmp_path, "on", RenderConfig())
    rows = pq.read_table(on).to_pylist()
    catalog = load_catalog()
    for row, scene in zip(rows, _scenes()):
        assert row["depth"]["path"] == f"{row['id']}_depth.png"
        d = decode_depth_png(row["depth"]["bytes"])
        assert d.shape == (row["height"], row["width"])
        # 700 mm, +- 19 mm of tilt at the corners, minus stacked objects (68 mm at most each)
        assert 500 < d.min() and d.max() < 730
        # the stored poses give back the stored visible masks as the owners of the depth pixels
        poses = [None] * len(scene["objects"])
        for o in row["objects"]:
            poses[o["object_index"]] = o["pose"]
        _, owner = height_map(scene["objects"], poses, catalog, row["width"], row["height"], DepthParams())
        for o in row["objects"]:
            assert np.array_equal(owner == o["object_index"], decode_mask(o["mask"]))
    # stored uncompressed, like the image
    meta = pq.ParquetFile(on).metadata.row_group(0)
    comp = {meta.column(j).path_in_schema: meta.column(j).compression for j in range(meta.num_columns)}
    assert comp["depth.bytes"] == comp["image.bytes"] == "UNCOMPRESSED"
    # same bytes twice; depth off: null depth, identical image bytes
    again = pq.read_table(_render(tmp_path, "again", RenderConfig())).to_pylist()
    assert [r["depth"] for r in again] == [r["depth"] for r in rows]
    off = pq.read_table(_render(tmp_path, "off", RenderConfig(depth=DepthParams(enabled=False)))).to_pylist()
    assert all(r["depth"] is None for r in off)
    assert [r["image"] for r in off] == [r["image"] for r in rows]
    assert [r["objects"] for r in off] == [r["objects"] for r in rows]


def _shard_rows(depth_mm):
    """Two hand-made shard rows (one with depth, one without) through stages.shard.build_sample."""
    from stages.shard import build_sample

    mask = np.zeros((416, 416), bool)
    mask[100:200, 150:250] = True
    rle = encode_mask(mask)
    rows = []
    for i, depth in enumerate([{"bytes": encode_depth_png(depth_mm), "path": "s0_depth.png"}, None]):
        scene = {"id": f"s{i}", "index": i, "description": "a block", "surface": "a table", "backend": "hand",
                 "model": None, "prompt": None, "nearest_id": None, "nearest_score": None,
                 "objects": [{"name": "block", "phrase": "block", "attributes": [], "material": None, "color": None,
                              "parts": ["body"]}],
                 "instructions": [{"text": "Give me the block.", "level": "object", "object_index": 0,
                                   "part": "body"}]}
        render = {"image": {"bytes": encode_png(np.full((416, 416, 3), 90, np.uint8)), "path": f"s{i}.png"},
                  "depth": depth, "width": 416, "height": 416, "backend": "procedural", "model": None}
        ground = {"backend": "renderer", "model": None, "objects": [
            {"object_index": 0, "mask": rle, "bbox": [150, 100, 250, 200], "area": 10000,
             "parts": [{"part_index": 0, "name": "body", "mask": rle, "bbox": [150, 100, 250, 200], "area": 10000}]}]}
        grasp = {"object_index": 0, "part_index": 0, "cx": 200.0, "cy": 150.0, "w": 110.0, "h": 20.0, "theta": 0.0,
                 "torque": 1.0, "positive": True, "negative_reason": None}
        split = {"split": "base", "objects": [{"object_index": 0, "category_id": 1, "category": "block",
                                               "category_split": "base"}]}
        row, _ = build_sample(scene, render, ground, {"grasps": [grasp]}, split, seed=0, version="v")
        assert row["depth"] == depth
        rows.append(row)
    return rows


@pytest.fixture()
def shards(tmp_path):
    from stages.shard import ShardConfig, write_shard

    depth = np.full((416, 416), 700.0, np.float32)
    depth[100:200, 150:250] = 655.0
    out = tmp_path / "shards"
    write_shard(_shard_rows(depth), out / "data" / "base-00000-of-00001.parquet", ShardConfig())
    return out, depth


def test_depth_reaches_the_shards_in_millimetres(shards):
    out, depth = shards
    rows = pq.read_table(out / "data" / "base-00000-of-00001.parquet").to_pylist()
    assert rows[0]["depth"]["path"] == "s0_depth.png" and rows[1]["depth"] is None
    assert np.array_equal(decode_depth_png(rows[0]["depth"]["bytes"]), depth)
    raw = cv2.imdecode(np.frombuffer(rows[0]["depth"]["bytes"], np.uint8), cv2.IMREAD_UNCHANGED)
    assert raw.dtype == np.uint16 and raw[150, 200] == 655 and raw[0, 0] == 700


def test_datasets_decodes_depth_as_a_16_bit_image(shards, tmp_path):
    import datasets

    out, depth = shards
    ds = datasets.load_dataset("parquet", data_dir=str(out), cache_dir=str(tmp_path / "hf"))["base"]  # the split from the file name (data/base-SSSSS-of-NNNNN)
    img = ds[0]["depth"]
    assert img.mode == "I;16" and np.array(img).dtype == np.uint16
    assert np.array_equal(np.array(img), depth.astype(np.uint16))
    assert ds[1]["depth"] is None


def test_exports_write_depth_where_there_is_depth(shards, tmp_path):
    from dataset.export import export

    out, depth = shards
    ga = tmp_path / "ga"
    for fmt in ("grasp-anything", "grasp-anything-pp"):
        counts = export(out, ga / fmt, fmt)
        assert counts["depth_files"] == 1 and sorted(p.name for p in (ga / fmt / "depth").iterdir()) == ["s0.png"]
        assert np.array_equal(decode_depth_png((ga / fmt / "depth" / "s0.png").read_bytes()), depth)
    jq = tmp_path / "jq"
    export(out, jq, "jacquard")
    tiff = cv2.imread(str(jq / "s0" / "0_s0_perfect_depth.tiff"), cv2.IMREAD_UNCHANGED)
    assert tiff.dtype == np.float32 and tiff.shape == (416, 416)
    assert tiff[150, 200] == pytest.approx(0.655) and tiff[0, 0] == pytest.approx(0.700)  # metres
    assert (jq / "s1" / "0_s1_RGB.png").exists() and not list((jq / "s1").glob("*depth*"))
