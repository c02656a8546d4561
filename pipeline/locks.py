"""One pipeline run at a time per data directory.

Every ``python -m pipeline run`` (what each ``dvc repro`` stage calls) holds an exclusive lock on
``<data>/.lock`` while it runs, so two runs on one workspace never interleave writes into a stage's
output, and no stage reads chunks that another run is rewriting. A second run either stops at once with
a message naming the run that holds the lock (the default) or, with ``--wait``, waits for it. Two
``dvc repro`` on one workspace are already kept apart by DVC's own lock; this covers a ``pipeline run``
started beside a repro, and two ``pipeline run``.

The lock is ``flock(2)`` on an open file: the kernel drops it when the holder exits, however it exits
(a SIGKILL leaves no stale lock behind). The file's text says who holds it (pid, command, start time),
for the message only. flock is per machine: on a cluster, runs on different nodes are not kept apart
by it (the Ray executor runs one stage from one driver).
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import sys
import time
from collections.abc import Iterator
from pathlib import Path

LOCK_NAME = ".lock"
_HELD: set[int] = set()  # descriptors of the locks this process holds


def close_inherited() -> None:
    """In a forked child: close the copies of the parent's lock descriptors. The lock belongs to the run
    (the parent); a child that kept a copy would keep the data directory locked after the run was killed."""
    for fd in list(_HELD):
        try:
            os.close(fd)
        except OSError:
            pass
    _HELD.clear()


class WorkspaceBusy(RuntimeError):
    """Another pipeline run holds the data directory's lock."""


def _holder(path: Path) -> str:
    try:
        text = path.read_text().strip()
    except OSError:
        text = ""
    return text or "another process"


@contextlib.contextmanager
def workspace_lock(data_dir: Path, what: str, wait: bool = False, poll_s: float = 0.2) -> Iterator[Path]:
    """Hold ``<data_dir>/.lock`` for the duration; ``what`` (the command) is recorded for others' messages."""
    data_dir = Path(data_dir)
    data_dir.mkdir(parents=True, exist_ok=True)
    path = data_dir / LOCK_NAME
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        waited = False
        while True:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                break
            except BlockingIOError:
                if not wait:
                    raise WorkspaceBusy(
                        f"{data_dir} is in use by {_holder(path)}; wait for it to finish, or run again with --wait "
                        f"to queue behind it (two runs on one data directory would interleave their writes)"
                    ) from None
                if not waited:
                    print(f"waiting for {_holder(path)} to release {path} ...", file=sys.stderr)
                    waited = True
                time.sleep(poll_s)
        _HELD.add(fd)
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"pid {os.getpid()} ({what}, since {time.strftime('%Y-%m-%d %H:%M:%S')})\n".encode(), 0)
        try:
            yield path
        finally:
            os.ftruncate(fd, 0)  # a finished run leaves an empty file (a killed one, its line: harmless)
    finally:
        _HELD.discard(fd)
        os.close(fd)  # releases the lock; the file stays (removing it would race with a waiting run)
