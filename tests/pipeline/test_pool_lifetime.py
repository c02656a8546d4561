"""A local pool's workers live no longer than the run that started them, and hold its workspace lock while
they live (pipeline/executors.py ``die_with_parent``, pipeline/locks.py): a SIGKILLed run's workers are
gone soon after it, and no run takes the data directory while a process of the previous one lives."""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import pytest

from fault_harness import running
from pipeline.executors import LocalPoolExecutor, death_signal
from pipeline.locks import WorkspaceBusy, lock_holders, workspace_lock

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.skipif(sys.platform != "linux", reason="PR_SET_PDEATHSIG and /proc are Linux's")


class _Stage:
    """The least a pool needs of a stage: a name, preload, and not set up."""

    name = "probe"
    _ready = False

    def preload(self) -> None:
        pass


class _Whoami:
    def run(self, state) -> dict:
        return {"pid": os.getpid(), "ppid": os.getppid(), "sig": death_signal()}


def _wait_until(cond, timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while not cond():
        assert time.monotonic() < deadline, what
        time.sleep(0.02)


@pytest.mark.parametrize("method", ["fork", "spawn"])
def test_workers_of_a_pool_opened_from_the_main_thread_are_bound_to_its_life(tmp_path, monkeypatch, method):
    monkeypatch.setattr("pipeline.executors.start_method", lambda: method)
    pool = LocalPoolExecutor(2)
    got = list(pool.map(_Stage(), tmp_path, tmp_path, [_Whoami(), _Whoami()]))
    assert {r["ppid"] for r in got} == {os.getpid()}
    assert {r["sig"] for r in got} == {signal.SIGKILL}


def test_workers_started_from_another_thread_are_not_bound_to_it(tmp_path, monkeypatch):
    """PR_SET_PDEATHSIG fires when the thread that started a worker ends: a thread's pool must not use it."""
    monkeypatch.setattr("pipeline.executors.start_method", lambda: "spawn")  # a thread runs: never fork
    pool = LocalPoolExecutor(2, keep=True)
    got: list[dict] = []
    t = threading.Thread(target=lambda: got.extend(pool.map(_Stage(), tmp_path, tmp_path, [_Whoami(), _Whoami()])))
    t.start()
    t.join(120)
    try:
        assert got and {r["sig"] for r in got} == {0}
        again = list(pool.map(_Stage(), tmp_path, tmp_path, [_Whoami(), _Whoami()]))  # now from the main thread
        assert {r["sig"] for r in again} == {signal.SIGKILL}  # a new pool: the thread's workers were not reused
        assert not {r["pid"] for r in again} & {r["pid"] for r in got}
    finally:
        pool.close()


@pytest.mark.parametrize("bound", [True, False])
def test_a_worker_whose_parent_died_before_it_was_bound_exits(bound):
    """The parent pid the pool recorded is not this process's parent any more: the worker exits at once
    (bound: right after the prctl; not bound: on the watcher's first look)."""
    code = ("import time\nfrom pipeline.executors import die_with_parent\n"
            f"die_with_parent(1, {bound})\ntime.sleep(30)\nprint('still here')\n")
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert r.returncode == 1 and "still here" not in r.stdout, r.stderr[-2000:]


# A run: holds the workspace lock, opens a pool of 2 (fork or spawn) whose tasks write their pid and sleep.
DRIVER = textwrap.dedent("""
    import os, sys, time
    from pathlib import Path
    sys.path.insert(0, sys.argv[3])
    import pipeline.executors as ex
    from pipeline.locks import workspace_lock
    from poolprobe import Nap, Stage

    ex.start_method = lambda: sys.argv[2]
    data = Path(sys.argv[1])
    with workspace_lock(data, "pool probe"):
        list(ex.LocalPoolExecutor(2).map(Stage(), data, data, [Nap(), Nap()]))
""")

PROBE = textwrap.dedent("""
    import os, time
    from pathlib import Path

    class Stage:
        name = "probe"
        _ready = False
        def preload(self):
            pass

    class Nap:
        def run(self, state):
            (state.out_dir / f"worker-{os.getpid()}").touch()
            time.sleep(120)
            return {}
""")


@pytest.mark.parametrize("method", ["fork", "spawn"])
def test_a_sigkilled_runs_workers_hold_its_lock_and_go_with_it(tmp_path, method):
    (tmp_path / "poolprobe.py").write_text(PROBE)
    data = tmp_path / "data"
    proc = subprocess.Popen([sys.executable, "-c", DRIVER, str(data), method, str(tmp_path)], cwd=ROOT,
                            start_new_session=True, stderr=subprocess.PIPE, text=True)
    try:
        _wait_until(lambda: len(list(data.glob("worker-*"))) == 2 or proc.poll() is not None, 120,
                    "the pool's tasks did not start")
        assert proc.poll() is None, proc.stderr.read()[-2000:]
        workers = sorted(int(p.name.split("-")[1]) for p in data.glob("worker-*"))
        assert lock_holders(data / ".lock") == sorted([proc.pid, *workers])  # forked and spawned alike
        proc.kill()
        proc.wait()
        _wait_until(lambda: not any(running(p) for p in workers), 20, "pool workers outlived the killed run")
        with workspace_lock(data, "rerun", grace_s=0.0) as path:  # nothing of the killed run holds it now
            assert path.read_text().startswith(f"pid {os.getpid()} (rerun")
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.wait()
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


# A run that forks a child which is not bound to it (what a worker started without PR_SET_PDEATHSIG is).
HOLD_AND_FORK = textwrap.dedent("""
    import os, sys, time
    from pathlib import Path
    from pipeline.locks import workspace_lock

    with workspace_lock(Path(sys.argv[1]), "python -m pipeline run grasp"):
        if os.fork() == 0:
            time.sleep(120)
            os._exit(0)
        Path(sys.argv[2]).touch()
        time.sleep(120)
""")


@contextlib.contextmanager
def _killed_holder(tmp_path):
    """A run holding ``tmp_path / "data"`` with a forked child, SIGKILLed: yields (data, its pid, the child's
    pid, still alive and holding the lock); the whole group is killed afterwards."""
    data, ready = tmp_path / "data", tmp_path / "ready"
    proc = subprocess.Popen([sys.executable, "-c", HOLD_AND_FORK, str(data), str(ready)], cwd=ROOT,
                            start_new_session=True)
    try:
        _wait_until(lambda: ready.exists() or proc.poll() is not None, 60, "the holder did not start")
        (child,) = [p for p in lock_holders(data / ".lock") if p != proc.pid]
        proc.kill()
        proc.wait()
        yield data, proc.pid, child
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.wait()


def test_no_run_takes_the_workspace_while_a_process_of_the_killed_one_lives(tmp_path):
    with _killed_holder(tmp_path) as (data, pid, child):
        t0 = time.monotonic()
        with pytest.raises(WorkspaceBusy) as busy:
            with workspace_lock(data, "rerun", grace_s=0.5, poll_s=0.05):
                pass
        assert time.monotonic() - t0 >= 0.5  # it gave the killed run's processes the grace to go first
        msg = str(busy.value)
        assert f"pid {pid} (python -m pipeline run grasp" in msg and "has ended" in msg
        assert f"pids {child}" in msg and "--wait" in msg
        os.kill(child, signal.SIGKILL)
        _wait_until(lambda: not running(child), 20, "the child did not die")
        with workspace_lock(data, "rerun", grace_s=0.0):
            pass


def test_a_killed_runs_last_process_going_within_the_grace_lets_the_rerun_in(tmp_path):
    """What a rerun right after a kill meets: the workers are still exiting. It waits for them, not fails."""
    with _killed_holder(tmp_path) as (data, _, child):
        threading.Timer(0.4, os.kill, (child, signal.SIGKILL)).start()
        with workspace_lock(data, "rerun", grace_s=30.0, poll_s=0.05) as path:
            assert not running(child)
            assert path.read_text().startswith(f"pid {os.getpid()} (rerun")
