"""The whole DAG on model backends, through ``dvc repro``: text-to-image render (tiny Stable Diffusion),
depth from a tiny DPT, OWLv2 + SAM + CLIPSeg grounding and the CLIP review, in a copy of the project."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pyarrow.parquet as pq
import pytest
import yaml

from project_copy import BIN, copy_project, dvc_env
from tiny_models import dag_params

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.slow


def test_dvc_repro_runs_the_dag_on_tiny_models_to_shards(tmp_path):
    repo = copy_project(tmp_path / "repo")
    params = yaml.safe_load((ROOT / "params.yaml").read_text())
    params.update(seed=3, chunk_size=4)
    params["scenes"]["num_scenes"] = 6
    for section, values in dag_params(tmp_path / "models").items():
        for key, value in values.items():
            params[section][key] = {**params[section][key], **value} if isinstance(value, dict) else value
    (repo / "params.yaml").write_text(yaml.safe_dump(params, sort_keys=False))
    env = dvc_env(tmp_path)
    dvc = [str(BIN / "dvc")]
    subprocess.run([*dvc, "init", "--no-scm", "-q"], cwd=repo, env=env, check=True)
    r = subprocess.run([*dvc, "repro"], cwd=repo, env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]

    metrics = json.loads((repo / "metrics.json").read_text())
    assert metrics["accounting"]["complete"] and metrics["accounting"]["scenes"] == 6
    assert metrics["accounting"]["in_shards"] >= 1
    rows = [r for p in sorted((repo / "shards" / "data").glob("*.parquet")) for r in pq.read_table(p).to_pylist()]
    assert len(rows) == metrics["accounting"]["in_shards"]
    for row in rows:
        prov = row["provenance"]
        assert prov["render_backend"] == "diffusers" and prov["ground_backend"] == "owlv2-sam"
        render = json.loads(prov["render_params"])
        assert render["steps"] == 2 and render["depth"]["architecture"] == "DPTForDepthEstimation"
        assert row["depth"] is not None and row["objects"] and row["grasps"]
    # a second repro is a no-op: every stage is up to date
    r = subprocess.run([*dvc, "status"], cwd=repo, env=env, capture_output=True, text=True)
    assert r.returncode == 0 and "changed" not in r.stdout, r.stdout
