"""The bad-input corpus, hand-written records: scenes the renderer cannot draw, images, depths and masks the
ground stage must reject, checkpoints the grasp stage must refuse and grasps the filter must drop, each given
straight to its stage as a hand-written upstream chunk (see ``tests/bad_input.py``).

    pytest --collect-only -q tests/pipeline/test_bad_input_corpus_records.py     # the kinds and their count
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
import torch
from safetensors.torch import save_file

import schemas
from bad_input import (GOOD_GRASP, GOOD_T, KNIFE, RUN, SIZE, Case, Env, box_mask, good_knife_render, grasp, ground_row,
                       kind, knife_masks, random_png, read_details, read_ledger, read_outputs, render_object,
                       render_row, run_balanced, scene_object, scene_row, write_chunk)
from domain.images import encode_depth_png, encode_png
from domain.masks import encode_mask
from pipeline.runner import AccountingError, run_stage
from pipeline.store import ChunkStore
from stages.filter import FilterConfig, FilterStage
from stages.grasp import GraspConfig, GraspStage, NetParams
from graspnet.netspec import NetSpec
from graspnet.weights import WeightsError
from stages.ground import GroundConfig, GroundStage
from stages.render import RenderConfig, RenderStage


# --- render: hand-written dedup rows ------------------------------------------------------------------------------
def render_case(scenes: list[dict], counts: tuple[int, int, int], ledger: list[tuple], detail: str) -> Case:
    def case(env: Env) -> None:
        write_chunk(env.tmp, "dedup", scenes, schemas.DEDUP)
        run_balanced(RenderStage(RenderConfig(width=SIZE, height=SIZE), RUN), env.tmp, counts)
        assert read_ledger(env.tmp, "render") == ledger
        assert any(detail in d for d in read_details(env.tmp, "render").values()), read_details(env.tmp, "render")

    return case


def render_duplicate_ids(env: Env) -> None:
    knife = scene_object("knife", "knife", KNIFE)
    write_chunk(env.tmp, "dedup", [scene_row("s0", [knife]), scene_row("s0", [knife])], schemas.DEDUP)
    with pytest.raises(AccountingError, match="render: duplicate ids in the input of chunk 0"):
        run_stage(RenderStage(RenderConfig(width=SIZE, height=SIZE), RUN), env.tmp, progress=False)
    assert ChunkStore(env.tmp / "render").chunks() == []  # nothing half-written


def scene_without_objects(env: Env) -> None:
    """The procedural renderer draws an empty table for a scene without objects; the ground stage rejects it."""
    write_chunk(env.tmp, "dedup", [scene_row("s0", [])], schemas.DEDUP)
    run_balanced(RenderStage(RenderConfig(width=SIZE, height=SIZE), RUN), env.tmp, (1, 1, 0))
    assert read_outputs(env.tmp, "render")[0]["objects"] == []
    run_balanced(GroundStage(GroundConfig(), RUN), env.tmp, (1, 0, 1))
    assert read_ledger(env.tmp, "ground") == [("s0", None, "nothing_grounded")]


# --- ground: hand-written render (and dedup) rows -----------------------------------------------------------------
def ground_case(renders: list[dict], counts: tuple[int, int, int], ledger: list[tuple], detail: str,
                scenes: list[dict] | None = None) -> Case:
    def case(env: Env) -> None:
        write_chunk(env.tmp, "render", renders, schemas.RENDER)
        write_chunk(env.tmp, "dedup", scenes or [scene_row(r["id"], [scene_object("knife", "knife", KNIFE)]) for r in renders],
                    schemas.DEDUP)
        run_balanced(GroundStage(GroundConfig(), RUN), env.tmp, counts)
        assert read_ledger(env.tmp, "ground") == ledger
        assert any(detail in d for d in read_details(env.tmp, "ground").values()), read_details(env.tmp, "ground")

    return case


def _png_cut_in_half() -> bytes:
    png = random_png()
    return png[: len(png) // 2]


def _full_mask_render() -> dict:
    full = np.ones((SIZE, SIZE), bool)
    left = np.zeros((SIZE, SIZE), bool)
    left[:, : SIZE // 2] = True
    return render_row("s0", [render_object(0, full, [left, full & ~left])])


def _render_with_mask(mask: dict | np.ndarray) -> dict:
    _, handle, blade = knife_masks()
    return render_row("s0", [render_object(0, mask, [handle, blade])])


def _render_with_parts(n: int) -> dict:
    obj, handle, blade = knife_masks()
    return render_row("s0", [render_object(0, obj, ([handle, blade] * n)[:n])])


def _small_mask() -> np.ndarray:
    m = np.zeros((SIZE // 2, SIZE // 2), bool)
    m[5:15, 5:25] = True
    return m


# --- grasp: a checkpoint that does not fit the net, a render record with a corrupt depth -------------------------
def _checkpoint(path: Path, mutate=None, metadata="spec") -> Path:
    """Random-weight safetensors of the default NetSpec (grconvnet3, rgb + mask, 16 channels), mutated."""
    spec = NetSpec()
    tensors = {k: v.contiguous() for k, v in spec.build().state_dict().items()}
    if mutate is not None:
        mutate(tensors)
    save_file(tensors, str(path), metadata=spec.to_metadata() if metadata == "spec" else metadata)
    return path


def _grasp_inputs(data: Path, render: dict | None = None) -> None:
    obj, handle, blade = knife_masks()
    ground = ground_row("s0", obj, [handle, blade])
    ground["objects"][0]["bbox"] = [10.0, 20.0, 40.0, 30.0]
    write_chunk(data, "ground", [ground], schemas.GROUND)
    write_chunk(data, "render", [render or good_knife_render()], schemas.RENDER)


def checkpoint_case(make: Callable[[Path], Path], message: str) -> Case:
    """The grasp stage is given the checkpoint: it stops at start with a WeightsError naming the problem and
    writes no chunk."""

    def case(env: Env) -> None:
        path = make(env.tmp / "net.safetensors")
        _grasp_inputs(env.tmp)
        stage = GraspStage(GraspConfig(backend="grconvnet", net=NetParams(weights=str(path))), RUN)
        with pytest.raises(WeightsError, match=re.escape(message)):
            run_stage(stage, env.tmp, progress=False)
        assert ChunkStore(env.tmp / "grasp").chunks() == []

    return case


def _wrong_shape(t):
    t["conv1.weight"] = torch.zeros(16, 3, 9, 9)


def _missing_tensor(t):
    del t["conv1.weight"]


def _nan_weights(t):
    t["conv1.weight"] = torch.full_like(t["conv1.weight"], float("nan"))


def _truncated_checkpoint(path: Path) -> Path:
    _checkpoint(path)
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    return path


def _random_bytes_checkpoint(path: Path) -> Path:
    path.write_bytes(np.random.default_rng(0).integers(0, 256, 4096, dtype=np.uint8).tobytes())
    return path


def grasp_corrupt_depth(env: Env) -> None:
    """A render record whose depth PNG is broken, given straight to the grasp stage (the ground stage rejects
    it first in a real run): a reject, not a traceback from the PNG decoder."""
    path = _checkpoint(env.tmp / "net.safetensors")
    _grasp_inputs(env.tmp, good_knife_render(depth=b"\x89PNG\r\n\x1a\n" + b"\0" * 40))
    stage = GraspStage(GraspConfig(backend="grconvnet", net=NetParams(weights=str(path))), RUN)
    run_balanced(stage, env.tmp, (1, 0, 1))
    assert read_ledger(env.tmp, "grasp") == [("s0", None, "corrupt_image")]
    assert "depth bytes could not be decoded" in read_details(env.tmp, "grasp")[("s0", None, "corrupt_image")]


# --- filter: hand-written ground and grasp rows -------------------------------------------------------------------
def filter_case(grasps: list[dict], counts: tuple[int, int, int], ledger: list[tuple], detail: str,
                ground: dict | None = None, scored: list[float] | None = None) -> Case:
    """``scored``: the T~ of the grasps that must come out (in order)."""

    def case(env: Env) -> None:
        write_chunk(env.tmp, "ground", [ground or ground_row("s0", box_mask(), [box_mask()])], schemas.GROUND)
        write_chunk(env.tmp, "grasp", [{"id": "s0", "grasps": grasps, "backend": "hand", "model": None}], schemas.GRASP)
        run_balanced(FilterStage(FilterConfig(), RUN), env.tmp, counts)
        assert read_ledger(env.tmp, "filter") == ledger
        assert any(detail in d for d in read_details(env.tmp, "filter").values()), read_details(env.tmp, "filter")
        out = read_outputs(env.tmp, "filter")
        got = [g["torque"] for row in out for g in row["grasps"]]
        assert got == (scored or [])
        assert all(np.isfinite(v) for row in out for g in row["grasps"] for v in (g["cx"], g["cy"], g["w"], g["h"], g["theta"]))

    return case


def filter_without_ground_record(env: Env) -> None:
    write_chunk(env.tmp, "ground", [ground_row("other", box_mask(), [box_mask()])], schemas.GROUND)
    write_chunk(env.tmp, "grasp", [{"id": "s0", "grasps": [GOOD_GRASP], "backend": "hand", "model": None}], schemas.GRASP)
    with pytest.raises(AccountingError, match="filter: sample s0 missing from ground chunk 0"):
        run_stage(FilterStage(FilterConfig(), RUN), env.tmp, progress=False)
    assert ChunkStore(env.tmp / "filter").chunks() == []


def _mismatched_ground() -> dict:
    row = ground_row("s0", box_mask(), [box_mask()])
    row["objects"][0]["mask"] = encode_mask(np.ones((20, 20), bool))  # the part mask stays 40 x 40
    return row


# --- the corpus -------------------------------------------------------------------------------------------------------
_NAN, _INF = float("nan"), float("inf")
_ZERO = np.zeros((SIZE, SIZE), bool)

CASES = [
    # render
    kind(render_case([scene_row("s0", [scene_object("flux_capacitor", "flux capacitor", ["housing"])]),
                      scene_row("s1", [scene_object("../../etc/passwd", "passwd", ["root"])])], (2, 0, 2),
                     [("s0", None, "nothing_rendered"), ("s0", "obj0", "no_geometry"),
                      ("s1", None, "nothing_rendered"), ("s1", "obj0", "no_geometry")],
                     "catalog has no object '../../etc/passwd'"), "render-unknown-object"),
    kind(render_case([scene_row("s0", [scene_object("knife", "knife", [])])], (1, 0, 1),
                     [("s0", None, "nothing_rendered"), ("s0", "obj0", "part_mismatch")],
                     "parts [] != catalog parts ['handle', 'blade']"), "render-part-list-empty"),
    kind(render_case([scene_row("s0", [scene_object("knife", "knife", ["handle", "blade", "handle"])])], (1, 0, 1),
                     [("s0", None, "nothing_rendered"), ("s0", "obj0", "part_mismatch")],
                     "parts ['handle', 'blade', 'handle'] != catalog parts"), "render-part-list-repeated"),
    kind(render_case([scene_row("s0", [scene_object("knife", "knife", KNIFE)], surface="the surface of the moon"),
                      scene_row("s1", [scene_object("knife", "knife", KNIFE)], surface=None),
                      scene_row("s2", [scene_object("knife", "knife", KNIFE)])], (3, 1, 2),
                     [("s0", None, "unknown_surface"), ("s1", None, "unknown_surface")],
                     "no surface 'the surface of the moon'"), "render-unknown-surface"),
    kind(render_duplicate_ids, "duplicate-ids"),
    kind(scene_without_objects, "scene-without-objects"),
    # ground: images
    kind(ground_case([good_knife_render(image=_png_cut_in_half())], (1, 0, 1), [("s0", None, "corrupt_image")],
                     "s0.png: image bytes could not be decoded"), "png-cut-in-half"),
    kind(ground_case([good_knife_render(image=np.random.default_rng(1).integers(0, 256, 3000, dtype=np.uint8).tobytes())],
                     (1, 0, 1), [("s0", None, "corrupt_image")], "image bytes could not be decoded"), "image-random-bytes"),
    kind(ground_case([good_knife_render(width=SIZE - 16), good_knife_render("s1")], (2, 1, 1),
                     [("s0", None, "corrupt_image")], "image is 64x64, record says 48x64"), "image-wrong-size"),
    kind(ground_case([good_knife_render(image=encode_png(np.zeros((SIZE, SIZE, 3), np.uint8)))], (1, 0, 1),
                     [("s0", None, "blank_image")], "grey-level std 0.00 < 4.0"), "image-blank"),
    kind(ground_case([good_knife_render(depth=b"\x89PNG\r\n\x1a\n" + b"\0" * 40)], (1, 0, 1),
                     [("s0", None, "corrupt_image")], "s0_depth.png: depth bytes could not be decoded"), "depth-png-corrupt"),
    kind(ground_case([good_knife_render(depth=encode_depth_png(np.full((SIZE // 2, SIZE), 700.0)))], (1, 0, 1),
                     [("s0", None, "corrupt_image")], "depth is 64x32, image 64x64"), "depth-wrong-size"),
    # ground: masks
    kind(ground_case([render_row("s0", [render_object(0, _ZERO, [_ZERO, _ZERO])])], (1, 0, 1),
                     [("s0", None, "nothing_grounded"), ("s0", "obj0", "object_too_small")], "knife: 0 px < 64"),
         "mask-all-zero"),
    # the full 64 x 64 mask's long side is 63 + 1 = 64 px; the knife's longest catalog length, 190 px at 416 px,
    # is 29.2 px at 64 px, and 1.6 x 29.2 = 46.8
    kind(ground_case([_full_mask_render()], (1, 0, 1), [("s0", None, "nothing_grounded"), ("s0", "obj0", "implausible_size")],
                     "mask long side 64 px > 47"), "mask-full"),
    kind(ground_case([_render_with_mask(_small_mask())], (1, 0, 1),
                     [("s0", None, "nothing_grounded"), ("s0", "obj0", "corrupt_mask")], "knife: mask is 32x32, the image 64x64"),
         "mask-wrong-size"),
    kind(ground_case([_render_with_mask({"size": [SIZE, SIZE], "counts": "garbage!!"})], (1, 0, 1),
                     [("s0", None, "nothing_grounded"), ("s0", "obj0", "corrupt_mask")], "knife: mask does not decode"),
         "mask-rle-garbage"),
    # pycocotools decodes empty counts into uninitialised memory (a different mask each time): caught by re-encoding
    kind(ground_case([_render_with_mask({"size": [SIZE, SIZE], "counts": ""})], (1, 0, 1),
                     [("s0", None, "nothing_grounded"), ("s0", "obj0", "corrupt_mask")],
                     "knife: mask: its RLE counts do not describe a 64x64 mask"), "mask-rle-truncated"),
    kind(ground_case([_render_with_parts(3)], (1, 0, 1), [("s0", None, "nothing_grounded"), ("s0", "obj0", "corrupt_mask")],
                     "knife: 3 part masks for the scene's 2 parts"), "render-parts-disagree-with-scene"),
    # grasp: checkpoints whose tensors do not match the net's spec
    kind(checkpoint_case(lambda p: _checkpoint(p, _wrong_shape),
                         "tensor 'conv1.weight' has shape (16, 3, 9, 9), but the grconvnet3 net of its spec expects (16, 4, 9, 9)"),
         "checkpoint-wrong-shape"),
    kind(checkpoint_case(lambda p: _checkpoint(p, metadata=NetSpec(channel_size=8).to_metadata()),
                         "tensor 'conv1.weight' has shape (16, 4, 9, 9), but the grconvnet3 net of its spec expects (8, 4, 9, 9)"),
         "checkpoint-spec-disagrees-with-tensors"),
    kind(checkpoint_case(lambda p: _checkpoint(p, _missing_tensor), "missing ['conv1.weight']"), "checkpoint-missing-tensor"),
    kind(checkpoint_case(lambda p: _checkpoint(p, metadata=None), "the weights carry no graspgen.netspec metadata"),
         "checkpoint-without-netspec"),
    kind(checkpoint_case(lambda p: _checkpoint(p, metadata={"graspgen.netspec": "{arch: grconvnet3"}),
                         "its graspgen.netspec metadata is not valid JSON"), "checkpoint-netspec-not-json"),
    kind(checkpoint_case(_truncated_checkpoint, "is not a readable safetensors file"), "checkpoint-truncated"),
    kind(checkpoint_case(_random_bytes_checkpoint, "is not a safetensors file (the grasp stage reads safetensors only)"),
         "checkpoint-random-bytes"),
    kind(checkpoint_case(lambda p: _checkpoint(p, _nan_weights), "tensor 'conv1.weight' holds NaN or infinite values"),
         "checkpoint-nan-weights"),
    kind(grasp_corrupt_depth, "grasp-render-depth-corrupt"),
    # filter: NaN and infinite grasps, and grasps that do not fit the masks
    kind(filter_case([grasp(_NAN, 14.5, 16, 6, 90), grasp(17, _NAN, 16, 6, 90), grasp(17, 14.5, _NAN, 6, 90),
                      grasp(17, 14.5, 16, _NAN, 90), grasp(17, 14.5, 16, 6, _NAN), GOOD_GRASP], (1, 1, 0),
                     [("s0", "obj0/part0", "bad_grasp")],
                     "5 candidate(s) are not finite rectangles with w, h >= 0: grasp 0 cx=nan, grasp 1 cy=nan, grasp 2 w=nan, "
                     "grasp 3 h=nan, grasp 4 theta=nan", scored=[GOOD_T]), "grasp-nan"),
    kind(filter_case([grasp(_INF, 14.5, 16, 6, 90), grasp(17, -_INF, 16, 6, 90), grasp(17, 14.5, _INF, 6, 90),
                      grasp(17, 14.5, 16, _INF, 90), grasp(17, 14.5, 16, 6, -_INF), GOOD_GRASP], (1, 1, 0),
                     [("s0", "obj0/part0", "bad_grasp")],
                     "grasp 0 cx=inf, grasp 1 cy=-inf, grasp 2 w=inf, grasp 3 h=inf, grasp 4 theta=-inf", scored=[GOOD_T]),
         "grasp-inf"),
    kind(filter_case([grasp(17, 14.5, -16, 6, 90), grasp(17, 14.5, 16, -6, 90)], (1, 0, 1),
                     [("s0", None, "no_grasps"), ("s0", "obj0/part0", "bad_grasp")], "grasp 0 w=-16.0 < 0, grasp 1 h=-6.0 < 0"),
         "grasp-negative-size"),
    kind(filter_case([grasp(17, 14.5, 16, 6, 90, part=3), grasp(17, 12, 16, 6, 90, part=3), GOOD_GRASP], (1, 1, 0),
                     [("s0", "obj0/part3", "unknown_part")],
                     "2 candidate(s) on obj0/part3, which has no mask in the ground record", scored=[GOOD_T]),
         "grasp-on-unknown-part"),
    kind(filter_case([GOOD_GRASP], (1, 0, 1), [("s0", None, "corrupt_mask")], "the record's masks differ in size",
                     ground=_mismatched_ground()), "ground-masks-of-different-sizes"),
    kind(filter_case([GOOD_GRASP], (1, 0, 1), [("s0", None, "no_grasps"), ("s0", "obj0/part0", "unscorable_mask")],
                     "empty mask: no object pixels", ground=ground_row("s0", box_mask(), [np.zeros((40, 40), bool)])),
         "part-mask-all-zero-at-filter"),
    kind(filter_without_ground_record, "grasp-without-ground-record"),
]


@pytest.mark.parametrize("case", CASES)
def test_bad_input(case: Case, tmp_path: Path, request: pytest.FixtureRequest) -> None:
    case(Env(tmp_path, request))
