"""Fault injection (the short version of bench/bench_faults.py, on the same harness, tests/fault_harness.py):
a kill, a full disk, an LLM server that dies, a CUDA out-of-memory, corrupt chunk files. After each, the
stage is rerun and every file it wrote must be byte-identical to an uninterrupted run of the same params in
another folder, and nothing half-written may ever be taken for a finished chunk.

The reference run (24 template scenes, chunks of 4, 96x96 images, the default backends) is built once per
module, stage by stage, recording every file's sha256 before and after each stage; a trial starts from a
copy of the files from before its stage.
"""

from __future__ import annotations

import errno
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest

import fault_harness as fh
from pipeline.config import RunParams, build
from pipeline.runner import run_stage
from pipeline.store import ChunkReadError, ChunkStore, StoreWriteError
from stages import ORDER

ROOT = Path(__file__).resolve().parents[2]

KEY_ENV = "GRASPGEN_FAULTS_KEY"


@pytest.fixture(scope="module")
def code(tmp_path_factory):
    """The code every run of this module uses, frozen at its start: the subprocesses import a copy of it, and
    the code fingerprints of the runs in this process hash that copy. (Files of the working tree edited
    while the module runs would otherwise change the fingerprints between the reference and a trial.)"""
    import functools

    import pipeline.stage
    import pipeline.store
    import stages.shard

    snap = fh.snapshot_code(tmp_path_factory.mktemp("code"))
    frozen = functools.partial(pipeline.store.code_version, root=snap)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(fh, "CODE_ROOT", snap)
        mp.setattr(pipeline.stage, "code_version", frozen)
        mp.setattr(stages.shard, "code_version", frozen)
        yield snap


@pytest.fixture(scope="module")
def ref(code, tmp_path_factory) -> "fh.Reference":
    return fh.build_reference(tmp_path_factory.mktemp("reference") / "run", ORDER, in_process=True,
                              num_scenes=24, chunk_size=4, size=96)


def _hidden(d: Path) -> list[str]:
    return sorted(p.name for p in d.iterdir() if p.name.startswith("."))


def test_the_reference_run_is_complete_and_consistent(ref):
    # The harness compares against this run; it must be a complete, balanced run whose chunks match their
    # manifests (checked by reading the Parquet files directly).
    assert ORDER == fh.ORDER
    m = json.loads((ref.root / "metrics.json").read_text())
    assert m["accounting"]["scenes"] == 24 and m["accounting"]["complete"]
    for stage in ORDER:
        assert ref.outputs(stage), f"{stage} wrote nothing"
        assert fh.committed_violations(ref.root, stage) == [], stage
    manifests = [p for p in ref.after["report"] if p.startswith("data/render/chunk-") and p.endswith(".json")]
    assert len(manifests) == 6
    # manifests carry no wall times: they are compared byte for byte
    for rel in manifests:
        keys = set(json.loads((ref.root / rel).read_text()))
        assert not {k for k in keys if "second" in k or "time" in k}, keys


# --- SIGKILL at a random point, then rerun ---------------------------------------------------------------

def _kill_and_rerun(ref, stage, seed, tmp_path):
    t = fh.sigkill_trial(ref, stage, seed, tmp_path, after_first=(0.0, 0.25))
    assert t.violations == [], f"{t.detail}: committed chunks over missing or partial data: {t.violations}"
    assert t.rerun_rc == 0, t.rerun_err
    assert t.diff == [], f"{t.detail}: the rerun differs from the uninterrupted run: {t.diff[:8]}"
    return t


@pytest.mark.parametrize("stage, seed", [("render", 1), ("shard", 2)])
def test_sigkill_mid_stage_then_rerun_gives_the_uninterrupted_bytes(ref, tmp_path, stage, seed):
    _kill_and_rerun(ref, stage, seed, tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize("stage", [s for s in ORDER if s not in ("render", "shard")])
def test_sigkill_every_other_stage(ref, tmp_path, stage):
    _kill_and_rerun(ref, stage, 7, tmp_path)


def test_committed_violations_sees_a_manifest_over_partial_data(ref, tmp_path):
    # the check the kill trials rely on must itself catch what it looks for
    fh.copy_state(ref, "render", tmp_path, after=True)
    d = tmp_path / "data" / "render"
    assert fh.committed_violations(tmp_path, "render") == []
    p = d / "chunk-00002.parquet"
    p.write_bytes(p.read_bytes()[:-10])
    (d / "chunk-00004.rejects.parquet").unlink()
    m = json.loads((d / "chunk-00003.json").read_text())
    m["n_out"] += 1
    (d / "chunk-00003.json").write_text(json.dumps(m))
    found = fh.committed_violations(tmp_path, "render")
    assert len(found) == 3
    assert any("chunk-00002.parquet" in v for v in found) and any("chunk-00004.rejects" in v for v in found)
    assert any("chunk-00003.parquet has 4 rows, manifest says 5" in v for v in found)


ZOMBIE_PARENT = """
import os, sys, time
child = os.fork()
if child == 0:
    os._exit(0)  # exits at once; its parent never reaps it
print(child, flush=True)
time.sleep(60)
"""


@pytest.mark.skipif(sys.platform != "linux", reason="reads /proc")
def test_a_zombie_of_a_killed_run_is_not_counted_as_left_running():
    """fault_harness.live_members: the group of a process that sleeps beside its unreaped, exited child."""
    proc = subprocess.Popen([sys.executable, "-c", ZOMBIE_PARENT], stdout=subprocess.PIPE, text=True,
                            start_new_session=True)
    try:
        child = int(proc.stdout.readline())
        deadline = time.monotonic() + 30
        while Path(f"/proc/{child}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z":
            assert time.monotonic() < deadline, "the child did not exit"
            time.sleep(0.01)
        assert fh.live_members(proc.pid) == [proc.pid]  # the sleeper; its zombie child is in the group too
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        assert fh.live_members(proc.pid) == []  # the zombie, now PID 1's to reap, may still be listed in /proc
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


@pytest.mark.slow
def test_no_process_of_a_killed_run_outlives_it(ref, tmp_path):
    """SIGKILL of `python -m pipeline run` (the stage's process, not its group): its pool workers must not go
    on writing chunks into the folder a rerun is writing, nor idle forever holding the stage's model."""
    run = tmp_path / "run"
    fh.copy_state(ref, "render", run)
    with (run / "params.yaml").open("a") as f:
        f.write("executor:\n  workers: 2\n")  # a pool, whatever the machine's cores
    proc = subprocess.Popen(fh.stage_cmd("render"), cwd=run, env=fh.cli_env(tmp_path / "tmp"),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while not (run / "data" / "render" / "chunk-00000.json").exists() and proc.poll() is None:
            assert time.monotonic() < deadline
            time.sleep(0.01)
        assert proc.poll() is None, "render finished before the kill"
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        deadline = time.monotonic() + 10
        while fh.live_members(proc.pid) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert fh.live_members(proc.pid) == []  # no process is left in the killed run's group (zombies aside)
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


# --- a full disk -----------------------------------------------------------------------------------------

@pytest.mark.parametrize("fail, name", [(3, "chunk-00001.parquet"), (4, "chunk-00001.rejects.parquet"),
                                        ("replace", "chunk-00001.json")])
def test_full_disk_stops_naming_stage_and_chunk_and_a_rerun_resumes(ref, tmp_path, monkeypatch, fail, name):
    run = tmp_path / "run"
    fh.copy_state(ref, "render", run)
    if fail == "replace":  # the manifest's rename fails (the data files are already in place)
        real = os.replace

        def replace(src, dst, *a, **kw):
            if Path(dst).name == name:
                raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
            return real(src, dst, *a, **kw)

        monkeypatch.setattr(os, "replace", replace)
        with pytest.raises(StoreWriteError) as info:
            fh.run_in_process(run, "render")
        monkeypatch.setattr(os, "replace", real)
    else:  # the n-th Parquet write runs out of space half-way (chunk 1's outputs, then its rejects)
        with fh.parquet_writes_fail_at(fail), pytest.raises(StoreWriteError) as info:
            fh.run_in_process(run, "render")
    exc = info.value
    msg = str(exc)
    assert isinstance(exc, OSError) and exc.errno == errno.ENOSPC
    assert "render" in msg and "chunk 1" in msg and name in msg and "disk is full" in msg, msg
    d = run / "data" / "render"
    assert ChunkStore(d).chunks() == [0]
    assert _hidden(d) == [], "a temp file was left behind"
    assert fh.committed_violations(run, "render") == []
    summary = fh.run_in_process(run, "render")
    assert summary.chunks_skipped == 1 and summary.n_in == 24
    assert fh.differences(run, ref.expected("render")) == []


def _mount_tmpfs(path: Path, kb: int) -> bool:
    if not shutil.which("mount") or os.geteuid() != 0:
        return False
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={kb}k", "tmpfs", str(path)], capture_output=True)
    return r.returncode == 0


def test_a_real_full_tmpfs(ref, tmp_path):
    """The same with a real ENOSPC from the kernel: the render chunks go to a tmpfs with room for about half
    of them (skipped where a tmpfs cannot be mounted)."""
    run, mnt = tmp_path / "run", tmp_path / "mnt"
    fh.copy_state(ref, "render", run)
    outputs = {p: (ref.root / p).stat().st_size for p in ref.outputs("render") if p.startswith("data/render/")}
    pages = sum(-(-size // 4096) for size in outputs.values())
    mnt.mkdir()
    if not _mount_tmpfs(mnt, 4 * (pages // 2)):
        pytest.skip("cannot mount a tmpfs here (needs root and mount rights)")
    try:
        stage = fh.load_stage(run, "render")
        with pytest.raises(StoreWriteError) as info:
            run_stage(stage, run / "data", mnt / "render", progress=False)
        msg = str(info.value)
        assert info.value.errno == errno.ENOSPC and "disk is full" in msg and "render: chunk" in msg, msg
        store = ChunkStore(mnt / "render")
        done = store.chunks()
        assert 0 < len(done) < 6
        assert f"chunk {len(done)} " in msg, msg  # the first chunk that did not fit
        assert _hidden(mnt / "render") == []
        assert all(store.verify(k, deep=True) is None for k in done)
        subprocess.run(["mount", "-o", "remount,size=65536k", str(mnt)], check=True)
        summary = run_stage(fh.load_stage(run, "render"), run / "data", mnt / "render", progress=False)
        assert summary.chunks_skipped == len(done)
        got = {p.name: p.read_bytes() for p in (mnt / "render").iterdir()}
        want = {Path(p).name: (ref.root / p).read_bytes() for p in outputs}
        assert got.keys() == want.keys() and got == want
    finally:
        subprocess.run(["umount", "-l", str(mnt)], capture_output=True)


# --- an LLM server that dies mid-batch ---------------------------------------------------------------------

def _llm_run(url: str, data: Path):
    from stages.scenes import ScenesConfig, ScenesStage

    cfg = build(ScenesConfig, {"backend": "openai", "num_scenes": 12, "openai": {
        "base_url": url, "model": "test-model", "api_key_env": KEY_ENV, "retries": 2, "backoff_s": 0.0,
        "max_backoff_s": 0.01, "timeout_s": 5.0, "concurrency": 2}}, "scenes")
    return run_stage(ScenesStage(cfg, RunParams(seed=5, chunk_size=4)), data_dir=data, progress=False)


def _chunk_files(d: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(d.iterdir()) if p.is_file()}


def _cache(d: Path, drop=("seconds",)) -> dict[str, dict]:
    out = {}
    for p in sorted((d / "requests").rglob("*.json")):
        entry = json.loads(p.read_text())
        out[p.name] = {k: v for k, v in entry.items() if k not in drop}
    return out


@pytest.mark.parametrize("how", ["drop", "die"])
def test_llm_server_dies_mid_batch_then_a_rerun_resumes_to_the_same_bytes(code, tmp_path, monkeypatch, how):
    from chat_server import ChatServer
    from stages.scenes.openai_chat import LLMUnavailable

    monkeypatch.setenv(KEY_ENV, "sk-faults-test")
    clean, broken = tmp_path / "clean", tmp_path / "broken"
    srv = ChatServer().__enter__()
    try:
        port, url = srv.port, srv.url
        _llm_run(url, clean)  # uninterrupted
        sent = len(srv.requests)
        assert sent == 12
        if how == "drop":
            srv.drop_after = sent + 6  # answers chunk 0 and half of chunk 1, then drops every connection
        else:
            srv.die_after = sent + 6  # answers as many, then stops listening
        with pytest.raises(LLMUnavailable) as info:
            _llm_run(url, broken)
        msg = str(info.value)
        assert url in msg and "after 3 tries" in msg and "rerun to resume" in msg, msg
        # the client saw the connection close (drop), or be refused or reset (the server stopped
        # listening: a request already on an open connection reads a reset, a later one is refused)
        assert "RemoteProtocolError" in msg or (how == "die" and ("ConnectError" in msg or "ReadError" in msg)), msg
        store = ChunkStore(broken / "scenes")
        assert store.chunks() == [0]  # the finished chunk stays, the interrupted one is not written
        assert len(_cache(broken / "scenes")) == 6  # every answered request is kept
        if how == "drop":
            srv.drop_after = None  # the server is back
        else:
            srv.stop()
            srv = ChatServer(port=port).__enter__()  # a new server at the same address
        before = len(srv.requests)
        summary = _llm_run(url, broken)
        assert len(srv.requests) - before == 6  # only what was never answered
        assert summary.chunks_skipped == 1 and summary.n_out + summary.n_rejected == 12
    finally:
        srv.stop()
    assert _chunk_files(clean / "scenes") == _chunk_files(broken / "scenes")
    assert _cache(clean / "scenes") == _cache(broken / "scenes")


def test_the_request_cache_is_byte_identical_too(code, tmp_path, monkeypatch):
    from chat_server import ChatServer

    monkeypatch.setenv(KEY_ENV, "sk-faults-test")
    with ChatServer() as srv:
        _llm_run(srv.url, tmp_path / "a")
        _llm_run(srv.url, tmp_path / "b")
    a, b = ({p.relative_to(d).as_posix(): p.read_bytes() for p in (d / "scenes" / "requests").rglob("*.json")}
            for d in (tmp_path / "a", tmp_path / "b"))
    assert len(a) == 12 and a == b


# --- CUDA out of memory in a model backend -------------------------------------------------------------------

class _OOMAt:
    """Wraps a grasp backend; raises a CUDA out-of-memory on the first sample of chunk ``fail_chunk``."""

    calls: list[str] = []

    def __init__(self, inner, fail_ids: set[str]):
        self.inner, self.fail_ids = inner, fail_ids
        self.name, self.model = inner.name, inner.model

    def propose_scene(self, scene, rng):
        import torch

        _OOMAt.calls.append(scene.id)
        if scene.id in self.fail_ids:
            raise torch.OutOfMemoryError("CUDA out of memory. Tried to allocate 2.00 GiB (GPU 0; 15.77 GiB total "
                                         "capacity; 14.90 GiB already allocated)")
        return self.inner.propose_scene(scene, rng)


@pytest.mark.parametrize("registered_as", ["grconvnet", "oom-test"])
def test_cuda_oom_in_a_backend_keeps_finished_chunks_and_a_rerun_gives_the_bytes(ref, tmp_path, monkeypatch,
                                                                                  registered_as):
    """``grconvnet``: the shipped net's factory wrapped (same identity: the rerun reuses chunks 0-1);
    ``oom-test``: a test-only backend name (the rerun with grconvnet recomputes every chunk)."""
    import torch

    from stages import grasp as grasp_mod

    run = tmp_path / "run"
    fh.copy_state(ref, "grasp", run)
    fail_ids = {r["id"] for r in ChunkStore(run / "data" / "ground").read(2, ["id"]).to_pylist()}
    real = grasp_mod.BACKENDS._factories["grconvnet"]
    monkeypatch.setitem(grasp_mod.BACKENDS._factories, registered_as, lambda cfg: _OOMAt(real(cfg), fail_ids))
    if registered_as != "grconvnet":
        (run / "params.yaml").write_text((run / "params.yaml").read_text() + f"grasp:\n  backend: {registered_as}\n")
    _OOMAt.calls = []
    with pytest.raises(torch.OutOfMemoryError, match="CUDA out of memory"):
        fh.run_in_process(run, "grasp")
    assert ChunkStore(run / "data" / "grasp").chunks() == [0, 1]
    assert fh.committed_violations(run, "grasp") == []
    assert _hidden(run / "data" / "grasp") == []
    # the working backend
    monkeypatch.setitem(grasp_mod.BACKENDS._factories, "grconvnet", real)
    shutil.copyfile(ref.root / "params.yaml", run / "params.yaml")
    summary = fh.run_in_process(run, "grasp")
    assert summary.chunks_skipped == (2 if registered_as == "grconvnet" else 0)
    assert fh.differences(run, ref.expected("grasp")) == []


# --- corrupt or truncated chunk files ----------------------------------------------------------------------

@pytest.mark.parametrize("how", fh.CORRUPTIONS)
def test_a_damaged_chunk_is_recomputed_and_the_rerun_ends_byte_identical(ref, tmp_path, monkeypatch, how):
    from stages.filter import FilterStage

    run = tmp_path / "run"
    fh.copy_state(ref, "filter", run, after=True)
    fh.corrupt_chunk(run / "data" / "filter", 2, how)
    computed = []
    process = FilterStage.process

    def spy(self, rows, ctx):
        computed.append(ctx.chunk)
        return process(self, rows, ctx)

    monkeypatch.setattr(FilterStage, "process", spy)
    fh.run_in_process(run, "filter")
    assert computed == ([] if how == "stray-temp" else [2])
    assert fh.differences(run, ref.expected("filter")) == []


def test_reading_a_damaged_upstream_chunk_names_the_file(ref, tmp_path):
    run = tmp_path / "run"
    fh.copy_state(ref, "filter", run)
    bad = run / "data" / "grasp" / "chunk-00001.parquet"
    bad.write_bytes(bad.read_bytes()[:1000])
    with pytest.raises(ChunkReadError, match=r"chunk-00001\.parquet has 1000 bytes.*rerun the 'grasp' stage"):
        fh.run_in_process(run, "filter")
    bad.write_bytes(b"\0" * 1000 + bad.read_bytes()[1000:])  # wrong bytes, whatever the size: still named
    store = ChunkStore(run / "data" / "grasp")
    with pytest.raises(ChunkReadError, match=r"chunk-00001\.parquet"):
        store.read(1)


def test_same_size_damage_is_found_by_the_deep_check(ref, tmp_path):
    """``is_done`` compares sizes only (a stat per file); the sha256 in the manifest catches the rest."""
    fh.copy_state(ref, "filter", tmp_path, after=True)
    store = ChunkStore(tmp_path / "data" / "filter")
    p = store.out_path(1)
    data = bytearray(p.read_bytes())
    data[len(data) // 2] ^= 0xFF
    p.write_bytes(bytes(data))
    assert store.verify(1) is None
    assert "sha256" in store.verify(1, deep=True)
    assert all(store.verify(k, deep=True) is None for k in store.chunks() if k != 1)


def test_a_truncated_shard_is_rewritten(ref, tmp_path):
    run = tmp_path / "run"
    fh.copy_state(ref, "shard", run, after=True)
    shard = sorted((run / "shards").rglob("base-*.parquet"))[0]
    shard.write_bytes(shard.read_bytes()[: shard.stat().st_size // 2])
    r = subprocess.run(fh.stage_cmd("shard"), cwd=run, env=fh.cli_env(tmp_path / "tmp"), capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    assert pq.ParquetFile(shard).metadata.num_rows > 0
    assert fh.differences(run, ref.expected("shard")) == []


def test_a_stray_shard_temp_file_is_removed(ref, tmp_path):
    run = tmp_path / "run"
    fh.copy_state(ref, "shard", run)
    folder = run / "shards" / "data"  # where the shard files are written (not the stage's chunk folder)
    assert any(p.startswith("shards/data/") and p.endswith(".parquet") for p in ref.outputs("shard"))
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "..tmp-base-00000.parquet.tmp-4242").write_bytes(b"PAR1" + bytes(1000))  # what a kill leaves
    r = subprocess.run(fh.stage_cmd("shard"), cwd=run, env=fh.cli_env(tmp_path / "tmp"), capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    assert fh.differences(run, ref.expected("shard")) == []


@pytest.mark.slow
def test_the_bench_script_runs_and_prints_its_table(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "bench" / "bench_faults.py"), "--trials", "1", "--stages",
                        "scenes", "--faults", "sigkill", "--scenes", "8", "--work", str(tmp_path / "w")],
                       capture_output=True, text=True, timeout=600, env=fh.cli_env())
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    lines = r.stdout.strip().splitlines()
    assert any(line.split()[:3] == ["sigkill", "scenes", "1"] for line in lines), r.stdout
    row = next(line for line in lines if line.split()[:2] == ["sigkill", "scenes"])
    assert "1/1" in row  # the rerun was byte-identical


@pytest.mark.slow
def test_a_killed_dedup_leaves_no_scratch_behind(ref, tmp_path):
    t = fh.sigkill_trial(ref, "dedup", 3, tmp_path, after_first=(0.0, 0.0))
    assert t.identical  # the bytes are fine; the disk space is not
    assert t.scratch_left == []
