"""The segmenter ground backends (owlv2-sam, grounding-dino-sam; parts by CLIPSeg, optionally through SAM)
on tiny models: small configs with random weights and hand-made tokenizers, saved to a temp folder and
loaded back through the backends' own ``from_pretrained`` path. Random weights give random boxes and
masks, so these tests check the plumbing and the rules (every sample and object accounted for, the GROUND
schema, masks within the image, same bytes on a rerun), not accuracy."""

from __future__ import annotations

import dataclasses

import numpy as np
import pyarrow as pa
import pytest

import schemas
from pipeline.config import RunParams
from domain.images import decode_image
from domain.masks import decode_mask
from pipeline.runner import run_stage
from pipeline.store import ChunkStore
from stages.ground import GroundConfig, GroundStage
from stages.ground.assign import Miss, RulesParams, assign_boxes
from stages.ground.clipseg import ClipSegParams, ClipSegParts
from stages.ground.review import ReviewParams
from stages.ground.detectors import GroundingDinoDetector, GroundingDinoParams, Owlv2Detector, Owlv2Params
from stages.ground.sam import SamParams, SamSegmenter
from stages.ground.segmenters import build
from stages.render import RenderConfig, RenderStage
from stages.render.depth import DepthParams
from tiny_models import build_ground_models

RUN = RunParams(seed=3, chunk_size=8)
SIZE = 128
OBJECT_REASONS = {"object_not_found", "low_score", "region_claimed", "object_too_small", "mask_at_border", "no_parts",
                  "implausible_size"}  # the last: the review (stages/ground/review.py)
PART_REASONS = {"part_not_found", "part_outside_object", "part_too_small"}
LOOSE = RulesParams(same_region_iou=0.7, max_mask_iou=1.0, max_border_share=1.0, min_part_inside=0.0)


@pytest.fixture(scope="module")
def models(tmp_path_factory):
    """Folders of tiny OWLv2, Grounding DINO, SAM and CLIPSeg models (random weights, seed 0)."""
    return build_ground_models(tmp_path_factory.mktemp("tiny-ground-models"))


def _obj(key, parts):
    return {"key": key, "name": key, "phrase": f"steel {key}", "attributes": [], "material": None, "color": None,
            "parts": list(parts)}


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    """A data dir with dedup + render chunks of three procedural scenes (128 px, no depth)."""
    from domain.catalog import load_catalog

    catalog = load_catalog().objects
    keys = [["knife", "mug"], ["spoon", "fork", "hammer"], ["cup"]]
    rows = [{"id": f"s{i}", "index": i, "description": "d", "surface": "a wooden table",
             "objects": [_obj(k, catalog[k].part_names) for k in ks], "instructions": [], "backend": "hand",
             "model": None, "nearest_id": None, "nearest_score": None} for i, ks in enumerate(keys)]
    root = tmp_path_factory.mktemp("ground-data")
    ChunkStore(root / "dedup").write(0, pa.Table.from_pylist(rows, schema=schemas.DEDUP), schemas.REJECTS.empty_table(),
                                     {"fingerprint": "hand-dedup", "n_in": 3, "n_out": 3, "n_rejected": 0})
    render = RenderConfig(width=SIZE, height=SIZE, depth=DepthParams(enabled=False))
    assert run_stage(RenderStage(render, RUN), root, progress=False).n_out == 3
    return root


def _config(models, backend, **kw):
    rules = kw.pop("rules", LOOSE)
    threshold = kw.pop("box_threshold", 0.0)
    # random weights draw masks of any size: the review's size rule (tested on its own and below) is off here
    review = kw.pop("review", ReviewParams(size_check=False))
    return GroundConfig(
        backend=backend, device="cpu", min_object_area=1, min_part_area=1, rules=rules, review=review,
        owlv2=Owlv2Params(model=models["owlv2"], box_threshold=threshold, min_score=0.0, batch_size=2),
        grounding_dino=GroundingDinoParams(model=models["grounding_dino"], box_threshold=threshold, min_score=0.0,
                                           batch_size=2),
        sam=SamParams(model=models["sam"], batch_size=2),
        clipseg=ClipSegParams(model=models["clipseg"], threshold=kw.pop("part_threshold", 0.05), batch_size=3, **kw))


def _run(data, config, out):
    summary = run_stage(GroundStage(config, RUN), data, out_dir=out, progress=False)
    store = ChunkStore(out)
    return summary, store.read(0), store.read_rejects(0).to_pylist()


def _check_accounting(data, table, rejects, every_scene_object=False):
    """Every sample is an output or a sample reject; every object looked for (those the renderer drew, or
    with ``every_scene_object`` all of the scene's) is a record or an item reject."""
    render = {r["id"]: r for r in ChunkStore(data / "render").read(0).to_pylist()}
    scenes = {s["id"]: s for s in ChunkStore(data / "dedup").read(0).to_pylist()}
    out = {r["id"]: r for r in table.to_pylist()}
    sample_rejects = {r["id"] for r in rejects if r["item"] is None}
    assert sorted(out.keys() | sample_rejects) == sorted(render) and not out.keys() & sample_rejects
    for sid, r in render.items():
        looked_for = set(range(len(scenes[sid]["objects"]))) if every_scene_object else \
            {o["object_index"] for o in r["objects"]}
        grounded = {o["object_index"] for o in out.get(sid, {"objects": []})["objects"]}
        dropped = {int(x["item"][3:]) for x in rejects if x["id"] == sid and x["item"] and "/" not in x["item"]}
        assert grounded | dropped == looked_for and not grounded & dropped
    for x in rejects:
        if x["item"] is None:
            assert x["reason"] == "nothing_grounded"
        else:
            assert x["reason"] in (PART_REASONS if "/" in x["item"] else OBJECT_REASONS), x


def _check_records(table):
    assert table.schema.equals(schemas.GROUND)
    for row in table.to_pylist():
        assert row["backend"] in ("owlv2-sam", "grounding-dino-sam")
        for o in row["objects"]:
            mask = decode_mask(o["mask"])
            assert mask.shape == (SIZE, SIZE) and o["area"] == mask.sum() > 0
            x0, y0, x1, y1 = o["bbox"]
            assert 0 <= x0 < x1 <= SIZE and 0 <= y0 < y1 <= SIZE
            assert 0.0 <= o["score"] <= 1.0
            for p in o["parts"]:
                pmask = decode_mask(p["mask"])
                assert pmask.shape == (SIZE, SIZE) and p["area"] == pmask.sum() > 0
                assert not (pmask & ~mask).any()  # clipped to the object
                assert 0.0 <= p["score"] <= 1.0


def _bytes(out):
    return {p.name: p.read_bytes() for p in sorted(out.glob("chunk-*.parquet"))}


@pytest.mark.parametrize("backend", ["owlv2-sam", "grounding-dino-sam"])
def test_forced_detection_gives_schema_records_the_same_bytes_twice(models, data, tmp_path, backend):
    config = _config(models, backend)
    summary, table, rejects = _run(data, config, tmp_path / "a")
    assert summary.n_in == 3 and summary.n_out + summary.n_rejected == 3
    assert summary.n_out >= 1  # box_threshold 0, loose rules: objects get boxes and masks
    _check_accounting(data, table, rejects)
    _check_records(table)
    row = table.to_pylist()[0]
    detector = "owlv2" if backend == "owlv2-sam" else "grounding_dino"
    assert row["model"] == f"{detector} + sam + clipseg"  # local folders by name
    _run(data, config, tmp_path / "b")
    assert _bytes(tmp_path / "a") == _bytes(tmp_path / "b")


def test_the_review_size_rule_drops_implausible_segmenter_masks(models, data, tmp_path):
    """With the size rule on, random-weight masks far from the catalog's lengths become implausible_size
    item rejects; every sample is still accounted for."""
    config = _config(models, "owlv2-sam", review=ReviewParams(min_length_ratio=0.99, max_length_ratio=1.0))
    summary, table, rejects = _run(data, config, tmp_path / "a")
    assert summary.n_in == 3 and summary.n_out + summary.n_rejected == 3
    assert summary.item_reasons["implausible_size"] >= 1
    _check_accounting(data, table, rejects)


@pytest.mark.parametrize("backend", ["owlv2-sam", "grounding-dino-sam"])
def test_detection_rejects_are_the_assignment_of_the_bare_detections(models, data, tmp_path, backend):
    """With a box threshold at the median of the objects' best scores, some objects are low_score: the
    stage's detection rejects are exactly what assign_boxes makes of the detector's own output."""
    config = _config(models, backend)
    backend_obj = build(backend, config)
    render = ChunkStore(data / "render").read(0).to_pylist()
    scenes = {s["id"]: s for s in ChunkStore(data / "dedup").read(0).to_pylist()}
    targets = [backend_obj.targets(scenes[r["id"]], r) for r in render]
    queries = [[backend_obj.query(scenes[r["id"]]["objects"][i]) for i in t] for r, t in zip(render, targets)]
    dets = backend_obj.detector.detect([decode_image(r["image"]["bytes"]) for r in render], queries)
    threshold = float(np.median([np.nanmax(d.scores[q]) for d in dets for q in range(len(d.scores))]))
    expected = {}
    for r, t, d in zip(render, targets, dets):
        for i, a in zip(t, assign_boxes(d.boxes, d.scores, threshold, config.rules.same_region_iou)):
            if isinstance(a, Miss):
                expected[(r["id"], f"obj{i}")] = a.reason
    assert "low_score" in expected.values()
    summary, table, rejects = _run(data, _config(models, backend, box_threshold=threshold), tmp_path / "g")
    _check_accounting(data, table, rejects)
    got = {(x["id"], x["item"]): x["reason"] for x in rejects
           if x["reason"] in ("object_not_found", "low_score", "region_claimed")}
    assert got == expected


def test_parts_through_sam_points(models, data, tmp_path):
    config = _config(models, "owlv2-sam", part_mode="clipseg+sam")
    summary, table, rejects = _run(data, config, tmp_path / "g")
    assert summary.n_out + summary.n_rejected == 3
    _check_accounting(data, table, rejects)
    _check_records(table)


def test_default_rules_and_a_high_part_threshold_give_reasons_not_crashes(models, data, tmp_path):
    config = _config(models, "grounding-dino-sam", rules=RulesParams(), part_threshold=0.99)
    summary, table, rejects = _run(data, config, tmp_path / "g")
    assert summary.n_out + summary.n_rejected == 3
    _check_accounting(data, table, rejects)
    _check_records(table)
    assert sum(summary.item_reasons.values()) > 0


def test_maskless_renders_look_for_every_scene_object(models, data, tmp_path):
    """A text-to-image render row has no objects: the segmenter looks for every object of the scene."""
    (tmp_path / "d").mkdir()
    rows = ChunkStore(data / "render").read(0).to_pylist()
    for r in rows:
        r["objects"] = []
    ChunkStore(tmp_path / "d" / "render").write(0, pa.Table.from_pylist(rows, schema=schemas.RENDER),
                                                schemas.REJECTS.empty_table(),
                                                {"fingerprint": "hand-render", "n_in": 3, "n_out": 3, "n_rejected": 0})
    (tmp_path / "d" / "dedup").symlink_to(data / "dedup", target_is_directory=True)
    _, table, rejects = _run(tmp_path / "d", _config(models, "owlv2-sam"), tmp_path / "g")
    _check_accounting(data, table, rejects, every_scene_object=True)
    _check_records(table)


def test_the_model_calls_are_methods_and_batch_independent(models, data):
    """The bare calls a benchmark times: detect(images, queries), embed + masks_from_boxes / _points,
    part_maps(images, texts); a detector batch of 1 and of 3 agree."""
    images = [decode_image(r["image"]["bytes"]) for r in ChunkStore(data / "render").read(0).to_pylist()]
    queries = [["steel knife", "steel mug"], ["steel spoon"], ["steel cup", "steel fork", "steel hammer"]]
    config = _config(models, "owlv2-sam")
    for cls, params in ((Owlv2Detector, config.owlv2), (GroundingDinoDetector, config.grounding_dino)):
        one = cls(dataclasses.replace(params, batch_size=1, top_k=3), 0.7, device="cpu")
        three = cls(dataclasses.replace(params, batch_size=3, top_k=3), 0.7, device="cpu")
        dets = one.detect(images, queries)
        for d, q, other in zip(dets, queries, three.detect(images, queries)):
            assert d.scores.shape == (len(q), len(d.boxes)) and d.boxes.shape[1] == 4
            assert np.all(np.isnan(d.scores) | ((d.scores >= 0) & (d.scores <= 1)))
            assert ((d.boxes >= 0) & (d.boxes <= SIZE)).all()
            assert (np.sum(~np.isnan(d.scores), axis=1) <= 3).all()
            np.testing.assert_allclose(d.boxes, other.boxes, atol=1e-4)
            np.testing.assert_allclose(d.scores, other.scores, atol=1e-5)
    sam = SamSegmenter(config.sam, device="cpu")
    embedded = sam.embed(images)
    masks, iou = sam.masks_from_boxes(embedded[0], np.array([[10.0, 10.0, 60.0, 50.0], [0, 0, SIZE, SIZE]]))
    assert masks.shape == (2, SIZE, SIZE) and masks.dtype == bool and iou.shape == (2,)
    masks, iou = sam.masks_from_points(embedded[1], np.array([[30.0, 40.0]]))
    assert masks.shape == (1, SIZE, SIZE) and iou.shape == (1,)
    parts = ClipSegParts(config.clipseg, device="cpu")
    maps = parts.part_maps(images[:2], ["the handle of the knife", "the head of the spoon"])
    assert [m.shape for m in maps] == [(SIZE, SIZE)] * 2 and all(0 <= m.min() <= m.max() <= 1 for m in maps)
