"""A corpus of bad inputs, one ``pytest.param`` per kind (issue 9, part 2).

Every kind must end in a clear error (an exception, or an exit code, whose message names the problem) or in a
reasoned reject (a row of the stage's rejects ledger with its reason code), and every stage that ran must
balance (in = out + rejected); where the whole small DAG runs, ``metrics.json``'s accounting
(:func:`stages.report.build_metrics`) must be complete. Each case asserts the specific reason code or message.

Data: ``tests/corpus/replies/`` holds LLM replies, fed through the scenes stage's ``openai`` backend and the
local chat-completions server (``tests/chat_server.py``): each is answered to the first request and to the
repair turn, so the sample is rejected with the reason and both raw replies. Images, masks, grasps,
checkpoints and params files are made at test time in ``tmp_path``; upstream chunks are written by hand with
``ChunkStore(...).write`` as in ``tests/test_bad_data.py``.

    pytest --collect-only -q tests/test_bad_input_corpus.py     # the kinds and their count
"""

from __future__ import annotations

import copy
import re
import shutil
import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
import torch
import yaml
from safetensors.torch import save_file

import schemas
from chat_server import Answer, ChatServer, good_scene_text
from pipeline.cli import main
from pipeline.config import RunParams, build
from domain.images import encode_depth_png, encode_png
from domain.masks import encode_mask
from pipeline.runner import AccountingError, make_stage, run_stage
from pipeline.store import ChunkStore
from stages import get_stage
from stages.filter import FilterConfig, FilterStage
from stages.grasp import GraspConfig, GraspStage, NetParams
from stages.grasp.netspec import NetSpec
from stages.grasp.weights import WeightsError
from stages.ground import GroundConfig, GroundStage
from stages.render import RenderConfig, RenderStage
from stages.scenes import ScenesConfig, ScenesStage
from stages.scenes.llm import RAW_REPLY_CHARS

ROOT = Path(__file__).resolve().parents[1]
REPLIES = Path(__file__).resolve().parent / "corpus" / "replies"
RUN = RunParams(seed=0, chunk_size=8)
SIZE = 64  # every hand-made image is SIZE x SIZE


@dataclass
class Env:
    """What a case gets: its own temp dir, and the test's fixtures on demand."""

    tmp: Path
    request: pytest.FixtureRequest

    def fixture(self, name: str):
        return self.request.getfixturevalue(name)


Case = Callable[[Env], None]


# --- helpers: hand-written upstream chunks, ledgers, balanced runs ----------------------------------------------
def _write(data: Path, stage: str, rows: list[dict], schema: pa.Schema) -> None:
    ChunkStore(data / stage).write(0, pa.Table.from_pylist(rows, schema=schema), schemas.REJECTS.empty_table(),
                                   {"fingerprint": f"hand-{stage}", "n_in": len(rows), "n_out": len(rows), "n_rejected": 0})


def _ledger(data: Path, stage: str) -> list[tuple[str, str | None, str]]:
    """(id, item, reason) of every row of the stage's rejects ledger, sorted."""
    store = ChunkStore(data / stage)
    rows = [r for k in store.chunks() for r in store.read_rejects(k).to_pylist()]
    return sorted(((r["id"], r["item"], r["reason"]) for r in rows), key=lambda t: (t[0], t[1] or "", t[2]))


def _details(data: Path, stage: str) -> dict[tuple[str, str | None, str], str]:
    store = ChunkStore(data / stage)
    return {(r["id"], r["item"], r["reason"]): r["detail"] for k in store.chunks() for r in store.read_rejects(k).to_pylist()}


def _outputs(data: Path, stage: str) -> list[dict]:
    store = ChunkStore(data / stage)
    return [r for k in store.chunks() for r in store.read(k).to_pylist()]


def _run(stage, data: Path, counts: tuple[int, int, int]):
    """Run a stage; check (in, out, rejected) and that in = out + rejected, also in its ledger."""
    s = run_stage(stage, data, progress=False)
    assert (s.n_in, s.n_out, s.n_rejected) == counts
    assert s.n_in == s.n_out + s.n_rejected
    assert s.n_rejected == sum(1 for _, item, _ in _ledger(data, stage.name) if item is None)
    assert len(_outputs(data, stage.name)) == s.n_out
    return s


def _obj(key, name, parts) -> dict:
    return {"key": key, "name": name, "phrase": name, "attributes": [], "material": None, "color": None, "parts": parts}


def _scene(sid: str, objects: list[dict], surface: str | None = "a wooden table") -> dict:
    return {"id": sid, "index": 0, "description": "d", "surface": surface, "objects": objects, "instructions": [],
            "backend": "hand", "model": None, "prompt": None, "nearest_id": None, "nearest_score": None}


KNIFE = ["handle", "blade"]  # the catalog knife's parts (tests/test_bad_data.py reads them from the catalog too)


def _knife_masks() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A 30 x 10 px knife at rows 20-29, columns 10-39: handle (columns 10-24) and blade (25-39)."""
    obj = np.zeros((SIZE, SIZE), bool)
    obj[20:30, 10:40] = True
    handle = obj.copy()
    handle[:, 25:] = False
    return obj, handle, obj & ~handle


def _image(seed: int = 0) -> bytes:
    return encode_png(np.random.default_rng(seed).integers(0, 256, (SIZE, SIZE, 3), dtype=np.uint8))  # not blank


def _render_obj(i: int, mask, parts) -> dict:
    enc = lambda m: m if isinstance(m, dict) else encode_mask(m)  # noqa: E731 - a hand-made RLE passes as is
    return {"object_index": i, "mask": enc(mask),
            "parts": [{"part_index": j, "name": f"p{j}", "mask": enc(p)} for j, p in enumerate(parts)],
            "pose": {"cx": 0.0, "cy": 0.0, "angle_deg": 0.0, "length_px": 1.0, "flip": False, "depth": 0}}


def _render_row(sid: str, objects: list[dict], image: bytes | None = None, width: int = SIZE, height: int = SIZE,
                depth: bytes | None = None) -> dict:
    return {"id": sid, "image": {"bytes": _image() if image is None else image, "path": f"{sid}.png"},
            "depth": None if depth is None else {"bytes": depth, "path": f"{sid}_depth.png"},
            "width": width, "height": height, "objects": objects, "backend": "hand", "model": None, "params": None}


def _good_knife_render(sid: str = "s0", **kw) -> dict:
    obj, handle, blade = _knife_masks()
    return _render_row(sid, [_render_obj(0, obj, [handle, blade])], **kw)


def _ground_part(j: int, m: np.ndarray) -> dict:
    return {"part_index": j, "name": f"p{j}", "mask": encode_mask(m), "bbox": [0.0] * 4, "area": int(m.sum()), "score": 1.0}


def _ground_row(sid: str, obj_mask: np.ndarray, part_masks: list[np.ndarray]) -> dict:
    return {"id": sid, "objects": [{"object_index": 0, "name": "x", "mask": encode_mask(obj_mask), "bbox": [0.0] * 4,
                                    "area": int(obj_mask.sum()), "score": 1.0,
                                    "parts": [_ground_part(j, m) for j, m in enumerate(part_masks)]}],
            "backend": "hand", "model": None}


def _box() -> np.ndarray:
    """The 40 x 40 mask of tests/test_bad_data.py: rows 10-19, columns 5-29 (hull centroid (17, 14.5))."""
    box = np.zeros((40, 40), bool)
    box[10:20, 5:30] = True
    return box


def _grasp(cx, cy, w, h, theta, part: int = 0) -> dict:
    return {"object_index": 0, "part_index": part, "cx": cx, "cy": cy, "w": w, "h": h, "theta": theta,
            "proposal_score": 1.0}


# The one good candidate of the filter cases: it closes vertically through the box's hull centroid, so both
# contacts meet the horizontal edges at right angles (q = 2) and R = 0 + 1e-5: T~ = 2 / 1e-5, positive.
GOOD_GRASP = _grasp(17.0, 14.5, 16.0, 6.0, 90.0)
GOOD_T = 2 / 1e-5


# --- the scenes stage with an LLM: replies from the corpus ------------------------------------------------------
@pytest.fixture(scope="module")
def chat():
    with ChatServer() as srv:
        yield srv


def _llm_config(url: str, num_scenes: int = 1) -> ScenesConfig:
    return build(ScenesConfig, {"backend": "openai", "num_scenes": num_scenes,
                                "openai": {"base_url": url, "model": "corpus-model", "api_key_env": None, "retries": 0,
                                           "concurrency": 1, "timeout_s": 10.0}}, "scenes")


def _reply_text(name: str) -> str:
    if name == "name_10000_chars":  # the placeholder reply with a 10,000-character object name
        return (REPLIES / "name_placeholder.json").read_text().replace("NAME", "knife " * 1666 + "knif")
    return (REPLIES / name).read_text()


def llm_reply(name: str, reason: str, detail: str) -> Case:
    """The reply is sent to the first request and to the repair turn: the sample is rejected with ``reason``
    (its detail containing ``detail`` and both raw replies), and the repair turn named the problem."""

    def case(env: Env) -> None:
        srv, text = env.fixture("chat"), _reply_text(name)
        srv.script = [Answer(text=text, finish="length" if reason == "truncated" else "stop"), Answer(text=text)]
        sent = len(srv.requests)
        s = _run(ScenesStage(_llm_config(srv.url), RunParams(seed=1, chunk_size=4)), env.tmp, (1, 0, 1))
        assert s.reasons == {reason: 1}
        [(sid, item, got)] = _ledger(env.tmp, "scenes")
        assert (item, got) == (None, reason)
        why = _details(env.tmp, "scenes")[(sid, None, reason)]
        assert detail in why and "(after 1 repair)" in why
        assert f"reply 1: {text[:RAW_REPLY_CHARS]!r} | reply 2: {text[:RAW_REPLY_CHARS]!r}" in why
        assert len(srv.requests) - sent == 2  # the first request and one repair turn, no more
        repair = srv.requests[-1]["body"]["messages"]
        assert repair[-2] == {"role": "assistant", "content": text}
        assert f"- {reason}: " in repair[-1]["content"]  # the repair turn told the model what was wrong

    return case


# --- render: hand-written dedup rows ------------------------------------------------------------------------------
def render_case(scenes: list[dict], counts: tuple[int, int, int], ledger: list[tuple], detail: str) -> Case:
    def case(env: Env) -> None:
        _write(env.tmp, "dedup", scenes, schemas.DEDUP)
        _run(RenderStage(RenderConfig(width=SIZE, height=SIZE), RUN), env.tmp, counts)
        assert _ledger(env.tmp, "render") == ledger
        assert any(detail in d for d in _details(env.tmp, "render").values()), _details(env.tmp, "render")

    return case


def render_duplicate_ids(env: Env) -> None:
    knife = _obj("knife", "knife", KNIFE)
    _write(env.tmp, "dedup", [_scene("s0", [knife]), _scene("s0", [knife])], schemas.DEDUP)
    with pytest.raises(AccountingError, match="render: duplicate ids in the input of chunk 0"):
        run_stage(RenderStage(RenderConfig(width=SIZE, height=SIZE), RUN), env.tmp, progress=False)
    assert ChunkStore(env.tmp / "render").chunks() == []  # nothing half-written


def scene_without_objects(env: Env) -> None:
    """The procedural renderer draws an empty table for a scene without objects; the ground stage rejects it."""
    _write(env.tmp, "dedup", [_scene("s0", [])], schemas.DEDUP)
    _run(RenderStage(RenderConfig(width=SIZE, height=SIZE), RUN), env.tmp, (1, 1, 0))
    assert _outputs(env.tmp, "render")[0]["objects"] == []
    _run(GroundStage(GroundConfig(), RUN), env.tmp, (1, 0, 1))
    assert _ledger(env.tmp, "ground") == [("s0", None, "nothing_grounded")]


# --- ground: hand-written render (and dedup) rows -----------------------------------------------------------------
def ground_case(renders: list[dict], counts: tuple[int, int, int], ledger: list[tuple], detail: str,
                scenes: list[dict] | None = None) -> Case:
    def case(env: Env) -> None:
        _write(env.tmp, "render", renders, schemas.RENDER)
        _write(env.tmp, "dedup", scenes or [_scene(r["id"], [_obj("knife", "knife", KNIFE)]) for r in renders],
               schemas.DEDUP)
        _run(GroundStage(GroundConfig(), RUN), env.tmp, counts)
        assert _ledger(env.tmp, "ground") == ledger
        assert any(detail in d for d in _details(env.tmp, "ground").values()), _details(env.tmp, "ground")

    return case


def _png_cut_in_half() -> bytes:
    png = _image()
    return png[: len(png) // 2]


def _full_mask_render() -> dict:
    full = np.ones((SIZE, SIZE), bool)
    left = np.zeros((SIZE, SIZE), bool)
    left[:, : SIZE // 2] = True
    return _render_row("s0", [_render_obj(0, full, [left, full & ~left])])


def _render_with_mask(mask: dict | np.ndarray) -> dict:
    _, handle, blade = _knife_masks()
    return _render_row("s0", [_render_obj(0, mask, [handle, blade])])


def _render_with_parts(n: int) -> dict:
    obj, handle, blade = _knife_masks()
    return _render_row("s0", [_render_obj(0, obj, ([handle, blade] * n)[:n])])


def _small_mask() -> np.ndarray:
    m = np.zeros((SIZE // 2, SIZE // 2), bool)
    m[5:15, 5:25] = True
    return m


# --- grasp: a checkpoint that does not fit the net, a render record with a corrupt depth -------------------------
def _checkpoint(path: Path, mutate=None, metadata="spec") -> Path:
    """Random-weight safetensors of the default NetSpec (grconvnet3, rgb + mask, 16 channels), mutated."""
    spec = NetSpec()
    tensors = {k: v.contiguous() for k, v in spec.build().state_dict().items()}
    if mutate is not None:
        mutate(tensors)
    save_file(tensors, str(path), metadata=spec.to_metadata() if metadata == "spec" else metadata)
    return path


def _grasp_inputs(data: Path, render: dict | None = None) -> None:
    obj, handle, blade = _knife_masks()
    ground = _ground_row("s0", obj, [handle, blade])
    ground["objects"][0]["bbox"] = [10.0, 20.0, 40.0, 30.0]
    _write(data, "ground", [ground], schemas.GROUND)
    _write(data, "render", [render or _good_knife_render()], schemas.RENDER)


def checkpoint_case(make: Callable[[Path], Path], message: str) -> Case:
    """The grasp stage is given the checkpoint: it stops at start with a WeightsError naming the problem and
    writes no chunk."""

    def case(env: Env) -> None:
        path = make(env.tmp / "net.safetensors")
        _grasp_inputs(env.tmp)
        stage = GraspStage(GraspConfig(backend="grconvnet", net=NetParams(weights=str(path))), RUN)
        with pytest.raises(WeightsError, match=re.escape(message)):
            run_stage(stage, env.tmp, progress=False)
        assert ChunkStore(env.tmp / "grasp").chunks() == []

    return case


def _wrong_shape(t):
    t["conv1.weight"] = torch.zeros(16, 3, 9, 9)


def _missing_tensor(t):
    del t["conv1.weight"]


def _nan_weights(t):
    t["conv1.weight"] = torch.full_like(t["conv1.weight"], float("nan"))


def _truncated_checkpoint(path: Path) -> Path:
    _checkpoint(path)
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    return path


def _random_bytes_checkpoint(path: Path) -> Path:
    path.write_bytes(np.random.default_rng(0).integers(0, 256, 4096, dtype=np.uint8).tobytes())
    return path


def grasp_corrupt_depth(env: Env) -> None:
    """A render record whose depth PNG is broken, given straight to the grasp stage (the ground stage rejects
    it first in a real run): a reject, not a traceback from the PNG decoder."""
    path = _checkpoint(env.tmp / "net.safetensors")
    _grasp_inputs(env.tmp, _good_knife_render(depth=b"\x89PNG\r\n\x1a\n" + b"\0" * 40))
    stage = GraspStage(GraspConfig(backend="grconvnet", net=NetParams(weights=str(path))), RUN)
    _run(stage, env.tmp, (1, 0, 1))
    assert _ledger(env.tmp, "grasp") == [("s0", None, "corrupt_image")]
    assert "depth bytes could not be decoded" in _details(env.tmp, "grasp")[("s0", None, "corrupt_image")]


# --- filter: hand-written ground and grasp rows -------------------------------------------------------------------
def filter_case(grasps: list[dict], counts: tuple[int, int, int], ledger: list[tuple], detail: str,
                ground: dict | None = None, scored: list[float] | None = None) -> Case:
    """``scored``: the T~ of the grasps that must come out (in order)."""

    def case(env: Env) -> None:
        _write(env.tmp, "ground", [ground or _ground_row("s0", _box(), [_box()])], schemas.GROUND)
        _write(env.tmp, "grasp", [{"id": "s0", "grasps": grasps, "backend": "hand", "model": None}], schemas.GRASP)
        _run(FilterStage(FilterConfig(), RUN), env.tmp, counts)
        assert _ledger(env.tmp, "filter") == ledger
        assert any(detail in d for d in _details(env.tmp, "filter").values()), _details(env.tmp, "filter")
        out = _outputs(env.tmp, "filter")
        got = [g["torque"] for row in out for g in row["grasps"]]
        assert got == (scored or [])
        assert all(np.isfinite(v) for row in out for g in row["grasps"] for v in (g["cx"], g["cy"], g["w"], g["h"], g["theta"]))

    return case


def filter_without_ground_record(env: Env) -> None:
    _write(env.tmp, "ground", [_ground_row("other", _box(), [_box()])], schemas.GROUND)
    _write(env.tmp, "grasp", [{"id": "s0", "grasps": [GOOD_GRASP], "backend": "hand", "model": None}], schemas.GRASP)
    with pytest.raises(AccountingError, match="filter: sample s0 missing from ground chunk 0"):
        run_stage(FilterStage(FilterConfig(), RUN), env.tmp, progress=False)
    assert ChunkStore(env.tmp / "filter").chunks() == []


def _mismatched_ground() -> dict:
    row = _ground_row("s0", _box(), [_box()])
    row["objects"][0]["mask"] = encode_mask(np.ones((20, 20), bool))  # the part mask stays 40 x 40
    return row


# --- params: python -m pipeline check ------------------------------------------------------------------------------
def _deep_merge(base: dict, over: dict) -> dict:
    out = copy.deepcopy(base)
    for k, v in over.items():
        out[k] = _deep_merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def _check(env: Env, params: dict | str) -> tuple[int, str]:
    path = env.tmp / "params.yaml"
    path.write_text(params if isinstance(params, str) else yaml.safe_dump(params))
    capsys = env.fixture("capsys")
    capsys.readouterr()
    rc = main(["--params", str(path), "check"])
    return rc, capsys.readouterr().err


def params_case(overlay: dict | str, message: str) -> Case:
    """``python -m pipeline check`` on the defaults (which pass) with ``overlay``: exit code 2, an error naming
    the key. A str overlay is the whole params file."""

    def case(env: Env) -> None:
        assert _check(env, {}) == (0, "")  # the defaults pass, so the overlay is what fails
        rc, err = _check(env, overlay if isinstance(overlay, str) else _deep_merge({}, overlay))
        assert rc == 2, err
        assert err.startswith("error: ") and message in err, err

    return case


def params_subprocess(env: Env) -> None:
    """The real command line: ``python -m pipeline --params F check`` exits 2 naming the key."""
    path = env.tmp / "params.yaml"
    path.write_text(yaml.safe_dump({"seed": 3, "rendr": {"width": 64}}))
    proc = subprocess.run([sys.executable, "-m", "pipeline", "--params", str(path), "check"], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert "unknown top-level key 'rendr'" in proc.stderr and "Traceback" not in proc.stderr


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
        srv.script = [Answer() if a == "good" else Answer(text=dup if a == "dup" else _reply_text(a)) for a in DAG_SCRIPT]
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
def _p(case: Case, id: str, marks=()):
    return pytest.param(case, id=id, marks=marks)


_NAN, _INF = float("nan"), float("inf")
_ZERO = np.zeros((SIZE, SIZE), bool)
_OBJ, _HANDLE, _BLADE = _knife_masks()

CASES = [
    # LLM replies, through the openai backend and the chat server, to a reject in the scenes ledger
    _p(llm_reply("truncated.txt", "truncated", "never closes"), "llm-reply-truncated-json"),
    _p(llm_reply("malformed.json", "bad_json", "invalid JSON at character"), "llm-reply-malformed-json"),
    _p(llm_reply("not_an_object.json", "not_object", "a JSON list"), "llm-reply-json-list-not-object"),
    _p(llm_reply("two_objects.txt", "multiple_objects", "a second JSON object"), "llm-reply-two-json-objects"),
    _p(llm_reply("whitespace_only.txt", "empty", "the reply is empty"), "llm-reply-whitespace-only"),
    _p(llm_reply("name_path_traversal.json", "bad_name", "'../../etc/passwd' is not a plain noun"), "name-path-traversal"),
    _p(llm_reply("name_control_chars.json", "control_chars", "U+0007, U+001B"), "name-control-chars"),
    _p(llm_reply("name_zero_width.json", "control_chars", "U+200B"), "name-zero-width-char"),
    _p(llm_reply("name_script_tag.json", "markup", "markup '<script>'"), "name-script-tag"),
    _p(llm_reply("name_10000_chars", "schema", "at objects[0].name: 'knife knife"), "name-10000-chars"),
    _p(llm_reply("part_is_other_object.json", "part_names_object", "'knife' of 'mug' is the name of another object"),
       "name-of-another-object-as-part"),
    _p(llm_reply("object_name_repeated.json", "duplicate_object", "objects[1] 'knife' repeats objects[0]"),
       "name-of-another-object-repeated"),
    _p(llm_reply("instruction_names_other.json", "instruction_names_other", "names 'knife', but its object_index 1"),
       "instruction-names-another-object"),
    _p(llm_reply("parts_empty.json", "schema", "at objects[0].parts: [] should be non-empty"), "llm-part-list-empty"),
    _p(llm_reply("parts_repeated.json", "duplicate_part", "'handle' is listed twice"), "llm-part-list-repeated"),
    # render
    _p(render_case([_scene("s0", [_obj("flux_capacitor", "flux capacitor", ["housing"])]),
                    _scene("s1", [_obj("../../etc/passwd", "passwd", ["root"])])], (2, 0, 2),
                   [("s0", None, "nothing_rendered"), ("s0", "obj0", "no_geometry"),
                    ("s1", None, "nothing_rendered"), ("s1", "obj0", "no_geometry")],
                   "catalog has no object '../../etc/passwd'"), "render-unknown-object"),
    _p(render_case([_scene("s0", [_obj("knife", "knife", [])])], (1, 0, 1),
                   [("s0", None, "nothing_rendered"), ("s0", "obj0", "part_mismatch")],
                   "parts [] != catalog parts ['handle', 'blade']"), "render-part-list-empty"),
    _p(render_case([_scene("s0", [_obj("knife", "knife", ["handle", "blade", "handle"])])], (1, 0, 1),
                   [("s0", None, "nothing_rendered"), ("s0", "obj0", "part_mismatch")],
                   "parts ['handle', 'blade', 'handle'] != catalog parts"), "render-part-list-repeated"),
    _p(render_case([_scene("s0", [_obj("knife", "knife", KNIFE)], surface="the surface of the moon"),
                    _scene("s1", [_obj("knife", "knife", KNIFE)], surface=None),
                    _scene("s2", [_obj("knife", "knife", KNIFE)])], (3, 1, 2),
                   [("s0", None, "unknown_surface"), ("s1", None, "unknown_surface")],
                   "no surface 'the surface of the moon'"), "render-unknown-surface"),
    _p(render_duplicate_ids, "duplicate-ids"),
    _p(scene_without_objects, "scene-without-objects"),
    # ground: images
    _p(ground_case([_good_knife_render(image=_png_cut_in_half())], (1, 0, 1), [("s0", None, "corrupt_image")],
                   "s0.png: image bytes could not be decoded"), "png-cut-in-half"),
    _p(ground_case([_good_knife_render(image=np.random.default_rng(1).integers(0, 256, 3000, dtype=np.uint8).tobytes())],
                   (1, 0, 1), [("s0", None, "corrupt_image")], "image bytes could not be decoded"), "image-random-bytes"),
    _p(ground_case([_good_knife_render(width=SIZE - 16), _good_knife_render("s1")], (2, 1, 1),
                   [("s0", None, "corrupt_image")], "image is 64x64, record says 48x64"), "image-wrong-size"),
    _p(ground_case([_good_knife_render(image=encode_png(np.zeros((SIZE, SIZE, 3), np.uint8)))], (1, 0, 1),
                   [("s0", None, "blank_image")], "grey-level std 0.00 < 4.0"), "image-blank"),
    _p(ground_case([_good_knife_render(depth=b"\x89PNG\r\n\x1a\n" + b"\0" * 40)], (1, 0, 1),
                   [("s0", None, "corrupt_image")], "s0_depth.png: depth bytes could not be decoded"), "depth-png-corrupt"),
    _p(ground_case([_good_knife_render(depth=encode_depth_png(np.full((SIZE // 2, SIZE), 700.0)))], (1, 0, 1),
                   [("s0", None, "corrupt_image")], "depth is 64x32, image 64x64"), "depth-wrong-size"),
    # ground: masks
    _p(ground_case([_render_row("s0", [_render_obj(0, _ZERO, [_ZERO, _ZERO])])], (1, 0, 1),
                   [("s0", None, "nothing_grounded"), ("s0", "obj0", "object_too_small")], "knife: 0 px < 64"),
       "mask-all-zero"),
    # the full 64 x 64 mask's long side is 63 + 1 = 64 px; the knife's longest catalog length, 190 px at 416 px,
    # is 29.2 px at 64 px, and 1.6 x 29.2 = 46.8
    _p(ground_case([_full_mask_render()], (1, 0, 1), [("s0", None, "nothing_grounded"), ("s0", "obj0", "implausible_size")],
                   "mask long side 64 px > 47"), "mask-full"),
    _p(ground_case([_render_with_mask(_small_mask())], (1, 0, 1),
                   [("s0", None, "nothing_grounded"), ("s0", "obj0", "corrupt_mask")], "knife: mask is 32x32, the image 64x64"),
       "mask-wrong-size"),
    _p(ground_case([_render_with_mask({"size": [SIZE, SIZE], "counts": "garbage!!"})], (1, 0, 1),
                   [("s0", None, "nothing_grounded"), ("s0", "obj0", "corrupt_mask")], "knife: mask does not decode"),
       "mask-rle-garbage"),
    # pycocotools decodes empty counts into uninitialised memory (a different mask each time): caught by re-encoding
    _p(ground_case([_render_with_mask({"size": [SIZE, SIZE], "counts": ""})], (1, 0, 1),
                   [("s0", None, "nothing_grounded"), ("s0", "obj0", "corrupt_mask")],
                   "knife: mask: its RLE counts do not describe a 64x64 mask"), "mask-rle-truncated"),
    _p(ground_case([_render_with_parts(3)], (1, 0, 1), [("s0", None, "nothing_grounded"), ("s0", "obj0", "corrupt_mask")],
                   "knife: 3 part masks for the scene's 2 parts"), "render-parts-disagree-with-scene"),
    # grasp: checkpoints whose tensors do not match the net's spec
    _p(checkpoint_case(lambda p: _checkpoint(p, _wrong_shape),
                       "tensor 'conv1.weight' has shape (16, 3, 9, 9), but the grconvnet3 net of its spec expects (16, 4, 9, 9)"),
       "checkpoint-wrong-shape"),
    _p(checkpoint_case(lambda p: _checkpoint(p, metadata=NetSpec(channel_size=8).to_metadata()),
                       "tensor 'conv1.weight' has shape (16, 4, 9, 9), but the grconvnet3 net of its spec expects (8, 4, 9, 9)"),
       "checkpoint-spec-disagrees-with-tensors"),
    _p(checkpoint_case(lambda p: _checkpoint(p, _missing_tensor), "missing ['conv1.weight']"), "checkpoint-missing-tensor"),
    _p(checkpoint_case(lambda p: _checkpoint(p, metadata=None), "the weights carry no graspgen.netspec metadata"),
       "checkpoint-without-netspec"),
    _p(checkpoint_case(lambda p: _checkpoint(p, metadata={"graspgen.netspec": "{arch: grconvnet3"}),
                       "its graspgen.netspec metadata is not valid JSON"), "checkpoint-netspec-not-json"),
    _p(checkpoint_case(_truncated_checkpoint, "is not a readable safetensors file"), "checkpoint-truncated"),
    _p(checkpoint_case(_random_bytes_checkpoint, "is not a safetensors file (the grasp stage reads safetensors only)"),
       "checkpoint-random-bytes"),
    _p(checkpoint_case(lambda p: _checkpoint(p, _nan_weights), "tensor 'conv1.weight' holds NaN or infinite values"),
       "checkpoint-nan-weights"),
    _p(grasp_corrupt_depth, "grasp-render-depth-corrupt"),
    # filter: NaN and infinite grasps, and grasps that do not fit the masks
    _p(filter_case([_grasp(_NAN, 14.5, 16, 6, 90), _grasp(17, _NAN, 16, 6, 90), _grasp(17, 14.5, _NAN, 6, 90),
                    _grasp(17, 14.5, 16, _NAN, 90), _grasp(17, 14.5, 16, 6, _NAN), GOOD_GRASP], (1, 1, 0),
                   [("s0", "obj0/part0", "bad_grasp")],
                   "5 candidate(s) are not finite rectangles with w, h >= 0: grasp 0 cx=nan, grasp 1 cy=nan, grasp 2 w=nan, "
                   "grasp 3 h=nan, grasp 4 theta=nan", scored=[GOOD_T]), "grasp-nan"),
    _p(filter_case([_grasp(_INF, 14.5, 16, 6, 90), _grasp(17, -_INF, 16, 6, 90), _grasp(17, 14.5, _INF, 6, 90),
                    _grasp(17, 14.5, 16, _INF, 90), _grasp(17, 14.5, 16, 6, -_INF), GOOD_GRASP], (1, 1, 0),
                   [("s0", "obj0/part0", "bad_grasp")],
                   "grasp 0 cx=inf, grasp 1 cy=-inf, grasp 2 w=inf, grasp 3 h=inf, grasp 4 theta=-inf", scored=[GOOD_T]),
       "grasp-inf"),
    _p(filter_case([_grasp(17, 14.5, -16, 6, 90), _grasp(17, 14.5, 16, -6, 90)], (1, 0, 1),
                   [("s0", None, "no_grasps"), ("s0", "obj0/part0", "bad_grasp")], "grasp 0 w=-16.0 < 0, grasp 1 h=-6.0 < 0"),
       "grasp-negative-size"),
    _p(filter_case([_grasp(17, 14.5, 16, 6, 90, part=3), _grasp(17, 12, 16, 6, 90, part=3), GOOD_GRASP], (1, 1, 0),
                   [("s0", "obj0/part3", "unknown_part")],
                   "2 candidate(s) on obj0/part3, which has no mask in the ground record", scored=[GOOD_T]),
       "grasp-on-unknown-part"),
    _p(filter_case([GOOD_GRASP], (1, 0, 1), [("s0", None, "corrupt_mask")], "the record's masks differ in size",
                   ground=_mismatched_ground()), "ground-masks-of-different-sizes"),
    _p(filter_case([GOOD_GRASP], (1, 0, 1), [("s0", None, "no_grasps"), ("s0", "obj0/part0", "unscorable_mask")],
                   "empty mask: no object pixels", ground=_ground_row("s0", _box(), [np.zeros((40, 40), bool)])),
       "part-mask-all-zero-at-filter"),
    _p(filter_without_ground_record, "grasp-without-ground-record"),
    # params: an unknown key and an out-of-range value for every section, and the globals
    _p(params_case({"scenes": {"num_scene": 3}}, "scenes.num_scene: unknown key"), "params-scenes-unknown-key"),
    _p(params_case({"scenes": {"num_scenes": 0}}, "scenes.num_scenes: must be in [1, 1e8], got 0"), "params-scenes-out-of-range"),
    _p(params_case({"dedup": {"treshold": 0.5}}, "dedup.treshold: unknown key"), "params-dedup-unknown-key"),
    _p(params_case({"dedup": {"threshold": 1.5}}, "dedup.threshold: must be in (0, 1], got 1.5"), "params-dedup-out-of-range"),
    _p(params_case({"render": {"widht": 64}}, "render.widht: unknown key"), "params-render-unknown-key"),
    _p(params_case({"render": {"width": 16}}, "render.width: must be in [32, 4096], got 16"), "params-render-out-of-range"),
    _p(params_case({"ground": {"min_obj_area": 3}}, "ground.min_obj_area: unknown key"), "params-ground-unknown-key"),
    _p(params_case({"ground": {"min_object_area": 0}}, "ground.min_object_area: must be >= 1, got 0"),
       "params-ground-out-of-range"),
    _p(params_case({"grasp": {"net": {"per_parts": 3}}}, "grasp.net.per_parts: unknown key"), "params-grasp-unknown-key"),
    _p(params_case({"grasp": {"net": {"per_part": 0}}}, "grasp.net.per_part: must be in [1, 1000], got 0"),
       "params-grasp-out-of-range"),
    _p(params_case({"filter": {"clena": True}}, "filter.clena: unknown key"), "params-filter-unknown-key"),
    _p(params_case({"filter": {"max_jaw_overlap": 1.0}}, "filter.max_jaw_overlap: must be in [0, 1), got 1.0"),
       "params-filter-out-of-range"),
    _p(params_case({"split": {"base_frac": 0.5}}, "split.base_frac: unknown key"), "params-split-unknown-key"),
    _p(params_case({"split": {"base_fraction": 1.0}}, "split.base_fraction: must be in (0, 1), got 1.0"),
       "params-split-out-of-range"),
    _p(params_case({"shard": {"max_row": 3}}, "shard.max_row: unknown key"), "params-shard-unknown-key"),
    _p(params_case({"shard": {"max_rows": 0}}, "shard.max_rows: must be >= 1, got 0"), "params-shard-out-of-range"),
    _p(params_case({"evaluate": {"baseline": True}}, "evaluate.baseline: unknown key"), "params-evaluate-unknown-key"),
    _p(params_case({"evaluate": {"teacher_per_part": [0]}}, "evaluate.teacher_per_part: needs one or more values in [1, 1000]"),
       "params-evaluate-out-of-range"),
    _p(params_case({"evaluate": {"max_images": 0}}, "evaluate.max_images: must be >= 1 (or null for all), got 0"),
       "params-evaluate-max-images"),
    _p(params_case({"report": {"metric": "m.json"}}, "report.metric: unknown key"), "params-report-unknown-key"),
    _p(params_case({"report": {"metrics": ""}}, "report.metrics: must be a file path, got ''"),
       "params-report-out-of-range"),
    _p(params_case({"executor": {"wokers": 2}}, "executor.wokers: unknown key"), "params-executor-unknown-key"),
    _p(params_case({"executor": {"ray": {"num_cpus": 0}}}, "executor.ray.num_cpus: must be > 0, got 0"),
       "params-executor-out-of-range"),
    _p(params_case({"report": {"metrics": 5}}, "report.metrics: expected a string, got 5"), "params-report-wrong-type"),
    _p(params_case({"train_grasp": {"step": 3}}, "train_grasp.step: unknown key"), "params-train-grasp-unknown-key"),
    _p(params_case({"train_grasp": {"lr": 0.0}}, "train_grasp.lr: must be > 0"), "params-train-grasp-out-of-range"),
    _p(params_case({"seed": -1}, "seed: must be >= 0, got -1"), "params-seed-out-of-range"),
    _p(params_case({"seed": "abc"}, "seed: expected an integer, got 'abc'"), "params-seed-wrong-type"),
    _p(params_case({"chunk_size": 0}, "chunk_size: must be in [1, 100000], got 0"), "params-chunk-size-out-of-range"),
    _p(params_case({"rendr": {"width": 64}}, "unknown top-level key 'rendr'"), "params-unknown-section"),
    _p(params_case({"filter": [1, 2]}, "filter: must be a mapping, got list"), "params-section-not-a-mapping"),
    _p(params_case({"ground": {"sam": {"mask_threshold": _NAN}}}, "ground.sam.mask_threshold: expected a finite number, got nan"),
       "params-nan"),
    _p(params_case({"scenes": {"openai": {"timeout_s": _INF}}}, "scenes.openai.timeout_s: expected a finite number, got inf"),
       "params-inf"),
    _p(params_case("seed: [1\nchunk_size: 8\n", "not valid YAML"), "params-invalid-yaml"),
    _p(params_subprocess, "params-check-command-line"),
    # the whole small DAG, and its shards
    _p(dag_accounting, "dag-llm-replies-to-metrics-accounting"),
    _p(shard_older_schema, "shard-older-schema-version", marks=NO_SCHEMA_VERSION),
    _p(shard_version_1_layout, "shard-schema-version-1-layout", marks=NO_SCHEMA_VERSION),
]


@pytest.mark.parametrize("case", CASES)
def test_bad_input(case: Case, tmp_path: Path, request: pytest.FixtureRequest) -> None:
    case(Env(tmp_path, request))
