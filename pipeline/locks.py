"""One pipeline run at a time per data directory.

Every ``python -m pipeline run`` (what each ``dvc repro`` stage calls) holds an exclusive lock on
``<data>/.lock`` while it runs, so two runs on one workspace never interleave writes into a stage's
output, and no stage reads chunks that another run is rewriting. A second run either stops at once with
a message naming the run that holds the lock (the default) or, with ``--wait``, waits for it. Two
``dvc repro`` on one workspace are already kept apart by DVC's own lock; this covers a ``pipeline run``
started beside a repro, and two ``pipeline run``.

The lock is ``flock(2)`` on an open file. It belongs to the open file description, not to a process:
the kernel drops it when the last descriptor of that description is closed, however its holders exit (a
SIGKILL leaves no stale lock behind). A local pool's workers hold it too (a forked worker inherits the
descriptor; a spawned one is passed it, :func:`for_workers`), so the data directory stays locked until
the last process of the run has exited, and a rerun after a kill cannot start while a worker of the
killed run could still write a chunk. (The workers die with the run: :mod:`pipeline.executors`.) A run
that finds the lock held although the run named in the file has ended waits ``grace_s`` for those last
processes to go, then stops, naming them.

The file's text says who took the lock (pid, command, start time), for the message only. flock is per
machine: on a cluster, runs on different nodes are not kept apart by it (the Ray executor runs one stage
from one driver).
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import re
import sys
import time
from collections.abc import Iterable, Iterator
from pathlib import Path

LOCK_NAME = ".lock"
_HELD: set[int] = set()  # descriptors of the locks this process holds (a pool worker: its run's, too)


class WorkerLocks:
    """The workspace locks this process holds, as an argument of its pool workers' initializer, so that
    each worker holds them as well: a forked worker already has the descriptors (at the same numbers); a
    spawned one is passed them as it starts (multiprocessing's ``DupFd``), the only time this may be
    pickled. The locks are then released when the run and all its workers have exited."""

    def __init__(self, fds: Iterable[int]):
        self.fds = tuple(sorted(fds))

    def __reduce__(self):
        from multiprocessing import context, reduction

        if context.get_spawning_popen() is None:  # DupFd would otherwise start a descriptor-sharing thread
            raise TypeError("WorkerLocks crosses processes only as an argument of a worker being started")
        return _adopt, (tuple(reduction.DupFd(fd) for fd in self.fds),)


def _adopt(dups: tuple) -> WorkerLocks:
    """In a spawned worker: the descriptors it was passed, now its own."""
    fds = [d.detach() for d in dups]
    _HELD.update(fds)
    return WorkerLocks(fds)


def for_workers() -> WorkerLocks:
    """The locks this process holds, for the workers it is about to start."""
    return WorkerLocks(_HELD)


class WorkspaceBusy(RuntimeError):
    """Another pipeline run holds the data directory's lock."""


def _holder(path: Path) -> str:
    try:
        text = path.read_text().strip()
    except OSError:
        text = ""
    return text or "another process"


def _ended(holder: str) -> bool:
    """Whether the run the lock file names (``pid N (...)``) has exited (a zombie has), on this machine."""
    m = re.match(r"pid (\d+) ", holder)
    if not m:
        return False
    pid = int(m.group(1))
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except PermissionError:
        return False
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] in ("Z", "X")
    except (OSError, IndexError):
        return False


def lock_holders(path: Path) -> list[int]:
    """The processes whose descriptor of ``path`` holds its flock (Linux: ``/proc/PID/fdinfo`` lists a lock
    on the descriptor that owns it; only the processes this user may inspect; elsewhere: [])."""
    try:
        st = os.stat(path)
    except OSError:
        return []
    key = f" {os.major(st.st_dev):02x}:{os.minor(st.st_dev):02x}:{st.st_ino} "
    found = []
    for proc in Path("/proc").glob("[0-9]*"):
        try:
            infos = list((proc / "fdinfo").iterdir())
        except OSError:
            continue
        for info in infos:
            try:
                text = info.read_text()
            except OSError:
                continue
            if any(line.startswith("lock:") and key in line for line in text.splitlines()):
                found.append(int(proc.name))
                break
    return sorted(found)


def _busy(data_dir: Path, path: Path, holder: str, ended: bool) -> str:
    if not ended:
        return (f"{data_dir} is in use by {holder}; wait for it to finish, or run again with --wait to queue "
                f"behind it (two runs on one data directory would interleave their writes)")
    pids = lock_holders(path)
    who = f"pids {', '.join(map(str, pids))}" if pids else "processes this user cannot see"
    return (f"{data_dir} is still locked by processes of {holder}, which has ended: {who} (its pool workers, "
            f"which should have ended with it, may still be writing into the data directory); stop them, or run "
            f"again with --wait to queue behind them")


@contextlib.contextmanager
def workspace_lock(data_dir: Path, what: str, wait: bool = False, poll_s: float = 0.2,
                   grace_s: float = 5.0) -> Iterator[Path]:
    """Hold ``<data_dir>/.lock`` for the duration; ``what`` (the command) is recorded for others' messages.
    Held by another run: :class:`WorkspaceBusy`, or with ``wait``, wait for it. Held although the run that
    took it has ended (the last of its processes are exiting after a kill): wait up to ``grace_s`` first."""
    data_dir = Path(data_dir)
    data_dir.mkdir(parents=True, exist_ok=True)
    path = data_dir / LOCK_NAME
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        waited = False
        t0 = time.monotonic()
        while True:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                break
            except BlockingIOError:
                holder = _holder(path)
                if not wait:
                    ended = _ended(holder)
                    if ended and time.monotonic() - t0 < grace_s:
                        time.sleep(poll_s)
                        continue
                    raise WorkspaceBusy(_busy(data_dir, path, holder, ended)) from None
                if not waited:
                    last = "the last processes of " if _ended(holder) else ""
                    print(f"waiting for {last}{holder} to release {path} ...", file=sys.stderr)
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
