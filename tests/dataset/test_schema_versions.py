"""Schema versions: shards and chunk manifests carry one; a reader of version N reads N and N-1 and refuses
anything else with a message naming both versions."""

from __future__ import annotations

import json

import pyarrow as pa
import pyarrow.parquet as pq
import pytest

import schemas
from pipeline.cli import main
from pipeline.config import RunParams
from pipeline.runner import run_stage
from dataset.shards import shard_files, shard_rows
from pipeline.store import ChunkStore

N = schemas.SCHEMA_VERSION


def test_check_version_reads_this_and_the_previous_version_only():
    assert schemas.check_version(N, "x") == N
    assert schemas.check_version(N - 1, "x") == N - 1
    assert schemas.check_version(None, "x") == 1  # written before versions were
    with pytest.raises(schemas.SchemaVersionError, match=rf"x was written with schema version {N + 1}; "
                                                         rf"this code reads versions {N - 1} and {N} \(update"):
        schemas.check_version(N + 1, "x")
    with pytest.raises(schemas.SchemaVersionError, match=rf"version 3; this code reads versions 4 and 5 \(regenerate"):
        schemas.check_version(3, "x", current=5)


def _shard(path, version: int | None, ids=("a", "b")):
    path.parent.mkdir(parents=True, exist_ok=True)
    rows = [{"id": i, "split": "base"} for i in ids]
    table = pa.Table.from_pylist(rows, schema=schemas.SHARD)
    if version is not None:
        table = table.replace_schema_metadata({schemas.VERSION_KEY: str(version).encode()})
    pq.write_table(table, path)
    return path


def test_shard_readers_check_each_files_version(tmp_path, capsys):
    root = tmp_path / "shards"
    _shard(root / "data" / "base-00000-of-00002.parquet", N)
    _shard(root / "data" / "base-00001-of-00002.parquet", None, ids=("c",))  # version 1: rows as in 2
    assert [r["id"] for r in shard_rows(root, ("base",))] == ["a", "b", "c"]
    _shard(root / "data" / "new-00000-of-00001.parquet", N + 1)
    with pytest.raises(schemas.SchemaVersionError, match=rf"new-00000-of-00001.parquet was written with schema "
                                                         rf"version {N + 1}"):
        shard_files(root)
    assert main(["export", "grasp-anything", "--out", str(tmp_path / "out"), "--shards", str(root)]) == 1
    err = capsys.readouterr().err
    assert f"schema version {N + 1}" in err and f"reads versions {N - 1} and {N}" in err


def test_the_old_flat_layout_is_refused_with_what_to_do(tmp_path):
    _shard(tmp_path / "base-00000-of-00001.parquet", None)
    with pytest.raises(schemas.SchemaVersionError, match="layout of schema version 1.*rerun the shard stage"):
        shard_files(tmp_path)


def test_the_shard_stage_writes_the_version(tmp_path):
    from stages.shard import ShardConfig, write_shard

    path = tmp_path / "base-00000-of-00001.parquet"
    write_shard([{name: None for name in schemas.SHARD.names} | {"id": "a", "split": "base", "objects": [], "grasps": []}],
                path, ShardConfig())
    assert pq.read_schema(path).metadata[schemas.VERSION_KEY] == str(N).encode()


def test_a_chunk_of_an_unknown_version_stops_the_next_stage_naming_it(tmp_path):
    from stages.scenes import ScenesConfig, ScenesStage
    from stages.dedup import DedupConfig, DedupStage

    run = RunParams(seed=0, chunk_size=4)
    run_stage(ScenesStage(ScenesConfig(num_scenes=8), run), tmp_path, progress=False)
    store = ChunkStore(tmp_path / "scenes")
    m = store.manifest(1)
    assert m["schema_version"] == N
    store.manifest_path(1).write_text(json.dumps({**m, "schema_version": N + 3}))
    with pytest.raises(schemas.SchemaVersionError, match=rf"dedup: its input .*scenes chunk 1 was written with "
                                                         rf"schema version {N + 3}"):
        run_stage(DedupStage(DedupConfig(), run), tmp_path, progress=False)
    old = {k: v for k, v in m.items() if k != "schema_version"}  # version 1: accepted
    store.manifest_path(1).write_text(json.dumps(old))
    assert run_stage(DedupStage(DedupConfig(), run), tmp_path, progress=False).n_in == 8
