"""Benchmark: the shard stage with 1 and 2 local workers on the same run, side by side, and the same bytes.

    OMP_NUM_THREADS=1 .venv/bin/python bench/bench_shard.py [--scenes 2000] [--repeats 3] [--data DIR]

Makes an offline run of ``--scenes`` scenes up to the split stage (the default backends, chunks of 64, the
upstream stages on every core), unless ``--data`` names one already made by this script (it is kept
there). Then the shard stage, as ``python -m pipeline run shard --workers W`` processes, with 1 and 2
workers taking turns for ``--repeats`` rounds, each from an empty ledger and output folder (the chunk
pass and every file computed). Prints wall seconds (median, min-max), samples/s and the speed-up, and the
sha256 of every file: the bytes of every run must be the same (exit status 1 otherwise), and with
``shard.max_bytes`` at 50 MB the run has several files per split, so the plan and the file tasks are
what is measured.
"""

from __future__ import annotations

import argparse
import hashlib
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


def _run(params: Path, data: Path, stage: str, workers: int | None = None) -> tuple[float, float]:
    """(wall seconds of the process, seconds of the stage itself as its log records them)."""
    cmd = [sys.executable, "-m", "pipeline", "--params", str(params), "run", stage, "--data", str(data), "--no-progress"]
    if workers is not None:
        cmd += ["--workers", str(workers)]
    t = time.perf_counter()
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, env={**os.environ, "OMP_NUM_THREADS": "1"})
    if r.returncode != 0:
        sys.exit(f"{stage} failed:\n{r.stderr[-2000:]}")
    import json

    return time.perf_counter() - t, json.loads((data / "_logs" / f"{stage}.json").read_text())["seconds"]


def _digests(folder: Path) -> dict[str, str]:
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenes", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--max-mb", type=int, default=50, help="shard.max_bytes in MB (several files per split)")
    ap.add_argument("--data", type=Path, help="a run folder this script made before (reused, kept)")
    args = ap.parse_args()
    work = args.data or Path(tempfile.mkdtemp(prefix="bench-shard-"))
    work.mkdir(parents=True, exist_ok=True)
    params = yaml.safe_load((ROOT / "params.yaml").read_text())
    params["scenes"]["num_scenes"] = args.scenes
    params["shard"].update(out_dir=str(work / "shards"), max_bytes=args.max_mb * 1_000_000)
    p = work / "params.yaml"
    p.write_text(yaml.safe_dump(params, sort_keys=False))
    data = work / "data"
    t = time.perf_counter()
    for stage in UPSTREAM:
        _run(p, data, stage, workers=0)
    print(f"{args.scenes} scenes up to split in {time.perf_counter() - t:.0f} s ({work})", flush=True)

    times: dict[int, list[tuple[float, float]]] = {1: [], 2: []}
    digests = []
    for _ in range(args.repeats):
        for w in (1, 2):
            shutil.rmtree(data / "shard", ignore_errors=True)
            shutil.rmtree(work / "shards", ignore_errors=True)
            times[w].append(_run(p, data, "shard", workers=w))
            digests.append(_digests(work / "shards"))
    same = all(d == digests[0] for d in digests)
    n = sum(1 for _ in (data / "split").glob("chunk-*.json"))
    shipped = len([f for f in digests[0] if f.endswith(".parquet")])
    print(f"\nshard stage, {args.scenes} scenes ({n} chunks), {shipped} shard files, max_bytes {args.max_mb} MB; "
          f"{args.repeats} rounds, 1 and 2 workers taking turns; {os.cpu_count()} CPUs")
    print("  stage: the runner's own time (its _logs record); process: the command's wall time, start-up included")
    print(f"  {'workers':>7} {'stage s':>8} {'min-max':>11} {'samples/s':>10} {'speed-up':>8} {'process s':>9} "
          f"{'speed-up':>8}")
    base = [statistics.median(t[i] for t in times[1]) for i in (0, 1)]
    for w in (1, 2):
        wall, stage = (statistics.median(t[i] for t in times[w]) for i in (0, 1))
        lo, hi = min(t[1] for t in times[w]), max(t[1] for t in times[w])
        print(f"  {w:7d} {stage:8.1f} {lo:5.1f}-{hi:<5.1f} {args.scenes / stage:10.1f} {base[1] / stage:8.2f} "
              f"{wall:9.1f} {base[0] / wall:8.2f}")
    print(f"  same bytes in every run: {same}")
    for name, digest in digests[0].items():
        print(f"    {digest[:16]}  {name}")
    if not args.data:
        shutil.rmtree(work, ignore_errors=True)
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
