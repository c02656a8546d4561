"""The fault-injection harness that ``bench/bench_faults.py`` (the long version: many seeded trials and a
table) and ``tests/pipeline/test_faults.py`` (the short version) share; the bench's docstring says what each trial does.

- a small offline run: :func:`params_text`, and :func:`build_reference`, the uninterrupted run stage by stage
  with every file's sha256 before and after each stage (:class:`Reference`), :func:`copy_state` to start a
  trial from it and :func:`differences` to compare a trial's files with it, byte for byte (:func:`compared`:
  all but the files that hold wall times by design);
- what a kill may leave: :func:`committed_violations`, a committed chunk (or a sink's record) over missing,
  partial or disagreeing data, read with pyarrow directly rather than through the store;
- the trials, each a :class:`Trial`: :func:`sigkill_trial` (``python -m pipeline run`` killed at a seeded
  point, then rerun), :func:`enospc_trial` (a Parquet write that runs out of disk half-way,
  :func:`parquet_writes_fail_at`) and :func:`corrupt_trial` (a finished chunk damaged in one of the
  :data:`CORRUPTIONS` ways, :func:`corrupt_chunk`); in-process runs go through :func:`run_in_process`;
- the code the runs import: :data:`CODE_ROOT`, set by the caller to a copy from :func:`snapshot_code`, and
  :func:`cli_env`, the subprocesses' environment that imports it.

It imports nothing of the project at import time (only inside functions), so that a caller can put the
snapshot first on ``sys.path`` before the project is first imported.
"""

from __future__ import annotations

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
CODE = ("pipeline", "stages", "schemas", "domain", "dataset", "graspnet", "prompts", "models")  # what a run reads from the repository
PYTHON = sys.executable
# Where the subprocesses (and, once a caller set it up, this process) import the project from. The bench and
# tests/pipeline/test_faults.py point it at a private copy (snapshot_code): a file edited in the working tree during a
# long run would change the code fingerprints between the reference and a trial, and with them the bytes.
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
            "report:\n  metrics: metrics.json\n  summary: summary.json\n  timings: timings.json\n")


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
    exit_s: float | None = None  # from the kill until the killed run's last process had exited (None: survivors)
    seconds: float = 0.0

    @property
    def identical(self) -> bool:
        return self.rerun_rc == 0 and not self.diff


def running(pid: int) -> bool:
    """Whether process ``pid`` has a thread that has not exited. A zombie (exited, not yet reaped) has none:
    it runs nothing and holds no file. Its main thread alone does not tell: it shows Z as soon as it has
    exited itself, while the process's other threads may still hold its files."""
    try:
        tasks = list(Path(f"/proc/{pid}/task").iterdir())
    except OSError:
        return False
    for task in tasks:
        try:
            if (task / "stat").read_text().rsplit(")", 1)[1].split()[0] not in ("Z", "X"):
                return True
        except (OSError, IndexError):
            continue  # gone while listed
    return False


def live_members(pgid: int) -> list[int]:
    """The processes of process group ``pgid`` that are :func:`running` (an orphan's zombie waits for PID 1,
    which on some machines reaps a second or two late). Without /proc: ``[pgid]`` while signal 0 reaches
    the group (zombies too)."""
    if not Path("/proc/self/stat").exists():
        try:
            os.killpg(pgid, 0)
        except (ProcessLookupError, PermissionError):
            return []
        return [pgid]
    live = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            pgrp = int(stat.read_text().rsplit(")", 1)[1].split()[2])
        except (OSError, IndexError, ValueError):
            continue  # gone while listed
        if pgrp == pgid and running(int(stat.parent.name)):
            live.append(int(stat.parent.name))
    return sorted(live)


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
    t_kill = time.perf_counter()
    if alive:
        os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    log.close()
    written = {p for p in _listing(run) - known if compared(p)}
    complete = {p for p in ref.outputs(stage) if compared(p)}
    trial.mid_run = alive and bool(written) and not complete <= written
    trial.detail += ("" if alive else " (had exited)") + f", {len(written)}/{len(complete)} output files"
    while live_members(proc.pid) and time.perf_counter() - t_kill < 1.3:  # its pool workers, say
        time.sleep(0.005)
    left = live_members(proc.pid)
    if left:  # still there 1.3 s after the kill: left running
        trial.survivors = True
        trial.detail += f", left running: pids {left}"
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(proc.pid, signal.SIGKILL)
        time.sleep(0.2)
    else:
        trial.exit_s = time.perf_counter() - t_kill
        trial.detail += f", all its processes gone {trial.exit_s:.3f}s after the kill"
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

def load_stage(root: Path, name: str):
    """Stage ``name`` as run folder ``root``'s ``params.yaml`` configures it."""
    from pipeline.config import load_params
    from pipeline.runner import make_stage
    from stages import get_stage

    return make_stage(get_stage(name), load_params(root / "params.yaml"))


def run_in_process(root: Path, name: str):
    """``run_stage`` of ``name`` on run folder ``root`` in this process (serial: patches reach the writes)."""
    from pipeline.runner import run_stage

    with contextlib.chdir(root):
        return run_stage(load_stage(root, name), Path("data"), progress=False)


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
