"""Depth from a transformers depth-estimation model (stages/render/depth_model.py): the relative-to-mm
mapping on maps worked out by hand, a tiny random DPT saved and loaded through ``from_pretrained``, and the
render stage with the diffusers backend and the depth model."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from pipeline.config import ConfigError, build
from domain.images import decode_depth_png, encode_depth_png
from stages.render import DepthModelParams, RenderConfig
from stages.render.depth_model import DepthEstimator, relative_to_mm
from stages.render.hub import content_hash
from test_render_diffusers import HEIGHT, WIDTH, render_config, run_render, scenes
from tiny_models import build_tiny_dpt, build_tiny_sd

MAPPING = {"low_percentile": 2.0, "high_percentile": 98.0, "near_mm": 600.0, "far_mm": 700.0}


@pytest.fixture(scope="module")
def tiny_dpt(tmp_path_factory) -> Path:
    return build_tiny_dpt(tmp_path_factory.mktemp("tiny-dpt"))


@pytest.fixture(scope="module")
def tiny_sd(tmp_path_factory) -> Path:
    return build_tiny_sd(tmp_path_factory.mktemp("tiny-sd"))


def stored_mm(mm: np.ndarray) -> np.ndarray:
    """What the depth column holds: the uint16 PNG, decoded unchanged."""
    return cv2.imdecode(np.frombuffer(encode_depth_png(mm), np.uint8), cv2.IMREAD_UNCHANGED)


def test_mapping_by_hand():
    rel = np.arange(101, dtype=np.float32).reshape(1, 101)  # p2 = 2, p98 = 98 exactly
    at = [0, 2, 26, 50, 74, 98, 100]
    disparity = stored_mm(relative_to_mm(rel, output="disparity", **MAPPING))
    assert disparity.dtype == np.uint16 and disparity.shape == (1, 101)
    # t = (r - 2) / 96 clipped; mm = 600 + (1 - t) * 100: larger disparity = nearer
    assert disparity[0, at].tolist() == [700, 700, 675, 650, 625, 600, 600]
    depth = stored_mm(relative_to_mm(rel, output="depth", **MAPPING))
    assert depth[0, at].tolist() == [600, 600, 625, 650, 675, 700, 700]  # larger depth = farther
    # non-finite values are 0 (no depth) and do not enter the percentiles; 0 and 100 % are min and max
    rel = np.array([[np.nan, 1.0, 2.0], [3.0, 4.0, 5.0]])
    full = {**MAPPING, "low_percentile": 0.0, "high_percentile": 100.0}
    assert relative_to_mm(rel, output="disparity", **full).tolist() == [[0.0, 700.0, 675.0], [650.0, 625.0, 600.0]]
    wide = {**full, "near_mm": 100.0, "far_mm": 1100.0}
    assert relative_to_mm(np.arange(5.0)[None], output="disparity", **wide).tolist() == [[1100, 850, 600, 350, 100]]
    # a flat map has no relative depth: all at far_mm
    assert relative_to_mm(np.full((2, 2), 7.0), output="disparity", **MAPPING).tolist() == [[700.0] * 2] * 2
    assert relative_to_mm(np.full((2, 2), np.inf), output="depth", **MAPPING).tolist() == [[0.0] * 2] * 2


def test_depth_model_params_are_checked():
    assert RenderConfig().depth_model.model is None  # default: the backend's own depth, procedural unchanged
    with pytest.raises(ConfigError, match=r"render\.depth_model\.output: must be disparity or depth"):
        build(RenderConfig, {"depth_model": {"output": "inverse"}}, "render")
    with pytest.raises(ConfigError, match=r"render\.depth_model\.high_percentile: need 0 <= low_percentile"):
        build(RenderConfig, {"depth_model": {"low_percentile": 90, "high_percentile": 10}}, "render")
    with pytest.raises(ConfigError, match=r"render\.depth_model\.far_mm: need 1 <= near_mm < far_mm"):
        build(RenderConfig, {"depth_model": {"near_mm": 800}}, "render")


def test_estimator_shape_dtype_and_determinism(tiny_dpt):
    est = DepthEstimator(DepthModelParams(model=str(tiny_dpt), batch_size=3))
    assert est.revision == content_hash(tiny_dpt) and est.provenance["architecture"] == "DPTForDepthEstimation"
    rng = np.random.default_rng(0)
    images = [rng.integers(0, 256, (40, 48, 3), dtype=np.uint8) for _ in range(3)]
    rel = est.estimate(images)
    assert [r.shape for r in rel] == [(40, 48)] * 3 and all(r.dtype == np.float32 for r in rel)
    # the same image gives the same map alone, in another batch position, and from a second load
    assert np.array_equal(est.estimate(images[1:2])[0], rel[1])
    assert np.array_equal(est.estimate([images[2], images[1]])[1], rel[1])
    again = DepthEstimator(DepthModelParams(model=str(tiny_dpt), batch_size=3))
    assert all(np.array_equal(a, b) for a, b in zip(again.estimate(images), rel))
    for mm, r in zip(est.depth_mm(images), rel):
        stored = stored_mm(mm)
        assert stored.shape == (40, 48) and stored.dtype == np.uint16
        assert stored.min() == 600 and stored.max() == 700  # the robust range spans near..far
        assert np.array_equal(stored, stored_mm(relative_to_mm(r, output="disparity", **MAPPING)))


def test_bad_depth_model_is_a_clear_error(tmp_path):
    with pytest.raises(ValueError, match=r"render\.depth_model\.model: /no/such/dpt is not a folder"):
        DepthEstimator(DepthModelParams(model="/no/such/dpt"))
    with pytest.raises(ValueError, match=r"render\.depth_model\.model: .* does not load as a depth-estimation model"):
        DepthEstimator(DepthModelParams(model=str(tmp_path)))
    with pytest.raises(ValueError, match="fetching it as a hub model id failed"):  # HF_HUB_OFFLINE=1, empty cache
        DepthEstimator(DepthModelParams(model="nobody-here/no-such-dpt"))


def test_render_stage_with_diffusers_and_the_depth_model(tiny_sd, tiny_dpt, tmp_path):
    config = render_config(tiny_sd, depth_model={"model": str(tiny_dpt), "batch_size": 2})
    summary, rows = run_render(tmp_path / "a", config)
    assert summary.n_out == 3
    for row in rows:
        assert row["depth"]["path"] == f"{row['id']}_depth.png"
        d = decode_depth_png(row["depth"]["bytes"])
        assert d.shape == (HEIGHT, WIDTH) and 600 <= d.min() and d.max() <= 700
        p = json.loads(row["params"])
        assert p["scheduler"] == "EulerDiscreteScheduler"  # the render provenance stays, the depth model's joins it
        assert p["depth"]["model"] == tiny_dpt.name and p["depth"]["revision"] == content_hash(tiny_dpt)
        assert (p["depth"]["output"], p["depth"]["near_mm"], p["depth"]["far_mm"]) == ("disparity", 600.0, 700.0)
    _, again = run_render(tmp_path / "b", config)
    assert [r["depth"] for r in again] == [r["depth"] for r in rows]
    off = render_config(tiny_sd, depth={"enabled": False}, depth_model={"model": str(tiny_dpt)})
    _, rows_off = run_render(tmp_path / "c", off)
    assert all(r["depth"] is None and "depth" not in json.loads(r["params"]) for r in rows_off)
    assert [r["image"] for r in rows_off] == [r["image"] for r in rows]


def test_procedural_images_with_the_depth_model(tiny_dpt, tmp_path):
    from domain.catalog import load_catalog

    knife = load_catalog().objects["knife"]
    obj = {"key": "knife", "name": "knife", "phrase": "knife", "attributes": [], "material": None, "color": None,
           "parts": list(knife.part_names)}
    rows = [{**s, "objects": [obj]} for s in scenes()]
    _, plain = run_render(tmp_path / "a", RenderConfig(width=WIDTH * 2, height=HEIGHT * 2), rows=rows)
    config = build(RenderConfig, {"width": WIDTH * 2, "height": HEIGHT * 2, "depth_model": {"model": str(tiny_dpt)}},
                   "render")
    _, estimated = run_render(tmp_path / "b", config, rows=rows)
    for a, b in zip(plain, estimated):
        assert a["image"] == b["image"] and a["objects"] == b["objects"]  # only the depth changes
        assert a["params"] is None and list(json.loads(b["params"])) == ["depth"]
        assert decode_depth_png(b["depth"]["bytes"]).shape == (HEIGHT * 2, WIDTH * 2)
