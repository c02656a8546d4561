"""domain/numerics.py: a process of the pipeline runs the AVX2 kernels of torch, oneDNN, MKL, numpy and
OpenCV whatever CPU it is on, and the libraries obey the caps (a lower cap gives other bits)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from domain import numerics

ROOT = Path(__file__).resolve().parents[2]

# a matmul, a convolution and a layer norm, each as torch computes it in a fresh process
_PROBE = """
import hashlib, json, os, sys
{pre}
import numpy, torch
torch.manual_seed(0)
a, b = torch.randn(257, 384), torch.randn(384, 1536)
x, conv = torch.randn(2, 16, 48, 48), torch.nn.Conv2d(16, 32, 5, padding=2)
with torch.no_grad():
    out = {{"mm": a @ b, "conv": conv(x), "norm": torch.nn.functional.layer_norm(a, (384,))}}
digest = {{k: hashlib.sha256(v.numpy().tobytes()).hexdigest() for k, v in out.items()}}
print(json.dumps({{"capability": torch.backends.cpu.get_cpu_capability(), "digest": digest,
                  "env": {{k: os.environ.get(k) for k in {keys!r}}}}}))
"""


def _probe(env_over: dict[str, str]) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in numerics.wanted() and k != "OPENCV_CPU_DISABLE"}
    env.update(env_over)
    code = _PROBE.format(pre="import pipeline.config", keys=sorted(numerics.wanted()))
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    return json.loads(r.stdout.strip().splitlines()[-1])


def test_a_pipeline_process_gets_every_pin_before_the_libraries_load():
    got = _probe({})
    assert got["env"] == numerics.wanted()
    if "avx2" in numerics.cpu_flags():
        assert got["capability"] == "AVX2"  # on an AVX-512 machine torch would say AVX512 without the pin


def test_a_variable_the_user_set_is_left_as_it_is():
    assert _probe({"ATEN_CPU_CAPABILITY": "default"})["capability"] == "DEFAULT"


@pytest.mark.skipif("avx2" not in numerics.cpu_flags(), reason="needs an AVX2 CPU")
def test_the_libraries_obey_the_caps_so_a_lower_one_gives_other_bits():
    pinned = _probe({})["digest"]
    assert _probe({})["digest"] == pinned  # the same process twice: the same bits
    lower = _probe({"ATEN_CPU_CAPABILITY": "default"})["digest"]
    assert lower["norm"] != pinned["norm"]  # torch's own kernels: vectorised or not
    assert _probe({"ONEDNN_MAX_CPU_ISA": "SSE41"})["digest"]["conv"] != pinned["conv"]  # oneDNN's convolution
    assert _probe({"MKL_CBWR": "COMPATIBLE"})["digest"]["mm"] != pinned["mm"]  # MKL's matmul


def test_opencv_is_told_only_the_groups_the_cpu_has():
    avx2 = frozenset("sse4_1 sse4_2 avx avx2 fma f16c".split())
    skx = avx2 | {"avx512f", "avx512cd", "avx512bw", "avx512dq", "avx512vl"}
    assert numerics.opencv_disable(avx2) == ""
    assert numerics.opencv_disable(skx) == "AVX512F,AVX512-SKX"
    assert numerics.opencv_disable(skx | {"avx512_vnni", "avx_vnni"}) == "AVX512F,AVX512-SKX,AVX512-CLX,AVX_VNNI"


def test_ray_workers_get_the_pins_of_the_driver():
    env = numerics.worker_env()
    assert env["ATEN_CPU_CAPABILITY"] == os.environ["ATEN_CPU_CAPABILITY"]
    assert set(numerics.PINNED) <= set(env)
