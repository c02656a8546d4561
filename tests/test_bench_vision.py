"""The GPU benchmark script runs (tiny models on the CPU here; full size on a GPU machine)."""

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_bench_vision_runs_and_prints_its_ratios():
    r = subprocess.run([sys.executable, str(ROOT / "bench" / "bench_vision.py"), "--size", "tiny", "--images", "4",
                        "--batch", "2"], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    figures = json.loads(r.stdout.strip().splitlines()[-1])
    assert set(figures) == {"render (diffusers)", "depth (in render)", "ground (owlv2-sam)"}
    # durations are positive; "depth (in render)" is a difference of two stage runs, so only finite (tiny
    # models: it can come out below zero in the noise; timing is the benchmark's business, not a test's)
    assert all(f["bare_s"] > 0 and math.isfinite(f["stage_s"]) for f in figures.values())
