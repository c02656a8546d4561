"""Bad data becomes a reject with a reason, at the stage level: unknown objects, corrupt images,
degenerate masks. Upstream chunks are written by hand."""

import numpy as np
import pyarrow as pa

import schemas
from pipeline.config import RunParams
from domain.masks import encode_mask
from pipeline.runner import run_stage
from pipeline.store import ChunkStore
from stages.filter import FilterConfig, FilterStage
from stages.ground import GroundConfig, GroundStage
from stages.render import RenderConfig, RenderStage

RUN = RunParams(seed=0, chunk_size=8)


def _write(data, stage, rows, schema):
    ChunkStore(data / stage).write(0, pa.Table.from_pylist(rows, schema=schema), schemas.REJECTS.empty_table(),
                                   {"fingerprint": f"hand-{stage}", "n_in": len(rows), "n_out": len(rows), "n_rejected": 0})


def _obj(key, name, parts):
    return {"key": key, "name": name, "phrase": name, "attributes": [], "material": None, "color": None, "parts": parts}


def _scene(sid, objects):
    return {"id": sid, "index": int(sid[-1]), "description": "d", "surface": "a wooden table", "objects": objects,
            "instructions": [], "backend": "hand", "model": None, "nearest_id": None, "nearest_score": None}


def _rejects(data, stage):
    return sorted(((r["id"], r["item"], r["reason"]) for r in ChunkStore(data / stage).read_rejects(0).to_pylist()),
                  key=lambda t: (t[0], t[1] or "", t[2]))


def test_render_rejects_unknown_objects_and_part_mismatch(tmp_path):
    from domain.catalog import load_catalog

    knife = load_catalog().objects["knife"]
    rows = [
        _scene("s0", [_obj("laptop", "laptop", ["lid", "keyboard"]), _obj("knife", "knife", list(knife.part_names))]),
        _scene("s1", [_obj(None, "gizmo", ["body"])]),
        _scene("s2", [_obj("knife", "knife", ["blade", "handle", "tip"])]),
    ]
    _write(tmp_path, "dedup", rows, schemas.DEDUP)
    s = run_stage(RenderStage(RenderConfig(), RUN), tmp_path, progress=False)
    assert (s.n_in, s.n_out, s.n_rejected) == (3, 1, 2)
    assert _rejects(tmp_path, "render") == [
        ("s0", "obj0", "no_geometry"),
        ("s1", None, "nothing_rendered"),
        ("s1", "obj0", "no_geometry"),
        ("s2", None, "nothing_rendered"),
        ("s2", "obj0", "part_mismatch"),
    ]
    out = ChunkStore(tmp_path / "render").read(0).to_pylist()
    assert [o["object_index"] for o in out[0]["objects"]] == [1]


def test_ground_rejects_a_corrupt_image(tmp_path):
    mask = np.zeros((32, 32), bool)
    mask[4:20, 4:20] = True
    enc = encode_mask(mask)
    obj = {"object_index": 0, "mask": enc, "parts": [{"part_index": 0, "name": "body", "mask": enc}],
           "pose": {"cx": 0.0, "cy": 0.0, "angle_deg": 0.0, "length_px": 1.0, "flip": False, "depth": 0}}
    from domain.images import encode_png

    good = encode_png(np.random.default_rng(0).integers(0, 256, (32, 32, 3), dtype=np.uint8))  # not blank
    rows = [
        {"id": "s0", "image": {"bytes": b"\x89PNG truncated", "path": "s0.png"}, "width": 32, "height": 32,
         "objects": [obj], "backend": "hand", "model": None},
        {"id": "s1", "image": {"bytes": good, "path": "s1.png"}, "width": 64, "height": 64,
         "objects": [obj], "backend": "hand", "model": None},
        {"id": "s2", "image": {"bytes": good, "path": "s2.png"}, "width": 32, "height": 32,
         "objects": [obj], "backend": "hand", "model": None},
    ]
    _write(tmp_path, "render", rows, schemas.RENDER)
    _write(tmp_path, "dedup", [_scene(f"s{i}", [_obj("x", "box", ["body"])]) for i in range(3)], schemas.DEDUP)
    s = run_stage(GroundStage(GroundConfig(), RUN), tmp_path, progress=False)
    assert (s.n_out, s.reasons) == (1, {"corrupt_image": 2})
    assert _rejects(tmp_path, "ground") == [("s0", None, "corrupt_image"), ("s1", None, "corrupt_image")]


def test_filter_rejects_degenerate_part_masks(tmp_path):
    line = np.zeros((40, 40), bool)
    line[10, 5:30] = True  # one row: the hull has no area
    box = np.zeros((40, 40), bool)
    box[10:20, 5:30] = True

    def part(j, m):
        return {"part_index": j, "name": f"p{j}", "mask": encode_mask(m), "bbox": [0.0] * 4, "area": int(m.sum()), "score": 1.0}

    ground = [
        {"id": "s0", "objects": [{"object_index": 0, "name": "x", "mask": encode_mask(box | line), "bbox": [0.0] * 4,
                                  "area": 1, "score": 1.0, "parts": [part(0, line), part(1, box)]}], "backend": "h", "model": None},
        {"id": "s1", "objects": [{"object_index": 0, "name": "x", "mask": encode_mask(line), "bbox": [0.0] * 4,
                                  "area": 1, "score": 1.0, "parts": [part(0, line)]}], "backend": "h", "model": None},
    ]

    def g(j, cx, cy, w, th):
        return {"object_index": 0, "part_index": j, "cx": cx, "cy": cy, "w": w, "h": 6.0, "theta": th, "proposal_score": 1.0}

    grasps = [
        {"id": "s0", "grasps": [g(0, 17, 10, 10, 90), g(1, 17, 14.5, 16, 90)], "backend": "h", "model": None},
        {"id": "s1", "grasps": [g(0, 17, 10, 10, 90)], "backend": "h", "model": None},
    ]
    _write(tmp_path, "ground", ground, schemas.GROUND)
    _write(tmp_path, "grasp", grasps, schemas.GRASP)
    s = run_stage(FilterStage(FilterConfig(), RUN), tmp_path, progress=False)
    assert (s.n_out, s.reasons) == (1, {"no_grasps": 1})
    assert [(i, item, r) for i, item, r in _rejects(tmp_path, "filter")] == [
        ("s0", "obj0/part0", "unscorable_mask"), ("s1", None, "no_grasps"), ("s1", "obj0/part0", "unscorable_mask")]
    out = ChunkStore(tmp_path / "filter").read(0).to_pylist()[0]
    # the box's hull spans x 5..29, y 10..19, centroid (17, 14.5); the grasp closes vertically through it, so
    # both contacts meet the horizontal edges at right angles (q = 2) and R = 0 + 1e-5
    assert out["n_grasps"] == 1 and out["grasps"][0]["torque"] == 2 / 1e-5 and out["grasps"][0]["positive"]
