"""The stage contract and the runner that enforces it.

A :class:`Stage` is a thin object around a pure ``process(rows, ctx)`` that yields, for every input row,
either an output row (a dict with the row's ``id``) or a :class:`Reject`. The runner does the I/O at the
edges: it reads the upstream chunk, computes the chunk's fingerprint, skips the chunk when an identical
one is already on disk, otherwise calls ``process``, checks that every id that came in left as an output
or a sample reject (in = out + rejected), and writes outputs + rejects + manifest atomically.

Chunk ``k`` of every stage covers the same samples (scene indices ``[k*chunk_size, (k+1)*chunk_size)``),
so a stage may look up the rows of any earlier stage for the same chunk by id (``reads``).

Modes:
- by default chunk k depends on its inputs only;
- ``chained = True``: chunk k also depends on this stage's outputs for chunks < k (dedup against earlier
  kept samples); fingerprints chain and ``ctx.earlier`` / ``ctx.read_own(j)`` give those outputs;
- ``needs_all_inputs = True``: every chunk depends on all input chunks (split: category frequencies
  over the dataset); :meth:`Stage.prepare` sees all inputs first.
"""

from __future__ import annotations

import collections
import sys
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

import pyarrow as pa

from pipeline import ids as ids_mod
from pipeline.config import ConfigError, RunParams, build, to_dict
from pipeline.executors import ChunkTask, ExecutorParams, SerialExecutor, executor_for
from pipeline.registry import Registry
from pipeline.store import ChunkStore, code_version, fingerprint, write_json
import schemas

CORE_CODE = ("pipeline", "schemas")


class AccountingError(RuntimeError):
    """A stage lost or invented samples: in != out + rejected. Always a bug in the stage."""


class MissingInputError(RuntimeError):
    """The upstream stage has not produced anything yet."""


@dataclass(frozen=True)
class Reject:
    """A sample (``item is None``) or an object/part within it (``item = "obj2"``, ``"obj2/part1"``)
    that a stage could not use, with a reason code and a human-readable detail."""

    id: str
    reason: str
    detail: str
    item: str | None = None


@dataclass
class ChunkContext:
    stage: str
    chunk: int
    run: RunParams
    lookups: dict[str, dict[str, dict]] = field(default_factory=dict)
    uses_seed: bool = True  # False for stages that do not declare "seed" in ``globals_read``
    earlier: list[int] = field(default_factory=list)  # chained stages: this stage's chunks before this one
    read_own: Callable[[int], list[dict]] = lambda k: []  # chained stages: the output rows of chunk k

    def rng(self, sample_id: str, *extra: object):
        """The generator for this (run seed, sample, stage[, extra])."""
        if not self.uses_seed:
            raise RuntimeError(f"{self.stage}: draws random numbers but does not list 'seed' in globals_read "
                               "(so dvc.yaml would not rerun it when the seed changes)")
        return ids_mod.rng_for(self.run.seed, sample_id, self.stage, *extra)

    def lookup(self, stage: str, sample_id: str) -> dict:
        try:
            return self.lookups[stage][sample_id]
        except KeyError:
            raise AccountingError(f"{self.stage}: sample {sample_id} missing from {stage} chunk {self.chunk}") from None


class Stage:
    """Base class of a pipeline stage (see module docstring)."""

    name: ClassVar[str]
    upstream: ClassVar[str | None] = None
    reads: ClassVar[tuple[str, ...]] = ()
    globals_read: ClassVar[tuple[str, ...]] = ()  # which of seed / chunk_size the stage reads (dvc.yaml params)
    sections_read: ClassVar[tuple[str, ...]] = ()  # other stages' params sections it needs (built into ``sections``)
    chained: ClassVar[bool] = False
    needs_all_inputs: bool = False  # may be a property that depends on the config
    config_cls: ClassVar[type]
    schema: ClassVar[pa.Schema]
    media_columns: ClassVar[tuple[str, ...]] = ()
    code: ClassVar[tuple[str, ...]] = ()
    backends: ClassVar[Registry | None] = None
    model_backends: ClassVar[frozenset[str]] = frozenset()  # backends that load a model (Ray runs them as actors)

    def __init__(self, config: Any, run: RunParams, sections: dict[str, Any] | None = None):
        self.config = config
        self.run = run
        self.sections = dict(sections or {})  # the configs of ``sections_read``, by section name
        self.out_dir: Path | None = None  # set by run_stage: where the chunks go (a backend may keep a cache there)
        self._ready = False

    # --- hooks -------------------------------------------------------------------------------------------
    def setup(self) -> None:
        """Heavy initialisation (models, catalogs); called once, before the first chunk that is computed."""

    def preload(self) -> None:
        """Import what computing a chunk imports on first use, building nothing. The local pool calls this
        before it forks its workers, so they inherit the modules instead of each importing them again:
        pyarrow's pandas shim (0.2 s, on the first ``Table.from_pylist``) and, for a stage with a model,
        torch (1 s), against 2-4 s of work per worker in a short stage. Override to add a stage's own."""
        pa.Table.from_pylist([], schema=self.schema)
        if self.uses_model:
            import torch  # noqa: F401

    def source_rows(self) -> list[dict]:
        """For a source stage (no upstream): the rows ``{"id", "index"}`` of the whole run."""
        raise NotImplementedError

    def prepare(self, read_all: Callable[..., Iterator[pa.Table]]) -> None:
        """For ``needs_all_inputs`` stages: see all input chunks before processing any (called before
        :meth:`setup`; call :meth:`ensure_setup` here if the models are needed already).

        ``read_all(columns=None, other=None)`` yields, chunk by chunk, the upstream tables or those of
        stage ``other`` (one of ``reads``) for the same chunks."""

    def process(self, rows: list[dict], ctx: ChunkContext) -> Iterable[dict | Reject]:
        raise NotImplementedError

    def finalize(self, out_dir: Path) -> None:
        """After all chunks: write stage-level extras (e.g. the split's category table)."""

    # --- helpers -----------------------------------------------------------------------------------------
    @property
    def backend_name(self) -> str | None:
        return getattr(self.config, "backend", None)

    @property
    def uses_model(self) -> bool:
        """Whether computing a chunk needs a loaded model (the Ray executor then keeps it in actors)."""
        return self.backend_name in self.model_backends

    def identity(self) -> dict[str, Any]:
        """What besides the inputs decides this stage's output: code, config, the globals it reads."""
        ident = {
            "stage": self.name,
            "code": code_version(CORE_CODE + self.code),
            "config": to_dict(self.config),
            "globals": {k: getattr(self.run, k) for k in self.globals_read},
        }
        if self.sections:
            ident["sections"] = {k: to_dict(v) for k, v in sorted(self.sections.items())}
        return ident

    def ensure_setup(self) -> None:
        if not self._ready:
            self.setup()
            self._ready = True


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


def make_stage(stage_cls: type[Stage], params: dict, backend: str | None = None, source: str = "params") -> Stage:
    """Build a stage from the full params dict, validating its section (and the globals)."""
    from pipeline.config import run_params

    run = run_params(params, source)
    section = params.get(stage_cls.name)
    if backend is not None:
        section = dict(section or {})
        section["backend"] = backend
    config = build(stage_cls.config_cls, section, stage_cls.name, source)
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
            sections[other] = build(get_stage(other).config_cls, params.get(other), other, source)
    return stage_cls(config, run, sections)


def _to_table(rows: list[dict], schema: pa.Schema, stage: str) -> pa.Table:
    names = set(schema.names)
    for row in rows:
        extra = set(row) - names
        missing = names - set(row)
        if extra or missing:
            raise ValueError(f"{stage}: output row {row.get('id')} does not match the schema (extra {sorted(extra)}, missing {sorted(missing)})")
    return pa.Table.from_pylist(rows, schema=schema)


def debug_root(data_dir: Path) -> Path:
    """Where debug runs (``--limit``/``--ids``) write: ``<data>/_debug``, or ``<data>`` itself when it is
    already a debug root, so ``--data data/_debug`` chains debug runs stage after stage."""
    data_dir = Path(data_dir)
    return data_dir if data_dir.name == "_debug" else data_dir / "_debug"


def run_stage(
    stage: Stage,
    data_dir: Path = Path("data"),
    out_dir: Path | None = None,
    selection: Selection | None = None,
    progress: bool = True,
    log: Callable[[str], None] | None = None,
    executor: ExecutorParams | None = None,
) -> RunSummary:
    """Run ``stage`` over every chunk of its input, resuming from finished chunks. ``executor`` says where
    the chunks are computed (None: here, one after another); the bytes written do not depend on it."""
    selection = selection or Selection()
    data_dir = Path(data_dir)
    if out_dir is None:
        out_dir = debug_root(data_dir) / stage.name if selection.active else data_dir / stage.name
    out_dir = Path(out_dir)
    stage.out_dir = out_dir
    store = ChunkStore(out_dir)
    summary = RunSummary(stage.name, out_dir)
    t0 = time.perf_counter()

    # --- the input chunks: (chunk index, loader of input rows, input fingerprint) --------------------------
    inputs: list[tuple[int, Callable[[], list[dict]], Any]] = []
    if stage.upstream is None:
        rows = stage.source_rows()
        cs = stage.run.chunk_size
        for k in range(0, (len(rows) + cs - 1) // cs):
            part = rows[k * cs : (k + 1) * cs]
            inputs.append((k, (lambda part=part: part), fingerprint(part)))
    else:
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

    identity = stage.identity()
    identity["selection"] = selection.as_dict()
    global_fp = fingerprint([fp for _, _, fp in inputs]) if stage.needs_all_inputs else None

    if stage.needs_all_inputs:
        def read_all(columns=None, other: str | None = None):
            src = ChunkStore(data_dir / (other or stage.upstream))
            for k, _, _ in inputs:
                yield src.read(k, columns)

        stage.prepare(read_all)  # before setup: what it learns (e.g. idf weights) may shape the setup

    remaining = selection.limit
    total = None
    if stage.upstream is not None and progress:
        total = sum(ChunkStore(data_dir / stage.upstream).manifest(k).get("n_out", 0) for k, _, _ in inputs)
    elif progress:
        total = sum(len(load()) for _, load, _ in inputs)
    bar = progress_bar(total, stage.name, enabled=progress)

    # --- the plan: which chunks are up to date, which to compute (and with which fingerprint) -------------
    prev_fp = None
    done: list[int] = []
    tasks: list[ChunkTask] = []
    for k, load, in_fp in inputs:
        if remaining is not None and remaining <= 0:
            break
        fp = fingerprint({**identity, "chunk": k, "inputs": in_fp, "previous": prev_fp, "global": global_fp,
                          "limit_left": remaining})
        prev_fp = fp if stage.chained else None
        done.append(k)
        if store.is_done(k, fp):
            m = store.manifest(k)
            _add(summary, m)
            summary.chunks_skipped += 1
            if remaining is not None:
                remaining -= m["n_in"]
            bar.update(m["n_in"])
            continue
        rows = None
        if stage.upstream is None or selection.active:
            rows = load()
            if selection.ids is not None:
                rows = [r for r in rows if r["id"] in selection.ids]
            if remaining is not None:
                rows = rows[:remaining]
                remaining -= len(rows)
        tasks.append(ChunkTask(k, fp, rows, tuple(j for j in done if j < k) if stage.chained else ()))

    # --- the computation: in this process, a local pool or Ray (pipeline/executors.py) -------------------
    runner = SerialExecutor() if selection.active else executor_for(executor, stage, len(tasks))
    if log and runner.name != "serial":
        log(f"{stage.name}: {len(tasks)} chunks to compute on the {runner.name} executor")
    for manifest in runner.map(stage, data_dir, out_dir, tasks):
        summary.computed_in += manifest["n_in"]
        _add(summary, manifest)
        bar.update(manifest["n_in"])
    bar.close()
    removed = store.prune(done)
    if removed and log:
        log(f"{stage.name}: removed {len(removed)} stale chunk files")
    stage.finalize(out_dir)
    summary.chunks = len(done)
    summary.seconds = time.perf_counter() - t0
    if not selection.active:
        write_json(
            {"stage": stage.name, "seconds": round(summary.seconds, 3), "computed_in": summary.computed_in,
             "samples_per_s": round(summary.computed_in / summary.seconds, 2) if summary.seconds else None,
             "chunks": summary.chunks, "chunks_skipped": summary.chunks_skipped},
            data_dir / "_logs" / f"{stage.name}.json",
        )
    return summary


def load_chunk_rows(stage: Stage, data_dir: Path, k: int) -> list[dict]:
    """The input rows of chunk ``k``: the upstream stage's outputs of that chunk."""
    return ChunkStore(Path(data_dir) / stage.upstream).read(k).to_pylist()


def compute_chunk(stage: Stage, data_dir: Path, out_dir: Path, k: int, fp: str, rows: list[dict],
                  earlier: Sequence[int] = ()) -> dict:
    """Compute chunk ``k`` of ``stage`` from ``rows`` and write it (outputs, rejects, then the manifest);
    returns the manifest. The one place a chunk is made, whichever executor calls it."""
    data_dir = Path(data_dir)
    store = ChunkStore(Path(out_dir))
    stage.ensure_setup()
    ctx = ChunkContext(stage.name, k, stage.run, uses_seed="seed" in stage.globals_read)
    for other in stage.reads:
        ctx.lookups[other] = {r["id"]: r for r in ChunkStore(data_dir / other).read(k).to_pylist()}
    if stage.chained:
        ctx.earlier = list(earlier)
        ctx.read_own = lambda j: store.read(j).to_pylist()
    try:
        outs, rejects = _collect(stage, rows, ctx)
    except Exception as exc:
        exc.add_note(f"in {stage.name} chunk {k} (samples {rows[0]['id'] if rows else '-'} ...); "
                     f"finished chunks are kept, a rerun resumes")
        raise
    manifest = {
        "stage": stage.name,
        "chunk": k,
        "fingerprint": fp,
        "schema_version": schemas.SCHEMA_VERSION,
        "n_in": len(rows),
        "n_out": len(outs),
        "n_rejected": sum(1 for r in rejects if r.item is None),
        "reasons": dict(sorted(collections.Counter(r.reason for r in rejects if r.item is None).items())),
        "item_reasons": dict(sorted(collections.Counter(r.reason for r in rejects if r.item is not None).items())),
    }
    out_table = _to_table(outs, stage.schema, stage.name)
    rej_table = pa.Table.from_pylist(
        [{"id": r.id, "stage": stage.name, "item": r.item, "reason": r.reason, "detail": r.detail} for r in rejects],
        schema=schemas.REJECTS,
    )
    store.write(k, out_table, rej_table, manifest, media_columns=stage.media_columns)
    return manifest


def _collect(stage: Stage, rows: list[dict], ctx: ChunkContext) -> tuple[list[dict], list[Reject]]:
    in_ids = [r["id"] for r in rows]
    if len(set(in_ids)) != len(in_ids):
        raise AccountingError(f"{stage.name}: duplicate ids in the input of chunk {ctx.chunk}")
    outs: list[dict] = []
    rejects: list[Reject] = []
    for result in stage.process(rows, ctx):
        (rejects if isinstance(result, Reject) else outs).append(result)
    out_ids = [r["id"] for r in outs]
    rej_ids = [r.id for r in rejects if r.item is None]
    left = out_ids + rej_ids
    if sorted(left) != sorted(in_ids):
        lost = sorted(set(in_ids) - set(left))
        extra = sorted(set(left) - set(in_ids))
        dup = sorted(i for i, n in collections.Counter(left).items() if n > 1)
        raise AccountingError(
            f"{stage.name} chunk {ctx.chunk}: in != out + rejected (lost {lost[:5]}, unexpected {extra[:5]}, "
            f"duplicated {dup[:5]})"
        )
    unknown_items = sorted({r.id for r in rejects if r.item is not None} - set(in_ids))
    if unknown_items:
        raise AccountingError(f"{stage.name} chunk {ctx.chunk}: item rejects for unknown ids {unknown_items[:5]}")
    return outs, rejects


def _add(summary: RunSummary, manifest: dict) -> None:
    summary.n_in += manifest["n_in"]
    summary.n_out += manifest["n_out"]
    summary.n_rejected += manifest["n_rejected"]
    summary.reasons.update(manifest.get("reasons", {}))
    summary.item_reasons.update(manifest.get("item_reasons", {}))


class _NoBar:
    def update(self, n: int) -> None:
        pass

    def close(self) -> None:
        pass


def progress_bar(total: int | None, name: str, enabled: bool):
    if not enabled:
        return _NoBar()
    from tqdm import tqdm

    tqdm.monitor_interval = 0  # no monitor thread: the local executor forks only a single-threaded process
    return tqdm(total=total, desc=name, unit="sample", file=sys.stderr, disable=None, leave=False, dynamic_ncols=True)
