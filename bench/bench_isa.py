"""Benchmark: the whole offline DAG under two instruction-set caps on one machine, as two CPUs would run
it, and how far their outputs agree: the bytes of every chunk file and shard, and the decisions (scenes
kept, grasps, positives, the evaluation's success rates). Also the time of each stage under each cap.

    OMP_NUM_THREADS=1 .venv/bin/python bench/bench_isa.py [--scenes 300] [--work DIR]
        [--caps pinned,sse4]

Caps (the variables of ``domain/numerics.py``):
- ``pinned``: the project's own, AVX2 kernels in every library (what every run gets);
- ``sse4``: every library held below AVX (torch's scalar kernels, oneDNN at SSE4.1, MKL and OpenBLAS at
  their SSE4.2 / Nehalem paths, numpy and OpenCV without AVX): a CPU that the pins cannot make run AVX2
  kernels, as an AVX-512 machine without them would run its own;
- ``natural``: none of the pins: the kernels each library picks for this CPU.

Each cap runs ``python -m pipeline run STAGE`` for every stage (``--workers 0``: all cores) into
``DIR/<cap>``. Prints per stage: seconds under each cap, and for the first cap against each other one the
chunk files whose bytes are the same, and where they differ the decisions compared. Exit status 0 (the
figures are the result; a difference is reported, not an error).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pyarrow.parquet as pq
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from domain import numerics  # noqa: E402
from stages import ORDER  # noqa: E402

LOWER = {"ATEN_CPU_CAPABILITY": "default", "ONEDNN_MAX_CPU_ISA": "SSE41", "MKL_CBWR": "SSE4_2",
         "MKL_ENABLE_INSTRUCTIONS": "SSE4_2", "OPENBLAS_CORETYPE": "Nehalem",
         "NPY_DISABLE_CPU_FEATURES": "X86_V3 X86_V4 AVX512_ICL AVX512_SPR", "OPENCV_CPU_DISABLE": "AVX,AVX2,FP16"}


def cap_env(cap: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k not in numerics.wanted() and k != "OPENCV_CPU_DISABLE"}
    env["OMP_NUM_THREADS"] = "1"
    if cap == "pinned":
        env.update(numerics.wanted())
    elif cap == "sse4":
        env.update({**numerics.wanted(), **LOWER})
    elif cap == "natural":
        env[numerics.OFF] = "natural"
    else:
        raise SystemExit(f"unknown cap {cap!r} (pinned, sse4, natural)")
    return env


def run_dag(work: Path, scenes: int, cap: str) -> dict[str, float]:
    work.mkdir(parents=True, exist_ok=True)
    params = yaml.safe_load((ROOT / "params.yaml").read_text())
    params["scenes"]["num_scenes"] = scenes
    params["shard"]["out_dir"] = str(work / "shards")
    params["evaluate"]["shards"] = str(work / "shards")
    params["report"].update(metrics=str(work / "metrics.json"), summary=str(work / "summary.json"),
                            timings=str(work / "timings.json"), plots_dir=str(work / "report"), preview=0)
    p = work / "params.yaml"
    p.write_text(yaml.safe_dump(params, sort_keys=False))
    seconds = {}
    for stage in ORDER:
        t = time.perf_counter()
        r = subprocess.run([sys.executable, "-m", "pipeline", "--params", str(p), "run", stage, "--data",
                            str(work / "data"), "--no-progress", "--workers", "0"], cwd=ROOT, env=cap_env(cap),
                           capture_output=True, text=True)
        if r.returncode != 0:
            raise SystemExit(f"{cap}: {stage} failed:\n{r.stderr[-2000:]}")
        seconds[stage] = time.perf_counter() - t
    return seconds


def digests(work: Path, stage: str) -> dict[str, str]:
    folder = work / "shards" if stage == "shard" else work / "data" / stage
    files = sorted(f for f in folder.rglob("*") if f.is_file() and f.suffix in (".parquet", ".md")
                   or f.name == "grasp_eval.json")
    return {str(f.relative_to(folder)): hashlib.sha256(f.read_bytes()).hexdigest() for f in files}


def decisions(work: Path) -> dict:
    """What the labels say, independent of float bits: kept scenes, grasps and positives, success rates."""
    data = work / "data"

    def ids(stage):
        return sorted(i for f in sorted((data / stage).glob("chunk-*[0-9].parquet"))
                      for i in pq.read_table(f, columns=["id"]).column("id").to_pylist())

    grasps = positives = 0
    per_part = []
    for f in sorted((data / "filter").glob("chunk-*[0-9].parquet")):
        for row in pq.read_table(f, columns=["grasps"]).column("grasps").to_pylist():
            grasps += len(row)
            positives += sum(g["positive"] for g in row)
            per_part.append(tuple(sorted((g["object_index"], g["part_index"], g["positive"]) for g in row)))
    ev = json.loads((data / "evaluate" / "grasp_eval.json").read_text())["methods"]
    return {"dedup kept": ids("dedup"), "grasps": grasps, "positives": positives, "grasps by part": per_part,
            "success": {m: {k: round(v[k], 6) for k in ("base", "new", "H")} for m, v in sorted(ev.items())}}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenes", type=int, default=300)
    ap.add_argument("--caps", default="pinned,sse4")
    ap.add_argument("--work", type=Path)
    args = ap.parse_args()
    caps = [c for c in args.caps.split(",") if c]
    work = args.work or Path(tempfile.mkdtemp(prefix="bench-isa-"))
    print(f"{args.scenes} scenes, the offline default DAG; caps {', '.join(caps)}; {os.cpu_count()} CPUs; "
          f"CPU flags: {'avx512f' if 'avx512f' in numerics.cpu_flags() else 'no avx512f'}, "
          f"{'avx2' if 'avx2' in numerics.cpu_flags() else 'no avx2'} ({work})", flush=True)
    seconds = {cap: run_dag(work / cap, args.scenes, cap) for cap in caps}
    ref = caps[0]
    print(f"\n{'stage':9s}" + "".join(f"{c + ' s':>10s}" for c in caps)
          + "".join(f"  {'same files ' + c:>22s}" for c in caps[1:]))
    for stage in ORDER:
        if stage == "report":
            continue
        a = digests(work / ref, stage)
        row = f"{stage:9s}" + "".join(f"{seconds[c][stage]:10.1f}" for c in caps)
        for c in caps[1:]:
            b = digests(work / c, stage)
            same = sum(a.get(k) == v for k, v in b.items())
            row += f"  {f'{same}/{max(len(a), len(b))}':>22s}"
        print(row)
    d_ref = decisions(work / ref)
    for c in caps[1:]:
        d = decisions(work / c)
        print(f"\ndecisions, {ref} against {c}:")
        for key in d_ref:
            if key == "grasps by part":
                differ = sum(x != y for x, y in zip(d_ref[key], d[key])) + abs(len(d_ref[key]) - len(d[key]))
                print(f"  scenes whose grasps differ (part, positive): {differ} of {len(d_ref[key])}")
            elif key == "dedup kept":
                print(f"  dedup kept: {len(d_ref[key])} / {len(d[key])}, same ids: {d_ref[key] == d[key]}")
            else:
                print(f"  {key}: {d_ref[key]} / {d[key]}" + ("  (same)" if d_ref[key] == d[key] else ""))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
