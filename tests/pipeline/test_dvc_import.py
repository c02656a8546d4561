"""A training repository takes the shards with ``dvc import`` (and ``dvc get``) from a clone of this project
that pushed them to a DVC remote (here a local folder), and ``datasets`` reads base and new from what
arrived (README, "Taking the shards into a training repository")."""

from __future__ import annotations

from pathlib import Path

import pytest

from project_copy import copy_project, dvc_env, write_tiny_params
from project_copy import run as run_cmd

pytestmark = pytest.mark.slow


def _files(d: Path) -> dict[str, bytes]:
    return {str(p.relative_to(d)): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


def test_dvc_import_and_get_bring_the_shards_to_a_training_repo(tmp_path):
    env = dvc_env(tmp_path)

    def run(*cmd, cwd):
        return run_cmd(*cmd, cwd=cwd, env=env)

    # the producer: a clone of the project with a small run, its shards pushed to a local remote
    project = copy_project(tmp_path / "project")
    write_tiny_params(project, seed=4, num_scenes=8, size=160, preview=4)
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
