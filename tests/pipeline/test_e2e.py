"""The whole DAG on a tiny config: outputs load, every scene is accounted for, the leakage rule holds,
T~ agrees with an independent per-grasp computation, two runs give the same bytes, and a stage killed
mid-run resumes to the bytes of an uninterrupted run."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from pipeline.cli import main
from domain.masks import decode_mask
from stages import ORDER

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.slow


def _params(root: Path, num_scenes=16, chunk_size=4, seed=5) -> Path:
    p = root / "params.yaml"
    p.write_text(
        f"seed: {seed}\nchunk_size: {chunk_size}\nscenes:\n  num_scenes: {num_scenes}\n"
        f"shard:\n  out_dir: {root / 'shards'}\n  max_rows: 5\n"
        f"evaluate:\n  shards: {root / 'shards'}\n"
        f"report:\n  metrics: {root / 'metrics.json'}\n  summary: {root / 'summary.json'}\n  timings: {root / 'timings.json'}\n"
        f"  plots_dir: {root / 'report'}\n"
    )
    return p


def run_all(root: Path, **kw) -> None:
    root.mkdir(parents=True, exist_ok=True)
    params = _params(root, **kw)
    for stage in ORDER:
        assert main(["--params", str(params), "run", stage, "--data", str(root / "data"), "--no-progress"]) == 0, stage


def _tree_bytes(d: Path) -> dict[str, bytes]:
    return {str(p.relative_to(d)): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file() and "_logs" not in p.parts}


@pytest.fixture(scope="module")
def run_a(tmp_path_factory):
    root = tmp_path_factory.mktemp("run_a")
    run_all(root)
    return root


def test_metrics_account_for_every_scene(run_a):
    m = json.loads((run_a / "metrics.json").read_text())
    acc = m["accounting"]
    assert acc["scenes"] == 16 and acc["complete"]
    assert acc["in_shards"] + acc["rejected"] == 16
    assert all(s["balanced"] for s in m["stages"].values())
    rows = sum(pq.ParquetFile(p).metadata.num_rows for p in (run_a / "shards" / "data").glob("*.parquet"))
    assert rows == acc["in_shards"] == sum(m["split"]["images"].values())
    assert m["torque"]["grasps"] > 0 and 0 < m["torque"]["positive_fraction"] <= 1
    # the review's rules all report, and none removes a procedural image
    assert m["review"] == {"blank_image": 0, "low_clip_score": 0, "implausible_size": 0, "objects_missing": 0}
    lang = m["language"]  # paper Fig. 2b/2c figures over the kept scenes
    assert lang["scenes"] == m["stages"]["dedup"]["out"] and lang["object_names"]["distinct"] >= 2
    assert sum(lang["description_words"]["histogram"].values()) == lang["scenes"]


def test_summary_holds_the_headline_figures_of_the_run(run_a):
    s = json.loads((run_a / "summary.json").read_text())
    rows = {side: sum(pq.ParquetFile(p).metadata.num_rows for p in (run_a / "shards" / "data").glob(f"{side}-*.parquet"))
            for side in ("base", "new")}
    assert s["images"] == rows and s["scenes"]["in_shards"] == sum(rows.values())
    assert s["scenes"]["in"] == 16 == s["scenes"]["in_shards"] + s["scenes"]["rejected"]
    grasps = [g for p in sorted((run_a / "data" / "filter").glob("chunk-*[0-9].parquet"))
              for row in pq.read_table(p, columns=["grasps"]).column("grasps").to_pylist() for g in row]
    positive = sum(g["positive"] for g in grasps)
    assert (s["grasps"]["total"], s["grasps"]["positive"]) == (len(grasps), positive)
    assert s["grasps"]["positive_share"] == round(positive / len(grasps), 4)
    ev = json.loads((run_a / "data" / "evaluate" / "grasp_eval.json").read_text())["methods"]
    assert set(s["success"]) == set(ev)
    for name, m in ev.items():  # a rate with no object to score (a net's new side, all trained on) is left out
        assert s["success"][name] == {k: round(m[k], 4) for k in ("base", "new", "H") if m.get(k) is not None}

    def leaves(d):
        return sum(leaves(v) if isinstance(v, dict) else 1 for v in d.values())

    assert leaves(s) <= 30  # one screen of dvc exp show, against about 1,900 keys of metrics.json
    assert (run_a / "timings.json").is_file()


def test_shards_load_with_datasets_and_pandas(run_a):
    import datasets
    import pandas as pd

    shards = run_a / "shards"
    files = sorted(p.name for p in (shards / "data").glob("*.parquet"))
    assert not list(shards.glob("*.parquet"))  # the hub layout: data files under data/, the card beside
    assert all(f.split("-")[0] in ("base", "new") and f.endswith(".parquet") for f in files)
    # max_rows 5: several shards per split, named <split>-SSSSS-of-NNNNN
    n_base = len([f for f in files if f.startswith("base-")])
    assert f"base-00000-of-{n_base:05d}.parquet" in files
    flat = datasets.load_dataset("parquet", data_dir=str(shards), cache_dir=str(run_a / "hf"))
    by_card = datasets.load_dataset(str(shards), cache_dir=str(run_a / "hf2"))
    assert set(by_card) == {"base", "new"}
    assert sum(len(v) for v in by_card.values()) == sum(len(v) for v in flat.values())
    ex = by_card["base"][0]
    assert ex["image"].size == (416, 416) and ex["image"].mode == "RGB"
    assert ex["split"] == "base"
    df = pd.read_parquet(shards / "data" / files[0])
    assert {"id", "image", "objects", "grasps", "instructions", "provenance"} <= set(df.columns)
    card = (shards / "README.md").read_text()
    assert "configs:" in card and f"| base | {len(by_card['base'])} |" in card


def test_leakage_rule_and_category_table(run_a):
    from domain.catalog import catalog_sides

    cats = json.loads((run_a / "data" / "split" / "categories.json").read_text())["categories"]
    side = {c["category"]: c["side"] for c in cats}
    # the sides are the fixed rule's (LVIS v1 train image counts), not this run's frequencies: 120 of the
    # 172 catalog categories base, listed in the rule's order whether or not this run drew them
    rule = catalog_sides(0.7)
    assert side == {c: rule.side(c) for c in side}
    assert sum(c["catalog"] and c["side"] == "base" for c in cats) == 120
    assert sum(c["catalog"] for c in cats) == 172
    assert [c["lvis_rank"] for c in cats] == sorted(c["lvis_rank"] for c in cats)
    seen = {}
    for p in (run_a / "shards" / "data").glob("*.parquet"):
        for row in pq.read_table(p, columns=["id", "split", "objects"]).to_pylist():
            assert row["id"] not in seen
            seen[row["id"]] = row["split"]
            sides = {side[o["category"]] for o in row["objects"]}
            assert all(o["category_split"] == side[o["category"]] for o in row["objects"])
            if row["split"] == "base":
                assert sides == {"base"}
            else:
                assert "new" in sides


def test_stored_torque_matches_the_per_grasp_reference(run_a):
    from stages.filter import torque_surrogate_reference

    checked = 0
    for p in sorted((run_a / "shards" / "data").glob("*.parquet"))[:2]:
        for row in pq.read_table(p, columns=["objects", "grasps"]).to_pylist():
            masks = {(o["object_index"], q["part_index"]): decode_mask(q["mask"]) for o in row["objects"] for q in o["parts"]}
            for key, mask in masks.items():
                gs = [g for g in row["grasps"] if (g["object_index"], g["part_index"]) == key]
                if not gs:
                    continue
                arr = np.array([[g[c] for c in ("cx", "cy", "w", "h", "theta")] for g in gs])
                ref = torque_surrogate_reference(mask, arr)
                got = np.array([g["torque"] for g in gs])
                np.testing.assert_allclose(got, ref, rtol=1e-9, atol=1e-6)
                # T~ decides first (negative_reason "torque" iff T~ <= 0); the cleaning checks (ownership,
                # jaw collision) may only turn T~-positive grasps negative
                reasons = [g["negative_reason"] for g in gs]
                assert [r == "torque" for r in reasons] == list(ref <= 0)
                assert [g["positive"] for g in gs] == [r is None for r in reasons]
                checked += len(gs)
    assert checked > 50


def test_two_runs_give_identical_bytes_and_a_rerun_recomputes_nothing(run_a, tmp_path):
    run_all(tmp_path / "b")
    a, b = _tree_bytes(run_a / "shards"), _tree_bytes(tmp_path / "b" / "shards")
    assert a.keys() == b.keys() and a == b
    for stage in ORDER[: ORDER.index("shard")]:  # the sinks' ledgers name their (different) output paths
        assert _tree_bytes(run_a / "data" / stage) == _tree_bytes(tmp_path / "b" / "data" / stage), stage
    assert (run_a / "metrics.json").read_bytes() == (tmp_path / "b" / "metrics.json").read_bytes()
    before = _tree_bytes(tmp_path / "b" / "data")
    run_all(tmp_path / "b")
    for stage in ORDER[:-1]:
        log = json.loads((tmp_path / "b" / "data" / "_logs" / f"{stage}.json").read_text())
        assert log["computed_in"] == 0, stage  # everything was up to date
    assert _tree_bytes(tmp_path / "b" / "data") == before


@pytest.mark.parametrize("stage", ["dedup", "render"])
def test_kill_mid_stage_then_rerun_gives_the_uninterrupted_bytes(tmp_path, stage):
    upstream = ORDER[: ORDER.index(stage)]
    roots = {name: tmp_path / name for name in ("clean", "killed")}
    for root in roots.values():
        root.mkdir()
        params = _params(root, num_scenes=24, chunk_size=2)
        for s in upstream:
            assert main(["--params", str(params), "run", s, "--data", str(root / "data"), "--no-progress"]) == 0
    clean = roots["clean"]
    assert main(["--params", str(clean / "params.yaml"), "run", stage, "--data", str(clean / "data"), "--no-progress"]) == 0

    killed = roots["killed"]
    cmd = [sys.executable, "-m", "pipeline", "--params", str(killed / "params.yaml"), "run", stage,
           "--data", str(killed / "data"), "--no-progress"]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            env={**os.environ, "OMP_NUM_THREADS": "1"})
    out = killed / "data" / stage  # chunks may finish in any order (the local executor's pool)
    deadline = time.monotonic() + 120
    while len(list(out.glob("chunk-*.json"))) < 3 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.002)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    done = sorted((killed / "data" / stage).glob("chunk-*.json"))
    assert 3 <= len(done) < 12, f"the kill landed after {len(done)} of 12 chunks; the test needs it mid-run"
    assert main(["--params", str(killed / "params.yaml"), "run", stage, "--data", str(killed / "data"), "--no-progress"]) == 0
    log = json.loads((killed / "data" / "_logs" / f"{stage}.json").read_text())
    assert log["chunks_skipped"] >= 3
    assert _tree_bytes(clean / "data" / stage) == _tree_bytes(killed / "data" / stage)


@pytest.mark.parametrize("stage", ORDER)
def test_every_stage_runs_alone_on_a_few_samples(run_a, stage, capsys):
    params = run_a / "params.yaml"
    rc = main(["--params", str(params), "run", stage, "--limit", "3", "--data", str(run_a / "data"), "--no-progress"])
    assert rc == 0
    line = capsys.readouterr().out.strip().splitlines()[-1]
    if stage != "report":
        assert line.startswith(f"{stage}: 3 in, "), line
        assert "_debug" in line  # a debug run leaves the tracked outputs alone
    if stage not in ("shard", "evaluate", "report"):
        store_dir = run_a / "data" / "_debug" / stage
        assert sum(json.loads(p.read_text())["n_in"] for p in store_dir.glob("chunk-*.json")) == 3


def _gr_convnet_corners(row):
    """Corners, as (x, y), of the rectangle the reference loaders build from an exported row
    (T~, x, y, w, h, theta_deg): Grasp(center=[y, x], angle=-radians(theta), length=w, width=h).as_gr,
    whose points are [row, col] = center + (+-length/2)(sin a, -cos a) + (+-width/2)(-cos a, -sin a)."""
    _, x, y, w, h, th = row
    a = -np.radians(th)
    xo, yo = np.cos(a), np.sin(a)
    y1, x1 = y + w / 2 * yo, x - w / 2 * xo
    y2, x2 = y - w / 2 * yo, x + w / 2 * xo
    pts = [(y1 - h / 2 * xo, x1 - h / 2 * yo), (y2 - h / 2 * xo, x2 - h / 2 * yo),
           (y2 + h / 2 * xo, x2 + h / 2 * yo), (y1 + h / 2 * xo, x1 + h / 2 * yo)]
    return np.array([(c, r) for r, c in pts])


def test_export_grasp_anything_reads_back_as_the_reference_loader_would(run_a, tmp_path):
    import pickle
    import re

    import torch

    from stages.filter import grasp_corners

    out = tmp_path / "ga"
    assert main(["--params", str(run_a / "params.yaml"), "export", "grasp-anything", "--out", str(out)]) == 0
    seen = pickle.loads((out / "split" / "grasp-anything" / "seen.obj").read_bytes())
    unseen = pickle.loads((out / "split" / "grasp-anything" / "unseen.obj").read_bytes())
    assert seen and unseen and not set(seen) & set(unseen)
    rows = {r["id"]: r for p in (run_a / "shards" / "data").glob("*.parquet") for r in pq.read_table(p).to_pylist()}
    files = sorted((out / "grasp_label_positive").glob("*.pt"))
    assert {f.stem for f in files} == set(seen) | set(unseen)
    for f in files:
        image = Path(re.sub(r"_\d{1}\.pt", ".jpg", str(f)).replace("grasp_label_positive", "image"))
        assert image.exists()
        sid, i = f.stem.rsplit("_", 1)
        row = rows[sid]
        assert (f.stem in seen) == (row["split"] == "base")
        t = torch.load(f)  # plain tensors load with weights_only (the default)
        assert t.dtype == torch.float32 and t.ndim == 2 and t.shape[1] == 6
        assert (t[:, 0] > 0).all() and (t[1:, 0] <= t[:-1, 0]).all()
        obj = row["objects"][int(i)]
        mine = [g for g in row["grasps"] if g["object_index"] == obj["object_index"] and g["positive"]]
        assert len(mine) == len(t)
        desc, names = pickle.loads((out / "scene_description" / f"{sid}.pkl").read_bytes())
        assert desc == row["description"] and names[int(i)] == obj["name"]
        mask = np.load(out / "mask" / f"{f.stem}.npy")
        assert mask.dtype == np.uint8 and (mask == decode_mask(obj["mask"])).all()
        # the loader's rectangle has the same corners as ours (theta convention survives the export)
        ours = grasp_corners(np.array([[g["cx"], g["cy"], g["w"], g["h"], g["theta"]] for g in mine]))
        by_t = np.argsort([-g["torque"] for g in mine], kind="stable")
        for k, rowk in enumerate(t.double().numpy()):
            theirs = _gr_convnet_corners(rowk)
            mine_k = ours[by_t[k]]
            dist = np.abs(theirs[:, None, :] - mine_k[None, :, :]).max(-1)
            assert dist.min(1).max() < 1e-3  # same four points, in some order


def test_export_grasp_anything_pp_and_jacquard(run_a, tmp_path):
    import pickle

    out = tmp_path / "gapp"
    assert main(["--params", str(run_a / "params.yaml"), "export", "grasp-anything-pp", "--out", str(out)]) == 0
    stems = {p.stem for p in (out / "grasp_instructions").glob("*.pkl")}
    assert stems and stems == {p.stem for p in (out / "grasp_label_positive").glob("*.pt")}
    assert stems == {p.stem for p in (out / "part_mask").glob("*.npy")}
    split = set(pickle.loads((out / "split" / "grasp-anything-pp" / "seen.obj").read_bytes())) | set(
        pickle.loads((out / "split" / "grasp-anything-pp" / "unseen.obj").read_bytes()))
    assert split == stems
    some = sorted(stems)[0]
    text = pickle.loads((out / "grasp_instructions" / f"{some}.pkl").read_bytes())
    assert isinstance(text, str) and text

    jq = tmp_path / "jq"
    assert main(["--params", str(run_a / "params.yaml"), "export", "jacquard", "--out", str(jq)]) == 0
    grasp_files = sorted(jq.glob("*/*_grasps.txt"))
    assert grasp_files
    for f in grasp_files[:5]:
        lines = f.read_text().splitlines()
        assert lines and all(len(line.split(";")) == 5 for line in lines)
        assert Path(str(f).replace("grasps.txt", "RGB.png")).exists()
        assert Path(str(f).replace("grasps.txt", "mask.png")).exists()
