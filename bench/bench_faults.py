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
kill: pool workers; they are killed then, before the checks and the rerun), and the total time. The exit
status is 1 when any rerun differs or any partial chunk was read as finished. Everything runs on a copy of
the code taken at the start (``--live-code``: the working tree's, which others may be editing).

    .venv/bin/python bench/bench_faults.py                 # --trials 20 per stage, all stages, sigkill
    .venv/bin/python bench/bench_faults.py --trials 3 --faults sigkill enospc corrupt
    .venv/bin/python bench/bench_faults.py --stages render grasp --trials 5 --work /tmp/faults --keep
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import errno
import hashlib
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ORDER = ("scenes", "dedup", "render", "ground", "grasp", "filter", "split", "shard", "evaluate", "report")
CODE = ("pipeline", "stages", "schemas", "domain", "dataset", "prompts", "models")  # what a run reads from the repository
PYTHON = sys.executable
# Where the subprocesses (and, after main() set it up, this process) import the project from. main() runs on
# a private copy of the code: a file edited in the working tree during a long run would change the code
# fingerprints between the reference and a trial, and with them the bytes.
CODE_ROOT = ROOT


def snapshot_code(dest: Path) -> Path:
    """Copy the code and data a run reads (:data:`CODE`) to ``dest``; returns ``dest``."""
    for name in CODE:
        shutil.copytree(ROOT / name, dest / name, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    return dest


# --- a small run -------------------------------------------------------------------------------------------

def params_text(num_scenes: int = 24, chunk_size: int = 4, size: int = 96, seed: int = 11) -> str:
    """Params of a small offline run; every path is relative, so two run folders hold the same bytes."""
    return (f"seed: {seed}\nchunk_size: {chunk_size}\nscenes:\n  num_scenes: {num_scenes}\n"
            f"render:\n  width: {size}\n  height: {size}\n"
            "shard:\n  out_dir: shards\n  max_rows: 5\n"
            "evaluate:\n  shards: shards\n"
            "report:\n  metrics: metrics.json\n  timings: timings.json\n")


def cli_env(tmpdir: Path | None = None) -> dict[str, str]:
    env = {**os.environ, "OMP_NUM_THREADS": "1", "HF_HUB_OFFLINE": "1", "TOKENIZERS_PARALLELISM": "false",
           "PYTHONPATH": str(CODE_ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    env.setdefault("MPLCONFIGDIR", str(Path(tempfile.gettempdir()) / "graspgen-faults-mpl"))
    if tmpdir is not None:
        tmpdir.mkdir(parents=True, exist_ok=True)
        env["TMPDIR"] = str(tmpdir)
    return env


def stage_cmd(stage: str) -> list[str]:
    return [PYTHON, "-m", "pipeline", "--params", "params.yaml", "run", stage, "--data", "data", "--no-progress"]


def compared(rel: str) -> bool:
    """Whether a file must be byte-identical between runs: all but the wall-time logs and the workspace lock
    (``data/.lock``: its text names the run holding it)."""
    parts = rel.split("/")
    return not (parts[:2] == ["data", "_logs"] or rel == "timings.json" or parts[-1] == ".lock")


def snapshot(root: Path) -> dict[str, str]:
    """Every file under ``root`` (hidden ones too) -> sha256 of its bytes."""
    out = {}
    for dirpath, _, files in os.walk(root):
        for name in files:
            p = Path(dirpath) / name
            out[p.relative_to(root).as_posix()] = hashlib.sha256(p.read_bytes()).hexdigest()
    return dict(sorted(out.items()))


def _listing(root: Path) -> set[str]:
    out = set()
    for dirpath, _, files in os.walk(root):
        for name in files:
            out.add((Path(dirpath) / name).relative_to(root).as_posix())
    return out


@dataclasses.dataclass
class Reference:
    """The uninterrupted run: what the tree held before and after each stage, and how long each took."""

    root: Path
    before: dict[str, dict[str, str]]
    after: dict[str, dict[str, str]]
    wall: dict[str, float]  # seconds from start to exit (subprocess runs only)
    first: dict[str, float]  # seconds from start to the first new output file (subprocess runs only)
    last: dict[str, float] = dataclasses.field(default_factory=dict)  # ... to the last change of the outputs

    def outputs(self, stage: str) -> set[str]:
        before = self.before[stage]
        return {p for p, h in self.after[stage].items() if before.get(p) != h}

    def expected(self, stage: str) -> dict[str, str]:
        return {p: h for p, h in self.after[stage].items() if compared(p)}


def build_reference(root: Path, stages=ORDER, in_process: bool = False, **params) -> Reference:
    """Run ``stages`` one after another in ``root``, recording the tree before and after each.

    ``in_process``: through ``pipeline.cli.main`` in this process (faster: one import of everything; no
    timings), else as ``python -m pipeline`` subprocesses, timing each and its first output file."""
    root.mkdir(parents=True, exist_ok=True)
    (root / "params.yaml").write_text(params_text(**params))
    ref = Reference(root, {}, {}, {}, {})
    for stage in stages:
        ref.before[stage] = snapshot(root)
        if in_process:
            from pipeline.cli import main

            with contextlib.chdir(root):
                rc = main(["--params", "params.yaml", "run", stage, "--data", "data", "--no-progress"])
            if rc != 0:
                raise RuntimeError(f"reference: {stage} exited with {rc}")
        else:
            known = set(ref.before[stage])
            t0 = time.perf_counter()
            proc = subprocess.Popen(stage_cmd(stage), cwd=root, env=cli_env(root.parent / "ref-tmp"),
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            first = last = None
            seen: set[str] = set()
            while proc.poll() is None:
                new = {p for p in _listing(root) - known if compared(p)}
                if new != seen:
                    seen, last = new, time.perf_counter() - t0
                    first = last if first is None else first
                time.sleep(0.005)
            ref.wall[stage] = time.perf_counter() - t0
            ref.first[stage] = first if first is not None else ref.wall[stage]
            ref.last[stage] = last if last is not None else ref.wall[stage]
            out, err = proc.communicate()
            if proc.returncode != 0:
                raise RuntimeError(f"reference: {stage} exited with {proc.returncode}:\n{err[-3000:]}")
        ref.after[stage] = snapshot(root)
    return ref


def copy_state(ref: Reference, stage: str, dest: Path, after: bool = False) -> None:
    """The reference's files from before ``stage`` ran (``after``: from after it) into ``dest``."""
    files = ref.after[stage] if after else ref.before[stage]
    for rel, digest in files.items():
        if rel.split("/")[-1] == ".lock":
            continue
        src, dst = ref.root / rel, dest / rel
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(src, dst)
        if compared(rel) and hashlib.sha256(dst.read_bytes()).hexdigest() != digest:
            raise RuntimeError(f"reference file {src} changed since it was recorded")


def differences(root: Path, expected: dict[str, str]) -> list[str]:
    """How the files under ``root`` differ from ``expected`` (compared files only)."""
    got = {p: h for p, h in snapshot(root).items() if compared(p)}
    diff = [f"missing {p}" for p in sorted(expected.keys() - got.keys())]
    diff += [f"extra {p}" for p in sorted(got.keys() - expected.keys())]
    diff += [f"differs {p}" for p in sorted(p for p in expected.keys() & got.keys() if expected[p] != got[p])]
    return diff


# --- what a kill may leave: committed chunks must be whole ---------------------------------------------------

def _sink_violations(root: Path, stage: str) -> list[str]:
    """A sink's committed records (``outputs.json``; the shard stage's per-file records too) over files
    that are missing, of another size or, for shards, unreadable or holding other counts."""
    import pyarrow.parquet as pq

    bad: list[str] = []
    ledger = root / "data" / stage
    out = {"shard": root / "shards", "evaluate": ledger, "report": root}.get(stage)
    if out is None:
        return bad
    for rpath in sorted((ledger / "files").glob("*.json")) if stage == "shard" else []:
        rec = json.loads(rpath.read_text())
        f = out / "data" / f"{rpath.stem}.parquet"
        if not f.is_file() or f.stat().st_size != rec["bytes"]:
            bad.append(f"{rpath} commits {f.name}, which is missing or not of {rec['bytes']} bytes")
    rpath = ledger / "outputs.json"
    if not rpath.exists():
        return bad
    rec = json.loads(rpath.read_text())
    rows = 0
    for name, size in rec["files"].items():
        f = out / name
        if not f.is_file() or f.stat().st_size != size:
            bad.append(f"{rpath} commits {name}, which is missing or not of {size} bytes")
        elif stage == "shard" and name.endswith(".parquet"):
            try:
                rows += pq.ParquetFile(f).metadata.num_rows
            except Exception as exc:  # noqa: BLE001
                bad.append(f"{rpath} commits shard {name}, which is unreadable ({type(exc).__name__}: {exc})")
    if stage == "shard" and rows != rec["n_out"]:
        bad.append(f"{rpath}: the shards hold {rows} rows, the record says {rec['n_out']}")
    if stage == "shard" and "README.md" not in rec["files"]:
        bad.append(f"{rpath}: the dataset card is not among the files")
    return bad


def committed_violations(root: Path, stage: str) -> list[str]:
    """Committed outputs of ``stage`` under run folder ``root`` whose data is missing, unreadable or
    disagrees with the manifest's counts. Reads the files with pyarrow directly (not through the store)."""
    import re

    import pyarrow.parquet as pq

    bad: list[str] = []
    stage_dir = root / "data" / stage
    if stage_dir.is_dir():
        for mpath in sorted(stage_dir.iterdir()):
            m_name = re.match(r"^chunk-(\d{5})\.json$", mpath.name)
            if not m_name:
                continue
            try:
                manifest = json.loads(mpath.read_text())
            except (OSError, ValueError) as exc:
                bad.append(f"{mpath}: torn manifest ({exc})")
                continue
            base = stage_dir / f"chunk-{m_name.group(1)}"
            tables = {}
            for kind, path in (("out", Path(f"{base}.parquet")), ("rejects", Path(f"{base}.rejects.parquet"))):
                try:
                    tables[kind] = pq.read_table(path)
                except Exception as exc:  # noqa: BLE001 - missing or unreadable: both violations
                    bad.append(f"{mpath} commits {path.name}, which is unreadable ({type(exc).__name__}: {exc})")
            if "rejects" in tables:
                want = manifest["n_rejected"] + sum(manifest.get("item_reasons", {}).values())
                if tables["rejects"].num_rows != want:
                    bad.append(f"{base}.rejects.parquet has {tables['rejects'].num_rows} rows, manifest says {want}")
            if "out" in tables and tables["out"].num_rows != manifest["n_out"]:
                bad.append(f"{base}.parquet has {tables['out'].num_rows} rows, manifest says {manifest['n_out']}")
    bad += _sink_violations(root, stage)
    json_outputs = {"evaluate": sorted((root / "data" / "evaluate").glob("*.json")),
                    "report": [root / "metrics.json"]}.get(stage, [])
    for path in json_outputs:
        if path.exists():
            try:
                json.loads(path.read_text())
            except ValueError as exc:
                bad.append(f"{path}: unparseable ({exc})")
    return bad


# --- one SIGKILL trial ---------------------------------------------------------------------------------------

@dataclasses.dataclass
class Trial:
    fault: str
    stage: str
    seed: int
    detail: str = ""
    mid_run: bool = False  # the kill landed while the stage was running (some output written)
    violations: list[str] = dataclasses.field(default_factory=list)
    diff: list[str] = dataclasses.field(default_factory=list)
    rerun_rc: int = 0
    rerun_err: str = ""
    scratch_left: list[str] = dataclasses.field(default_factory=list)
    survivors: bool = False
    seconds: float = 0.0

    @property
    def identical(self) -> bool:
        return self.rerun_rc == 0 and not self.diff


def sigkill_trial(ref: Reference, stage: str, seed: int, work: Path, window: tuple[float, float] | None = None,
                  after_first: tuple[float, float] | None = None, timeout: float = 300.0) -> Trial:
    """SIGKILL ``python -m pipeline run STAGE`` after a seeded random delay, check what it left, rerun it.

    ``window=(lo, hi)``: the delay is uniform in [lo, hi] seconds after the start. ``after_first=(lo, hi)``:
    uniform in [lo, hi] seconds after the stage's first new output file appears (a kill that lands while
    the stage writes, however slow the machine is). Default: ``after_first`` up to 1.2 x the reference's time
    from its first output file to the last change of its outputs (see the module doc)."""
    t_start = time.perf_counter()
    rng = random.Random(f"sigkill:{stage}:{seed}")
    run, tmp = work / "run", work / "tmp"
    copy_state(ref, stage, run)
    known = {p for p in ref.before[stage]}
    if window is None and after_first is None:
        after_first = (0.0, max(0.05, 1.2 * (ref.last.get(stage, 1.0) - ref.first.get(stage, 0.0))))
    trial = Trial("sigkill", stage, seed)
    log = (work / "killed.log").open("w")
    proc = subprocess.Popen(stage_cmd(stage), cwd=run, env=cli_env(tmp), stdout=log, stderr=log,
                            start_new_session=True)
    t0 = time.perf_counter()
    if window is not None:
        delay = rng.uniform(*window)
        while proc.poll() is None and time.perf_counter() - t0 < delay:
            time.sleep(0.002)
        trial.detail = f"kill at {delay:.2f}s"
    else:
        while proc.poll() is None and not any(compared(p) for p in _listing(run) - known):
            if time.perf_counter() - t0 > timeout:
                break
            time.sleep(0.002)
        delay = rng.uniform(*after_first)
        t1 = time.perf_counter()
        while proc.poll() is None and time.perf_counter() - t1 < delay:
            time.sleep(0.002)
        trial.detail = f"kill {delay:.2f}s after the first output ({t1 - t0:.2f}s)"
    alive = proc.poll() is None
    if alive:
        os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    log.close()
    written = {p for p in _listing(run) - known if compared(p)}
    complete = {p for p in ref.outputs(stage) if compared(p)}
    trial.mid_run = alive and bool(written) and not complete <= written
    trial.detail += ("" if alive else " (had exited)") + f", {len(written)}/{len(complete)} output files"
    time.sleep(0.3)
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(proc.pid, 0)  # anyone left in the killed run's process group (its pool workers)?
        time.sleep(1.0)
        os.killpg(proc.pid, 0)  # still there a second later: left running
        trial.survivors = True
        os.killpg(proc.pid, signal.SIGKILL)
        time.sleep(0.2)
    trial.violations = committed_violations(run, stage)
    r = subprocess.run(stage_cmd(stage), cwd=run, env=cli_env(tmp), capture_output=True, text=True, timeout=timeout)
    trial.rerun_rc, trial.rerun_err = r.returncode, r.stderr[-2000:]
    trial.diff = differences(run, ref.expected(stage))
    # torch's own compile cache (torchinductor_<user>) is not the pipeline's scratch
    trial.scratch_left = sorted(p.name for p in tmp.iterdir() if not p.name.startswith("torchinductor_")) \
        if tmp.is_dir() else []
    trial.seconds = time.perf_counter() - t_start
    return trial


# --- in-process faults: a full disk, corrupt chunks ------------------------------------------------------------

def _stage(root: Path, name: str):
    from pipeline.config import load_params
    from pipeline.runner import make_stage
    from stages import get_stage

    return make_stage(get_stage(name), load_params(root / "params.yaml"))


def run_in_process(root: Path, name: str):
    """``run_stage`` of ``name`` on run folder ``root`` in this process (serial: patches reach the writes)."""
    from pipeline.runner import run_stage

    with contextlib.chdir(root):
        return run_stage(_stage(root, name), Path("data"), progress=False)


@contextlib.contextmanager
def parquet_writes_fail_at(n: int, errno_: int = errno.ENOSPC):
    """Make the ``n``-th call (1-based) of ``pyarrow.parquet.write_table`` write half its bytes, then raise
    ``OSError(errno_)``, as a write that runs out of disk does."""
    import pyarrow.parquet as pq

    real = pq.write_table
    calls = {"n": 0}

    def write_table(table, where, *args, **kwargs):
        calls["n"] += 1
        real(table, where, *args, **kwargs)
        if calls["n"] == n:
            data = Path(where).read_bytes()
            Path(where).write_bytes(data[: len(data) // 2])
            raise OSError(errno_, os.strerror(errno_))

    pq.write_table = write_table
    try:
        yield calls
    finally:
        pq.write_table = real


def enospc_trial(ref: Reference, seed: int, work: Path, stage: str = "render") -> Trial:
    from pipeline.store import StoreWriteError

    t_start = time.perf_counter()
    run = work / "run"
    copy_state(ref, stage, run)
    n_chunks = sum(1 for p in ref.outputs(stage) if p.startswith(f"data/{stage}/chunk-") and p.endswith(".json"))
    n = random.Random(f"enospc:{stage}:{seed}").randint(1, 2 * n_chunks)  # two Parquet writes a chunk
    trial = Trial("enospc", stage, seed, detail=f"write {n} of {2 * n_chunks} fails")
    try:
        with parquet_writes_fail_at(n):
            run_in_process(run, stage)
        trial.violations.append("no error raised")
    except StoreWriteError as exc:
        msg = str(exc)
        chunk = (n - 1) // 2
        if exc.errno != errno.ENOSPC or "disk is full" not in msg or f"chunk {chunk}" not in msg or stage not in msg:
            trial.violations.append(f"unclear error: {msg}")
    temps = [p.name for p in (run / "data" / stage).iterdir() if p.name.startswith(".")]
    if temps:
        trial.violations.append(f"temp files left: {temps}")
    trial.violations += committed_violations(run, stage)
    run_in_process(run, stage)
    trial.diff = differences(run, ref.expected(stage))
    trial.seconds = time.perf_counter() - t_start
    return trial


CORRUPTIONS = ("truncate", "empty", "delete", "truncate-rejects", "torn-manifest", "stray-temp")


def corrupt_chunk(stage_dir: Path, k: int, how: str) -> None:
    """Damage finished chunk ``k`` of a stage folder in one of the :data:`CORRUPTIONS` ways."""
    out, rej, man = (stage_dir / f"chunk-{k:05d}{s}" for s in (".parquet", ".rejects.parquet", ".json"))
    if how == "truncate":
        out.write_bytes(out.read_bytes()[: out.stat().st_size // 2])
    elif how == "empty":
        out.write_bytes(b"")
    elif how == "delete":
        out.unlink()
    elif how == "truncate-rejects":
        rej.write_bytes(rej.read_bytes()[:-7])
    elif how == "torn-manifest":
        man.write_text(man.read_text()[:40])
    elif how == "stray-temp":
        (stage_dir / f".chunk-{k:05d}.parquet.tmp-123").write_bytes(out.read_bytes()[:100])
    else:
        raise ValueError(how)


CORRUPT_STAGES = ("scenes", "render", "ground", "grasp", "filter", "split")


def corrupt_trial(ref: Reference, seed: int, work: Path) -> Trial:
    t_start = time.perf_counter()
    rng = random.Random(f"corrupt:{seed}")
    stage = rng.choice([s for s in CORRUPT_STAGES if s in ref.after])
    how = rng.choice(CORRUPTIONS)
    run = work / "run"
    copy_state(ref, stage, run, after=True)
    chunks = sorted(int(p.split("chunk-")[1][:5]) for p in ref.outputs(stage)
                    if p.startswith(f"data/{stage}/chunk-") and p.endswith(".json"))
    k = rng.choice(chunks)
    corrupt_chunk(run / "data" / stage, k, how)
    trial = Trial("corrupt", stage, seed, detail=f"{how} chunk {k}")
    run_in_process(run, stage)
    trial.diff = differences(run, ref.expected(stage))
    trial.seconds = time.perf_counter() - t_start
    return trial


# --- the table -----------------------------------------------------------------------------------------------

def table(trials: list[Trial]) -> str:
    rows = []
    keys = list(dict.fromkeys((t.fault, t.stage) for t in trials))
    head = (f"{'fault':8s} {'stage':9s} {'trials':>6s} {'mid-run':>7s} {'reruns byte-identical':>21s} "
            f"{'partial chunks read as finished':>31s} {'scratch left':>12s} {'survivors':>9s} {'total s':>8s}")
    rows.append(head)
    rows.append("-" * len(head))
    for fault, stage in keys:
        ts = [t for t in trials if (t.fault, t.stage) == (fault, stage)]
        mid = str(sum(t.mid_run for t in ts)) if fault == "sigkill" else "-"
        rows.append(f"{fault:8s} {stage:9s} {len(ts):6d} {mid:>7s} {sum(t.identical for t in ts):>15d}/{len(ts):<5d} "
                    f"{sum(len(t.violations) for t in ts):>31d} {sum(bool(t.scratch_left) for t in ts):>12d} "
                    f"{sum(t.survivors for t in ts):>9d} {sum(t.seconds for t in ts):>8.1f}")
    tot = trials
    rows.append("-" * len(head))
    rows.append(f"{'all':8s} {'':9s} {len(tot):6d} {sum(t.mid_run for t in tot):>7d} "
                f"{sum(t.identical for t in tot):>15d}/{len(tot):<5d} {sum(len(t.violations) for t in tot):>31d} "
                f"{sum(bool(t.scratch_left) for t in tot):>12d} {sum(t.survivors for t in tot):>9d} "
                f"{sum(t.seconds for t in tot):>8.1f}")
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
    global CODE_ROOT
    if not args.live_code:
        shutil.rmtree(work / "code", ignore_errors=True)
        CODE_ROOT = snapshot_code(work / "code")
    sys.path.insert(0, str(CODE_ROOT))  # before the first import of the project in this process
    from stages import ORDER as order

    assert tuple(order) == ORDER, "bench_faults.ORDER is out of date"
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
