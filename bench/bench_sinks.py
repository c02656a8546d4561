"""Benchmark: the sink stages (shard, evaluate, report) with 1 and 2 local workers on the same run, side
by side, and the same bytes.

    OMP_NUM_THREADS=1 .venv/bin/python bench/bench_sinks.py [--scenes 2000] [--repeats 3]
        [--stages shard,evaluate,report] [--eval-images 200] [--data DIR]

Makes an offline run of ``--scenes`` scenes up to the split stage (the default backends, chunks of 64, the
upstream stages on every core), unless ``--data`` names one already made by this script (it is kept
there). Then each stage of ``--stages`` in turn, as ``python -m pipeline run STAGE --workers W``
processes, with 1 and 2 workers taking turns for ``--repeats`` rounds, each from an empty ledger and
output folder (the chunk pass, when the stage has one, and every file computed). Prints, per stage and
worker count, the stage's own seconds (median, min-max: the runner's ``_logs`` record), samples a second
and the speed-up, the median seconds of its steps (chunk pass, plan, tasks, finish; the plan and finish
run in the stage's process), and checks that the bytes of every output file are the same in every run
(exit status 1 otherwise; ``timings.json``, which holds wall-clock times, aside).

- shard: ``shard.max_bytes`` at ``--max-mb`` (50 MB) gives several files per split, so the plan and the
  file tasks are what is measured;
- evaluate: ``evaluate.max_images`` at ``--eval-images`` a split, with the shipped net and the baselines;
  its samples are the images scored;
- report: metrics, plots and the preview into the run's folder.

The last line of each stage gives its per-worker cost, what the README's 1M-scene projection uses:
core-milliseconds a sample of the spread steps (chunk pass and tasks with one worker) and of the steps
in the stage's process (plan and finish).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
UPSTREAM = ("scenes", "dedup", "render", "ground", "grasp", "filter", "split")
SINKS = ("shard", "evaluate", "report")


def _run(params: Path, data: Path, stage: str, workers: int | None = None) -> tuple[float, dict]:
    """(wall seconds of the process, the stage's ``_logs`` record)."""
    cmd = [sys.executable, "-m", "pipeline", "--params", str(params), "run", stage, "--data", str(data), "--no-progress"]
    if workers is not None:
        cmd += ["--workers", str(workers)]
    t = time.perf_counter()
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, env={**os.environ, "OMP_NUM_THREADS": "1"})
    if r.returncode != 0:
        sys.exit(f"{stage} failed:\n{r.stderr[-2000:]}")
    return time.perf_counter() - t, json.loads((data / "_logs" / f"{stage}.json").read_text())


def _digests(paths: list[Path], base: Path) -> dict[str, str]:
    files = sorted(f for p in paths for f in ([p] if p.is_file() else p.rglob("*")) if f.is_file())
    return {str(f.relative_to(base)): hashlib.sha256(f.read_bytes()).hexdigest() for f in files}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenes", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--stages", default=",".join(SINKS), help="comma-separated, of " + ", ".join(SINKS))
    ap.add_argument("--max-mb", type=int, default=50, help="shard.max_bytes in MB (several files per split)")
    ap.add_argument("--eval-images", type=int, default=200, help="evaluate.max_images (a split)")
    ap.add_argument("--data", type=Path, help="a run folder this script made before (reused, kept)")
    args = ap.parse_args()
    stages = [s for s in args.stages.split(",") if s]
    if not stages or set(stages) - set(SINKS):
        ap.error(f"--stages: choose from {', '.join(SINKS)}")
    work = args.data or Path(tempfile.mkdtemp(prefix="bench-sinks-"))
    work.mkdir(parents=True, exist_ok=True)
    params = yaml.safe_load((ROOT / "params.yaml").read_text())
    params["scenes"]["num_scenes"] = args.scenes
    params["shard"].update(out_dir=str(work / "shards"), max_bytes=args.max_mb * 1_000_000)
    params["evaluate"].update(shards=str(work / "shards"), max_images=args.eval_images)
    params["report"].update(metrics=str(work / "metrics.json"), summary=str(work / "summary.json"), timings=str(work / "timings.json"),
                            plots_dir=str(work / "report"))
    p = work / "params.yaml"
    p.write_text(yaml.safe_dump(params, sort_keys=False))
    data = work / "data"
    t = time.perf_counter()
    for stage in UPSTREAM:
        _run(p, data, stage, workers=0)
    print(f"{args.scenes} scenes up to split in {time.perf_counter() - t:.0f} s ({work})", flush=True)
    outputs = {"shard": [work / "shards"], "evaluate": [data / "evaluate" / "grasp_eval.json"],
               "report": [work / "metrics.json", work / "report"]}
    clear = {"shard": [data / "shard", work / "shards"], "evaluate": [data / "evaluate"],
             "report": [data / "report", work / "metrics.json", work / "summary.json", work / "timings.json", work / "report"]}
    if "shard" not in stages and not (work / "shards").is_dir():
        _run(p, data, "shard")  # evaluate and report read the shards
    if "report" in stages and "evaluate" not in stages and not (data / "evaluate").is_dir():
        _run(p, data, "evaluate")

    ok = True
    n_chunks = sum(1 for _ in (data / "split").glob("chunk-*.json"))
    print(f"\n{args.scenes} scenes ({n_chunks} chunks of 64); {args.repeats} rounds, 1 and 2 workers taking turns; "
          f"{os.cpu_count()} CPUs. stage s: the runner's own time (its _logs record), median and min-max; "
          f"steps: median seconds of the chunk pass, plan, tasks, finish")
    for stage in stages:
        runs: dict[int, list[dict]] = {1: [], 2: []}
        digests = []
        for _ in range(args.repeats):
            for w in (1, 2):
                for path in clear[stage]:
                    if path.is_dir():
                        shutil.rmtree(path)
                    else:
                        path.unlink(missing_ok=True)
                wall, log = _run(p, data, stage, workers=w)
                runs[w].append({"wall": wall, **log})
                digests.append(_digests(outputs[stage], work))
        same = all(d == digests[0] for d in digests)
        ok &= same
        samples = runs[1][0]["computed_in"] or args.scenes
        print(f"\n{stage}: {samples} samples, {len(digests[0])} output files, same bytes in every run: {same}")
        print(f"  {'workers':>7} {'stage s':>8} {'min-max':>11} {'samples/s':>10} {'speed-up':>8}   steps")
        base = statistics.median(r["seconds"] for r in runs[1])
        for w in (1, 2):
            secs = [r["seconds"] for r in runs[w]]
            med = statistics.median(secs)
            steps = {k: statistics.median(r["phases"].get(k, 0.0) for r in runs[w]) for k in runs[w][0]["phases"]}
            print(f"  {w:7d} {med:8.2f} {min(secs):5.2f}-{max(secs):<5.2f} {samples / med:10.1f} {base / med:8.2f}   "
                  + ", ".join(f"{k} {v:.2f}" for k, v in steps.items()))
        one = {k: statistics.median(r["phases"].get(k, 0.0) for r in runs[1]) for k in ("chunks", "plan", "tasks", "finish")}
        print(f"  per sample on one worker: spread steps {(one['chunks'] + one['tasks']) / samples * 1e3:.3f} ms, "
              f"in the stage's process {(one['plan'] + one['finish']) / samples * 1e3:.3f} ms")
        for name, digest in list(digests[0].items())[:20]:
            print(f"    {digest[:16]}  {name}")
    if not args.data:
        shutil.rmtree(work, ignore_errors=True)
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
