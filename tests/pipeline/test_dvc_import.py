"""A training repository takes the shards with ``dvc import`` (and ``dvc get``) from a clone of this project
that pushed them to a DVC remote (here a local folder), and ``datasets`` reads base and new from what
arrived (README, "Taking the shards into a training repository")."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.slow


def _files(d: Path) -> dict[str, bytes]:
    return {str(p.relative_to(d)): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


def test_dvc_import_and_get_bring_the_shards_to_a_training_repo(tmp_path):
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}",
           "OMP_NUM_THREADS": "1", "HF_HUB_OFFLINE": "1", "GIT_CONFIG_GLOBAL": str(tmp_path / "gitconfig"),
           "GIT_AUTHOR_NAME": "t", "GIT_AUTHOR_EMAIL": "t@example.org",
           "GIT_COMMITTER_NAME": "t", "GIT_COMMITTER_EMAIL": "t@example.org"}
    bin_dir = Path(sys.executable).parent

    def run(*cmd, cwd):
        r = subprocess.run([str(bin_dir / cmd[0]) if cmd[0] == "dvc" else cmd[0], *cmd[1:]], cwd=cwd, env=env,
                           capture_output=True, text=True)
        assert r.returncode == 0, f"{' '.join(cmd)}:\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}"
        return r.stdout

    # the producer: a clone of the project with a small run, its shards pushed to a local remote
    project = tmp_path / "project"
    project.mkdir()
    for item in ("pipeline", "stages", "schemas", "domain", "dataset", "graspnet", "prompts", "models", "dvc.yaml", "dvc.lock", ".gitignore", ".dvcignore"):
        src = ROOT / item
        (shutil.copytree if src.is_dir() else shutil.copy)(src, project / item,
                                                          **({"ignore": shutil.ignore_patterns("__pycache__")}
                                                             if src.is_dir() else {}))
    params = yaml.safe_load((ROOT / "params.yaml").read_text())
    params.update(seed=4, chunk_size=4)
    params["scenes"]["num_scenes"] = 8
    params["render"].update(width=160, height=160)
    params["report"]["preview"] = 4
    params["executor"]["workers"] = 1
    (project / "params.yaml").write_text(yaml.safe_dump(params, sort_keys=False))
    run("git", "init", "-q", cwd=project)
    run("dvc", "init", "-q", cwd=project)
    run("dvc", "remote", "add", "-d", "store", str(tmp_path / "remote"), cwd=project)
    run("dvc", "repro", "-q", cwd=project)
    run("dvc", "push", "-q", cwd=project)
    run("git", "add", "-A", cwd=project)
    run("git", "commit", "-q", "-m", "a run", cwd=project)
    shipped = _files(project / "shards")
    assert "README.md" in shipped and any(k.startswith("data/base-") for k in shipped)

    # the consumer: a training repository
    trainer = tmp_path / "trainer"
    trainer.mkdir()
    run("git", "init", "-q", cwd=trainer)
    run("dvc", "init", "-q", cwd=trainer)
    (trainer / "data").mkdir()
    run("dvc", "import", str(project), "shards", "-o", "data/grasp-shards", cwd=trainer)
    assert _files(trainer / "data" / "grasp-shards") == shipped
    assert (trainer / "data" / "grasp-shards.dvc").is_file()  # records the source repo and revision
    run("dvc", "get", str(project), "shards", "-o", str(tmp_path / "got"), cwd=tmp_path)
    assert _files(tmp_path / "got") == shipped

    import datasets

    ds = datasets.load_dataset(str(trainer / "data" / "grasp-shards"), cache_dir=str(tmp_path / "hf"))
    assert set(ds) == {"base", "new"}
    card = (trainer / "data" / "grasp-shards" / "README.md").read_text()
    assert all(f"| {s} | {len(ds[s])} |" in card and len(ds[s]) >= 1 for s in ds)
