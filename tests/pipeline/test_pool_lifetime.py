"""A local pool's workers live no longer than the run that started them (pipeline/executors.py
``_die_with_parent``)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from pipeline.executors import LocalPoolExecutor, death_signal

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
def test_workers_of_a_pool_opened_from_the_main_thread_die_with_it(tmp_path, monkeypatch, method):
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
    code = ("import time\nfrom pipeline.executors import _die_with_parent\n"
            f"_die_with_parent(1, {bound})\ntime.sleep(30)\nprint('still here')\n")
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert r.returncode == 1 and "still here" not in r.stdout, r.stderr[-2000:]
