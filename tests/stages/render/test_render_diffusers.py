"""The ``diffusers`` render backend through the real loading path: a tiny random Stable Diffusion pipeline
(UNet, VAE, CLIP text encoder, a CLIP tokenizer from a hand-written byte-level vocab) saved to a folder and
loaded back with ``AutoPipelineForText2Image.from_pretrained``, run through the render stage."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pyarrow as pa
import pytest

import schemas
from pipeline.config import ConfigError, RunParams, build
from pipeline.ids import rng_for
from domain.images import decode_image
from pipeline.runner import Selection, run_stage
from pipeline.store import ChunkStore
from stages.render import DiffusersParams, RenderConfig, RenderStage
from stages.render.diffusion import DiffusersRenderer, fit_prompt, fit_to_size, sample_seed
from stages.render.hub import content_hash, folder_revision, placement
from tiny_models import build_tiny_sd

LONG = " ".join(["a small red ceramic mug and a steel knife"] * 12)  # 108 words: far over 77 tokens
DESCRIPTIONS = ["A red mug and a steel fork on a wooden table.", LONG, "A yellow banana beside a glass bowl."]
WIDTH, HEIGHT = 48, 40  # the tiny model generates 32 x 32: cropped to 32 x 27, then enlarged


@pytest.fixture(scope="module")
def tiny_sd(tmp_path_factory) -> Path:
    return build_tiny_sd(tmp_path_factory.mktemp("tiny-sd"))


def scenes(descriptions=DESCRIPTIONS) -> list[dict]:
    return [{"id": f"{i:07d}-00000000000{i}", "index": i, "description": d, "surface": "a wooden table",
             "objects": [], "instructions": [], "backend": "hand", "model": None, "prompt": None,
             "nearest_id": None, "nearest_score": None} for i, d in enumerate(descriptions)]


def write_dedup(data: Path, rows: list[dict]) -> None:
    ChunkStore(data / "dedup").write(0, pa.Table.from_pylist(rows, schema=schemas.DEDUP), schemas.REJECTS.empty_table(),
                                     {"fingerprint": "hand", "n_in": len(rows), "n_out": len(rows), "n_rejected": 0})


def sd_params(folder: Path, **kw) -> DiffusersParams:
    return DiffusersParams(**{"model": str(folder), "steps": 2, "batch_size": 3, **kw})


def render_config(folder: Path, **kw) -> RenderConfig:
    return build(RenderConfig, {"backend": "diffusers", "width": WIDTH, "height": HEIGHT,
                                "diffusers": {"model": str(folder), "steps": 2, "batch_size": 3,
                                              "scheduler": "EulerDiscreteScheduler", "guidance_scale": 6.0,
                                              "negative_prompt": "blurry"}, **kw}, "render")


def run_render(data: Path, config: RenderConfig, selection: Selection | None = None, rows=None):
    write_dedup(data, rows or scenes())
    summary = run_stage(RenderStage(config, RunParams(seed=7, chunk_size=8)), data, selection=selection, progress=False)
    out = data / ("_debug" if selection else "") / "render"
    return summary, ChunkStore(out).read(0).to_pylist()


def test_device_and_dtype_rules(monkeypatch):
    import torch

    assert placement("auto", "auto", "render.diffusers") == ("cpu", torch.float32)
    assert placement("cpu", "bfloat16", "render.diffusers") == ("cpu", torch.bfloat16)
    monkeypatch.setattr(torch.cuda, "is_available", lambda: False)
    with pytest.raises(ValueError, match=r"render\.diffusers\.device: 'cuda' asked for, and torch sees no CUDA"):
        placement("cuda", "auto", "render.diffusers")
    monkeypatch.setattr(torch.cuda, "is_available", lambda: True)
    assert placement("auto", "auto", "render.diffusers") == ("cuda", torch.float16)
    assert placement("cuda:1", "bfloat16", "render.diffusers") == ("cuda:1", torch.bfloat16)
    with pytest.raises(ConfigError, match=r"render\.diffusers\.device: must be auto, cpu, cuda or cuda:N"):
        build(RenderConfig, {"diffusers": {"device": "gpu"}}, "render")
    with pytest.raises(ConfigError, match=r"render\.diffusers\.native_width: must be null or a multiple of 8"):
        build(RenderConfig, {"diffusers": {"native_width": 500}}, "render")


def test_cuda_asked_for_without_a_gpu_fails_before_loading(tiny_sd, monkeypatch):
    import torch

    monkeypatch.setattr(torch.cuda, "is_available", lambda: False)
    with pytest.raises(ValueError, match=r"render\.diffusers\.device: 'cuda' asked for"):
        DiffusersRenderer(sd_params(tiny_sd, device="cuda"), WIDTH, HEIGHT)


def test_bad_model_is_a_clear_error(tiny_sd, tmp_path):
    with pytest.raises(ConfigError, match=r"render\.diffusers\.model: give a local pipeline folder or a hub model id"):
        build(RenderConfig, {"backend": "diffusers"}, "render")
    with pytest.raises(ValueError, match=r"render\.diffusers\.model: /no/such/pipeline is not a folder"):
        DiffusersRenderer(sd_params(Path("/no/such/pipeline")), WIDTH, HEIGHT)
    with pytest.raises(ValueError, match="has no model_index.json"):
        DiffusersRenderer(sd_params(tiny_sd / "unet"), WIDTH, HEIGHT)
    with pytest.raises(ValueError, match="fetching it as a hub model id failed"):  # HF_HUB_OFFLINE=1, empty cache
        DiffusersRenderer(sd_params(Path("nobody-here/no-such-model")), WIDTH, HEIGHT)
    with pytest.raises(ValueError, match=r"render\.diffusers\.revision: only for hub model ids"):
        DiffusersRenderer(sd_params(tiny_sd, revision="main"), WIDTH, HEIGHT)
    with pytest.raises(ValueError, match=r"render\.diffusers\.scheduler: 'EulerScheduler' is not a diffusers"):
        DiffusersRenderer(sd_params(tiny_sd, scheduler="EulerScheduler"), WIDTH, HEIGHT)


def test_revision_is_a_folder_hash_stable_across_loads_and_changed_with_the_files(tiny_sd, tmp_path):
    a = DiffusersRenderer(sd_params(tiny_sd), WIDTH, HEIGHT)
    b = DiffusersRenderer(sd_params(tiny_sd), WIDTH, HEIGHT)
    assert a.revision == b.revision == content_hash(tiny_sd) and a.revision.startswith("sha256:")
    copy = shutil.copytree(tiny_sd, tmp_path / "copy")
    assert content_hash(copy) == a.revision  # the same files under another name: the same revision
    weights = copy / "unet" / "diffusion_pytorch_model.safetensors"
    data = bytearray(weights.read_bytes())
    data[-1] ^= 1
    weights.write_bytes(bytes(data))
    assert content_hash(copy) != a.revision
    snapshot = tmp_path / "models--org--name" / "snapshots" / ("0123abcd" * 5)
    shutil.copytree(tiny_sd, snapshot)
    assert folder_revision(snapshot) == "0123abcd" * 5  # a hub-cache snapshot is its commit


def test_prompt_is_cut_to_whole_words_that_fit_the_tokenizer(tiny_sd):
    r = DiffusersRenderer(sd_params(tiny_sd), WIDTH, HEIGHT)
    (tok,) = r.tokenizers
    short = DESCRIPTIONS[0]
    assert fit_prompt(short, r.tokenizers) == (short, len(short.split()), False)
    prompt, words, cut = fit_prompt(LONG, r.tokenizers)
    assert cut and prompt == " ".join(LONG.split()[:words])
    assert len(tok(prompt)["input_ids"]) <= 77 < len(tok(" ".join(LONG.split()[:words + 1]))["input_ids"])


def test_fit_to_size_crops_the_centre_then_resizes():
    img = np.arange(2 * 4 * 3, dtype=np.uint8).reshape(2, 4, 3)  # 4 wide, 2 high
    assert np.array_equal(fit_to_size(img, 2, 2), img[:, 1:3])
    flat = np.zeros((4, 4, 3), np.uint8)
    flat[:2, :2] = 200  # INTER_AREA on an exact 2x shrink is the mean of each 2x2 block
    assert fit_to_size(flat, 2, 2)[:, :, 0].tolist() == [[200, 0], [0, 0]]
    assert fit_to_size(img, 8, 8).shape == (8, 8, 3)


def test_same_id_same_bytes_in_any_batch_and_the_bare_call_is_the_same_computation(tiny_sd):
    r = DiffusersRenderer(sd_params(tiny_sd), WIDTH, HEIGHT)
    prompts, seeds = ["a red mug", "a knife and a fork", "a bowl"], [11, 22, 33]
    three, flagged = r.render_batch(prompts, seeds)
    (one,), _ = r.render_batch(prompts[1:2], seeds[1:2])
    two, _ = r.render_batch([prompts[2], prompts[1]], [seeds[2], seeds[1]])
    assert flagged == [False] * 3
    assert all(im.shape == (HEIGHT, WIDTH, 3) and im.dtype == np.uint8 for im in three)
    assert np.array_equal(three[1], one) and np.array_equal(three[1], two[1]) and np.array_equal(three[2], two[0])
    assert not np.array_equal(three[0], three[1])
    bare = r.pipe(**r.pipeline_kwargs(prompts, seeds)).images
    assert bare.shape == (3, 32, 32, 3)  # native size, before the crop and resize
    # exact in float too (unpadded, a batch of 1 and one of 3 differ by ~1e-6 here)
    assert np.array_equal(r.pipe(**r.pipeline_kwargs(prompts[1:2], seeds[1:2])).images[0], bare[1])
    assert np.array_equal(fit_to_size(np.rint(bare[1] * 255).astype(np.uint8), WIDTH, HEIGHT), three[1])


def test_render_stage_records_provenance_and_reruns_to_the_same_bytes(tiny_sd, tmp_path):
    config = render_config(tiny_sd)
    summary, rows = run_render(tmp_path / "a", config)
    assert (summary.n_in, summary.n_out, summary.n_rejected) == (3, 3, 0)
    revision = content_hash(tiny_sd)
    for row, scene in zip(rows, scenes()):
        image = decode_image(row["image"]["bytes"])
        assert image.shape == (HEIGHT, WIDTH, 3) and image.dtype == np.uint8
        assert (row["width"], row["height"]) == (WIDTH, HEIGHT)
        assert row["objects"] == [] and row["depth"] is None  # no masks, no depth model
        assert (row["backend"], row["model"]) == ("diffusers", "sd")
        p = json.loads(row["params"])
        assert row["params"] == json.dumps(p, sort_keys=True, separators=(",", ":"))
        assert (p["steps"], p["guidance_scale"], p["scheduler"], p["negative_prompt"]) == (
            2, 6.0, "EulerDiscreteScheduler", "blurry")
        assert (p["revision"], p["model"], p["pipeline"]) == (revision, "sd", "StableDiffusionPipeline")
        assert (p["native_size"], p["dtype"], p["device"], p["batch_size"]) == ([32, 32], "float32", "cpu", 3)
        assert p["seed"] == sample_seed(rng_for(7, scene["id"], "render"))
        assert p["prompt_truncated"] == (scene["description"] == LONG)
    assert json.loads(rows[1]["params"])["prompt_words"] < len(LONG.split())
    # a second run gives the same chunk bytes; one id alone (a padded batch of one) the same image
    run_render(tmp_path / "b", config)
    chunk = Path("render") / "chunk-00000.parquet"
    assert (tmp_path / "a" / chunk).read_bytes() == (tmp_path / "b" / chunk).read_bytes()
    _, (alone,) = run_render(tmp_path / "c", config, Selection(ids=frozenset({rows[1]["id"]})))
    assert alone["image"] == rows[1]["image"] and alone["params"] == rows[1]["params"]


def test_a_flagged_image_is_a_reject_and_out_of_memory_names_the_batch_size(tiny_sd, tmp_path):
    import torch

    stage = RenderStage(render_config(tiny_sd), RunParams(seed=7, chunk_size=8))
    stage.ensure_setup()
    real = stage.backend.pipe

    def flag_banana(**kw):
        out = real(**kw)
        out.nsfw_content_detected = ["banana" in p for p in kw["prompt"]]
        return out

    stage.backend.pipe = flag_banana
    write_dedup(tmp_path, scenes())
    summary = run_stage(stage, tmp_path, progress=False)
    assert (summary.n_out, summary.n_rejected, dict(summary.reasons)) == (2, 1, {"safety_filtered": 1})

    def oom(**kw):
        raise torch.cuda.OutOfMemoryError("CUDA out of memory")

    stage.backend.pipe = oom
    with pytest.raises(RuntimeError, match=r"render\.diffusers\.batch_size: a batch of 3 at 32x32 runs out of GPU"):
        stage.backend.render_batch(["x"], [1])


def test_procedural_rows_keep_a_null_params(tmp_path):
    from domain.catalog import load_catalog

    knife = load_catalog().objects["knife"]
    obj = {"key": "knife", "name": "knife", "phrase": "knife", "attributes": [], "material": None, "color": None,
           "parts": list(knife.part_names)}
    _, (row,) = run_render(tmp_path, RenderConfig(), rows=[{**scenes()[0], "objects": [obj]}])
    assert row["backend"] == "procedural" and row["params"] is None and row["objects"] and row["depth"]


def test_shards_carry_render_params():
    from stages.shard import build_sample

    scene = {"id": "s0", "index": 0, "description": "a block", "surface": "a table", "backend": "hand",
             "model": None, "prompt": None, "nearest_id": None, "nearest_score": None,
             "objects": [{"name": "block", "phrase": "block", "attributes": [], "material": None, "color": None,
                          "parts": ["body"]}],
             "instructions": [{"text": "Give me the block.", "level": "object", "object_index": 0, "part": "body"}]}
    mask = {"size": [4, 4], "counts": "04"}
    ground = {"backend": "sam", "model": "m", "objects": [
        {"object_index": 0, "mask": mask, "bbox": [0, 0, 4, 4], "area": 16,
         "parts": [{"part_index": 0, "name": "body", "mask": mask, "bbox": [0, 0, 4, 4], "area": 16}]}]}
    split = {"split": "base", "objects": [{"object_index": 0, "category_id": 1, "category": "book",
                                           "category_split": "base"}]}
    render = {"image": {}, "width": 4, "height": 4, "backend": "diffusers", "model": "sd", "params": '{"seed":1}'}
    row, _ = build_sample(scene, render, ground, {"grasps": []}, split, 0, "v")
    assert row["provenance"]["render_params"] == '{"seed":1}'
    row, _ = build_sample(scene, {**render, "params": None}, ground, {"grasps": []}, split, 0, "v")
    assert row["provenance"]["render_params"] is None
