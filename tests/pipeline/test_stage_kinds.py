"""The three kinds of stage on toy stages (pipeline/stage.py): a whole-input stage that spreads its heavy
step as tasks and decides per chunk from a prefix of the inputs, and a sink with a chunk pass and output
tasks; the runner owns their fingerprint, skip, accounting and records, whatever the executor."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import pyarrow as pa
import pytest

from pipeline.chunk import AccountingError, Reject, WorkerState
from pipeline.config import RunParams
from pipeline.executors import ExecutorParams
from pipeline.ids import sample_id
from pipeline.runner import OUTPUTS, run_stage
from pipeline.stage import SinkContext, SinkStage, Stage, WholeContext, WholeInputStage
from pipeline.store import ChunkStore

SRC = pa.schema([("id", pa.string()), ("index", pa.int64())])
OUT = pa.schema([("id", pa.string()), ("index", pa.int64()), ("total", pa.int64())])
RUN = RunParams(seed=5, chunk_size=3)
POOL = ExecutorParams(workers=2)


@dataclass(frozen=True)
class NCfg:
    n: int = 10
    shift_from: int = 99  # indices from here on are shifted by 100 (a change of some chunks' input only)


class Src(Stage):
    name = "scenes"  # a real stage name, so that executor params may name it
    config_cls = NCfg
    schema = SRC

    def identity(self):
        ident = super().identity()
        ident["config"].pop("shift_from")  # what it changes shows in the rows of the chunks it changes
        return ident

    def source_rows(self):
        c = self.config
        return [{"id": sample_id(5, i), "index": i + (100 if i >= c.shift_from else 0)} for i in range(c.n)]

    def process(self, rows, ctx):
        yield from rows


@dataclass(frozen=True)
class SquareTask:
    """The heavy step of the toy whole stage: squares of the indices of one chunk, read by the worker."""

    k: int

    def run(self, state: WorkerState) -> dict:
        rows = ChunkStore(state.data_dir / "scenes").read(self.k).to_pylist()
        return {"k": self.k, "squares": [r["index"] ** 2 for r in rows]}


@dataclass(frozen=True)
class Empty:
    pass


class RunningSum(WholeInputStage):
    """Chunk k's rows get the running sum of the squares of every index up to theirs (a prefix of the
    inputs); indices that are multiples of 4 are rejected. The squares are computed as tasks."""

    name = "dedup"
    upstream = "scenes"
    scope = "prefix"
    config_cls = Empty
    schema = OUT
    processed: list[int] = []

    def prepare(self, ctx: WholeContext) -> None:
        last = ctx.chunks.index(ctx.todo[-1]) + 1 if ctx.todo else 0
        results = list(ctx.map([SquareTask(k) for k in ctx.chunks[:last]]))
        assert [r["k"] for r in results] == ctx.chunks[:last]  # in task order, whichever worker ran them
        total, self.totals = 0, {}
        for k, r in zip(ctx.chunks, results):
            for row, sq in zip(ctx.rows(k), r["squares"]):
                total += sq
                self.totals[row["id"]] = total

    def process(self, rows, ctx):
        RunningSum.processed.append(ctx.chunk)
        for r in rows:
            if r["index"] % 4 == 0:
                yield Reject(r["id"], "multiple_of_4", str(r["index"]))
            else:
                yield {**r, "total": self.totals[r["id"]]}


def _tree(d: Path) -> dict[str, bytes]:
    return {str(p.relative_to(d)): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


def _source(data: Path, n: int = 10, shift_from: int = 99) -> None:
    run_stage(Src(NCfg(n, shift_from), RUN), data, progress=False)


def test_a_whole_stage_decides_from_a_prefix_and_its_tasks_spread(tmp_path):
    for name, executor in (("serial", None), ("pool", POOL)):
        _source(tmp_path / name)
        s = run_stage(RunningSum(Empty(), RUN), tmp_path / name, progress=False, executor=executor)
        assert (s.n_in, s.n_out, s.n_rejected) == (10, 7, 3)  # indices 0, 4, 8 rejected
    assert _tree(tmp_path / "serial" / "dedup") == _tree(tmp_path / "pool" / "dedup")
    rows = [r for k in range(4) for r in ChunkStore(tmp_path / "serial" / "dedup").read(k).to_pylist()]
    assert [(r["index"], r["total"]) for r in rows][:3] == [(1, 1), (2, 5), (3, 14)]  # 0+1, +4, +9
    assert rows[-1]["total"] == sum(i * i for i in range(10))


def test_a_prefix_stage_recomputes_a_changed_chunk_and_every_chunk_after_it(tmp_path):
    _source(tmp_path)
    run_stage(RunningSum(Empty(), RUN), tmp_path, progress=False)
    before = _tree(tmp_path / "dedup")
    _source(tmp_path, shift_from=7)  # the input of chunk 2 (indices 6-8) changes, of chunks 0, 1 and 3 not
    RunningSum.processed = []
    s = run_stage(RunningSum(Empty(), RUN), tmp_path, progress=False)
    assert RunningSum.processed == [2, 3] and s.chunks_skipped == 2  # chunk 3's sums start from chunk 2's
    after = _tree(tmp_path / "dedup")
    assert all(after[f] == before[f] for f in before if f.startswith(("chunk-00000", "chunk-00001")))
    last = ChunkStore(tmp_path / "dedup").read(3).to_pylist()[-1]
    assert last["total"] == sum((i + 100 * (i >= 7)) ** 2 for i in range(10))


@dataclass(frozen=True)
class PairFileTask:
    """A sink's output task: the ids of two chunks of the sink's ledger, one per line, into ``name``."""

    name: str
    chunks: tuple[int, ...]
    out: str

    def run(self, state: WorkerState) -> dict:
        store = ChunkStore(state.out_dir)
        ids = [i for k in self.chunks for i in store.read(k).column("id").to_pylist()]
        path = Path(self.out) / self.name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text("\n".join(ids) + "\n")
        return {"files": [self.name], "rows": len(ids)}


class Lists(SinkStage):
    """A sink: its chunk pass keeps even indices (odd ones are rejects); its files list them, two chunks a
    file; the last word, an index file, comes from ``finish``."""

    name = "shard"
    upstream = "scenes"
    config_cls = Empty
    schema = SRC
    spread_outputs = True
    lose_one = False

    def out_root(self, data_dir, debug_dir):
        return Path(data_dir).parent / "lists"

    def process(self, rows, ctx):
        for r in rows[1:] if self.lose_one else rows:
            yield r if r["index"] % 2 == 0 else Reject(r["id"], "odd", str(r["index"]))

    def plan(self, ctx: SinkContext):
        chunks = ChunkStore(ctx.ledger).chunks()
        return [PairFileTask(f"part-{i // 2}.txt", tuple(chunks[i:i + 2]), str(ctx.out)) for i in range(0, len(chunks), 2)]

    def finish(self, ctx: SinkContext, records):
        files = sorted(f for r in records for f in r["files"])
        (ctx.out / "index.json").write_text(json.dumps(files))
        n = sum(r["rows"] for r in records)
        return {"files": files + ["index.json"], "n_in": n, "n_out": n}


def test_a_sink_is_accounted_recorded_last_and_the_same_on_a_pool(tmp_path):
    for name, executor in (("serial", None), ("pool", POOL)):
        _source(tmp_path / name / "data")
        s = run_stage(Lists(Empty(), RUN), tmp_path / name / "data", progress=False, executor=executor)
        assert (s.n_in, s.n_out, s.n_rejected, s.chunks) == (10, 5, 5, 4)
    lists = _tree(tmp_path / "serial" / "lists")
    assert sorted(lists) == ["index.json", "part-0.txt", "part-1.txt"]
    assert lists["part-0.txt"].decode().split() == [sample_id(5, i) for i in (0, 2, 4)]  # chunks 0-1: 0..5
    assert _tree(tmp_path / "pool" / "lists") == lists
    record = json.loads((tmp_path / "serial" / "data" / "shard" / OUTPUTS).read_text())
    assert record["files"] == {f: len(b) for f, b in lists.items()}


def test_a_sink_skips_when_unchanged_and_rewrites_a_damaged_file(tmp_path):
    data = tmp_path / "data"
    _source(data)
    run_stage(Lists(Empty(), RUN), data, progress=False)
    part = tmp_path / "lists" / "part-1.txt"
    good = part.read_bytes()
    part.write_text("x")  # truncated after the run committed it
    s = run_stage(Lists(Empty(), RUN), data, progress=False)
    assert part.read_bytes() == good and s.chunks_skipped == 4
    mtime = part.stat().st_mtime_ns
    run_stage(Lists(Empty(), RUN), data, progress=False)
    assert part.stat().st_mtime_ns == mtime  # nothing changed: nothing written


def test_a_sink_that_loses_a_sample_is_an_accounting_error(tmp_path):
    _source(tmp_path / "data")
    stage = Lists(Empty(), RUN)
    stage.lose_one = True
    with pytest.raises(AccountingError, match="lost"):
        run_stage(stage, tmp_path / "data", progress=False)
    assert not (tmp_path / "data" / "shard" / OUTPUTS).exists()
