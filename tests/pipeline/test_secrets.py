"""Secrets stay secret, and pickles stay shut.

- An API key planted in the variable named by ``scenes.openai.api_key_env`` reaches the server (in the
  ``Authorization`` header) and nothing else: after a whole DAG whose scenes come from the ``openai`` backend
  (with a 500 then a success, unusable replies, a refused request whose error body repeats the key), the
  report and an export, and after a run stopped by a 401 whose body repeats the key, no file written and no
  byte printed holds the key, raw or base64-encoded (Parquet files are decoded too: their columns are
  compressed, so a key in a rejects ledger would not show in the raw bytes).
- ``python -m pipeline convert-weights IN OUT`` refuses every pickle without ``--trust-pickle``, and with it
  refuses any pickle that names a global outside the GR-ConvNet allow-list, naming that global, before
  anything runs (tests/graspnet/test_weights.py covers the unpickler in-process; these go through the command line).
"""

from __future__ import annotations

import base64
import io
import json
import os
import pickle
import secrets
import struct
import subprocess
import sys
import urllib.parse
import zipfile
from pathlib import Path

import pyarrow.parquet as pq
import pytest
import torch

from chat_server import Answer, ChatServer
from pipeline.cli import main

ROOT = Path(__file__).resolve().parents[2]
ENV = "GRASPGEN_SECRETS_TEST_KEY"
KEY = "sk-live-" + secrets.token_hex(20)  # random per session: found only if it leaked from this run


# --- scanning for the key ----------------------------------------------------------------------------------

def needles(key: str) -> dict[str, bytes]:
    """The key as it could appear in a file: raw, URL-encoded, and base64 (standard and URL-safe) at each of
    the three alignments it can have inside a longer encoded string (the part of the encoding that depends
    on the key's bytes only)."""
    raw = key.encode()
    out = {"raw": raw, "url-encoded": urllib.parse.quote(key).encode()}
    for shift in range(3):
        for name, enc in (("base64", base64.b64encode), ("base64-url", base64.urlsafe_b64encode)):
            e = enc(b"\0" * shift + raw)
            start = 4 if shift else 0  # the first quantum mixes in the preceding bytes
            usable = (len(raw) + shift) // 3 * 4  # complete quanta; a partial last one mixes in what follows
            out[f"{name}+{shift}"] = e[start:usable]
    return out


NEEDLES = needles(KEY)


def hits(data: bytes) -> list[str]:
    return [name for name, n in NEEDLES.items() if n in data]


def _decoded(path: Path) -> list[tuple[str, bytes]]:
    """Decoded views of a file whose format compresses its content (Parquet columns, zip members)."""
    views = []
    if path.suffix == ".parquet":
        try:
            table = pq.read_table(path)
        except Exception:  # noqa: BLE001 - not readable as Parquet: the raw bytes are scanned anyway
            return views
        views.append(("parquet values", json.dumps(table.to_pylist(), default=repr).encode()))
        for col in table.column_names:  # binary columns as they are
            if str(table.schema.field(col).type) in ("binary", "large_binary"):
                views += [(f"parquet {col}", v) for v in table.column(col).to_pylist() if v]
    if zipfile.is_zipfile(path):
        with zipfile.ZipFile(path) as z:
            views += [(f"zip {n}", z.read(n)) for n in z.namelist()]
    return views


def scan_tree(root: Path) -> dict[str, list[str]]:
    found = {}
    files = [p for p in root.rglob("*") if p.is_file()]
    assert files, f"nothing under {root}"
    for p in files:
        data = p.read_bytes()
        where = [f"bytes: {h}" for h in hits(data)]
        for view, blob in _decoded(p):
            where += [f"{view}: {h}" for h in hits(blob)]
        if where:
            found[str(p.relative_to(root))] = where
    return found


def test_the_scanner_finds_the_key_in_every_form_it_looks_for(tmp_path):
    # a key in a compressed Parquet column, base64 at each alignment, URL-encoded: all found; a near miss not
    import pyarrow as pa

    pq.write_table(pa.table({"detail": [f"oops {KEY} here " * 20]}), tmp_path / "a.parquet", compression="zstd")
    rng = secrets.SystemRandom()
    for i in range(12):  # any prefix length and surroundings, both alphabets
        enc = base64.b64encode if i % 2 else base64.urlsafe_b64encode
        blob = secrets.token_bytes(rng.randrange(40)) + KEY.encode() + secrets.token_bytes(rng.randrange(5))
        (tmp_path / f"b{i}.txt").write_bytes(b"data:" + enc(blob) + b"==")
    (tmp_path / "c.txt").write_text(urllib.parse.quote(f"key={KEY}&x", safe=""))
    (tmp_path / "d.txt").write_text(KEY[:-1] + "Z")
    found = scan_tree(tmp_path)
    assert "a.parquet" in found and any("parquet values" in h for h in found["a.parquet"])
    assert {f"b{i}.txt" for i in range(12)} <= set(found)
    assert "c.txt" in found and "d.txt" not in found


# --- the key through a whole DAG ---------------------------------------------------------------------------

def _params(root: Path, url: str, chunk_size: int = 4, **openai) -> Path:
    o = {"base_url": url, "model": "test-model", "api_key_env": ENV, "retries": 2, "backoff_s": 0.0,
         "max_backoff_s": 0.01, "timeout_s": 5.0, "concurrency": 1, **openai}
    p = root / "params.yaml"
    p.write_text(
        f"seed: 3\nchunk_size: {chunk_size}\nscenes:\n  backend: openai\n  num_scenes: 8\n  openai: {json.dumps(o)}\n"
        "render:\n  width: 96\n  height: 96\n"
        f"shard:\n  out_dir: {root / 'shards'}\n  max_rows: 4\n"
        f"evaluate:\n  shards: {root / 'shards'}\n"
        f"report:\n  metrics: {root / 'metrics.json'}\n  summary: {root / 'summary.json'}\n  timings: {root / 'timings.json'}\n")
    return p


@pytest.mark.slow
def test_the_key_reaches_the_server_and_nothing_else(tmp_path, monkeypatch, capfd):
    from stages import ORDER

    monkeypatch.setenv(ENV, KEY)
    monkeypatch.chdir(tmp_path)  # anything written to a relative default path lands here, and is scanned
    data = tmp_path / "data"
    with ChatServer(api_key=KEY) as srv:
        params = _params(tmp_path, srv.url, chunk_size=8)
        # one chunk, one request at a time: arrival order = the order below (first requests, then repair turns)
        srv.script = [Answer(500, echo_auth=True), Answer(),  # sample 0: a 500 naming the key, then a scene
                      Answer(text="{not json"),  # sample 1: unusable (repaired below)
                      Answer(400, echo_auth=True),  # sample 2: refused, the error body repeats the key
                      Answer(text='{"description": "A mug."}'),  # sample 3: unusable ...
                      Answer(), Answer(), Answer(), Answer(),  # samples 4-7
                      Answer(),  # sample 1's repair turn: a scene
                      Answer(text="still not a scene")]  # sample 3's repair turn: rejected with its raw reply
        for stage in ORDER:
            assert main(["--params", str(params), "run", stage, "--data", str(data), "--no-progress"]) == 0, stage
        export = tmp_path / "export"
        assert main(["--params", str(params), "export", "grasp-anything", "--out", str(export)]) == 0
    # the key was in play: sent with every request, and repeated by the server in two error bodies
    assert srv.requests and all(r["headers"].get("Authorization") == f"Bearer {KEY}" for r in srv.requests)
    assert srv.unauthorized == 0 and len(srv.requests) == 8 + 1 + 2  # one retry, two repair turns
    rejects = [r for p in sorted((data / "scenes").glob("chunk-*.rejects.parquet"))
               for r in pq.read_table(p).to_pylist()]
    reasons = sorted(r["reason"] for r in rejects)
    assert "request_refused" in reasons and len(reasons) == 2, reasons
    refused = next(r for r in rejects if r["reason"] == "request_refused")
    assert "HTTP 400" in refused["detail"] and "***" in refused["detail"]  # the key blanked, the message kept
    assert list((data / "scenes" / "requests").rglob("*.json"))  # the request cache was written (and scanned)
    assert (tmp_path / "metrics.json").is_file() and any(export.rglob("*.pt"))
    out, err = capfd.readouterr()
    assert "scenes: 8 in" in out
    assert not hits((out + err).encode()), "the key was printed"
    assert scan_tree(tmp_path) == {}


def test_a_401_that_repeats_the_key_stops_the_run_without_writing_or_printing_it(tmp_path):
    env = {**os.environ, ENV: KEY, "OMP_NUM_THREADS": "1", "PYTHONPATH": str(ROOT)}
    with ChatServer(api_key="sk-the-right-one") as srv:
        params = _params(tmp_path, srv.url, concurrency=2)
        r = subprocess.run([sys.executable, "-m", "pipeline", "--params", str(params), "run", "scenes", "--data",
                            str(tmp_path / "data"), "--no-progress"], cwd=tmp_path, env=env, capture_output=True,
                           timeout=300)
    assert r.returncode != 0
    err = r.stderr.decode()
    assert "HTTP 401" in err and "api_key_env" in err and "Incorrect API key" in err, err[-2000:]
    assert srv.unauthorized >= 1 and srv.requests[0]["headers"]["Authorization"] == f"Bearer {KEY}"
    assert not hits(r.stdout + r.stderr), "the key was printed"
    assert scan_tree(tmp_path) == {}


def test_a_reply_that_repeats_the_key_is_not_written(tmp_path, monkeypatch):
    from pipeline.config import RunParams, build
    from pipeline.runner import run_stage
    from stages.scenes import ScenesConfig, ScenesStage

    monkeypatch.setenv(ENV, KEY)
    with ChatServer(api_key=KEY) as srv:
        srv.script = [Answer(echo_auth=True), Answer(echo_auth=True)]
        cfg = build(ScenesConfig, {"backend": "openai", "num_scenes": 2, "openai": {
            "base_url": srv.url, "model": "test-model", "api_key_env": ENV, "concurrency": 1}}, "scenes")
        run_stage(ScenesStage(cfg, RunParams(seed=1, chunk_size=2)), data_dir=tmp_path, progress=False)
    assert scan_tree(tmp_path) == {}


# --- pickles through convert-weights -------------------------------------------------------------------------

def _legacy(payload: bytes) -> bytes:
    """A legacy-format torch file (the GR-ConvNet release's) whose object pickle is ``payload``."""
    ser = torch.serialization
    return (b"".join(pickle.dumps(x, protocol=2) for x in (
        ser.MAGIC_NUMBER, ser.PROTOCOL_VERSION, {"protocol_version": ser.PROTOCOL_VERSION, "little_endian": True}))
        + payload)


def _reduce(module: str, name: str, arg, protocol: int) -> bytes:
    """A pickle that calls ``module.name(arg)`` when loaded: GLOBAL (protocol 2) or STACK_GLOBAL (4)."""
    a = arg if isinstance(arg, bytes) else str(arg).encode()
    op_arg = (b"C" + bytes([len(a)]) + a) if isinstance(arg, bytes) and len(a) < 256 else (
        (b"B" if isinstance(arg, bytes) else b"X") + struct.pack("<I", len(a)) + a)
    if protocol == 2:
        head = b"\x80\x02c" + f"{module}\n{name}\n".encode()
    else:
        m, n = module.encode(), name.encode()
        head = b"\x80\x04\x8c" + bytes([len(m)]) + m + b"\x8c" + bytes([len(n)]) + n + b"\x93"
    return head + op_arg + b"\x85R."


def _nested_evil(marker: Path) -> bytes:
    """torch.save bytes whose load (weights_only=False) would run os.system: the argument of
    ``torch.storage._load_from_bytes``, which calls torch.load on it."""

    class P:
        def __reduce__(self):
            return os.system, (f"touch {marker}",)

    buf = io.BytesIO()
    torch.save(P(), buf)
    return buf.getvalue()


def _hostile(marker: Path) -> list[tuple[str, str, object]]:
    m = str(marker)
    return [
        ("posix", "system", f"touch {m}"),
        ("subprocess", "getoutput", f"touch {m}"),
        ("builtins", "exec", f"open({m!r}, 'w').close()"),
        ("runpy", "run_path", m),
        ("importlib", "import_module", "antigravity"),
        ("pickle", "loads", _reduce("posix", "system", f"touch {m}", 2)),  # a pickle inside the pickle
        ("torch.storage", "_load_from_bytes", _nested_evil(marker)),
        ("torch.serialization", "load", m),
        ("torch._utils", "_rebuild_tensor", m),  # an allowed module, a name off the list
        ("collections", "namedtuple", "X"),
        ("inference.models.grconvnet3", "os", "x"),  # an allowed module path of the release
    ]


@pytest.mark.filterwarnings("ignore:Detected pickle protocol 4")  # torch's weights_only probe
@pytest.mark.parametrize("protocol", [2, 4])
def test_convert_weights_refuses_globals_off_the_allow_list_naming_them(tmp_path, capsys, protocol):
    marker = tmp_path / "pwned"
    for module, name, arg in _hostile(marker):
        src, dst = tmp_path / f"{module}.{name}.pt", tmp_path / "out.safetensors"
        src.write_bytes(_legacy(_reduce(module, name, arg, protocol)))
        assert main(["convert-weights", str(src), str(dst), "--trust-pickle"]) == 1, (module, name)
        err = capsys.readouterr().err
        assert f"'{module}.{name}'" in err and "not on the allow-list" in err, err
        assert "Traceback" not in err
        # without the opt-in it is refused as a pickle, and the global is named too
        assert main(["convert-weights", str(src), str(dst)]) == 1
        err = capsys.readouterr().err
        assert "--trust-pickle" in err and f"{module}.{name}" in err, err
        assert not marker.exists() and not dst.exists(), (module, name)


def test_a_bad_global_after_good_tensors_is_still_refused(tmp_path, capsys):
    """A real checkpoint's first globals are allowed (OrderedDict, _rebuild_tensor_v2, FloatStorage); the
    payload after them must not slip through."""
    marker = tmp_path / "pwned"

    class P:
        def __reduce__(self):
            return os.system, (f"touch {marker}",)

    src = tmp_path / "mixed.pt"
    import collections

    torch.save(collections.OrderedDict(w=torch.ones(3), evil=P()), src, _use_new_zipfile_serialization=False)
    assert b"_rebuild_tensor_v2" in src.read_bytes()
    assert main(["convert-weights", str(src), str(tmp_path / "o.safetensors"), "--trust-pickle"]) == 1
    assert f"'{os.system.__module__}.system'" in capsys.readouterr().err
    assert not marker.exists() and not (tmp_path / "o.safetensors").exists()


def test_the_command_line_refuses_pickles_in_a_fresh_process(tmp_path):
    """``python -m pipeline convert-weights`` itself: a pickled module (harmless, but a pickle) is refused
    without --trust-pickle; an os.system payload in torch's zip format is refused with it, naming the global."""
    from torch import nn

    env = {**os.environ, "OMP_NUM_THREADS": "1", "PYTHONPATH": str(ROOT)}
    cmd = [sys.executable, "-m", "pipeline", "convert-weights"]
    module = tmp_path / "module.pt"
    torch.save(nn.Conv2d(1, 1, 3), module)
    r = subprocess.run([*cmd, str(module), str(tmp_path / "m.safetensors")], env=env, capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 1 and "--trust-pickle" in r.stderr and "Traceback" not in r.stderr, r.stderr
    assert not (tmp_path / "m.safetensors").exists()

    marker = tmp_path / "pwned"

    class P:
        def __reduce__(self):
            return os.system, (f"touch {marker}",)

    evil = tmp_path / "evil.pt"
    torch.save({"net": P()}, evil)  # zip format
    r = subprocess.run([*cmd, str(evil), str(tmp_path / "e.safetensors"), "--trust-pickle"], env=env,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 1 and f"'{os.system.__module__}.system'" in r.stderr, r.stderr
    assert "Traceback" not in r.stderr
    assert not marker.exists() and not (tmp_path / "e.safetensors").exists()
