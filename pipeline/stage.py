"""The stage contract: three kinds of stage, one runner (:mod:`pipeline.runner`) that enforces it.

Every stage is a thin object around pure functions; the runner does the I/O at the edges, the
fingerprint and skip, the accounting (in = out + rejected), the rejects ledger, logs and progress.

- :class:`Stage` (``kind = "chunked"``): ``process(rows, ctx)`` maps one chunk of input rows to output
  rows and :class:`~pipeline.chunk.Reject` s. Chunk k depends on input chunk k only, so chunks go to any
  executor (local pool, Ray). Chunk ``k`` of every stage covers the same samples (scene indices
  ``[k*chunk_size, (k+1)*chunk_size)``), so a stage may look up the rows of an earlier stage for the same
  chunk by id (``reads``).
- :class:`WholeInputStage` (``kind = "whole"``): each output chunk depends on a view of many input
  chunks: the inputs of chunks ``<= k`` (``scope = "prefix"``: dedup's keep-first rule) or all of them
  (``scope = "all"``: split's category frequencies). The runner calls :meth:`WholeInputStage.prepare`
  once, with a :class:`WholeContext` that reads every input chunk and spreads the stage's heavy steps as
  tasks over the executor (:meth:`WholeContext.map`), then ``process`` for each chunk to compute: in
  chunk order in its own process (dedup: it applies what ``prepare`` decided), or with
  ``spread_chunks`` on the executor, whose workers get the stage as ``prepare`` left it (split).
- :class:`SinkStage` (``kind = "sink"``): writes files outside the chunk stores (shards, an
  evaluation, the report). An optional chunk pass (``upstream`` set: a chunked ``process`` into the
  stage's ledger directory, with its accounting) is followed by output tasks from
  :meth:`SinkStage.plan`, spread over the executor, and :meth:`SinkStage.finish`, which writes what
  comes last (a dataset card). The runner records every output file's size in the ledger's
  ``outputs.json``, written last, and skips the stage when its fingerprint and files are unchanged.

A new kind is a subclass here and one entry in the runner's table of kinds.

Every stage may also refuse a combination of settings before any work: :meth:`Stage.check`, run for each
stage by :func:`pipeline.checks.cross_checks` (``python -m pipeline check`` and every ``run``).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar

import pyarrow as pa

from pipeline.chunk import ChunkContext, Reject
from pipeline.config import RunParams, to_dict
from pipeline.registry import Registry
from pipeline.store import code_version

if TYPE_CHECKING:
    from pipeline.checks import Problem

CORE_CODE = ("pipeline", "schemas", "domain")


class MissingInputError(RuntimeError):
    """The upstream stage has not produced anything yet."""


class Stage:
    """A per-chunk stage (see module docstring); the base of every kind."""

    kind: ClassVar[str] = "chunked"
    name: ClassVar[str]
    upstream: ClassVar[str | None] = None
    reads: ClassVar[tuple[str, ...]] = ()
    read_columns: ClassVar[dict[str, list[str]]] = {}  # of ``reads``: only these columns (default: all)
    globals_read: ClassVar[tuple[str, ...]] = ()  # which of seed / chunk_size the stage reads (dvc.yaml params)
    sections_read: ClassVar[tuple[str, ...]] = ()  # other stages' params sections it needs (built into ``sections``)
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
        self.out_dir: Path | None = None  # set by the runner: where the chunks go (a backend may keep a cache there)
        self._ready = False

    # --- hooks -------------------------------------------------------------------------------------------
    @classmethod
    def check(cls, config: Any, configs: Mapping[str, Any], environ: Mapping[str, str]) -> Iterable[Problem]:
        """The problems of this stage's settings that its section alone cannot decide, found before any
        work (:func:`pipeline.checks.cross_checks` calls it for every stage in ``configs``, in that order): ``config`` is
        this stage's config, ``configs`` every stage's by section name (this one's included; a stage may be
        missing), ``environ`` the environment. Model paths and CUDA devices are checked for every stage by
        :mod:`pipeline.checks` itself. Default: no problem."""
        return ()

    def setup(self) -> None:
        """Heavy initialisation (models, catalogs); called once per process, before its first task."""

    def preload(self) -> None:
        """Import what computing a chunk imports on first use, building nothing. The local pool calls this
        before it forks its workers, so they inherit the modules instead of each importing them again:
        pyarrow's pandas shim (0.2 s, on the first ``Table.from_pylist``) and, for a stage with a model,
        torch (1 s), against 2-4 s of work per worker in a short stage. Override to add a stage's own."""
        if hasattr(self, "schema"):
            pa.Table.from_pylist([], schema=self.schema)
        if self.uses_model:
            import torch  # noqa: F401

    def source_rows(self) -> list[dict]:
        """For a source stage (no upstream): the rows ``{"id", "index"}`` of the whole run."""
        raise NotImplementedError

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
class WholeContext:
    """What :meth:`WholeInputStage.prepare` sees: every input chunk, the chunks to compute, and the
    executor to spread tasks over."""

    stage: str
    upstream: str
    data_dir: Path
    out_dir: Path
    chunks: list[int]  # every input chunk, in order
    todo: list[int]  # the chunks whose output is to be computed (in order; up-to-date ones are skipped)
    map: Callable[[Sequence[Any]], Iterator[dict]]  # tasks (``run(state) -> dict``) -> results, in task order
    rows: Callable[[int], list[dict]] = lambda k: []  # the input rows of chunk k (after a debug selection)
    log: Callable[[str], None] = lambda message: None

    def read_own(self, k: int, columns: Sequence[str] | None = None) -> pa.Table:
        """This stage's committed output of chunk ``k`` (one that is up to date, not in ``todo``)."""
        from pipeline.store import ChunkStore

        return ChunkStore(self.out_dir).read(k, columns)

    def read_all(self, columns: Sequence[str] | None = None, other: str | None = None) -> Iterator[pa.Table]:
        """The input tables (or stage ``other``'s, one of ``reads``) of every chunk, chunk by chunk."""
        from pipeline.store import ChunkStore

        src = ChunkStore(self.data_dir / (other or self.upstream))
        for k in self.chunks:
            yield src.read(k, columns)


class WholeInputStage(Stage):
    """A stage whose chunk k depends on the inputs of chunks ``<= k`` (``scope = "prefix"``) or of all
    chunks (``"all"``); :meth:`prepare` sees them all before any chunk is computed."""

    kind: ClassVar[str] = "whole"
    scope: str = "all"  # may be a property that depends on the config
    # whether the chunks, after prepare, go to the executor too: the workers then get this stage as
    # prepare left it (so prepare must keep only picklable state, and not set the stage up here)
    spread_chunks: ClassVar[bool] = False

    def prepare(self, ctx: WholeContext) -> None:
        """Read the inputs, run the heavy steps (``ctx.map`` spreads tasks over the executor, whose workers
        get this stage as it was before :meth:`setup`) and keep what ``process`` needs. Called before this
        process's :meth:`setup` (call :meth:`ensure_setup` here if it needs the models itself), and also
        when ``ctx.todo`` is empty, so a stage can rewrite what :meth:`finalize` writes."""


@dataclass(frozen=True)
class SinkContext:
    """What :meth:`SinkStage.plan` and :meth:`SinkStage.finish` see."""

    data_dir: Path
    ledger: Path  # the stage's chunk store / ledger directory
    out: Path  # where its output files go
    selection: Any  # pipeline.runner.Selection
    progress: bool = True
    log: Callable[[str], None] = lambda message: None


class SinkStage(Stage):
    """A stage that writes files outside the chunk stores (module docstring). ``upstream`` set: a chunk
    pass first (``process`` into the ledger directory, accounted); ``schema`` is then that pass's."""

    kind: ClassVar[str] = "sink"
    sources: ClassVar[tuple[str, ...]] = ()  # stages whose committed outputs the sink reads (fingerprinted)
    spread_outputs: ClassVar[bool] = False  # whether the output tasks may run on the executor's workers

    def out_root(self, data_dir: Path, debug_dir: Path | None) -> Path:
        """Where the output files go (``debug_dir``: the debug root, for a run with a selection)."""
        raise NotImplementedError

    def extra_inputs(self, data_dir: Path) -> Any:
        """Inputs besides the sources' outputs that decide the files (e.g. weights digests)."""
        return None

    def plan(self, ctx: SinkContext) -> list[Any]:
        """The output tasks (``run(state) -> dict`` with ``"files"``: the paths written, relative to
        ``ctx.out``), made before any is written so their contents do not depend on the executor."""
        raise NotImplementedError

    def finish(self, ctx: SinkContext, records: list[dict]) -> dict[str, Any]:
        """After every output task: write what comes last; returns the run's record, with ``"files"``
        (relative to ``ctx.out``: every file the run owns) and ``"n_in"`` / ``"n_out"``."""
        raise NotImplementedError
