"""The GPU benchmark script runs (tiny models on the CPU here; full size on a GPU machine) and its stage runs do
the work of its bare model calls: what it reports about them is checked against values worked out here."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
IMAGES, BATCH, SIZE = 4, 2, 64  # --images, --batch, and the tiny models' render size


def template_scenes(n: int) -> list[dict]:
    """The scenes the benchmark renders: the template backend's first ``n`` of run seed 1."""
    from pipeline.ids import rng_for, sample_id
    from stages.scenes import ScenesConfig
    from stages.scenes.template import TemplateBackend

    backend = TemplateBackend.from_config(ScenesConfig())
    return [backend.generate(i, rng_for(1, sample_id(1, i), "scenes")) for i in range(n)]


@pytest.mark.slow
def test_bench_vision_runs_and_its_stages_do_the_work_of_the_bare_calls():
    r = subprocess.run([sys.executable, str(ROOT / "bench" / "bench_vision.py"), "--size", "tiny", "--images",
                        str(IMAGES), "--batch", str(BATCH)], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    figures = json.loads(r.stdout.strip().splitlines()[-1])
    assert set(figures) == {"render (diffusers)", "depth (in render)", "ground (owlv2-sam)"}
    render, depth, ground = figures["render (diffusers)"], figures["depth (in render)"], figures["ground (owlv2-sam)"]
    # render: every scene becomes one SIZE x SIZE RGB image (the tiny pipeline has no safety checker), and it is
    # pixel for pixel the image of the bare pipeline call on the same prompt and seed
    assert (render["n_in"], render["n_out"], render["n_rejected"]) == (IMAGES, IMAGES, 0)
    assert render["images"] == render["bare_shapes"] == [[SIZE, SIZE, 3, "uint8"]]
    assert render["bare_images"] == IMAGES
    assert render["max_abs_diff_to_bare"] == 0
    # depth: the same images again, each with a depth of the image's size; the bare forward gives one map each
    assert (depth["n_in"], depth["n_out"], depth["n_rejected"], depth["without_depth"]) == (IMAGES, IMAGES, 0, 0)
    assert depth["depths"] == depth["bare_shapes"] == [[SIZE, SIZE, "float32"]]
    assert depth["bare_maps"] == IMAGES
    # ground: a text-to-image render has no objects of its own, so every scene object is a detector query and
    # every part of every object a CLIPSeg text; every scene ends as an output or a reject
    scenes = template_scenes(IMAGES)
    assert ground["images"] == ground["n_in"] == IMAGES
    assert ground["n_out"] + ground["n_rejected"] == IMAGES
    assert ground["queries"] == sum(len(s["objects"]) for s in scenes)
    assert ground["part_texts"] == sum(len(o["parts"]) for s in scenes for o in s["objects"])
