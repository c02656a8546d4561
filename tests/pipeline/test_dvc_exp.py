"""Two ``dvc exp run -S ...`` on a tiny run, and ``dvc exp show`` / ``dvc metrics diff`` read back the
headline figures of ``summary.json`` side by side (README, "Comparing runs")."""

from __future__ import annotations

import json

import pytest

from project_copy import copy_project, dvc_env, run, write_tiny_params

pytestmark = pytest.mark.slow


def test_dvc_exp_show_puts_two_experiments_headline_figures_side_by_side(tmp_path):
    env = dvc_env(tmp_path)
    project = copy_project(tmp_path / "project")
    write_tiny_params(project, seed=2, num_scenes=6, size=128, preview=0, evaluate={"baselines": False})
    for cmd in (("git", "init", "-q"), ("dvc", "init", "-q"), ("git", "add", "-A"), ("git", "commit", "-q", "-m", "tiny")):
        run(*cmd, cwd=project, env=env)
    for n in (5, 7):
        run("dvc", "exp", "run", "-q", "-n", f"scenes{n}", "-S", f"scenes.num_scenes={n}", cwd=project, env=env)

    rows = json.loads(run("dvc", "exp", "show", "--json", cwd=project, env=env))
    exps = {e["name"]: e for row in rows for e in [row, *[x for r in row.get("experiments") or [] for x in r["revs"]]]
            if (e.get("name") or "").startswith("scenes")}
    assert set(exps) == {"scenes5", "scenes7"}
    for n, e in ((5, exps["scenes5"]), (7, exps["scenes7"])):
        data = e["data"]
        assert data["params"]["params.yaml"]["data"]["scenes"]["num_scenes"] == n
        summary = data["metrics"]["summary.json"]["data"]
        assert summary["scenes"]["in"] == n == summary["scenes"]["in_shards"] + summary["scenes"]["rejected"]
        assert sum(summary["images"].values()) == summary["scenes"]["in_shards"]
        assert 0 <= summary["success"]["graspnet"]["new"] <= 1
        assert list(data["metrics"]) == ["summary.json"]  # metrics.json is an output, not a metrics file

    # the table a person reads: the headline columns only, one line an experiment
    table = run("dvc", "exp", "show", "--csv", "--only-changed", cwd=project, env=env).splitlines()
    header = table[0].split(",")
    assert "scenes.in" in header and "grasps.positive_share" in header and "success.graspnet.new" in header
    assert len(header) <= 40 and not any(h.startswith("language.") or h.startswith("torque.") for h in header)
    # dvc metrics diff between the two experiments names the figures that moved
    diff = json.loads(run("dvc", "metrics", "diff", "--json", "scenes5", "scenes7", cwd=project, env=env))
    moved = diff["summary.json"]
    assert moved["scenes.in"] == {"old": 5, "new": 7, "diff": 2}
