"""The runner: plans a stage's chunks, skips those that are up to date, has the rest computed and
accounts for every sample, for each kind of stage (:mod:`pipeline.stage`).

For every kind the runner reads the upstream chunk manifests, computes each chunk's fingerprint (the
stage's identity, the chunk's input fingerprints, and for whole-input stages those of the chunks it
depends on), skips a chunk whose committed manifest has that fingerprint and intact files, and has the
rest computed by :func:`pipeline.chunk.compute_chunk`, which checks in = out + rejected and writes the
chunk atomically. Where the chunks or tasks are computed (this process, a local pool, Ray) is the
executor's business (:mod:`pipeline.executors`); the bytes do not depend on it.

- chunked stages: the chunks to compute go to the executor;
- whole-input stages: :meth:`~pipeline.stage.WholeInputStage.prepare` runs first (spreading its tasks
  over the executor), then the chunks are computed here, in order;
- sinks: the chunk pass (if any) as for a chunked stage, into the ledger ``<data>/<stage>``; then the
  output tasks of :meth:`~pipeline.stage.SinkStage.plan` go to the executor, :meth:`finish` writes what
  comes last, and ``<ledger>/outputs.json`` (the fingerprint and every output file's size) is written
  after every file is in place. An unchanged fingerprint with intact files skips the outputs.

Every full run (no debug selection) leaves ``<data>/_logs/<stage>.json`` (time, samples computed).
"""

from __future__ import annotations

import collections
import json
import pickle
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pipeline.chunk import AccountingError, ChunkContext, ChunkTask, Reject, WorkerState, compute_chunk  # noqa: F401
from pipeline.config import ConfigError, RunParams, build, section  # noqa: F401  (RunParams: re-exported)
from pipeline.executors import ExecutorParams, SerialExecutor, executor_for
from pipeline.stage import (CORE_CODE, MissingInputError, SinkContext, SinkStage, Stage, WholeContext,  # noqa: F401
                            WholeInputStage)
from pipeline.store import ChunkStore, fingerprint, write_json
import schemas

OUTPUTS = "outputs.json"  # a sink's record in its ledger: fingerprint, files and their sizes (written last)


@dataclass
class Selection:
    """Debug selection: only the first ``limit`` input ids and/or only ``ids``."""

    limit: int | None = None
    ids: frozenset[str] | None = None

    @property
    def active(self) -> bool:
        return self.limit is not None or self.ids is not None

    def as_dict(self) -> dict[str, Any]:
        return {"limit": self.limit, "ids": sorted(self.ids) if self.ids is not None else None}


@dataclass
class RunSummary:
    stage: str
    out_dir: Path
    n_in: int = 0
    n_out: int = 0
    n_rejected: int = 0
    reasons: collections.Counter = field(default_factory=collections.Counter)
    item_reasons: collections.Counter = field(default_factory=collections.Counter)
    chunks: int = 0
    chunks_skipped: int = 0
    seconds: float = 0.0
    computed_in: int = 0
    phases: dict = field(default_factory=dict)  # a sink's seconds per step: chunks, plan, tasks, finish

    def line(self) -> str:
        reasons = ", ".join(f"{n} {r}" for r, n in sorted(self.reasons.items())) or "none"
        rate = self.computed_in / self.seconds if self.seconds > 0 and self.computed_in else 0.0
        items = sum(self.item_reasons.values())
        extra = f"; {items} item rejects" if items else ""
        return (
            f"{self.stage}: {self.n_in} in, {self.n_out} out, {self.n_rejected} rejected ({reasons}){extra}; "
            f"{self.chunks} chunks ({self.chunks_skipped} up to date); {self.seconds:.1f}s"
            + (f", {rate:.1f} samples/s" if rate else "")
            + f" -> {self.out_dir}"
        )

    def add(self, manifest: dict) -> None:
        self.n_in += manifest["n_in"]
        self.n_out += manifest["n_out"]
        self.n_rejected += manifest["n_rejected"]
        self.reasons.update(manifest.get("reasons", {}))
        self.item_reasons.update(manifest.get("item_reasons", {}))


def make_stage(stage_cls: type[Stage], params: dict, backend: str | None = None, source: str = "params") -> Stage:
    """Build a stage from the full params dict, validating its section (and the globals)."""
    from pipeline.config import run_params

    run = run_params(params, source)
    data = section(params, stage_cls.name, source)
    if backend is not None:
        data["backend"] = backend
    config = build(stage_cls.config_cls, data, stage_cls.name, source)
    if stage_cls.backends is not None:
        name = getattr(config, "backend", None)
        try:
            stage_cls.backends.check(name)
        except ValueError as exc:
            raise ConfigError(f"{source}: {stage_cls.name}.backend: {exc}") from None
    sections = {}
    if stage_cls.sections_read:
        from stages import get_stage

        for other in stage_cls.sections_read:
            sections[other] = build(get_stage(other).config_cls, section(params, other, source), other, source)
    return stage_cls(config, run, sections)


def debug_root(data_dir: Path) -> Path:
    """Where debug runs (``--limit``/``--ids``) write: ``<data>/_debug``, or ``<data>`` itself when it is
    already a debug root, so ``--data data/_debug`` chains debug runs stage after stage."""
    data_dir = Path(data_dir)
    return data_dir if data_dir.name == "_debug" else data_dir / "_debug"


@dataclass
class _Run:
    """One run of one stage: where it reads and writes, how, and what it has counted so far."""

    stage: Stage
    data_dir: Path
    out_dir: Path
    selection: Selection
    progress: bool
    log: Callable[[str], None]
    executor: ExecutorParams | None
    blob: bytes | None  # the stage as workers get it: pickled before anything in this process set it up
    summary: RunSummary
    t0: float
    pool: Any = None  # the local pool of this run, kept between its map calls (one start a run)

    def runner(self, n_tasks: int, spreadable: bool = True):
        if self.selection.active or not spreadable:
            return SerialExecutor()
        chosen = executor_for(self.executor, self.stage, n_tasks, keep=True)
        if chosen.name != "local":
            return chosen
        if self.pool is None:
            self.pool = chosen
        return self.pool

    def close(self) -> None:
        if self.pool is not None:
            self.pool.close()

    def map(self, tasks: Sequence[Any], out_dir: Path | None = None, spreadable: bool = True,
            ordered: bool = False) -> Iterator[dict]:
        """Results of ``tasks`` (``run(state) -> dict``) on the executor: as they finish, or in task order."""
        runner = self.runner(len(tasks), spreadable)
        if runner.name != "serial":
            self.log(f"{self.stage.name}: {len(tasks)} tasks on the {runner.name} executor")
        return runner.map(self.stage, self.data_dir, out_dir or self.out_dir, tasks, blob=self.blob, ordered=ordered)


def run_stage(
    stage: Stage,
    data_dir: Path = Path("data"),
    out_dir: Path | None = None,
    selection: Selection | None = None,
    progress: bool = True,
    log: Callable[[str], None] | None = None,
    executor: ExecutorParams | None = None,
) -> RunSummary:
    """Run ``stage`` over its input, resuming from what is up to date. ``executor`` says where chunks and
    tasks are computed (None: here, one after another); the bytes written do not depend on it."""
    selection = selection or Selection()
    data_dir = Path(data_dir)
    ledger = (debug_root(data_dir) if selection.active else data_dir) / stage.name
    if isinstance(stage, SinkStage):  # out_dir: where its files go; its chunks and record go to the ledger
        out_dir = Path(out_dir) if out_dir else stage.out_root(data_dir, debug_root(data_dir) if selection.active else None)
        stage.out_dir = ledger
    else:
        out_dir = Path(out_dir) if out_dir else ledger
        stage.out_dir = out_dir
    try:  # the stage as workers get it, before this process sets it up (a serial run never needs it)
        blob = None if stage._ready else pickle.dumps(stage)
    except (pickle.PicklingError, AttributeError, TypeError):
        blob = None
    r = _Run(stage, data_dir, out_dir, selection, progress, log or (lambda m: None), executor, blob,
             RunSummary(stage.name, out_dir), time.perf_counter())
    try:
        KINDS[stage.kind](r)
    finally:
        r.close()
    r.summary.seconds = time.perf_counter() - r.t0
    if not selection.active:
        s = r.summary
        write_json({"stage": stage.name, "seconds": round(s.seconds, 3), "computed_in": s.computed_in,
                    "samples_per_s": round(s.computed_in / s.seconds, 2) if s.seconds else None,
                    "chunks": s.chunks, "chunks_skipped": s.chunks_skipped, **({"phases": s.phases} if s.phases else {})},
                   data_dir / "_logs" / f"{stage.name}.json")
    return r.summary


# --- the chunk plan, shared by every kind ----------------------------------------------------------------


@dataclass
class _Plan:
    done: list[int]  # every chunk of this run (skipped or to compute), in order
    tasks: list[ChunkTask]  # those to compute
    rows: Callable[[int], list[dict]]  # input rows of a chunk of this run (after the selection)


def _inputs(stage: Stage, data_dir: Path) -> list[tuple[int, Callable[[], list[dict]], Any]]:
    """The input chunks: (chunk index, loader of input rows, input fingerprint)."""
    inputs: list[tuple[int, Callable[[], list[dict]], Any]] = []
    if stage.upstream is None:
        rows = stage.source_rows()
        cs = stage.run.chunk_size
        for k in range(0, (len(rows) + cs - 1) // cs):
            part = rows[k * cs : (k + 1) * cs]
            inputs.append((k, (lambda part=part: part), fingerprint(part)))
        return inputs
    up = ChunkStore(data_dir / stage.upstream)
    chunks = up.chunks()
    if not chunks:
        hint = ""
        if ChunkStore(debug_root(data_dir) / stage.upstream).chunks() and data_dir != debug_root(data_dir):
            hint = f"; to chain debug runs, read them with --data {debug_root(data_dir)}"
        raise MissingInputError(
            f"{stage.name}: no input in {up.root} — run the '{stage.upstream}' stage first "
            f"(python -m pipeline run {stage.upstream}, or dvc repro -s {stage.upstream}){hint}"
        )
    for k in chunks:
        m = up.manifest(k)
        schemas.check_version(m.get("schema_version"), f"{stage.name}: its input {up.root} chunk {k}")
        fps = {stage.upstream: m["fingerprint"]}
        for other in stage.reads:
            m = ChunkStore(data_dir / other).manifest(k)
            if m is None:
                raise MissingInputError(f"{stage.name}: chunk {k} of '{other}' is missing in {data_dir / other}")
            schemas.check_version(m.get("schema_version"), f"{stage.name}: its input {data_dir / other} chunk {k}")
            fps[other] = m["fingerprint"]
        inputs.append((k, (lambda k=k: up.read(k).to_pylist()), fps))
    return inputs


def _plan(r: _Run, out_dir: Path, scope: str = "chunk") -> _Plan:
    """Which chunks are up to date (counted into the summary) and which to compute. ``scope``: what a
    chunk's fingerprint covers besides its own inputs: nothing (``chunk``), the chunks before it
    (``prefix``) or every chunk (``all``)."""
    stage, selection, summary = r.stage, r.selection, r.summary
    inputs = _inputs(stage, r.data_dir)
    identity = {**stage.identity(), "selection": selection.as_dict()}
    global_fp = fingerprint([fp for _, _, fp in inputs]) if scope == "all" else None
    store = ChunkStore(out_dir)
    remaining = selection.limit
    prev_fp = None
    done: list[int] = []
    tasks: list[ChunkTask] = []
    selected: dict[int, list[dict]] = {}
    loaders = {k: load for k, load, _ in inputs}
    for k, load, in_fp in inputs:
        if remaining is not None and remaining <= 0:
            break
        fp = fingerprint({**identity, "chunk": k, "inputs": in_fp, "previous": prev_fp, "global": global_fp,
                          "limit_left": remaining})
        prev_fp = fp if scope == "prefix" else None
        done.append(k)
        rows = None
        if stage.upstream is None or selection.active:
            rows = load()
            if selection.ids is not None:
                rows = [row for row in rows if row["id"] in selection.ids]
            if remaining is not None:
                rows = rows[:remaining]
                remaining -= len(rows)
            selected[k] = rows
        if store.is_done(k, fp):
            summary.add(store.manifest(k))
            summary.chunks_skipped += 1
            continue
        tasks.append(ChunkTask(k, fp, rows))
    summary.chunks += len(done)
    return _Plan(done, tasks, lambda k: selected[k] if k in selected else loaders[k]())


def _total(r: _Run, plan: _Plan) -> int | None:
    if not r.progress:
        return None
    if r.stage.upstream is None or r.selection.active:
        return sum(len(plan.rows(k)) for k in plan.done)
    up = ChunkStore(r.data_dir / r.stage.upstream)
    return sum(up.manifest(k).get("n_out", 0) for k in plan.done)


def _account(r: _Run, manifest: dict, bar) -> None:
    r.summary.computed_in += manifest["n_in"]
    r.summary.add(manifest)
    bar.update(manifest["n_in"])


def _prune(r: _Run, out_dir: Path, plan: _Plan) -> None:
    removed = ChunkStore(out_dir).prune(plan.done)
    if removed:
        r.log(f"{r.stage.name}: removed {len(removed)} stale chunk files")


# --- the kinds ---------------------------------------------------------------------------------------------


def _run_chunked(r: _Run, out_dir: Path | None = None) -> None:
    out_dir = out_dir or r.out_dir
    plan = _plan(r, out_dir)
    bar = progress_bar(_total(r, plan), r.stage.name, enabled=r.progress)
    bar.update(r.summary.n_in)
    for manifest in r.map(plan.tasks, out_dir):
        _account(r, manifest, bar)
    bar.close()
    _prune(r, out_dir, plan)
    r.stage.finalize(out_dir)


def _run_whole(r: _Run) -> None:
    stage = r.stage
    assert isinstance(stage, WholeInputStage)
    plan = _plan(r, r.out_dir, stage.scope)
    ctx = WholeContext(stage.name, stage.upstream, r.data_dir, r.out_dir, plan.done, [t.k for t in plan.tasks],
                       map=lambda tasks: r.map(tasks, ordered=True), rows=plan.rows, log=r.log)
    stage.prepare(ctx)  # also when nothing is to compute: a stage may rewrite its extras (split's table)
    bar = progress_bar(_total(r, plan), stage.name, enabled=r.progress)
    bar.update(r.summary.n_in)
    if stage.spread_chunks and not stage._ready and not r.selection.active:
        r.blob = pickle.dumps(stage)  # the workers get what prepare decided
        for manifest in r.map(plan.tasks):
            _account(r, manifest, bar)
    else:
        for task in plan.tasks:  # in chunk order, in this process: what prepare decided, applied per chunk
            rows = task.rows if task.rows is not None else plan.rows(task.k)
            _account(r, compute_chunk(stage, r.data_dir, r.out_dir, task.k, task.fingerprint, rows), bar)
    bar.close()
    _prune(r, r.out_dir, plan)
    stage.finalize(r.out_dir)


def _run_sink(r: _Run) -> None:
    stage = r.stage
    assert isinstance(stage, SinkStage)
    ledger, out = stage.out_dir, r.out_dir
    mark = time.perf_counter()

    def phase(name: str) -> None:
        nonlocal mark
        now = time.perf_counter()
        r.summary.phases[name] = round(now - mark, 3)
        mark = now

    if stage.upstream is not None:
        _run_chunked(r, ledger)
        phase("chunks")
    own = ChunkStore(ledger)
    fp = fingerprint({**stage.identity(), "selection": r.selection.as_dict(),
                      "inputs": {s: input_fingerprints(r.data_dir, s) for s in stage.sources},
                      "chunks": [own.manifest(k)["fingerprint"] for k in own.chunks()] if stage.upstream else None,
                      "extra": stage.extra_inputs(r.data_dir), "out": str(out)})
    record = _read_outputs(ledger)
    if record.get("fingerprint") == fp and _intact(out, record.get("files")):
        if stage.upstream is None:
            r.summary.chunks_skipped = r.summary.chunks = 1
            r.summary.add(record)
        return
    ctx = SinkContext(r.data_dir, ledger, out, r.selection, r.progress, r.log)
    tasks = stage.plan(ctx)
    phase("plan")
    bar = progress_bar(len(tasks), stage.name, enabled=r.progress, unit="task")
    records = []
    for record in r.map(tasks, ledger, spreadable=stage.spread_outputs):
        records.append(record)
        bar.update(1)
    bar.close()
    phase("tasks")
    result = stage.finish(ctx, records)
    files = {f: (out / f).stat().st_size for f in sorted(result["files"])}
    counted = {"n_in": result["n_in"], "n_out": result["n_out"], "n_rejected": result.get("n_rejected", 0),
               "reasons": result.get("reasons", {}), "item_reasons": result.get("item_reasons", {})}
    if stage.upstream is None:
        r.summary.chunks = 1
        r.summary.add(counted)
        r.summary.computed_in += result["n_in"]
    write_json({"stage": stage.name, "fingerprint": fp, "files": files, **counted,
                **{k: v for k, v in result.items() if k not in ("files", *counted)}}, ledger / OUTPUTS)
    phase("finish")


KINDS: dict[str, Callable[[_Run], None]] = {"chunked": _run_chunked, "whole": _run_whole, "sink": _run_sink}


def input_fingerprints(data_dir: Path, stage: str) -> Any:
    """What a downstream sink fingerprints of ``stage``'s committed output: its chunk fingerprints and,
    for a sink, the fingerprint of its outputs record."""
    store = ChunkStore(Path(data_dir) / stage)
    return {"chunks": [store.manifest(k)["fingerprint"] for k in store.chunks()],
            "outputs": _read_outputs(store.root).get("fingerprint")}


def sink_record(data_dir: Path, stage: str) -> dict | None:
    """The outputs record of sink ``stage`` in ``data_dir`` (None before its first complete run)."""
    return _read_outputs(Path(data_dir) / stage) or None


def _read_outputs(ledger: Path) -> dict:
    try:
        return json.loads((ledger / OUTPUTS).read_text())
    except (FileNotFoundError, json.JSONDecodeError):
        return {}


def _intact(out: Path, files: Any) -> bool:
    """Every file of a finished sink run is there with the size it was written with (a truncated or
    replaced file makes the run write its outputs again)."""
    if not isinstance(files, dict):
        return False
    return all((out / f).is_file() and (out / f).stat().st_size == n for f, n in files.items())


class _NoBar:
    def update(self, n: int) -> None:
        pass

    def close(self) -> None:
        pass


def progress_bar(total: int | None, name: str, enabled: bool, unit: str = "sample"):
    if not enabled:
        return _NoBar()
    from tqdm import tqdm

    tqdm.monitor_interval = 0  # no monitor thread: the local executor forks only a single-threaded process
    return tqdm(total=total, desc=name, unit=unit, file=sys.stderr, disable=None, leave=False, dynamic_ncols=True)
