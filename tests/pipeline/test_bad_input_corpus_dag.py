"""The bad-input corpus, the whole small DAG: eight scenes asked of an LLM (the local chat server, replies from
``tests/corpus/replies/``) run through every stage to shards, and ``metrics.json`` must account for each; then
copies of those shards with an older schema version or layout, which export must refuse (see
``tests/bad_input.py``).

    pytest --collect-only -q tests/pipeline/test_bad_input_corpus_dag.py     # the kinds and their count
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

import pyarrow.parquet as pq
import pytest

import schemas
from bad_input import SIZE, Case, Env, kind, reply_text
from chat_server import Answer, ChatServer, good_scene_text
from pipeline.cli import main
from pipeline.runner import make_stage, run_stage
from stages import get_stage


# --- the whole small DAG: scenes from an LLM -> shards -> metrics ----------------------------------------------------
@dataclass
class DagRun:
    root: Path
    metrics: dict


# The LLM's replies, one per sample in request order (concurrency 1, one chunk), then the two repair turns.
DAG_SCRIPT = ["good", "truncated.txt", "name_script_tag.json", "dup", "dup", "surface_off_catalog.json",
              "unknown_object.json", "good", "truncated.txt", "name_script_tag.json"]


@pytest.fixture(scope="module")
def dag(tmp_path_factory) -> DagRun:
    from stages.report import build_metrics

    root = tmp_path_factory.mktemp("dag")
    dup = good_scene_text(11)
    with ChatServer() as srv:
        srv.script = [Answer() if a == "good" else Answer(text=dup if a == "dup" else reply_text(a)) for a in DAG_SCRIPT]
        params = {"seed": 3, "chunk_size": 8,
                  "scenes": {"backend": "openai", "num_scenes": 8,
                             "openai": {"base_url": srv.url, "model": "corpus-model", "api_key_env": None,
                                        "retries": 0, "concurrency": 1}},
                  "render": {"width": SIZE, "height": SIZE}, "grasp": {"backend": "antipodal"},
                  "shard": {"out_dir": str(root / "shards")}}
        for name in ("scenes", "dedup", "render", "ground", "grasp", "filter", "split"):
            run_stage(make_stage(get_stage(name), params), root / "data", progress=False)
        assert len(srv.requests) == 10
    run_stage(make_stage(get_stage("shard"), params), root / "data", progress=False)
    return DagRun(root, build_metrics(root / "data")[0])


def dag_accounting(env: Env) -> None:
    """Eight scenes asked of an LLM: two replies refused (truncated, markup), one a verbatim copy of another
    (near_duplicate), one on a surface the renderer has not (unknown_surface), one of an object it cannot draw
    (nothing_rendered); the three left go on. Every scene ends in a shard or in exactly one ledger."""
    m = env.fixture("dag").metrics
    st = m["stages"]
    assert (st["scenes"]["in"], st["scenes"]["out"], st["scenes"]["reasons"]) == (8, 6, {"markup": 1, "truncated": 1})
    assert (st["dedup"]["in"], st["dedup"]["out"], st["dedup"]["reasons"]) == (6, 5, {"near_duplicate": 1})
    assert (st["render"]["in"], st["render"]["out"]) == (5, 3)
    assert st["render"]["reasons"] == {"nothing_rendered": 1, "unknown_surface": 1}
    assert st["render"]["item_reasons"] == {"no_geometry": 1}
    assert all(s["balanced"] for s in st.values()), {k: (s["in"], s["out"], s["rejected"]) for k, s in st.items()}
    acc = m["accounting"]
    assert acc["scenes"] == 8 and acc["complete"]
    assert acc["in_shards"] + acc["rejected"] == 8
    assert acc["rejected_by_stage"]["scenes"] == 2 and acc["rejected_by_stage"]["dedup"] == 1
    assert acc["rejected_by_stage"]["render"] == 2
    rows = sum(pq.ParquetFile(p).metadata.num_rows for p in (env.fixture("dag").root / "shards").rglob("*-of-*.parquet"))
    assert rows == acc["in_shards"] == st["shard"]["out"]


def _export_error(env: Env, shards: Path) -> str:
    """``python -m pipeline export`` on ``shards``: it must fail (exit code 1); its error message."""
    (env.tmp / "params.yaml").write_text("{}\n")
    capsys = env.fixture("capsys")
    capsys.readouterr()
    rc = main(["--params", str(env.tmp / "params.yaml"), "export", "grasp-anything", "--out", str(env.tmp / "ga"),
               "--shards", str(shards)])
    err = capsys.readouterr().err
    assert rc == 1, err
    assert not (env.tmp / "ga").exists() or not any((env.tmp / "ga").rglob("*.jpg"))  # nothing exported
    return err


def _dag_shards(env: Env) -> tuple[Path, list[Path]]:
    """A copy of the small DAG's shards (``<root>/data/<split>-*.parquet``, the current schema version)."""
    shards = env.tmp / "shards"
    shutil.copytree(env.fixture("dag").root / "shards", shards)
    files = sorted(shards.rglob("*-of-*.parquet"))
    assert files and all(pq.read_schema(f).metadata[schemas.VERSION_KEY] == str(schemas.SCHEMA_VERSION).encode()
                         for f in files)
    return shards, files


def shard_older_schema(env: Env) -> None:
    """A real shard whose metadata says schema version N - 2 (a reader of N reads N and N - 1): export refuses
    it, naming both versions."""
    n = schemas.SCHEMA_VERSION
    shards, files = _dag_shards(env)
    for f in files:
        table = pq.read_table(f)
        pq.write_table(table.replace_schema_metadata({**table.schema.metadata, schemas.VERSION_KEY: str(n - 2).encode()}), f)
    err = _export_error(env, shards)
    assert f"was written with schema version {n - 2}; this code reads versions {n - 1} and {n}" in err, err
    assert "regenerate it" in err


def shard_version_1_layout(env: Env) -> None:
    """The real shards as the writer before schema versions left them: files directly in the shard root, no
    version key. Export refuses them, saying what to do."""
    shards, files = _dag_shards(env)
    for f in files:
        table = pq.read_table(f)
        meta = {k: v for k, v in table.schema.metadata.items() if k != schemas.VERSION_KEY}
        pq.write_table(table.replace_schema_metadata(meta), shards / f.name)
        f.unlink()
    err = _export_error(env, shards)
    assert "layout of schema version 1" in err and "rerun the shard stage" in err, err


NO_SCHEMA_VERSION = pytest.mark.skipif(
    not hasattr(schemas, "SCHEMA_VERSION"),
    reason="schemas has no SCHEMA_VERSION yet (shard schema versions are being added); runs once it lands")


# --- the corpus -------------------------------------------------------------------------------------------------------
CASES = [
    # the whole small DAG, and its shards
    kind(dag_accounting, "dag-llm-replies-to-metrics-accounting"),
    kind(shard_older_schema, "shard-older-schema-version", marks=NO_SCHEMA_VERSION),
    kind(shard_version_1_layout, "shard-schema-version-1-layout", marks=NO_SCHEMA_VERSION),
]


@pytest.mark.parametrize("case", CASES)
def test_bad_input(case: Case, tmp_path: Path, request: pytest.FixtureRequest) -> None:
    case(Env(tmp_path, request))
