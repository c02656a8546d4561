"""Executors (pipeline/executors.py): a pool of local workers and Ray write the bytes the serial runner
writes; a chunk that fails stops the stage, keeps the finished chunks, and a rerun completes them; the
executor params are checked like every other section."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pyarrow as pa
import pytest

import schemas
from pipeline.cli import main
from pipeline.config import ConfigError, RunParams
from pipeline.executors import ExecutorParams, LocalPoolExecutor, SerialExecutor, build_executor_params, executor_for
from pipeline.runner import Reject, Stage, run_stage
from pipeline.store import ChunkStore

DAG = ("scenes", "dedup", "render", "ground", "grasp", "filter", "split", "shard")


def _tree(d: Path) -> dict[str, bytes]:
    return {str(p.relative_to(d)): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


def _run_dag(root: Path, executor: str) -> None:
    root.mkdir()
    params = root / "params.yaml"
    params.write_text(
        "seed: 3\nchunk_size: 3\nscenes: {num_scenes: 12}\n"
        "render: {width: 160, height: 160}\n"
        f"shard: {{out_dir: {root / 'shards'}, max_rows: 5, row_group_rows: 2}}\n"
        f"evaluate: {{shards: {root / 'shards'}, max_images: 3}}\n"
        f"report: {{metrics: {root / 'metrics.json'}, summary: {root / 'summary.json'}, timings: {root / 'timings.json'}, plots_dir: {root / 'report'}, "
        f"preview: 2}}\n"
        f"executor: {executor}\n"
    )
    for stage in DAG + ("evaluate", "report"):
        assert main(["--params", str(params), "run", stage, "--data", str(root / "data"), "--no-progress"]) == 0, stage


@pytest.fixture(scope="module")
def ray_local():
    ray = pytest.importorskip("ray")
    yield ray
    if ray.is_initialized():
        ray.shutdown()


@pytest.mark.slow
def test_local_pool_and_ray_write_the_serial_bytes(tmp_path, ray_local):
    _run_dag(tmp_path / "serial", "{workers: 1}")
    _run_dag(tmp_path / "pool", "{backend: local, workers: 2}")
    _run_dag(tmp_path / "ray", "{backend: ray, workers: 2, ray: {object_store_mb: 128}}")
    assert ray_local.is_initialized()  # the Ray runs did run on Ray
    for stage in DAG[:-1]:
        serial = _tree(tmp_path / "serial" / "data" / stage)
        assert len([k for k in serial if k.startswith("chunk-") and k.endswith(".json")]) == 4, stage  # 12 in chunks of 3
        for other in ("pool", "ray"):
            assert _tree(tmp_path / other / "data" / stage) == serial, (other, stage)
    shards = _tree(tmp_path / "serial" / "shards")
    assert shards and _tree(tmp_path / "pool" / "shards") == shards == _tree(tmp_path / "ray" / "shards")
    evaluation = (tmp_path / "serial" / "data" / "evaluate" / "grasp_eval.json").read_bytes()
    import pyarrow.parquet as pq

    from dataset.shards import shard_files

    per_split = {s: sum(pq.ParquetFile(f).metadata.num_rows for f in shard_files(tmp_path / "serial" / "shards", [s]))
                 for s in ("base", "new")}
    assert json.loads(evaluation)["objects"]["rows"] == sum(min(3, n) for n in per_split.values())  # tasks of 2 rows, 1
    report = _tree(tmp_path / "serial" / "report")
    assert "preview.png" in report
    for other in ("pool", "ray"):
        theirs = json.loads((tmp_path / other / "data" / "evaluate" / "grasp_eval.json").read_bytes())
        assert theirs.pop("config")["shards"] == str(tmp_path / other / "shards")  # the one path in it
        assert theirs == {k: v for k, v in json.loads(evaluation).items() if k != "config"}, other
        assert (tmp_path / other / "metrics.json").read_bytes() == (tmp_path / "serial" / "metrics.json").read_bytes()
        assert _tree(tmp_path / other / "report") == report, other


# --- a stage whose chunk fails, run on a pool --------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class CountConfig:
    n: int = 12
    fail_index: int = -1  # the sample whose chunk raises (-1: none)


class CountStage(Stage):
    """A source stage: sample i -> {"id", "value": i * i}; a reject for every multiple of 5."""

    name = "scenes"  # a real stage name: executor params per stage are keyed by stage names
    config_cls = CountConfig
    schema = pa.schema([("id", pa.string()), ("value", pa.int64())])

    def source_rows(self):
        return [{"id": f"s{i:03d}", "index": i} for i in range(self.config.n)]

    def process(self, rows, ctx):
        for row in rows:
            if row["index"] == self.config.fail_index:
                raise ValueError(f"sample {row['id']} is broken on purpose")
            if row["index"] % 5 == 0:
                yield Reject(row["id"], "multiple_of_five", "by construction")
            else:
                yield {"id": row["id"], "value": row["index"] ** 2}


def test_a_failing_chunk_stops_the_pool_keeps_finished_chunks_and_a_rerun_completes(tmp_path):
    run = RunParams(seed=0, chunk_size=2)
    pool = ExecutorParams(workers=2)
    assert isinstance(executor_for(pool, CountStage(CountConfig(), run), 6), LocalPoolExecutor)
    with pytest.raises(ValueError, match="s008 is broken on purpose"):
        run_stage(CountStage(CountConfig(fail_index=8), run), tmp_path / "a", progress=False, executor=pool)
    store = ChunkStore(tmp_path / "a" / "scenes")
    finished = store.chunks()
    assert 4 not in finished  # chunk 4 holds s008 and s009
    for k in finished:  # whatever finished is complete and consistent
        m = store.manifest(k)
        assert store.read(k).num_rows == m["n_out"] and m["n_in"] == 2
    # the fixed stage has another config, so every chunk is recomputed; same config = same fingerprints
    s = run_stage(CountStage(CountConfig(), run), tmp_path / "a", progress=False, executor=pool)
    assert (s.n_in, s.n_out, s.n_rejected, dict(s.reasons)) == (12, 9, 3, {"multiple_of_five": 3})
    again = run_stage(CountStage(CountConfig(), run), tmp_path / "a", progress=False, executor=pool)
    assert again.chunks_skipped == 6 and again.computed_in == 0
    run_stage(CountStage(CountConfig(), run), tmp_path / "b", progress=False)  # serial
    assert _tree(tmp_path / "a" / "scenes") == _tree(tmp_path / "b" / "scenes")
    values = [r["value"] for k in store.chunks() for r in store.read(k).to_pylist()]
    assert values == [1, 4, 9, 16, 36, 49, 64, 81, 121]


def test_when_tasks_are_spread():
    run = RunParams(seed=0, chunk_size=2)
    stage = CountStage(CountConfig(), run)
    assert isinstance(executor_for(None, stage, 6), SerialExecutor)
    assert isinstance(executor_for(ExecutorParams(workers=1), stage, 6), SerialExecutor)
    assert isinstance(executor_for(ExecutorParams(workers=2), stage, 1), SerialExecutor)  # nothing to spread
    assert isinstance(executor_for(ExecutorParams(workers=2), stage, 6), LocalPoolExecutor)
    one_for_scenes = build_executor_params({"workers": 2, "stages": {"scenes": {"workers": 1}}})
    assert isinstance(executor_for(one_for_scenes, stage, 6), SerialExecutor)


def test_model_stages_are_the_ones_ray_keeps_in_actors():
    from pipeline.runner import make_stage
    from stages import get_stage

    def uses(stage, **section):
        return make_stage(get_stage(stage), {stage: section}).uses_model

    assert uses("grasp", backend="grconvnet") and uses("grasp", backend="ggcnn")
    assert not uses("grasp", backend="antipodal")
    assert not uses("render") and uses("render", backend="diffusers", diffusers={"model": "some/sd-model"})
    assert uses("render", depth_model={"model": "some/depth-model"})
    assert not uses("ground") and uses("ground", backend="owlv2-sam")
    assert not uses("scenes") and uses("scenes", backend="transformers", transformers={"model": "some/llm"})


@pytest.mark.parametrize(
    "section, message",
    [
        ({"backend": "dask"}, "executor.backend: expected one of 'local', 'ray'"),
        ({"workers": -1}, "executor.workers: must be >= 0"),
        ({"wokers": 2}, "executor.wokers: unknown key"),
        ({"ray": {"num_gpus": -1}}, "executor.ray.num_gpus: must be >= 0"),
        ({"ray": {"adress": "auto"}}, "executor.ray.adress: unknown key"),
        ({"stages": {"rendr": {"workers": 1}}}, "executor.stages.rendr: not a stage"),
        ({"stages": {"render": {"gpus": 1}}}, "executor.stages.render.gpus: unknown key"),
    ],
)
def test_bad_executor_params_name_the_key(section, message):
    with pytest.raises(ConfigError, match=message.replace("(", r"\(").replace(")", r"\)")):
        build_executor_params(section, "params.yaml")


def test_per_stage_overrides_and_the_command_line(tmp_path, capsys):
    p = build_executor_params({"workers": 4, "ray": {"num_gpus": 0.5},
                               "stages": {"ground": {"workers": 1, "num_gpus": 1}}})
    assert p.for_stage("ground").workers == 1 and p.for_stage("ground").ray.num_gpus == 1
    assert p.for_stage("render").workers == 4 and p.for_stage("render").ray.num_gpus == 0.5
    params = tmp_path / "params.yaml"
    params.write_text("scenes: {num_scenes: 4}\nexecutor: {workers: 3}\n")
    assert main(["--params", str(params), "check"]) == 0
    params.write_text("scenes: {num_scenes: 4}\nexecutor: {workers: -3}\n")
    assert main(["--params", str(params), "check"]) == 2
    assert "executor.workers: must be >= 0" in capsys.readouterr().err
    # --workers overrides the params (here back to a valid value)
    assert main(["--params", str(params), "run", "scenes", "--workers", "1", "--data", str(tmp_path / "d"),
                 "--no-progress"]) == 0
    assert json.loads((tmp_path / "d" / "scenes" / "chunk-00000.json").read_text())["n_in"] == 4


def _children(pid: int) -> list[int]:
    kids = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            kids.append(int(stat.parent.name))
    return kids


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


@pytest.mark.slow
def test_a_killed_pool_run_leaves_no_workers_and_resumes_to_the_serial_bytes(tmp_path):
    import os
    import signal
    import subprocess
    import sys
    import time

    root = Path(__file__).resolve().parents[2]
    params = tmp_path / "params.yaml"
    params.write_text("seed: 2\nchunk_size: 2\nscenes: {num_scenes: 24}\nrender: {width: 192, height: 192}\n"
                      "executor: {workers: 2}\n")
    for name, data in (("scenes", "a"), ("dedup", "a"), ("scenes", "b"), ("dedup", "b")):
        assert main(["--params", str(params), "run", name, "--data", str(tmp_path / data), "--no-progress",
                     "--workers", "1"]) == 0
    cmd = [sys.executable, "-m", "pipeline", "--params", str(params), "run", "render", "--data", str(tmp_path / "a"),
           "--no-progress"]
    proc = subprocess.Popen(cmd, cwd=root, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            env={**os.environ, "OMP_NUM_THREADS": "1"})
    first = tmp_path / "a" / "render" / "chunk-00000.json"
    deadline = time.monotonic() + 180
    workers: list[int] = []
    while proc.poll() is None and time.monotonic() < deadline:
        workers = _children(proc.pid) or workers  # forked (or spawned) pool workers
        if len(list(first.parent.glob("chunk-*.json"))) >= 2 and len(workers) >= 2:
            break
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert len(workers) >= 2, "the pool did not start before the stage ended; the test needs it mid-run"
    done = len(list(first.parent.glob("chunk-*.json")))
    assert done < 12, f"the kill landed after {done} of 12 chunks"
    deadline = time.monotonic() + 10
    while any(_alive(p) for p in workers) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not [p for p in workers if _alive(p)], "pool workers outlived the killed run"
    assert main(["--params", str(params), "run", "render", "--data", str(tmp_path / "a"), "--no-progress"]) == 0
    assert main(["--params", str(params), "run", "render", "--data", str(tmp_path / "b"), "--no-progress",
                 "--workers", "1"]) == 0
    assert _tree(tmp_path / "a" / "render") == _tree(tmp_path / "b" / "render")


@pytest.mark.parametrize("backend, imported, absent", [
    ("grconvnet", ["torch", "graspnet.predict", "pandas"], []),
    ("antipodal", ["stages.grasp.antipodal", "pandas"], ["torch"]),
])
def test_preload_imports_what_a_chunk_needs_and_builds_nothing(backend, imported, absent):
    """What the local pool does before it forks: in a fresh interpreter, so nothing was imported before."""
    import subprocess
    import sys

    code = (
        "import json, sys\n"
        "from pipeline.runner import make_stage\n"
        "from pipeline.executors import stage_blob\n"
        "from stages import get_stage\n"
        f"before = {{m: m in sys.modules for m in {imported + absent!r}}}\n"
        f"stage = make_stage(get_stage('grasp'), {{'grasp': {{'backend': {backend!r}}}}})\n"
        "stage.preload()\n"
        "stage_blob(stage)  # still sendable: preload sets nothing up\n"
        "print(json.dumps([before, {m: m in sys.modules for m in before}, stage._ready]))\n"
    )
    r = subprocess.run([sys.executable, "-c", code], cwd=Path(__file__).resolve().parents[2], capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 0, r.stderr[-2000:]
    before, after, ready = json.loads(r.stdout.strip().splitlines()[-1])
    assert not ready
    for m in imported:
        assert not before[m] and after[m], m  # imported by preload, not by the imports of the stage module
    for m in absent:
        assert not after[m], m
