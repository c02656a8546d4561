"""Two runs on one data directory: the second stops with a message naming the first, or waits for it with
--wait; a killed holder leaves no stale lock."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from pipeline.cli import main
from pipeline.locks import WorkspaceBusy, workspace_lock

ROOT = Path(__file__).resolve().parents[2]

HOLD = """
import sys, time
from pathlib import Path
from pipeline.locks import workspace_lock
with workspace_lock(Path(sys.argv[1]), "python -m pipeline run render"):
    Path(sys.argv[2]).touch()
    time.sleep(float(sys.argv[3]))
"""


def _holder(data: Path, seconds: float) -> subprocess.Popen:
    ready = data.parent / "held"
    proc = subprocess.Popen([sys.executable, "-c", HOLD, str(data), str(ready), str(seconds)], cwd=ROOT)
    deadline = time.monotonic() + 60
    while not ready.exists():
        assert proc.poll() is None and time.monotonic() < deadline, "the holder did not start"
        time.sleep(0.01)
    return proc


def _params(tmp_path: Path) -> str:
    p = tmp_path / "params.yaml"
    p.write_text("scenes: {num_scenes: 4}\nexecutor: {workers: 1}\n")
    return str(p)


def test_a_second_run_stops_naming_the_first(tmp_path, capsys):
    data = tmp_path / "data"
    proc = _holder(data, 30)
    try:
        rc = main(["--params", _params(tmp_path), "run", "scenes", "--data", str(data), "--no-progress"])
        assert rc == 4
        err = capsys.readouterr().err
        assert f"pid {proc.pid} (python -m pipeline run render" in err and "--wait" in err
        assert not (data / "scenes").exists()  # nothing was written
        with pytest.raises(WorkspaceBusy):
            with workspace_lock(data, "test"):
                pass
    finally:
        proc.kill()
        proc.wait()


def test_wait_queues_behind_the_holder(tmp_path):
    data = tmp_path / "data"
    proc = _holder(data, 1.5)
    rc = main(["--params", _params(tmp_path), "run", "scenes", "--data", str(data), "--no-progress", "--wait"])
    assert rc == 0
    assert proc.poll() is not None  # it ran only after the holder had finished
    assert (data / "scenes" / "chunk-00000.json").exists()


def test_a_killed_holder_leaves_no_stale_lock(tmp_path):
    data = tmp_path / "data"
    proc = _holder(data, 30)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert (data / ".lock").exists()  # the file stays; the lock went with the process
    with workspace_lock(data, "test") as path:
        assert path.read_text().startswith(f"pid {os.getpid()} (test, since ")
