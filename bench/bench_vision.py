"""GPU throughput of the model stages: render (diffusers), depth (transformers) and ground (OWLv2 + SAM +
CLIPSeg), each run as a pipeline stage against the bare model calls on the same batches.

Full-size architectures with random weights (throughput does not depend on weight values), built from
configs, saved and loaded through the stages' real ``from_pretrained`` path:

- render: Stable Diffusion 2.1-base / SD-Turbo (UNet 865M, OpenCLIP-H text encoder, 512 px), 4 steps,
  guidance 0 (SD-Turbo's setting), batches of 4;
- depth: Depth Anything V2 Small (DINOv2 ViT-S/14 at 518 px);
- ground: OWLv2 base/16 (960 px) + SAM ViT-H (1024 px) + CLIPSeg rd64.

For each, "bare" is the model call alone (the diffusers pipeline call, the depth forward with its
processor, the detector / SAM / CLIPSeg calls), and "stage" is the stage run over one chunk of the same
samples (prompt fitting, PNG encoding, mask RLEs, rules, Parquet). The ratio stage / bare is the
pipeline's overhead; the target is at most 1.10. The last line of output is JSON: per stage the two times
and their ratio, and what the runs produced (counts and shapes, and for render the largest pixel difference
between the stage's images and the bare calls' images, which see the same prompts and seeds), so that
``tests/bench/test_bench_vision.py`` can check the stage and the bare calls did the same work.

    python bench/bench_vision.py                 # on a GPU: full size (a few minutes)
    python bench/bench_vision.py --size tiny     # anywhere: tiny models, checks the script runs
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pyarrow as pa

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]


def build_full(root: Path) -> dict[str, str]:
    """Full-size random models saved under ``root`` (fp16 on disk, so they load fast)."""
    import torch
    from diffusers import AutoencoderKL, EulerDiscreteScheduler, StableDiffusionPipeline, UNet2DConditionModel
    from transformers import (CLIPSegConfig, CLIPSegForImageSegmentation, CLIPSegProcessor, CLIPTextConfig,
                              CLIPTextModel, DepthAnythingConfig, DepthAnythingForDepthEstimation, DPTImageProcessor,
                              Owlv2Config, Owlv2ForObjectDetection, Owlv2ImageProcessor, Owlv2Processor, SamConfig,
                              SamImageProcessor, SamModel, SamProcessor, ViTImageProcessor)

    from tiny_models import _clip_tokenizer

    device = "cuda" if torch.cuda.is_available() else "cpu"
    out = {k: root / k for k in ("sd", "depth", "owlv2", "sam", "clipseg")}
    for f in out.values():
        f.mkdir(parents=True)
    torch.manual_seed(0)
    with torch.device(device):
        tok, n = _clip_tokenizer(out["sd"], 77)
        text = CLIPTextModel(CLIPTextConfig(vocab_size=49408, hidden_size=1024, intermediate_size=4096,
                                            num_hidden_layers=23, num_attention_heads=16, max_position_embeddings=77,
                                            hidden_act="gelu", projection_dim=512, bos_token_id=n - 2, eos_token_id=n - 1))
        unet = UNet2DConditionModel(sample_size=64, block_out_channels=(320, 640, 1280, 1280), layers_per_block=2,
                                    cross_attention_dim=1024, attention_head_dim=(5, 10, 20, 20),
                                    use_linear_projection=True,
                                    down_block_types=("CrossAttnDownBlock2D",) * 3 + ("DownBlock2D",),
                                    up_block_types=("UpBlock2D",) + ("CrossAttnUpBlock2D",) * 3)
        vae = AutoencoderKL(block_out_channels=(128, 256, 512, 512), layers_per_block=2, latent_channels=4,
                            sample_size=512, down_block_types=("DownEncoderBlock2D",) * 4,
                            up_block_types=("UpDecoderBlock2D",) * 4)
        scheduler = EulerDiscreteScheduler(beta_start=0.00085, beta_end=0.012, beta_schedule="scaled_linear",
                                           timestep_spacing="trailing", steps_offset=1)
        StableDiffusionPipeline(unet=unet, vae=vae, text_encoder=text, tokenizer=tok, scheduler=scheduler,
                                safety_checker=None, feature_extractor=None, requires_safety_checker=False
                                ).to(torch.float16).save_pretrained(out["sd"] / "pipe")
        del unet, vae, text
        depth = DepthAnythingForDepthEstimation(DepthAnythingConfig(
            backbone_config={"model_type": "dinov2", "hidden_size": 384, "num_hidden_layers": 12,
                             "num_attention_heads": 6, "image_size": 518, "patch_size": 14,
                             "out_indices": [9, 10, 11, 12], "reshape_hidden_states": False},
            neck_hidden_sizes=[48, 96, 192, 384], fusion_hidden_size=64))
        depth.to(torch.float16).save_pretrained(out["depth"])
        DPTImageProcessor(size={"height": 518, "width": 518}, keep_aspect_ratio=True, ensure_multiple_of=14,
                          resample=3).save_pretrained(out["depth"])
        tok, n = _clip_tokenizer(out["owlv2"], 16)
        Owlv2ForObjectDetection(Owlv2Config(text_config={"vocab_size": n, "bos_token_id": n - 2, "eos_token_id": n - 1},
                                            vision_config={"image_size": 960, "patch_size": 16})
                                ).to(torch.float16).save_pretrained(out["owlv2"])
        Owlv2Processor(image_processor=Owlv2ImageProcessor(), tokenizer=tok).save_pretrained(out["owlv2"])
        SamModel(SamConfig(vision_config={"hidden_size": 1280, "num_hidden_layers": 32, "num_attention_heads": 16,
                                          "global_attn_indexes": [7, 15, 23, 31]})
                 ).to(torch.float16).save_pretrained(out["sam"])
        SamProcessor(image_processor=SamImageProcessor()).save_pretrained(out["sam"])
        tok, n = _clip_tokenizer(out["clipseg"], 77)
        CLIPSegForImageSegmentation(CLIPSegConfig(text_config={"vocab_size": n, "bos_token_id": n - 2,
                                                               "eos_token_id": n - 1})
                                    ).to(torch.float16).save_pretrained(out["clipseg"])
        CLIPSegProcessor(image_processor=ViTImageProcessor(size={"height": 352, "width": 352}),
                         tokenizer=tok).save_pretrained(out["clipseg"])
    return {"sd": str(out["sd"] / "pipe"), "depth": str(out["depth"]), "owlv2": str(out["owlv2"]),
            "sam": str(out["sam"]), "clipseg": str(out["clipseg"])}


def build_tiny(root: Path) -> dict[str, str]:
    from tiny_models import build_ground_models, build_tiny_dpt, build_tiny_sd

    ground = build_ground_models(root / "ground")
    return {"sd": str(build_tiny_sd(root / "sd")), "depth": str(build_tiny_dpt(root / "dpt")),
            "owlv2": ground["owlv2"], "sam": ground["sam"], "clipseg": ground["clipseg"]}


def scenes(n: int) -> list[dict]:
    """``n`` template scenes as dedup rows (the render stage's input)."""
    from pipeline.ids import rng_for, sample_id
    from stages.scenes import ScenesConfig
    from stages.scenes.template import TemplateBackend

    backend = TemplateBackend.from_config(ScenesConfig())
    rows = []
    for i in range(n):
        sid = sample_id(1, i)
        s = backend.generate(i, rng_for(1, sid, "scenes"))
        rows.append({"id": sid, "index": i, **s, "backend": "template", "model": None, "prompt": None,
                     "nearest_id": None, "nearest_score": None})
    return rows


def write_chunk(folder: Path, rows: list[dict], schema) -> None:
    import schemas
    from pipeline.store import ChunkStore

    ChunkStore(folder).write(0, pa.Table.from_pylist(rows, schema=schema), schemas.REJECTS.empty_table(),
                             {"fingerprint": f"bench-{folder.name}", "n_in": len(rows), "n_out": len(rows),
                              "n_rejected": 0})


def timed(fn, sync) -> tuple[float, object]:
    """Seconds ``fn()`` takes (the device synchronised before and after), and what it returned."""
    sync()
    t0 = time.perf_counter()
    out = fn()
    sync()
    return time.perf_counter() - t0, out


def shapes(arrays) -> list[list]:
    """The distinct (shape..., dtype) of ``arrays``, sorted: what a run produced, in JSON."""
    return [list(t) for t in sorted({(*a.shape, str(a.dtype)) for a in arrays}, key=str)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", choices=("full", "tiny"), default="full")
    ap.add_argument("--images", type=int, default=16, help="samples per stage (one chunk)")
    ap.add_argument("--batch", type=int, default=4)
    args = ap.parse_args()

    import torch

    import schemas
    from pipeline.config import RunParams, build
    from domain.images import decode_depth_png, decode_image
    from pipeline.ids import rng_for
    from pipeline.runner import run_stage
    from pipeline.store import ChunkStore
    from stages.ground import GroundConfig, GroundStage
    from stages.render import RenderConfig, RenderStage
    from stages.render.diffusion import fit_prompt, fit_to_size, sample_seed, to_uint8

    cuda = torch.cuda.is_available()
    sync = torch.cuda.synchronize if cuda else (lambda: None)
    size = 512 if args.size == "full" else 64
    run = RunParams(seed=1, chunk_size=args.images)
    print(f"bench_vision: {args.size} models, {args.images} images in one chunk, batch {args.batch}, "
          f"device {torch.cuda.get_device_name() if cuda else 'cpu'}, torch {torch.__version__}")
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        t0 = time.perf_counter()
        models = (build_full if args.size == "full" else build_tiny)(tmp / "models")
        print(f"  built and saved the models in {time.perf_counter() - t0:.0f} s")
        rows = scenes(args.images)
        data = tmp / "data"
        write_chunk(data / "dedup", rows, schemas.DEDUP)
        steps = 4 if args.size == "full" else 2

        # --- render: the diffusers stage vs the bare pipeline call ---------------------------------------
        render_cfg = build(RenderConfig, {"backend": "diffusers", "width": size, "height": size,
                                          "diffusers": {"model": models["sd"], "steps": steps, "guidance_scale": 0.0,
                                                        "batch_size": args.batch}}, "render")
        stage = RenderStage(render_cfg, run)
        stage.ensure_setup()
        r = stage.backend
        prompts = [fit_prompt(s["description"], r.tokenizers)[0] for s in rows]
        seeds = [sample_seed(rng_for(1, s["id"], "render")) for s in rows]
        batches = [(prompts[i:i + args.batch], seeds[i:i + args.batch]) for i in range(0, len(rows), args.batch)]
        r.pipe(**r.pipeline_kwargs(*batches[0]))  # warm-up (kernels, allocator)
        bare, outs = timed(lambda: [r.pipe(**r.pipeline_kwargs(p, s)) for p, s in batches], sync)
        full, summary = timed(lambda: run_stage(stage, data, progress=False), sync)
        rendered = ChunkStore(data / "render").read(0).to_pylist()
        images = [decode_image(x["image"]["bytes"]) for x in rendered]
        bare_images = [fit_to_size(to_uint8(im), size, size)  # what the stage makes of a pipeline image
                       for (p, _), out in zip(batches, outs) for im in out.images[:len(p)]]
        bare_by_id = dict(zip((s["id"] for s in rows), bare_images))
        facts = {"render (diffusers)": {
            "n_in": summary.n_in, "n_out": summary.n_out, "n_rejected": summary.n_rejected, "images": shapes(images),
            "bare_images": len(bare_images), "bare_shapes": shapes(bare_images),
            "max_abs_diff_to_bare": max((int(np.abs(im.astype(np.int16) - bare_by_id[x["id"]]).max())
                                         for x, im in zip(rendered, images)), default=None)}}
        results.append(("render (diffusers)", bare, full))

        # --- depth: the render stage's depth step vs the bare forward -------------------------------------
        depth_cfg = build(RenderConfig, {"backend": "diffusers", "width": size, "height": size,
                                         "diffusers": {"model": models["sd"], "steps": steps, "guidance_scale": 0.0,
                                                       "batch_size": args.batch},
                                         "depth_model": {"model": models["depth"], "batch_size": args.batch}}, "render")
        dstage = RenderStage(depth_cfg, run)
        dstage.ensure_setup()
        est = dstage.estimator
        est.estimate(images[: args.batch])
        bare_depth, maps = timed(lambda: est.estimate(images), sync)
        with_depth, dsummary = timed(lambda: run_stage(dstage, data, out_dir=tmp / "render-depth", progress=False), sync)
        depths = [decode_depth_png(x["depth"]["bytes"]) if x["depth"] else None
                  for x in ChunkStore(tmp / "render-depth").read(0).to_pylist()]
        facts["depth (in render)"] = {
            "n_in": dsummary.n_in, "n_out": dsummary.n_out, "n_rejected": dsummary.n_rejected,
            "without_depth": sum(d is None for d in depths), "depths": shapes(d for d in depths if d is not None),
            "bare_maps": len(maps), "bare_shapes": shapes(np.asarray(m) for m in maps)}
        results.append(("depth (in render)", bare_depth, with_depth - full))  # the stage's extra time for depth

        # --- ground: the segmenter stage vs the bare detector / SAM / CLIPSeg calls -----------------------
        ground_cfg = build(GroundConfig, {"backend": "owlv2-sam", "min_object_area": 1, "min_part_area": 1,
                                          "owlv2": {"model": models["owlv2"], "box_threshold": 0.0, "min_score": 0.0,
                                                    "batch_size": args.batch},
                                          "sam": {"model": models["sam"], "batch_size": args.batch},
                                          "clipseg": {"model": models["clipseg"], "batch_size": 4 * args.batch},
                                          "review": {"size_check": False}}, "ground")
        gstage = GroundStage(ground_cfg, run)
        gstage.ensure_setup()
        g = gstage.backend
        rendered = ChunkStore(data / "render").read(0).to_pylist()
        queries = [[g.query(s["objects"][i]) for i in g.targets(s, x)] for s, x in zip(rows, rendered)]
        texts = [(k, g.parts.params.text(p, o)) for k, s in enumerate(rows) for o in s["objects"] for p in o["parts"]]

        def bare_ground():
            dets = g.detector.detect(images, queries)
            for start in range(0, len(images), args.batch):
                embedded = g.sam.embed(images[start:start + args.batch])
                for emb, det in zip(embedded, dets[start:start + args.batch]):
                    best = det.boxes[np.argmax(np.nan_to_num(det.scores, nan=-1.0), axis=1)] if len(det.boxes) else det.boxes
                    if len(best):
                        g.sam.masks_from_boxes(emb, best)
            g.parts.part_maps([images[k] for k, _ in texts], [t for _, t in texts])

        bare_ground()  # warm-up
        bare_g, _ = timed(bare_ground, sync)
        full_g, gsummary = timed(lambda: run_stage(gstage, data, progress=False), sync)
        facts["ground (owlv2-sam)"] = {
            "n_in": gsummary.n_in, "n_out": gsummary.n_out, "n_rejected": gsummary.n_rejected,
            "images": len(images), "queries": sum(len(q) for q in queries), "part_texts": len(texts)}
        results.append(("ground (owlv2-sam)", bare_g, full_g))

    n = args.images
    print(f"  {'stage':20s} {'bare s':>8s} {'stage s':>8s} {'ratio':>6s} {'bare img/s':>11s} {'stage img/s':>12s}")
    for name, bare_s, stage_s in results:
        print(f"  {name:20s} {bare_s:8.2f} {stage_s:8.2f} {stage_s / bare_s:6.2f} {n / bare_s:11.1f} {n / stage_s:12.1f}")
    print(json.dumps({name: {"bare_s": round(b, 6), "stage_s": round(s, 6), "ratio": round(s / b, 3), **facts[name]}
                      for name, b, s in results}))


if __name__ == "__main__":
    main()
