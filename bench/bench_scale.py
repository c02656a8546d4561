"""The offline DAG at several sizes: wall time and peak memory per stage, and how each grows.

Each stage runs as its own ``python -m pipeline run`` process (as under ``dvc repro``), in a fresh data
directory per size, with the executor of ``params.yaml`` (or ``--workers``). Peak memory is the largest
resident set among the stage's process and its worker processes (``wait4``'s rusage of the stage).

    OMP_NUM_THREADS=1 .venv/bin/python bench/bench_scale.py --sizes 1000 10000 [--workers 0] [--chunk 64]

The growth column is (time at the largest size / time at the smallest) / (size ratio): 1.0 is linear, and
dedup, which compares every scene with the earlier kept ones through a blocked top-k search, is the stage
to watch.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
STAGES = ("scenes", "dedup", "render", "ground", "grasp", "filter", "split", "shard", "evaluate", "report")


def run_size(n: int, work: Path, args) -> dict[str, tuple[float, float]]:
    params = yaml.safe_load((ROOT / "params.yaml").read_text())
    params["scenes"]["num_scenes"] = n
    params["chunk_size"] = args.chunk
    params["shard"]["out_dir"] = str(work / "shards")
    params["evaluate"]["shards"] = str(work / "shards")
    params["report"].update(metrics=str(work / "metrics.json"), summary=str(work / "summary.json"), timings=str(work / "timings.json"),
                            plots_dir=str(work / "report"))
    if args.workers is not None:
        params["executor"]["workers"] = args.workers
    p = work / "params.yaml"
    p.write_text(yaml.safe_dump(params, sort_keys=False))
    out = {}
    for stage in STAGES:
        cmd = [sys.executable, "-m", "pipeline", "--params", str(p), "run", stage, "--data", str(work / "data"),
               "--no-progress"]
        t = time.perf_counter()
        log = work / f"{stage}.log"
        with log.open("w") as f:
            proc = subprocess.Popen(cmd, cwd=ROOT, stdout=f, stderr=subprocess.STDOUT,
                                    env={**os.environ, "OMP_NUM_THREADS": "1"})
            _, status, usage = os.wait4(proc.pid, 0)  # the stage's rusage, its waited-for workers included
        seconds = time.perf_counter() - t
        proc.returncode = os.waitstatus_to_exitcode(status)
        if proc.returncode != 0:
            sys.exit(f"{stage} at {n} scenes failed:\n{log.read_text()[-2000:]}")
        peak_mb = usage.ru_maxrss / 1024  # kB on Linux: the largest of the stage's process and its workers
        out[stage] = (seconds, peak_mb)
        last = log.read_text().strip().splitlines()[-1][:100]
        print(f"  {n:>7d} {stage:9s} {seconds:8.1f} s  peak {peak_mb:7.0f} MB  {last}", flush=True)
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[1000, 10000])
    ap.add_argument("--workers", type=int, default=None, help="executor.workers (default: params.yaml)")
    ap.add_argument("--chunk", type=int, default=64)
    ap.add_argument("--keep", action="store_true")
    args = ap.parse_args()
    results = {}
    for n in sorted(args.sizes):
        work = Path(tempfile.mkdtemp(prefix=f"bench-scale-{n}-"))
        print(f"{n} scenes in {work}", flush=True)
        t = time.perf_counter()
        results[n] = run_size(n, work, args)
        results[n]["total"] = (time.perf_counter() - t, max(v[1] for v in results[n].values()))
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    sizes = sorted(results)
    lo, hi = sizes[0], sizes[-1]
    print("\nwall s and peak MB per stage; growth = (time ratio) / (size ratio), 1.0 = linear")
    print(f"  {'stage':9s} " + " ".join(f"{str(n) + ' s':>10s} {'MB':>7s}" for n in sizes)
          + (f" {'growth':>7s}" if hi > lo else ""))
    for stage in (*STAGES, "total"):
        row = " ".join(f"{results[n][stage][0]:10.1f} {results[n][stage][1]:7.0f}" for n in sizes)
        growth = (results[hi][stage][0] / results[lo][stage][0]) / (hi / lo) if hi > lo else None
        print(f"  {stage:9s} {row}" + (f" {growth:7.2f}" if growth is not None else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
