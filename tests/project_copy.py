"""A copy of the project that DVC can run in a test: its code, prompts, models and DAG files (no data,
no .venv), and an environment whose ``dvc`` and ``python`` are this interpreter's, offline, one thread,
with git told who commits."""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
PROJECT = ("pipeline", "stages", "schemas", "domain", "dataset", "graspnet", "prompts", "models",
           "dvc.yaml", "dvc.lock", ".gitignore", ".dvcignore")


def copy_project(dst: Path) -> Path:
    dst.mkdir(parents=True, exist_ok=True)
    for item in PROJECT:
        src = ROOT / item
        if src.is_dir():
            shutil.copytree(src, dst / item, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy(src, dst / item)
    return dst


def write_tiny_params(project: Path, seed: int, num_scenes: int, size: int, preview: int, **overrides) -> None:
    """The project's params.yaml shrunk to a tiny run (chunks of 4, one worker), into ``project``;
    ``overrides``: section -> keys to set."""
    import yaml

    params = yaml.safe_load((ROOT / "params.yaml").read_text())
    params.update(seed=seed, chunk_size=4)
    params["scenes"]["num_scenes"] = num_scenes
    params["render"].update(width=size, height=size)
    params["report"]["preview"] = preview
    params["executor"]["workers"] = 1
    for section, keys in overrides.items():
        params[section].update(keys)
    (project / "params.yaml").write_text(yaml.safe_dump(params, sort_keys=False))


def dvc_env(tmp: Path) -> dict[str, str]:
    return {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}", "OMP_NUM_THREADS": "1",
            "HF_HUB_OFFLINE": "1", "GIT_CONFIG_GLOBAL": str(tmp / "gitconfig"),
            "GIT_AUTHOR_NAME": "t", "GIT_AUTHOR_EMAIL": "t@example.org",
            "GIT_COMMITTER_NAME": "t", "GIT_COMMITTER_EMAIL": "t@example.org"}


def run(*cmd: str, cwd: Path, env: dict[str, str]) -> str:
    """Run ``cmd`` (``dvc`` is this interpreter's) and return its stdout; fail the test with its output."""
    import subprocess

    exe = str(BIN / cmd[0]) if cmd[0] == "dvc" else cmd[0]
    r = subprocess.run([exe, *cmd[1:]], cwd=cwd, env=env, capture_output=True, text=True)
    assert r.returncode == 0, f"{' '.join(cmd)}:\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}"
    return r.stdout
