"""The stage contract on toy stages: accounting, resume by fingerprint, atomic chunks, pruning, debug runs."""

from dataclasses import dataclass
from pathlib import Path

import pyarrow as pa
import pytest

from pipeline.config import RunParams
from pipeline.ids import sample_id
from pipeline.runner import AccountingError, Reject, Selection, Stage, run_stage
from pipeline.store import ChunkStore

SCHEMA = pa.schema([("id", pa.string()), ("index", pa.int64()), ("value", pa.int64())])


@dataclass(frozen=True)
class SrcCfg:
    n: int = 10


class Src(Stage):
    name = "src"
    globals_read = ("seed", "chunk_size")
    config_cls = SrcCfg
    schema = SCHEMA

    def source_rows(self):
        return [{"id": sample_id(self.run.seed, i), "index": i} for i in range(self.config.n)]

    def process(self, rows, ctx):
        for r in rows:
            yield {**r, "value": int(ctx.rng(r["id"]).integers(1000))}


@dataclass(frozen=True)
class DoubleCfg:
    factor: int = 2
    crash_at_chunk: int = -1


class Double(Stage):
    """Doubles values; rejects odd indices; optionally crashes at a chunk (a simulated kill)."""

    name = "double"
    upstream = "src"
    config_cls = DoubleCfg
    schema = SCHEMA
    calls: list = []

    def identity(self):
        ident = super().identity()
        ident["config"].pop("crash_at_chunk")  # a crash switch is not part of what decides the output
        return ident

    def process(self, rows, ctx):
        Double.calls.append(ctx.chunk)
        if ctx.chunk == self.config.crash_at_chunk:
            raise KeyboardInterrupt("killed")
        for r in rows:
            if r["index"] % 2:
                yield Reject(r["id"], "odd", f"index {r['index']} is odd")
            else:
                yield {**r, "value": r["value"] * self.config.factor}


class Lossy(Double):
    def process(self, rows, ctx):
        for r in rows[1:]:  # silently drops one sample
            yield r


def _run(cls, cfg, data, run=RunParams(seed=1, chunk_size=3), **kw):
    return run_stage(cls(cfg, run), data_dir=data, progress=False, **kw)


def _bytes(d: Path):
    return {p.name: p.read_bytes() for p in sorted(d.iterdir()) if p.is_file()}


def test_outputs_rejects_and_accounting(tmp_path):
    s = _run(Src, SrcCfg(10), tmp_path)
    assert (s.n_in, s.n_out, s.n_rejected, s.chunks) == (10, 10, 0, 4)  # chunks of 3: 3+3+3+1
    d = _run(Double, DoubleCfg(), tmp_path)
    assert (d.n_in, d.n_out, d.n_rejected) == (10, 5, 5)
    assert d.reasons == {"odd": 5}
    store = ChunkStore(tmp_path / "double")
    src = ChunkStore(tmp_path / "src")
    out = [r for k in store.chunks() for r in store.read(k).to_pylist()]
    inp = {r["id"]: r["value"] for k in src.chunks() for r in src.read(k).to_pylist()}
    assert [r["index"] for r in out] == [0, 2, 4, 6, 8]
    assert all(r["value"] == 2 * inp[r["id"]] for r in out)
    rej = [r for k in store.chunks() for r in store.read_rejects(k).to_pylist()]
    assert sorted(r["id"] for r in rej) == sorted(sample_id(1, i) for i in (1, 3, 5, 7, 9))
    assert all(r["stage"] == "double" and r["item"] is None for r in rej)


def test_lost_sample_is_an_accounting_error(tmp_path):
    _run(Src, SrcCfg(4), tmp_path)
    with pytest.raises(AccountingError, match="in != out \\+ rejected"):
        _run(Lossy, DoubleCfg(), tmp_path)


def test_resume_after_crash_gives_the_bytes_of_an_uninterrupted_run(tmp_path):
    clean, crashed = tmp_path / "clean", tmp_path / "crashed"
    for d in (clean, crashed):
        _run(Src, SrcCfg(10), d)
    _run(Double, DoubleCfg(), clean)
    with pytest.raises(KeyboardInterrupt):
        _run(Double, DoubleCfg(crash_at_chunk=2), crashed)
    assert ChunkStore(crashed / "double").chunks() == [0, 1]  # finished chunks survive the crash
    Double.calls.clear()
    s = _run(Double, DoubleCfg(), crashed)
    assert Double.calls == [2, 3]  # only unfinished chunks are computed
    assert s.chunks_skipped == 2 and (s.n_in, s.n_out) == (10, 5)
    assert _bytes(clean / "double") == _bytes(crashed / "double")


def test_stale_and_torn_chunks_are_recomputed(tmp_path):
    _run(Src, SrcCfg(9), tmp_path)
    _run(Double, DoubleCfg(), tmp_path)
    store = ChunkStore(tmp_path / "double")
    store.manifest_path(1).unlink()  # a chunk whose manifest never landed
    Double.calls.clear()
    _run(Double, DoubleCfg(), tmp_path)
    assert Double.calls == [1]
    Double.calls.clear()
    _run(Double, DoubleCfg(factor=3), tmp_path)  # other params: every chunk is stale
    assert Double.calls == [0, 1, 2]
    Double.calls.clear()
    _run(Src, SrcCfg(9), tmp_path, run=RunParams(seed=2, chunk_size=3))  # other seed upstream
    _run(Double, DoubleCfg(factor=3), tmp_path, run=RunParams(seed=2, chunk_size=3))
    assert Double.calls == [0, 1, 2]


def test_fewer_samples_prunes_stale_chunks(tmp_path):
    _run(Src, SrcCfg(9), tmp_path)
    assert ChunkStore(tmp_path / "src").chunks() == [0, 1, 2]
    _run(Src, SrcCfg(4), tmp_path)
    assert ChunkStore(tmp_path / "src").chunks() == [0, 1]
    assert not (tmp_path / "src" / "chunk-00002.parquet").exists()


def test_debug_selection_writes_elsewhere(tmp_path):
    _run(Src, SrcCfg(10), tmp_path)
    s = _run(Double, DoubleCfg(), tmp_path, selection=Selection(limit=4))
    assert s.n_in == 4 and s.out_dir == tmp_path / "_debug" / "double"
    assert not (tmp_path / "double").exists()
    wanted = frozenset({sample_id(1, 2), sample_id(1, 7)})
    s = _run(Double, DoubleCfg(), tmp_path, selection=Selection(ids=wanted))
    assert (s.n_in, s.n_out, s.n_rejected) == (2, 1, 1)


def test_debug_runs_chain_through_the_debug_root(tmp_path):
    from pipeline.runner import MissingInputError

    s = _run(Src, SrcCfg(10), tmp_path, selection=Selection(limit=5))
    assert s.out_dir == tmp_path / "_debug" / "src"
    with pytest.raises(MissingInputError, match="--data .*_debug"):
        _run(Double, DoubleCfg(), tmp_path, selection=Selection(limit=2))
    d = _run(Double, DoubleCfg(), tmp_path / "_debug", selection=Selection(limit=2))
    assert d.out_dir == tmp_path / "_debug" / "double" and d.n_in == 2


def test_a_stage_that_draws_randomness_must_declare_the_seed(tmp_path):
    class Sneaky(Double):
        def process(self, rows, ctx):
            ctx.rng(rows[0]["id"])
            yield from super().process(rows, ctx)

    _run(Src, SrcCfg(3), tmp_path)
    with pytest.raises(RuntimeError, match="does not list 'seed' in globals_read"):
        _run(Sneaky, DoubleCfg(), tmp_path)
