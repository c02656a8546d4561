"""The bad-input corpus, params files: ``python -m pipeline check`` on the defaults with an unknown key, an
out-of-range value or a wrong type in every section and in the globals, or a file that is not YAML, must exit
with code 2 and an error naming the key (see ``tests/bad_input.py``).

    pytest --collect-only -q tests/pipeline/test_bad_input_corpus_params.py     # the kinds and their count
"""

from __future__ import annotations

import copy
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from bad_input import ROOT, Case, Env, kind
from pipeline.cli import main


# --- params: python -m pipeline check ------------------------------------------------------------------------------
def _deep_merge(base: dict, over: dict) -> dict:
    out = copy.deepcopy(base)
    for k, v in over.items():
        out[k] = _deep_merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def _check(env: Env, params: dict | str) -> tuple[int, str]:
    path = env.tmp / "params.yaml"
    path.write_text(params if isinstance(params, str) else yaml.safe_dump(params))
    capsys = env.fixture("capsys")
    capsys.readouterr()
    rc = main(["--params", str(path), "check"])
    return rc, capsys.readouterr().err


def params_case(overlay: dict | str, message: str) -> Case:
    """``python -m pipeline check`` on the defaults (which pass) with ``overlay``: exit code 2, an error naming
    the key. A str overlay is the whole params file."""

    def case(env: Env) -> None:
        assert _check(env, {}) == (0, "")  # the defaults pass, so the overlay is what fails
        rc, err = _check(env, overlay if isinstance(overlay, str) else _deep_merge({}, overlay))
        assert rc == 2, err
        assert err.startswith("error: ") and message in err, err

    return case


def params_subprocess(env: Env) -> None:
    """The real command line: ``python -m pipeline --params F check`` exits 2 naming the key."""
    path = env.tmp / "params.yaml"
    path.write_text(yaml.safe_dump({"seed": 3, "rendr": {"width": 64}}))
    proc = subprocess.run([sys.executable, "-m", "pipeline", "--params", str(path), "check"], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert "unknown top-level key 'rendr'" in proc.stderr and "Traceback" not in proc.stderr


# --- the corpus -------------------------------------------------------------------------------------------------------
_NAN, _INF = float("nan"), float("inf")

CASES = [
    # params: an unknown key and an out-of-range value for every section, and the globals
    kind(params_case({"scenes": {"num_scene": 3}}, "scenes.num_scene: unknown key"), "params-scenes-unknown-key"),
    kind(params_case({"scenes": {"num_scenes": 0}}, "scenes.num_scenes: must be in [1, 1e8], got 0"), "params-scenes-out-of-range"),
    kind(params_case({"dedup": {"treshold": 0.5}}, "dedup.treshold: unknown key"), "params-dedup-unknown-key"),
    kind(params_case({"dedup": {"threshold": 1.5}}, "dedup.threshold: must be in (0, 1], got 1.5"), "params-dedup-out-of-range"),
    kind(params_case({"render": {"widht": 64}}, "render.widht: unknown key"), "params-render-unknown-key"),
    kind(params_case({"render": {"width": 16}}, "render.width: must be in [32, 4096], got 16"), "params-render-out-of-range"),
    kind(params_case({"ground": {"min_obj_area": 3}}, "ground.min_obj_area: unknown key"), "params-ground-unknown-key"),
    kind(params_case({"ground": {"min_object_area": 0}}, "ground.min_object_area: must be >= 1, got 0"),
         "params-ground-out-of-range"),
    kind(params_case({"grasp": {"net": {"per_parts": 3}}}, "grasp.net.per_parts: unknown key"), "params-grasp-unknown-key"),
    kind(params_case({"grasp": {"net": {"per_part": 0}}}, "grasp.net.per_part: must be in [1, 1000], got 0"),
         "params-grasp-out-of-range"),
    kind(params_case({"filter": {"clena": True}}, "filter.clena: unknown key"), "params-filter-unknown-key"),
    kind(params_case({"filter": {"max_jaw_overlap": 1.0}}, "filter.max_jaw_overlap: must be in [0, 1), got 1.0"),
         "params-filter-out-of-range"),
    kind(params_case({"split": {"base_frac": 0.5}}, "split.base_frac: unknown key"), "params-split-unknown-key"),
    kind(params_case({"split": {"base_fraction": 1.0}}, "split.base_fraction: must be in (0, 1), got 1.0"),
         "params-split-out-of-range"),
    kind(params_case({"shard": {"max_row": 3}}, "shard.max_row: unknown key"), "params-shard-unknown-key"),
    kind(params_case({"shard": {"max_rows": 0}}, "shard.max_rows: must be >= 1, got 0"), "params-shard-out-of-range"),
    kind(params_case({"evaluate": {"baseline": True}}, "evaluate.baseline: unknown key"), "params-evaluate-unknown-key"),
    kind(params_case({"evaluate": {"teacher_per_part": [0]}}, "evaluate.teacher_per_part: needs one or more values in [1, 1000]"),
         "params-evaluate-out-of-range"),
    kind(params_case({"evaluate": {"max_images": 0}}, "evaluate.max_images: must be >= 1 (or null for all), got 0"),
         "params-evaluate-max-images"),
    kind(params_case({"report": {"metric": "m.json"}}, "report.metric: unknown key"), "params-report-unknown-key"),
    kind(params_case({"report": {"metrics": ""}}, "report.metrics: must be a file path, got ''"),
         "params-report-out-of-range"),
    kind(params_case({"executor": {"wokers": 2}}, "executor.wokers: unknown key"), "params-executor-unknown-key"),
    kind(params_case({"executor": {"ray": {"num_cpus": 0}}}, "executor.ray.num_cpus: must be > 0, got 0"),
         "params-executor-out-of-range"),
    kind(params_case({"report": {"metrics": 5}}, "report.metrics: expected a string, got 5"), "params-report-wrong-type"),
    kind(params_case({"train_grasp": {"step": 3}}, "train_grasp.step: unknown key"), "params-train-grasp-unknown-key"),
    kind(params_case({"train_grasp": {"lr": 0.0}}, "train_grasp.lr: must be > 0"), "params-train-grasp-out-of-range"),
    kind(params_case({"seed": -1}, "seed: must be >= 0, got -1"), "params-seed-out-of-range"),
    kind(params_case({"seed": "abc"}, "seed: expected an integer, got 'abc'"), "params-seed-wrong-type"),
    kind(params_case({"chunk_size": 0}, "chunk_size: must be in [1, 100000], got 0"), "params-chunk-size-out-of-range"),
    kind(params_case({"rendr": {"width": 64}}, "unknown top-level key 'rendr'"), "params-unknown-section"),
    kind(params_case({"filter": [1, 2]}, "filter: must be a mapping, got list"), "params-section-not-a-mapping"),
    kind(params_case({"ground": {"sam": {"mask_threshold": _NAN}}}, "ground.sam.mask_threshold: expected a finite number, got nan"),
         "params-nan"),
    kind(params_case({"scenes": {"openai": {"timeout_s": _INF}}}, "scenes.openai.timeout_s: expected a finite number, got inf"),
         "params-inf"),
    kind(params_case("seed: [1\nchunk_size: 8\n", "not valid YAML"), "params-invalid-yaml"),
    kind(params_subprocess, "params-check-command-line"),
]


@pytest.mark.parametrize("case", CASES)
def test_bad_input(case: Case, tmp_path: Path, request: pytest.FixtureRequest) -> None:
    case(Env(tmp_path, request))
