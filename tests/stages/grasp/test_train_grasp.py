"""Training, evaluation and the teacher on tiny shards made by the pipeline itself."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from pipeline.cli import main

ROOT = Path(__file__).resolve().parents[3]
pytestmark = pytest.mark.slow

TINY_TRAIN = ("train_grasp:\n  steps: 6\n  epoch_steps: 2\n  batch_size: 4\n  input_size: 32\n  channel_size: 4\n"
              "  threads: 1\n  max_val_objects: 6\n  val_fraction: 0.3\n")


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    """A 12-scene run up to the shards, labelled by the antipodal backend (no weights needed)."""
    root = tmp_path_factory.mktemp("tiny")
    params = root / "params.yaml"
    params.write_text(
        f"seed: 3\nchunk_size: 6\nscenes:\n  num_scenes: 12\ngrasp:\n  backend: antipodal\n"
        f"shard:\n  out_dir: {root / 'shards'}\n"
        f"evaluate:\n  shards: {root / 'shards'}\n  weights: []\n"
        + TINY_TRAIN + f"  shards: {root / 'shards'}\n  out: {root / 'w.safetensors'}\n  work_dir: {root / 'work'}\n")
    for stage in ("scenes", "dedup", "render", "ground", "grasp", "filter", "split", "shard"):
        assert main(["--params", str(params), "run", stage, "--data", str(root / "data"), "--no-progress"]) == 0
    return root


def _train(tiny, tag, extra=()):
    out = tiny / f"{tag}.safetensors"
    work = tiny / f"work-{tag}"
    rc = main(["--params", str(tiny / "params.yaml"), "train-grasp", "--out", str(out), "--no-progress", *extra])
    return rc, out, work


def _params_with_work(tiny, tag):
    p = tiny / f"params-{tag}.yaml"
    p.write_text((tiny / "params.yaml").read_text().replace(str(tiny / "work"), str(tiny / f"work-{tag}")))
    return p


def test_teacher_grasps_are_clean_positives_on_their_own_part(tiny):
    from dataset.export import shard_rows
    from stages.filter import FilterConfig
    from stages.filter.cleaning import jaw_collision, owned
    from stages.filter.torque import torque_surrogate
    from stages.grasp.antipodal import AntipodalParams
    from stages.grasp.teacher import scene_targets

    n = 0
    for row in shard_rows(tiny / "shards"):
        t = scene_targets(row, 3, AntipodalParams(), FilterConfig())
        union = np.zeros_like(t.objects[0].mask)
        for o in t.objects:
            union |= o.mask
        for o in t.objects:
            for p in o.parts:
                if not len(p.teacher):
                    continue
                assert (torque_surrogate(p.mask, p.teacher) > 0).all()
                assert owned(p.teacher, p.mask, union & ~o.mask).all()
                assert not jaw_collision(p.teacher, union, 4.0, 0.05).any()
                n += len(p.teacher)
        # the same row gives the same teacher (its own generators, not the grasp stage's)
        again = scene_targets(row, 3, AntipodalParams(), FilterConfig(), with_image=False)
        assert all(np.array_equal(a.teacher, b.teacher) for a, b in zip(t.objects, again.objects))
    assert n > 20


def test_two_seeded_runs_give_identical_weights(tiny):
    rc1, a, _ = _train(tiny, "a", ["--steps", "4"])
    p = _params_with_work(tiny, "b")
    rc2 = main(["--params", str(p), "train-grasp", "--out", str(tiny / "b.safetensors"), "--steps", "4", "--no-progress"])
    assert rc1 == rc2 == 0
    assert a.read_bytes() == (tiny / "b.safetensors").read_bytes()
    record = json.loads(a.with_suffix(".json").read_text())
    assert record["steps"] == 4 and [h["step"] for h in record["history"]] == [2, 4]
    assert record["data"]["val_images"] > 0 and record["data"]["train_images"] > 0


def test_a_killed_run_resumes_to_the_uninterrupted_weights(tiny):
    p_clean = _params_with_work(tiny, "clean")
    assert main(["--params", str(p_clean), "train-grasp", "--out", str(tiny / "clean.safetensors"), "--no-progress"]) == 0

    p_kill = _params_with_work(tiny, "kill")
    ckpt = tiny / "work-kill" / "last.pt"
    cmd = [sys.executable, "-m", "pipeline", "--params", str(p_kill), "train-grasp", "--out",
           str(tiny / "kill.safetensors"), "--no-progress", "--steps", "6"]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            env={**os.environ, "OMP_NUM_THREADS": "1"})
    deadline = time.monotonic() + 240
    while not ckpt.exists() and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert ckpt.exists(), "the run ended before its first checkpoint"
    assert not (tiny / "kill.safetensors").exists()
    assert main(["--params", str(p_kill), "train-grasp", "--out", str(tiny / "kill.safetensors"), "--no-progress"]) == 0
    assert (tiny / "kill.safetensors").read_bytes() == (tiny / "clean.safetensors").read_bytes()


def test_evaluation_scores_known_answers(tiny):
    """An oracle (a teacher grasp) always succeeds; the same grasp moved off the image never does."""
    from dataset.export import shard_rows
    from stages.filter import FilterConfig
    from stages.grasp.antipodal import AntipodalParams
    from stages.grasp.evaluation import evaluate

    def oracle(scene):  # methods see every object; those without a teacher grasp are not scored
        return [(o.teacher[0], 1.0) if len(o.teacher) else (None, None) for o in scene.objects]

    def turned(scene):
        out = []
        for o in scene.objects:
            g = o.teacher[0].copy() if len(o.teacher) else np.zeros(5)
            g[0] += 1000.0
            out.append((g, 0.5))
        return out

    def nothing(scene):
        return [(None, None) for _ in scene.objects]

    res = evaluate(shard_rows(tiny / "shards"), {"oracle": oracle, "turned": turned, "nothing": nothing}, 3,
                   AntipodalParams(), FilterConfig(), min_category_objects=1)
    counts, m = res["objects"], res["methods"]
    assert counts["objects"] == counts["base"] + counts["new"] > 0 and counts["rows"] == 12
    assert m["oracle"]["scene"] == 1.0 and m["turned"]["scene"] == 0.0 and m["nothing"]["scene"] == 0.0
    for side in ("base", "new"):
        if counts[side]:
            assert m["oracle"][side] == 1.0 and m["turned"][side] == 0.0 and m["nothing"][side] == 0.0
    if counts["base"] and counts["new"]:
        assert m["oracle"]["H"] == 1.0 and m["turned"]["H"] == 0.0
    cats = m["oracle"]["by_category"]
    assert sum(c["objects"] for c in cats.values()) == counts["objects"]
    assert all(c["success"] == 1.0 for c in cats.values())
    assert all(c["success"] == 0.0 for c in m["turned"]["by_category"].values())
    assert {c["split"] for c in cats.values()} <= {"base", "new"}
    assert m["nothing"]["no_grasp"] == counts["objects"] and m["oracle"]["no_grasp"] == 0
    # with a minimum of 1000 objects no category is shown, and every object is counted as left out
    few = evaluate(shard_rows(tiny / "shards"), {"oracle": oracle}, 3, AntipodalParams(), FilterConfig(),
                   min_category_objects=1000)["methods"]["oracle"]
    assert few["by_category"] == {}
    assert sum(v["objects"] for v in few["categories_left_out"].values()) == counts["objects"]


def test_eval_grasps_command_prints_every_method(tiny, capsys):
    assert (tiny / "a.safetensors").exists() or _train(tiny, "a", ["--steps", "4"])[0] == 0
    out_json = tiny / "eval.json"
    rc = main(["--params", str(tiny / "params.yaml"), "eval-grasps", "--weights", str(tiny / "a.safetensors"),
               "--json", str(out_json), "--no-progress"])
    assert rc == 0
    text = capsys.readouterr().out
    for name in ("a", "a+filter", "min_area_rect", "antipodal", "labeller", "ceiling"):
        assert sum(line.strip().startswith(name + " ") for line in text.splitlines()) == 2, text  # two teachers
    assert "teacher: 16 antipodal candidates per part, cleaned (headline)" in text
    result = json.loads(out_json.read_text())
    assert set(result["methods"]) == {"a", "a+filter", "min_area_rect", "antipodal", "labeller", "ceiling"}
    assert set(result["by_teacher"]) == {"16", "6"} and result["teacher_per_part"] == 16
    assert result["methods"] == result["by_teacher"]["16"]["methods"]
    for r in result["methods"].values():
        assert r["images"] == result["objects"]["images"]
        assert all(v is None or 0.0 <= v <= 1.0 for v in (r["base"], r["new"], r["H"], r["scene"]))
        for k in ("base", "new", "H", "scene"):  # every rate with its interval around it
            assert r[k] is None or r[f"{k}_ci"][0] <= r[k] <= r[f"{k}_ci"][1]
    assert result["methods"]["a"]["train_categories"]["known"] and result["unchecked_nets"] == []
    assert result["methods"]["a+filter"]["train_categories"] == result["methods"]["a"]["train_categories"]
    assert main(["--params", str(tiny / "params.yaml"), "eval-grasps", "--weights", str(tiny / "nope.safetensors")]) == 1


def test_max_images_takes_the_first_images_of_each_split(tiny):
    """``max_images`` caps each split (the stage's bound at scale), not the two together."""
    import pyarrow.parquet as pq

    from dataset.shards import shard_files

    per_split = {s: sum(pq.ParquetFile(f).metadata.num_rows for f in shard_files(tiny / "shards", [s]))
                 for s in ("base", "new")}
    assert min(per_split.values()) >= 2, per_split  # the tiny run has both splits
    out_json = tiny / "eval-capped.json"
    rc = main(["--params", str(tiny / "params.yaml"), "eval-grasps", "--weights", "--max-images", "2",
               "--teacher-per-part", "6", "--json", str(out_json), "--no-progress"])
    assert rc == 0
    assert json.loads(out_json.read_text())["objects"]["rows"] == 4  # 2 base + 2 new, of the 12 rows
    assert main(["--params", str(tiny / "params.yaml"), "eval-grasps", "--weights", "--max-images", "0"]) == 2


def test_tallies_of_a_partition_of_the_rows_merge_to_those_of_all(tiny):
    from dataset.export import shard_rows
    from stages.filter import FilterConfig
    from stages.grasp.antipodal import AntipodalParams
    from stages.grasp import GraspConfig
    from stages.grasp.evaluation import evaluate, load_methods, summarize, tally

    rows = list(shard_rows(tiny / "shards"))
    methods = load_methods([], GraspConfig(backend="antipodal"), 3)  # the baselines: right on some objects, not all
    args = (methods, 3, AntipodalParams(), FilterConfig(), (16, 6))
    whole = summarize(tally(rows, *args))
    parts = tally(rows[:5], *args).merge(tally(rows[5:6], *args)).merge(tally(rows[6:], *args))
    assert summarize(parts) == whole == evaluate(rows, *args)
    rates = [whole["methods"][m][s] for m in methods for s in ("base", "new") if whole["methods"][m][s] is not None]
    assert rates and 0.0 < max(rates)  # something was scored right, so a merge that lost hits would show
    assert whole["objects"]["rows"] == len(rows) == 12


def test_the_evaluate_stage_spread_over_row_groups_scores_what_eval_grasps_scores(tiny, tmp_path):
    """Shards of 2-row row groups: one task each; 1 and 2 workers write the same result, which is
    run_evaluation's on the first max_images rows of each split."""
    import pyarrow.parquet as pq

    from dataset.shards import DATA_DIR, shard_files
    from stages.evaluate import RESULT, row_slices, run_evaluation
    from stages.filter import FilterConfig
    from stages.grasp import GraspConfig

    regrouped = tmp_path / "shards"
    (regrouped / DATA_DIR).mkdir(parents=True)
    per_split = {}
    for f in shard_files(tiny / "shards"):
        t = pq.read_table(f)
        pq.write_table(t, regrouped / DATA_DIR / f.name, row_group_size=2)
        per_split[f.name.split("-")[0]] = per_split.get(f.name.split("-")[0], 0) + t.num_rows
    slices = row_slices(regrouped, max_images=5)
    assert [n for *_, n in slices] == [n for s in ("base", "new") if s in per_split
                                       for n in [2] * (min(5, per_split[s]) // 2) + [min(5, per_split[s]) % 2] if n]
    params = tmp_path / "params.yaml"
    params.write_text((tiny / "params.yaml").read_text().replace(
        f"evaluate:\n  shards: {tiny / 'shards'}\n", f"evaluate:\n  shards: {regrouped}\n  max_images: 5\n"))
    results = []
    for workers in (1, 2):
        shutil.rmtree(tiny / "data" / "evaluate", ignore_errors=True)  # else the second run is up to date
        assert main(["--params", str(params), "run", "evaluate", "--data", str(tiny / "data"), "--no-progress",
                     "--workers", str(workers)]) == 0
        results.append((tiny / "data" / "evaluate" / RESULT).read_bytes())
    shutil.rmtree(tiny / "data" / "evaluate")
    assert results[0] == results[1]
    stored = json.loads(results[0])
    direct = run_evaluation(regrouped, [], 3, GraspConfig(backend="antipodal"), FilterConfig(), max_images=5,
                            progress=False)
    assert {k: v for k, v in stored.items() if k != "config"} == json.loads(json.dumps(direct))
    assert stored["objects"]["rows"] == sum(min(5, n) for n in per_split.values())


def test_the_weights_list_the_categories_of_the_training_images(tiny):
    """train-grasp's categories: those of every object in the base images it trained on, not the held-out
    ones (val_fraction 0.3 of this run) and never a new-side one."""
    from dataset.export import shard_rows
    from graspnet.header import train_categories
    from stages.grasp.train import is_validation

    assert (tiny / "a.safetensors").exists() or _train(tiny, "a", ["--steps", "4"])[0] == 0
    rows = list(shard_rows(tiny / "shards", ["base"]))
    trained = {o["category"] for r in rows if not is_validation(r["id"], 0.3) for o in r["objects"]}
    new = {o["category"] for r in shard_rows(tiny / "shards", ["new"]) for o in r["objects"] if o["category_split"] == "new"}
    assert train_categories(tiny / "a.safetensors") == trained
    assert trained and not trained & new
    assert json.loads((tiny / "a.json").read_text())["data"]["categories"] == sorted(trained)


def test_the_labeller_offers_the_top_positive_label_the_pipeline_wrote(tiny):
    """The tiny run is labelled by the antipodal backend and the filter, so its shards hold the labeller's
    grasps: for every object the labeller's grasp is the stored positive with the highest T~."""
    from dataset.export import shard_rows
    from stages.filter import FilterConfig
    from stages.grasp import GraspConfig
    from stages.grasp.eval_methods import LABELLER, draw_labels, load_methods

    labeller = load_methods([], GraspConfig(backend="antipodal"), 3)[LABELLER]
    n = none = 0
    for row in shard_rows(tiny / "shards"):
        labels = draw_labels(labeller, row, 3, GraspConfig().antipodal, FilterConfig())
        for o, g in zip(row["objects"], labels):
            pos = [x for x in row["grasps"] if x["object_index"] == o["object_index"] and x["positive"]]
            if not pos:
                assert g is None
                none += 1
                continue
            top = max(pos, key=lambda x: x["torque"])  # max keeps the first of equal ones, as the export's sort
            assert np.allclose(g, [top[c] for c in ("cx", "cy", "w", "h", "theta")], rtol=0, atol=1e-9)
            n += 1
    assert n > 20


def test_eval_grasps_warns_when_a_new_category_is_one_the_net_trained_on(tiny, capsys):
    from dataset.export import shard_rows
    from graspnet.header import categories_metadata, rewrite_metadata

    assert (tiny / "a.safetensors").exists() or _train(tiny, "a", ["--steps", "4"])[0] == 0
    new = sorted({o["category"] for r in shard_rows(tiny / "shards", ["new"]) for o in r["objects"]
                  if o["category_split"] == "new"})
    leaky = tiny / "leaky.safetensors"
    rewrite_metadata(tiny / "a.safetensors", categories_metadata(["made-up", new[0]]), out=leaky)
    out_json = tiny / "eval-leaky.json"
    rc = main(["--params", str(tiny / "params.yaml"), "eval-grasps", "--weights", str(leaky), "--no-baselines",
               "--teacher-per-part", "16", "--json", str(out_json), "--no-progress"])
    assert rc == 0
    err = capsys.readouterr().err
    assert "WARNING: leaky trained on 1 of the new side's categories here (" in err and new[0] in err
    result = json.loads(out_json.read_text())
    leak = result["leaked_categories"]["leaky"]
    assert leak["categories"] == [new[0]] and leak["objects"] >= 1
    m = result["methods"]["leaky"]
    assert m["new_objects"] + leak["objects"] == m["train_categories"]["new_with_leaked_objects"] == result["objects"]["new"]


def test_keep_best_writes_the_weights_of_the_best_validation(tiny):
    import torch
    from safetensors.torch import load_file

    p = tiny / "params-best.yaml"
    p.write_text((tiny / "params.yaml").read_text().replace(str(tiny / "work"), str(tiny / "work-best"))
                 .replace("train_grasp:\n", "train_grasp:\n  keep: best\n"))
    out = tiny / "best.safetensors"
    assert main(["--params", str(p), "train-grasp", "--out", str(out), "--no-progress"]) == 0
    record = json.loads(out.with_suffix(".json").read_text())
    vals = [h["val_success"] for h in record["history"]]
    first_best = record["history"][vals.index(max(vals))]["step"]  # the earliest of the highest
    assert record["kept"] == {"rule": "best", "step": first_best, "val_success": max(vals)}
    state = torch.load(tiny / "work-best" / "last.pt", weights_only=True)
    assert state["best_step"] == first_best
    written = load_file(out)
    for k, v in state["best_model"].items():
        if v.is_floating_point():
            assert torch.equal(written[k], v.contiguous()), k
