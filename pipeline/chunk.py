"""One chunk of one stage: its context, its accounting and the one function that writes it.

This is what a worker needs to compute a chunk, wherever it runs (the stage's process, a local pool
worker, a Ray task or actor): :class:`ChunkTask` names the chunk, :func:`compute_chunk` calls the
stage's ``process``, checks that every id that came in left as an output or a sample reject (in = out +
rejected) and writes outputs, rejects and manifest atomically. It imports neither the runner (which
plans chunks) nor the executors (which carry tasks): both import it.

A task is any picklable object with ``run(state) -> dict``, ``state`` being the worker's
:class:`WorkerState` (the stage, set up once per worker, and the data and output directories); the
executors know nothing else of it. :class:`ChunkTask` is the task of a stage's chunk; a stage may define
its own (dedup's encoding and scoring, the shard files).
"""

from __future__ import annotations

import collections
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pyarrow as pa

from pipeline import ids as ids_mod
from pipeline.config import RunParams
from pipeline.store import ChunkStore
import schemas


class AccountingError(RuntimeError):
    """A stage lost or invented samples: in != out + rejected. Always a bug in the stage."""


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
    data_dir: Path | None = None  # where the stages' chunk folders are (a stage reading more than ``reads`` gives)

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


@dataclass
class WorkerState:
    """What a worker holds between tasks: the stage (set up on its first task) and where it reads/writes."""

    stage: Any
    data_dir: Path
    out_dir: Path


@dataclass(frozen=True)
class ChunkTask:
    """Chunk ``k`` to compute with fingerprint ``fingerprint``; ``rows`` for a source stage or a debug
    selection (else the worker reads chunk ``k`` of the upstream stage itself)."""

    k: int
    fingerprint: str
    rows: list[dict] | None = None

    def run(self, state: WorkerState) -> dict:
        """Read the chunk's input (unless the task carries it), compute and write it; its manifest."""
        stage = state.stage
        rows = self.rows if self.rows is not None else ChunkStore(state.data_dir / stage.upstream).read(self.k).to_pylist()
        return compute_chunk(stage, state.data_dir, state.out_dir, self.k, self.fingerprint, rows)


def rejects_table(rejects: Iterable[Reject], stage: str) -> pa.Table:
    """The rejects ledger of ``stage`` (schemas.REJECTS)."""
    return pa.Table.from_pylist(
        [{"id": r.id, "stage": stage, "item": r.item, "reason": r.reason, "detail": r.detail} for r in rejects],
        schema=schemas.REJECTS,
    )


def counts(n_in: int, n_out: int, rejects: Sequence[Reject]) -> dict[str, Any]:
    """The counting part of a manifest: in, out, sample rejects and their reasons, item rejects' reasons."""
    return {
        "n_in": n_in,
        "n_out": n_out,
        "n_rejected": sum(1 for r in rejects if r.item is None),
        "reasons": dict(sorted(collections.Counter(r.reason for r in rejects if r.item is None).items())),
        "item_reasons": dict(sorted(collections.Counter(r.reason for r in rejects if r.item is not None).items())),
    }


def compute_chunk(stage: Any, data_dir: Path, out_dir: Path, k: int, fp: str, rows: list[dict]) -> dict:
    """Compute chunk ``k`` of ``stage`` from ``rows`` and write it (outputs, rejects, then the manifest);
    returns the manifest. The one place a chunk is made, whichever executor calls it."""
    data_dir = Path(data_dir)
    store = ChunkStore(Path(out_dir))
    stage.ensure_setup()
    ctx = ChunkContext(stage.name, k, stage.run, uses_seed="seed" in stage.globals_read, data_dir=data_dir)
    for other in stage.reads:
        ctx.lookups[other] = {r["id"]: r for r in ChunkStore(data_dir / other).read(k, stage.read_columns.get(other))
                              .to_pylist()}
    try:
        outs, rejects = collect(stage.name, stage.process(rows, ctx), rows, k)
    except Exception as exc:
        exc.add_note(f"in {stage.name} chunk {k} (samples {rows[0]['id'] if rows else '-'} ...); "
                     f"finished chunks are kept, a rerun resumes")
        raise
    manifest = {"stage": stage.name, "chunk": k, "fingerprint": fp, "schema_version": schemas.SCHEMA_VERSION,
                **counts(len(rows), len(outs), rejects)}
    store.write(k, to_table(outs, stage.schema, stage.name), rejects_table(rejects, stage.name), manifest,
                media_columns=stage.media_columns)
    return manifest


def collect(stage: str, results: Iterable[dict | Reject], rows: list[dict], k: int) -> tuple[list[dict], list[Reject]]:
    """Split a chunk's results into outputs and rejects, checking in = out + rejected."""
    in_ids = [r["id"] for r in rows]
    if len(set(in_ids)) != len(in_ids):
        raise AccountingError(f"{stage}: duplicate ids in the input of chunk {k}")
    outs: list[dict] = []
    rejects: list[Reject] = []
    for result in results:
        (rejects if isinstance(result, Reject) else outs).append(result)
    check_accounting(stage, k, in_ids, [r["id"] for r in outs], rejects)
    return outs, rejects


def check_accounting(stage: str, k: int, in_ids: Sequence[str], out_ids: Sequence[str], rejects: Sequence[Reject]) -> None:
    """Every id that came in left exactly once, as an output or a sample reject; item rejects name known ids."""
    left = list(out_ids) + [r.id for r in rejects if r.item is None]
    if sorted(left) != sorted(in_ids):
        lost = sorted(set(in_ids) - set(left))
        extra = sorted(set(left) - set(in_ids))
        dup = sorted(i for i, n in collections.Counter(left).items() if n > 1)
        raise AccountingError(
            f"{stage} chunk {k}: in != out + rejected (lost {lost[:5]}, unexpected {extra[:5]}, duplicated {dup[:5]})"
        )
    unknown_items = sorted({r.id for r in rejects if r.item is not None} - set(in_ids))
    if unknown_items:
        raise AccountingError(f"{stage} chunk {k}: item rejects for unknown ids {unknown_items[:5]}")


def to_table(rows: list[dict], schema: pa.Schema, stage: str) -> pa.Table:
    names = set(schema.names)
    for row in rows:
        extra = set(row) - names
        missing = names - set(row)
        if extra or missing:
            raise ValueError(f"{stage}: output row {row.get('id')} does not match the schema (extra {sorted(extra)}, missing {sorted(missing)})")
    return pa.Table.from_pylist(rows, schema=schema)

