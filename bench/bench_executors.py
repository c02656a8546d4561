"""Executors and the runner, measured side by side in one run (issue: scale).

Prints, on an offline DAG of ``--scenes`` template scenes in chunks of ``--chunk``:
- per-stage throughput (samples/s) of render, ground, grasp and filter in one process;
- the runner's overhead: each of those stages through ``run_stage`` against the bare loop (the stage's
  own ``process`` over the same chunks, outputs discarded), and a no-op stage's cost per sample;
- ``local`` with 1 worker against a pool of every core, and ``local`` against ``ray``, on the same chunks,
  with the outputs checked byte-identical: each ``--repeats`` times, taking turns, and the median of the
  ratios with their range (on a shared machine one pair of runs can land anywhere from 1.3x to 2.3x);
- shard read speed: pyarrow ``read_table`` against ``datasets`` (``load_dataset`` cold and warm, and
  iterating rows with images decoded).

    OMP_NUM_THREADS=1 .venv/bin/python bench/bench_executors.py [--scenes 256] [--chunk 16] [--repeats 3] [--no-ray]

Every figure is wall time on this machine at the moment of the run; compare ratios, not absolute times.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("HF_HUB_OFFLINE", "1")
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import pyarrow as pa  # noqa: E402

from pipeline.config import RunParams  # noqa: E402
from pipeline.executors import ExecutorParams, RayParams, available_cores  # noqa: E402
from pipeline.runner import ChunkContext, Stage, make_stage, run_stage  # noqa: E402
from pipeline.store import ChunkStore  # noqa: E402
from stages import get_stage  # noqa: E402

STAGES = ("render", "ground", "grasp", "filter")


def _tree(d: Path) -> dict[str, bytes]:
    return {str(p.relative_to(d)): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


def _params(n: int, chunk: int, out: Path) -> dict:
    return {"seed": 11, "chunk_size": chunk, "scenes": {"num_scenes": n},
            "shard": {"out_dir": str(out / "shards")}}


def _timed(fn) -> tuple[float, object]:
    t = time.perf_counter()
    result = fn()
    return time.perf_counter() - t, result


def bare_loop(stage: Stage, data: Path) -> float:
    """The stage's own ``process`` over every input chunk, nothing written: what the runner wraps."""
    up = ChunkStore(data / stage.upstream)
    t = time.perf_counter()
    stage.ensure_setup()
    for k in up.chunks():
        rows = up.read(k).to_pylist()
        ctx = ChunkContext(stage.name, k, stage.run, uses_seed="seed" in stage.globals_read)
        for other in stage.reads:
            ctx.lookups[other] = {r["id"]: r for r in ChunkStore(data / other).read(k).to_pylist()}
        for _ in stage.process(rows, ctx):
            pass
    return time.perf_counter() - t


@dataclasses.dataclass(frozen=True)
class NoopConfig:
    n: int = 20_000


class NoopStage(Stage):
    """A source stage whose backend does nothing: the runner's cost alone (fingerprints, accounting,
    Parquet writes of one small row per sample, manifests)."""

    name = "scenes"
    config_cls = NoopConfig
    schema = pa.schema([("id", pa.string())])

    def source_rows(self):
        return [{"id": f"{i:07d}", "index": i} for i in range(self.config.n)]

    def process(self, rows, ctx):
        for row in rows:
            yield {"id": row["id"]}


def shard_reads(shards: Path, tmp: Path) -> dict[str, float]:
    import datasets
    import pyarrow.parquet as pq

    from domain.images import decode_image
    from dataset.shards import shard_files

    files = shard_files(shards)
    rows = sum(pq.ParquetFile(f).metadata.num_rows for f in files)
    t_pa, _ = _timed(lambda: [pq.read_table(f) for f in files])
    t_pa_dec, _ = _timed(lambda: [decode_image(r["image"]["bytes"]) for f in files
                                  for r in pq.read_table(f, columns=["image"]).to_pylist()])
    cache = tmp / "hf-cache"
    t_cold, ds = _timed(lambda: datasets.load_dataset(str(shards), cache_dir=str(cache)))
    t_warm, ds = _timed(lambda: datasets.load_dataset(str(shards), cache_dir=str(cache)))
    t_iter, _ = _timed(lambda: [row["image"].size for split in ds.values() for row in split])
    return {"rows": rows, "pyarrow_read": t_pa, "pyarrow_read_decode": t_pa_dec, "datasets_cold": t_cold,
            "datasets_warm": t_warm, "datasets_iter_decode": t_iter}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenes", type=int, default=256)
    ap.add_argument("--chunk", type=int, default=16)
    ap.add_argument("--no-ray", action="store_true")
    ap.add_argument("--repeats", type=int, default=3, help="runs of each executor per stage, taking turns")
    ap.add_argument("--keep", action="store_true", help="keep the temp directory")
    args = ap.parse_args()
    cores = available_cores()
    tmp = Path(tempfile.mkdtemp(prefix="bench-exec-"))
    data = tmp / "data"
    params = _params(args.scenes, args.chunk, tmp)
    print(f"bench_executors: {args.scenes} scenes, chunks of {args.chunk}, {cores} cores, in {tmp}")
    for name in ("scenes", "dedup"):
        run_stage(make_stage(get_stage(name), params), data, progress=False)

    executors = {"serial": ExecutorParams(workers=1), f"local x{cores}": ExecutorParams(workers=cores)}
    if not args.no_ray:
        executors[f"ray x{cores}"] = ExecutorParams(backend="ray", workers=cores, ray=RayParams(object_store_mb=256))
    # Two phases, every stage in each: serial and local taking turns, then serial and Ray taking turns. Ray goes
    # last because its driver leaves threads running in this process, after which the local pool must spawn its
    # workers (a fork is unsafe) and each of them imports everything again.
    phases = [["serial", f"local x{cores}"]] + ([["serial", f"ray x{cores}"]] if not args.no_ray else [])
    runs: dict[str, dict[str, list[float]]] = {name: {label: [] for label in executors} for name in STAGES}
    ratios: dict[str, dict[str, list[float]]] = {name: {label: [] for label in executors} for name in STAGES}
    references: dict[str, dict[str, bytes]] = {}
    times: dict[str, dict[str, float]] = {name: {} for name in STAGES}
    bare: dict[str, float] = {}
    for phase in phases:
        for name in STAGES:
            if name not in bare:
                bare[name] = bare_loop(make_stage(get_stage(name), params), data)
            for _ in range(args.repeats):  # executors take turns, so the machine's drift hits each alike
                for label in phase:
                    out = tmp / "runs" / label.replace(" ", "_") / name
                    shutil.rmtree(out, ignore_errors=True)
                    seconds, summary = _timed(lambda: run_stage(make_stage(get_stage(name), params), data,
                                                                 out_dir=out, progress=False,
                                                                 executor=executors[label]))
                    runs[name][label].append(seconds)
                    got = _tree(out)
                    if name not in references:
                        references[name] = got
                        shutil.copytree(out, data / name, dirs_exist_ok=True)  # the next stage's input
                    elif got != references[name]:
                        print(f"  !! {name} on {label}: bytes differ from the serial run")
                        return 1
                ratios[name][phase[1]].append(runs[name]["serial"][-1] / runs[name][phase[1]][-1])
            times[name]["n"] = summary.n_in
    for name in STAGES:
        ratios[name]["serial"] = [1.0]
        for label in executors:
            times[name][label] = statistics.median(runs[name][label])
        # the runner's fixed cost: the same call with every chunk up to date (identity, manifests, plan)
        times[name]["fixed"], _ = _timed(lambda: run_stage(make_stage(get_stage(name), params), data,
                                                           out_dir=tmp / "runs" / "serial" / name, progress=False,
                                                           executor=executors["serial"]))

    noop = NoopStage(NoopConfig(), RunParams(seed=0, chunk_size=64))
    t_noop, _ = _timed(lambda: run_stage(noop, tmp / "noop", progress=False))
    per_sample = t_noop / NoopConfig.n
    print(f"\nthe runner alone: a no-op stage, {NoopConfig.n} samples in chunks of 64: {per_sample * 1e6:.0f} us a "
          "sample (fingerprints, accounting, Parquet writes, manifests)")
    print("per-stage throughput in one process, and the runner's share of it: its fixed cost (a rerun with every")
    print("chunk up to date) + the no-op cost per sample; 'vs bare' = runner / the bare process() loop - 1 (one run,")
    print("so it carries the machine's noise)")
    print(f"  {'stage':8s} {'samples/s':>10s} {'runner s':>9s} {'fixed s':>8s} {'share':>7s} {'bare s':>8s} {'vs bare':>8s}")
    for name in STAGES:
        t, n, fixed = times[name]["serial"], times[name]["n"], times[name]["fixed"]
        share = (fixed + n * per_sample) / t
        print(f"  {name:8s} {n / t:10.1f} {t:9.2f} {fixed:8.2f} {share:7.1%} {bare[name]:8.2f} {t / bare[name] - 1:8.1%}")

    print(f"\nexecutors on the same chunks, {args.repeats} runs each taking turns with a serial run (median wall s; "
          "ratio = serial / this: the median of the pairs' ratios and their range); outputs byte-identical")
    labels = list(executors)
    print(f"  {'stage':8s} " + " ".join(f"{lab:>12s} {'ratio':>6s} {'range':>11s}" for lab in labels))
    for name in STAGES:
        row = times[name]
        cells = []
        for lab in labels:
            r = ratios[name][lab]
            cells.append(f"{row[lab]:12.2f} {statistics.median(r):6.2f} {min(r):5.2f}-{max(r):<5.2f}")
        print(f"  {name:8s} " + " ".join(cells))
    total = {lab: sum(times[n][lab] for n in STAGES) for lab in labels}  # serial: the median of all its runs
    print(f"  {'4 stages':8s} " + " ".join(f"{total[lab]:12.2f} {total['serial'] / total[lab]:6.2f} {'':11s}"
                                          for lab in labels))

    run_stage(make_stage(get_stage("split"), params), data, progress=False)
    run_stage(make_stage(get_stage("shard"), params), data, progress=False)
    r = shard_reads(tmp / "shards", tmp)
    print(f"\nshard reads: {r['rows']} rows")
    for key in ("pyarrow_read", "pyarrow_read_decode", "datasets_cold", "datasets_warm", "datasets_iter_decode"):
        print(f"  {key:22s} {r[key]:7.3f} s  {r['rows'] / r[key]:9.0f} rows/s")
    if not args.keep:
        shutil.rmtree(tmp, ignore_errors=True)
    if not args.no_ray:
        import ray

        ray.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
