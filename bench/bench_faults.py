"""Fault injection, the long version: SIGKILL at a random point of every stage, a full disk, corrupt chunks.

A small offline run (``--scenes`` scenes in chunks of ``--chunk-size``, ``--size`` px images, the default
backends: template scenes, MiniLM dedup, procedural render, the shipped grasp net) is built once, stage by
stage, as the reference; the files each stage wrote are recorded (path -> sha256). Then, per trial:

- **sigkill** (every stage of the DAG): a fresh run folder holds the reference's files from before the
  stage; ``python -m pipeline --params params.yaml run STAGE --data data`` starts as a subprocess and gets
  SIGKILL at a seeded random point of its work: once its first output file appears, after a delay drawn
  uniformly between 0 and 1.2 x the time the reference run of the stage took from its first output file
  to the last change of its outputs, so most kills land while it writes (``--anchor start``: a delay from
  the process start, between 0.9 x the reference's time to its first output and its whole run time; most
  of a small stage's run is imports and teardown). Then, before any rerun,
  every committed chunk (a chunk with a manifest) is checked: both Parquet files readable and holding the
  manifest's counts (``n_out`` rows; ``n_rejected`` + item rejects), the shard ledger's shard files present
  with ``n_out`` rows in all, every JSON output parseable. Each failure is a *partial chunk read as
  finished*. The stage is rerun to completion and every file of the run folder is compared, byte for
  byte, with the reference (``data/_logs/*`` and ``timings.json`` excepted: they hold wall times by
  design); a missing, extra (a temp file left behind) or different file fails the trial.
- **enospc** (``--faults enospc``): the render stage in-process with the Nth Parquet write (N seeded)
  failing with ``OSError(ENOSPC)`` after writing half its bytes; the error must name the stage, the chunk
  and the full disk, no temp file may stay, and a rerun must give the reference's bytes.
- **corrupt** (``--faults corrupt``): a finished chunk of a seeded stage is truncated, emptied, deleted,
  its manifest torn, or a stray ``.chunk-NNNNN.parquet.tmp-123`` left beside it; the rerun must recompute
  that chunk and end byte-identical.

The closing table has one row per stage and fault: trials, how many kills landed while the stage was
running (``mid-run``), reruns byte-identical, partial chunks read as finished (must be 0), scratch
entries the killed processes left in ``TMPDIR`` (the dedup stage spills token embeddings there; a
SIGKILL cannot clean them), trials whose killed run left processes behind (still alive 1.3 s after the
kill: pool workers; a zombie, exited and waiting for PID 1 to reap it, is not alive; they are killed then,
before the checks and the rerun), the longest time from a kill until the last process of the killed run
had exited (``exit s``, over the trials without survivors; polled every few ms), and the total time. The exit
status is 1 when any rerun differs or any partial chunk was read as finished. Everything runs on a copy of
the code taken at the start (``--live-code``: the working tree's, which others may be editing).

    .venv/bin/python bench/bench_faults.py                 # --trials 20 per stage, all stages, sigkill
    .venv/bin/python bench/bench_faults.py --trials 3 --faults sigkill enospc corrupt
    .venv/bin/python bench/bench_faults.py --stages render grasp --trials 5 --work /tmp/faults --keep
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))  # the harness (tests/fault_harness.py); it imports nothing of the project

import fault_harness as fh  # noqa: E402
from fault_harness import (  # noqa: E402
    CORRUPT_STAGES, ORDER, Trial, build_reference, corrupt_trial, enospc_trial, sigkill_trial, snapshot_code,
)


def _longest(trials: list[Trial]) -> str:
    times = [t.exit_s for t in trials if t.exit_s is not None]
    return f"{max(times):.3f}" if times else "-"


def table(trials: list[Trial]) -> str:
    rows = []
    keys = list(dict.fromkeys((t.fault, t.stage) for t in trials))
    head = (f"{'fault':8s} {'stage':9s} {'trials':>6s} {'mid-run':>7s} {'reruns byte-identical':>21s} "
            f"{'partial chunks read as finished':>31s} {'scratch left':>12s} {'survivors':>9s} {'exit s':>6s} "
            f"{'total s':>8s}")
    rows.append(head)
    rows.append("-" * len(head))
    for fault, stage in keys:
        ts = [t for t in trials if (t.fault, t.stage) == (fault, stage)]
        mid = str(sum(t.mid_run for t in ts)) if fault == "sigkill" else "-"
        rows.append(f"{fault:8s} {stage:9s} {len(ts):6d} {mid:>7s} {sum(t.identical for t in ts):>15d}/{len(ts):<5d} "
                    f"{sum(len(t.violations) for t in ts):>31d} {sum(bool(t.scratch_left) for t in ts):>12d} "
                    f"{sum(t.survivors for t in ts):>9d} {_longest(ts):>6s} {sum(t.seconds for t in ts):>8.1f}")
    tot = trials
    rows.append("-" * len(head))
    rows.append(f"{'all':8s} {'':9s} {len(tot):6d} {sum(t.mid_run for t in tot):>7d} "
                f"{sum(t.identical for t in tot):>15d}/{len(tot):<5d} {sum(len(t.violations) for t in tot):>31d} "
                f"{sum(bool(t.scratch_left) for t in tot):>12d} {sum(t.survivors for t in tot):>9d} "
                f"{_longest(tot):>6s} {sum(t.seconds for t in tot):>8.1f}")
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=20, help="trials per stage (sigkill) and per fault (others)")
    ap.add_argument("--stages", nargs="+", default=list(ORDER), choices=ORDER, help="stages to kill")
    ap.add_argument("--faults", nargs="+", default=["sigkill"], choices=("sigkill", "enospc", "corrupt"))
    ap.add_argument("--anchor", choices=("first-output", "start"), default="first-output",
                    help="sigkill: draw the kill delay from the stage's first output file, or from the process start")
    ap.add_argument("--scenes", type=int, default=32)
    ap.add_argument("--chunk-size", type=int, default=4)
    ap.add_argument("--size", type=int, default=96, help="image width and height, px")
    ap.add_argument("--seed", type=int, default=0, help="seed of the kill delays and fault positions")
    ap.add_argument("--work", type=Path, help="work folder (default: a temporary one, deleted at the end)")
    ap.add_argument("--keep", action="store_true", help="keep the work folder")
    ap.add_argument("--live-code", action="store_true",
                    help="run the working tree's code, not a copy taken at the start (edits during the run then "
                         "change the bytes)")
    ap.add_argument("-v", "--verbose", action="store_true", help="one line per trial")
    args = ap.parse_args(argv)

    work = args.work or Path(tempfile.mkdtemp(prefix="graspgen-faults-"))
    work.mkdir(parents=True, exist_ok=True)
    if not args.live_code:
        shutil.rmtree(work / "code", ignore_errors=True)
        fh.CODE_ROOT = snapshot_code(work / "code")  # what cli_env's subprocesses import
    sys.path.insert(0, str(fh.CODE_ROOT))  # before the first import of the project in this process
    from stages import ORDER as order

    assert tuple(order) == ORDER, "fault_harness.ORDER is out of date"
    t0 = time.perf_counter()
    trials: list[Trial] = []
    try:
        print(f"fault injection: {args.scenes} scenes, chunks of {args.chunk_size}, {args.size}x{args.size} px, "
              f"{args.trials} trials, seed {args.seed}; work folder {work}", flush=True)
        last = max([ORDER.index(s) for s in args.stages] if "sigkill" in args.faults else [0])
        if "enospc" in args.faults:
            last = max(last, ORDER.index("render"))
        if "corrupt" in args.faults:
            last = max(last, ORDER.index(CORRUPT_STAGES[-1]))
        built = ORDER[: last + 1]  # the reference as far as the trials need it
        ref = build_reference(work / "reference", built, num_scenes=args.scenes, chunk_size=args.chunk_size,
                              size=args.size)
        print("reference (s: first output, outputs complete, exit): "
              + ", ".join(f"{s} {ref.first[s]:.1f}/{ref.last[s]:.1f}/{ref.wall[s]:.1f}" for s in built), flush=True)
        plan = []
        if "sigkill" in args.faults:
            plan += [("sigkill", s, i) for s in args.stages for i in range(args.trials)]
        plan += [(f, None, i) for f in ("enospc", "corrupt") if f in args.faults for i in range(args.trials)]
        for n, (fault, stage, i) in enumerate(plan):
            tw = work / f"trial-{n:04d}"
            seed = args.seed * 100_003 + i
            if fault == "sigkill":
                lo = 0.9 * ref.first[stage]
                window = (lo, max(lo, ref.wall[stage])) if args.anchor == "start" else None
                t = sigkill_trial(ref, stage, seed, tw, window=window)
            elif fault == "enospc":
                t = enospc_trial(ref, seed, tw)
            else:
                t = corrupt_trial(ref, seed, tw)
            trials.append(t)
            if args.verbose or not t.identical or t.violations:
                status = "ok" if t.identical and not t.violations else "FAIL"
                print(f"  {status} {fault} {t.stage} #{i}: {t.detail}; {len(t.violations)} violations"
                      + (f"; diff {t.diff[:4]}" if t.diff else "") + (f"; {t.violations[:2]}" if t.violations else "")
                      + (f"; rerun rc {t.rerun_rc}: {t.rerun_err[-300:]}" if t.rerun_rc else "")
                      + (f"; left in TMPDIR: {t.scratch_left}" if t.scratch_left else "")
                      + ("; processes left running" if t.survivors else ""), flush=True)
            if not args.keep:
                shutil.rmtree(tw, ignore_errors=True)
    finally:
        if not args.keep and args.work is None:
            shutil.rmtree(work, ignore_errors=True)
    print(table(trials))
    print(f"total {time.perf_counter() - t0:.1f}s")
    bad = any(not t.identical or t.violations for t in trials)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
