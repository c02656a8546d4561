"""Benchmark: the grasp stage on one core, this tree against the code of an earlier commit, side by side
on the same run, and how far apart their labels are.

    OMP_NUM_THREADS=1 .venv/bin/python bench/bench_grasp_stage.py [--reference ebacc04] [--repeats 3]
        [--data data] [--limit N]

``--data`` is a finished run (``make repro``): the stage reads its ``ground`` and ``render`` chunks, which
are linked into a scratch folder, so the run's own outputs and logs are left alone. ``--reference`` is
checked out with ``git worktree`` into a scratch folder (its own code, params and weights). Then, for
``--repeats`` rounds, each tree runs ``python -m pipeline run grasp --workers 1`` into an empty output
folder, taking turns, in a process where the stage's ``setup`` (the net's load) and its per-chunk work
(``process``: decoding the images and masks, the net, the grasps' decoding) are timed apart.

Prints, per tree: the median (min-max) seconds of the per-chunk work, images a second from it, the setup
and the whole stage; the speed-up of the per-chunk work (what a long run pays per image); whether each
tree wrote the same bytes in every round (exit status 1 otherwise); and the labels against the
reference's: grasps at the same pixel, part and rank, and over those the largest difference in angle,
opening and score.
"""

from __future__ import annotations

import argparse
import glob
import hashlib
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# Run inside the tree under test (its cwd and sys.path): time GraspStage.setup and the iteration of
# GraspStage.process, then run the stage through the CLI as a user would.
DRIVER = r"""
import json, sys, time
sys.path.insert(0, ".")
import stages.grasp as g
times = {"setup": 0.0, "process": 0.0}
setup, process = g.GraspStage.setup, g.GraspStage.process
def timed_setup(self):
    t = time.perf_counter(); setup(self); times["setup"] += time.perf_counter() - t
def timed_process(self, rows, ctx):
    it = iter(process(self, rows, ctx))
    while True:
        t = time.perf_counter()
        try:
            item = next(it)
        except StopIteration:
            times["process"] += time.perf_counter() - t
            return
        times["process"] += time.perf_counter() - t
        yield item
g.GraspStage.setup, g.GraspStage.process = timed_setup, timed_process
from pipeline.cli import main
t = time.perf_counter()
rc = main(sys.argv[2:])
times["stage"] = time.perf_counter() - t
json.dump(times, open(sys.argv[1], "w"))
sys.exit(rc)
"""


def _link_or_copy(a: str, b: str) -> None:
    try:
        os.link(a, b)
    except OSError:
        shutil.copy2(a, b)


def one_run(tree: Path, data: Path, out: Path, limit: int | None) -> dict:
    if out.exists():
        shutil.rmtree(out)
    timing = out.parent / f"{out.name}.times.json"
    args = ["run", "grasp", "--data", str(data), "--out", str(out), "--workers", "1", "--no-progress"]
    if limit:
        args += ["--limit", str(limit)]
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    proc = subprocess.run([sys.executable, "-c", DRIVER, str(timing), *args], cwd=tree, env=env,
                          capture_output=True, text=True)
    if proc.returncode:
        raise SystemExit(f"grasp stage failed in {tree}:\n{proc.stdout}\n{proc.stderr}")
    times = json.loads(timing.read_text())
    times["digests"] = {Path(f).name: _sha(f) for f in sorted(glob.glob(str(out / "chunk-*.parquet")))}
    return times


def _sha(path: str) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def load_grasps(out: Path) -> dict:
    import pyarrow.parquet as pq

    rows = {}
    for f in sorted(out.glob("chunk-*[0-9].parquet")):
        for r in pq.read_table(f, columns=["id", "grasps"]).to_pylist():
            rows[r["id"]] = r["grasps"]
    return rows


def label_agreement(ref: dict, new: dict) -> dict:
    """Grasps of the same sample, part and rank at the same pixel (1e-6 px), and over those the largest
    angle (degrees, modulo 180), opening (px) and score differences."""
    n = same = 0
    worst = {"theta": 0.0, "w": 0.0, "score": 0.0}
    for sid, grasps in ref.items():
        other = new.get(sid, [])
        n += max(len(grasps), len(other))
        for a, b in zip(grasps, other):
            if (a["object_index"], a["part_index"]) != (b["object_index"], b["part_index"]):
                continue
            if abs(a["cx"] - b["cx"]) > 1e-6 or abs(a["cy"] - b["cy"]) > 1e-6:
                continue
            same += 1
            worst["theta"] = max(worst["theta"], abs((a["theta"] - b["theta"] + 90.0) % 180.0 - 90.0))
            worst["w"] = max(worst["w"], abs(a["w"] - b["w"]))
            worst["score"] = max(worst["score"], abs(a["proposal_score"] - b["proposal_score"]))
    return {"grasps": n, "same_pixel": same, **worst}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reference", default="ebacc04", help="commit whose grasp stage is the baseline")
    ap.add_argument("--data", type=Path, default=ROOT / "data", help="a finished run (ground and render chunks)")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--limit", type=int, default=None, help="only the first N scenes")
    args = ap.parse_args(argv)
    for stage in ("ground", "render"):
        if not (args.data / stage).is_dir():
            raise SystemExit(f"{args.data / stage} is missing: run `make repro` first (or pass --data)")
    scratch = Path(tempfile.mkdtemp(prefix="bench-grasp-"))
    ref_tree = scratch / "reference"
    try:
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(ref_tree), args.reference],
                       check=True, capture_output=True)
        data = scratch / "data"
        data.mkdir()
        for stage in ("ground", "render"):
            shutil.copytree(args.data / stage, data / stage, copy_function=_link_or_copy)
        trees = {"reference": ref_tree, "this tree": ROOT}
        runs: dict[str, list[dict]] = {k: [] for k in trees}
        for _ in range(args.repeats):
            for name, tree in trees.items():
                runs[name].append(one_run(tree, data, scratch / f"out-{name.replace(' ', '-')}", args.limit))
        ref_grasps = load_grasps(scratch / "out-reference")
        n = len(ref_grasps)
        print(f"grasp stage, 1 worker, {n} scenes of {args.data}, {args.repeats} rounds taking turns; "
              f"reference {args.reference}")
        med = {}
        ok = True
        for name, rs in runs.items():
            proc = [r["process"] for r in rs]
            med[name] = statistics.median(proc)
            same = all(r["digests"] == rs[0]["digests"] for r in rs)
            ok &= same
            print(f"  {name:10s} per-chunk work {med[name]:7.2f} s ({min(proc):.2f}-{max(proc):.2f}), "
                  f"{n / med[name]:6.2f} images/s; setup {statistics.median(r['setup'] for r in rs):5.2f} s; "
                  f"stage {statistics.median(r['stage'] for r in rs):7.2f} s; same bytes every round: {same}")
        print(f"  speed-up of the per-chunk work: {med['reference'] / med['this tree']:.2f}x")
        agree = label_agreement(ref_grasps, load_grasps(scratch / "out-this-tree"))
        print(f"  labels: {agree['same_pixel']} of {agree['grasps']} grasps at the same pixel, part and rank "
              f"({agree['same_pixel'] / max(agree['grasps'], 1):.5f}); over those the largest differences: "
              f"angle {agree['theta']:.2e} deg, opening {agree['w']:.2e} px, score {agree['score']:.2e}")
        return 0 if ok else 1
    finally:
        subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(ref_tree)], capture_output=True)
        shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
