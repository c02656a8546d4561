"""Where a stage's chunks are computed: in the stage's own process, in a pool of local worker processes,
or on a Ray cluster. The choice never changes what is written.

Params (``executor:`` in params.yaml; not a DVC param of any stage, because no output depends on it)::

    executor:
      backend: local      # local | ray
      workers: 0          # local: worker processes (0 = every core this process may use; 1 = no pool)
      ray: {...}          # RayParams
      stages: {ground: {workers: 1, num_gpus: 1}}   # per-stage overrides (StageExecParams)

Executors carry tasks: objects with ``run(state) -> dict`` (:mod:`pipeline.chunk`): a stage's chunk
(:class:`~pipeline.chunk.ChunkTask`) or a task of a stage's own (dedup's encoding and scoring, the shard
files). They import neither the runner nor any stage.

Why the bytes are the same under every executor: a task's result depends only on its inputs, the
stage's config and ``ctx.rng(sample id)`` (never on which process computed it, what it computed before, or
the order tasks finish in), and a chunk is written by the one function
:func:`~pipeline.chunk.compute_chunk` wherever it runs. The runner decides which tasks to run and accounts
for them; executors only carry the calls. Debug runs (``--limit`` / ``--ids``) run in the stage's process.

Each worker (a pool process, a Ray task's worker process, a Ray actor) unpickles the stage once, before
its ``setup``, and builds its backend on the first chunk it computes: a model is loaded once per worker,
not once per chunk. Workers write their chunks straight into the stage's output directory (atomically, as
the serial runner does); on a cluster that directory must be on storage every node sees at the same path.

A chunk that fails stops the stage: chunks not yet started are cancelled, chunks that finished stay on
disk, and the error is raised in the main process as it was raised in the worker (or, when it cannot be
carried across processes, as :class:`ChunkFailed` naming its type and message).
"""

from __future__ import annotations

import dataclasses
import os
import pickle
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from pipeline.chunk import WorkerState
from pipeline.config import require


class ChunkFailed(RuntimeError):
    """A chunk raised an exception in a worker that could not be carried back as itself."""


@dataclass(frozen=True)
class RayParams:
    """Ray: chunks of model-free stages as tasks, model stages as actors that hold the model."""

    address: str | None = None  # None: start a Ray instance on this machine; "auto" / "HOST:PORT": join a cluster
    num_cpus: float = 1.0       # CPUs per task / actor
    num_gpus: float = 0.0       # GPUs per model actor (fractions share a GPU)
    actors_per_node: int = 0    # model actors per node; 0 = as many as its GPUs / num_gpus (or CPUs / num_cpus) allow
    max_in_flight: int = 0      # chunks submitted at once per task / actor (0 = 2 per worker)
    object_store_mb: int | None = None  # local start only: the object store size (None = Ray's default)
    include_dashboard: bool = False     # local start only

    def __post_init__(self) -> None:
        require(self.num_cpus > 0, "num_cpus", f"must be > 0, got {self.num_cpus}")
        require(self.num_gpus >= 0, "num_gpus", f"must be >= 0, got {self.num_gpus}")
        require(self.actors_per_node >= 0, "actors_per_node", f"must be >= 0, got {self.actors_per_node}")
        require(self.max_in_flight >= 0, "max_in_flight", f"must be >= 0, got {self.max_in_flight}")
        require(self.object_store_mb is None or self.object_store_mb >= 64, "object_store_mb",
                f"must be >= 64 (or null), got {self.object_store_mb}")


@dataclass(frozen=True)
class StageExecParams:
    """Per-stage overrides of ``executor`` (null = the executor-wide value)."""

    workers: int | None = None
    num_cpus: float | None = None
    num_gpus: float | None = None
    actors_per_node: int | None = None

    def __post_init__(self) -> None:
        require(self.workers is None or self.workers >= 0, "workers", f"must be >= 0, got {self.workers}")
        require(self.num_cpus is None or self.num_cpus > 0, "num_cpus", f"must be > 0, got {self.num_cpus}")
        require(self.num_gpus is None or self.num_gpus >= 0, "num_gpus", f"must be >= 0, got {self.num_gpus}")
        require(self.actors_per_node is None or self.actors_per_node >= 0, "actors_per_node",
                f"must be >= 0, got {self.actors_per_node}")


@dataclass(frozen=True)
class ExecutorParams:
    backend: Literal["local", "ray"] = "local"
    workers: int = 0  # local: worker processes; 0 = the cores this process may use; 1 = in the stage's process
    ray: RayParams = field(default_factory=RayParams)
    stages: dict[str, StageExecParams] = field(default_factory=dict)

    def __post_init__(self) -> None:
        require(self.workers >= 0, "workers", f"must be >= 0, got {self.workers}")
        from stages import ORDER

        for name in self.stages:
            require(name in ORDER, f"stages.{name}", f"not a stage (stages: {', '.join(ORDER)})")

    def for_stage(self, name: str) -> ExecutorParams:
        """These params with ``stages.<name>`` applied (and no per-stage table left)."""
        o = self.stages.get(name, StageExecParams())
        ray = dataclasses.replace(self.ray, **{k: v for k, v in (("num_cpus", o.num_cpus), ("num_gpus", o.num_gpus),
                                                                 ("actors_per_node", o.actors_per_node)) if v is not None})
        return ExecutorParams(self.backend, self.workers if o.workers is None else o.workers, ray, {})


def build_executor_params(data: Any, source: str = "params") -> ExecutorParams:
    """``executor:`` of the params (absent = the defaults), checked like a stage section."""
    from pipeline.config import ConfigError, build

    data = dict(data or {})
    stages = data.pop("stages", None) or {}
    if not isinstance(stages, dict):
        raise ConfigError(f"{source}: executor.stages: must be a mapping of stage name -> overrides")
    per_stage = {name: build(StageExecParams, value, f"executor.stages.{name}", source) for name, value in stages.items()}
    params = build(ExecutorParams, data, "executor", source)
    try:
        return dataclasses.replace(params, stages=per_stage)
    except ValueError as exc:  # FieldError from __post_init__
        raise ConfigError(f"{source}: executor.{exc}") from None


def available_cores() -> int:
    """The cores this process may run on (its CPU affinity, which containers and ``taskset`` narrow)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not Linux
        return max(1, os.cpu_count() or 1)


# --- the work of one task, in a worker ------------------------------------------------------------------------


def run_task(state: WorkerState, task: Any) -> dict:
    """``task.run(state)`` in a worker: an exception that cannot cross processes comes back as ChunkFailed."""
    try:
        return task.run(state)
    except BaseException as exc:
        raise _portable(exc, state.stage.name, getattr(task, "k", "-")) from None


def _portable(exc: BaseException, stage: str, k: Any) -> BaseException:
    """``exc`` if it survives pickling (it is re-raised in the main process as itself), else ChunkFailed."""
    try:
        if isinstance(exc, Exception):
            pickle.loads(pickle.dumps(exc))
            return exc
    except Exception:
        pass
    return ChunkFailed(f"{stage} task {k}: {type(exc).__name__}: {exc}")


def make_worker_state(stage_blob: bytes, data_dir: str, out_dir: str) -> WorkerState:
    stage = pickle.loads(stage_blob)
    stage.out_dir = Path(out_dir)
    return WorkerState(stage, Path(data_dir), Path(out_dir))


def stage_blob(stage: Any) -> bytes:
    """The stage as it is sent to workers: before its setup (no model, no open handles)."""
    if getattr(stage, "_ready", False):
        raise RuntimeError(f"{stage.name}: a stage sent to workers must not be set up in the main process")
    return pickle.dumps(stage)


# --- executors ------------------------------------------------------------------------------------------------


class Executor:
    """Runs tasks (``run(state) -> dict``: a chunk, or a stage's own) and yields each one's result: as they
    finish, or with ``ordered`` in task order. ``blob``: the stage as workers get it (default: pickled
    now, which refuses a stage already set up in this process)."""

    name: str = ""

    def map(self, stage: Any, data_dir: Path, out_dir: Path, tasks: Sequence[Any], blob: bytes | None = None,
            ordered: bool = False) -> Iterator[dict]:
        raise NotImplementedError

    def close(self) -> None:
        """Release what the executor keeps between map calls (worker processes)."""


class SerialExecutor(Executor):
    """In the stage's own process, one chunk after another (what debug runs and 1 worker use)."""

    name = "serial"

    def map(self, stage, data_dir, out_dir, tasks, blob=None, ordered=False):
        state = WorkerState(stage, Path(data_dir), Path(out_dir))
        for task in tasks:
            yield task.run(state)


_WORKER: WorkerState | None = None


_RUN_LOCKS: Any = None  # the run's workspace locks, held by this worker too (pipeline.locks.WorkerLocks)


def _pool_init(blob: bytes, data_dir: str, out_dir: str, parent: int, bound: bool, locks: Any) -> None:
    global _WORKER, _RUN_LOCKS
    _RUN_LOCKS = locks  # kept open for this worker's life: the data directory stays locked while it lives
    die_with_parent(parent, bound)
    _WORKER = make_worker_state(blob, data_dir, out_dir)


PR_SET_PDEATHSIG = 1  # <linux/prctl.h>
PR_GET_PDEATHSIG = 2


def _prctl(option: int, arg: Any) -> int:
    import ctypes

    libc = ctypes.CDLL(None, use_errno=True)
    return libc.prctl(ctypes.c_int(option), arg, ctypes.c_ulong(0), ctypes.c_ulong(0), ctypes.c_ulong(0))


def death_signal() -> int:
    """The signal this process gets when its parent dies (PR_GET_PDEATHSIG; 0: none or not Linux)."""
    import ctypes
    import sys

    if sys.platform != "linux":
        return 0
    sig = ctypes.c_int(0)
    return sig.value if _prctl(PR_GET_PDEATHSIG, ctypes.byref(sig)) == 0 else 0


def die_with_parent(parent: int, bound: bool) -> None:
    """End this process (a pool worker) when the run that started it (pid ``parent``) ends, however it
    ends: a worker that outlived a killed run would go on writing into the folder its rerun writes, or
    idle forever (its queue never reports end-of-file: every worker holds its writing end).

    On Linux (``bound``: the pool was started from the main thread) the kernel sends SIGKILL when the
    parent dies (PR_SET_PDEATHSIG). It fires when the *thread* that started the worker ends, which for the
    main thread is when the process does; concurrent.futures starts every worker in the thread that
    calls ``submit`` (Python 3.11: all at the first submit under fork, on demand under spawn), so a pool
    opened from another thread is not bound and is reopened when used from the main thread (see
    :meth:`LocalPoolExecutor._open`). The parent may have died before the request: then this process
    already has another parent, and exits. Elsewhere, or unbound, a watcher thread polls the parent pid.
    A chunk it was writing is left as temp files, which the next run removes."""
    import ctypes
    import signal
    import sys
    import threading

    if bound and sys.platform == "linux" and _prctl(PR_SET_PDEATHSIG, ctypes.c_ulong(signal.SIGKILL)) == 0:
        if os.getppid() != parent:
            os._exit(1)
        return

    def watch() -> None:
        while True:
            if os.getppid() != parent:
                os._exit(1)
            time.sleep(0.5)

    threading.Thread(target=watch, name="exit-with-parent", daemon=True).start()


def _pool_run(task: Any) -> dict:
    assert _WORKER is not None, "worker not initialised"
    return run_task(_WORKER, task)


class LocalPoolExecutor(Executor):
    """A pool of ``workers`` processes on this machine, each keeping its stage (and model) for all the
    chunks it is given.

    Forked when that is safe (Linux, and this process runs no other thread: a fork copies only the
    calling thread, so a lock another thread held would stay locked in the child forever), else spawned.
    A forked worker starts at once with the project already imported, and with what the stage's
    :meth:`~pipeline.runner.Stage.preload` imports (torch, for a model); a spawned one imports it all again
    (a second or two each for torch and the stage).

    Workers end with the process that started them, killed or not (:func:`die_with_parent`), and hold
    its workspace lock (:mod:`pipeline.locks`) while they live: no rerun takes the data directory while a
    worker of the last run could still write into it."""

    name = "local"

    def __init__(self, workers: int, keep: bool = False):
        self.workers = workers
        self.keep = keep  # keep the pool between map calls (until close): one start per run, not per map
        self._pool = None
        self._key = None

    def _open(self, stage, data_dir, out_dir, blob, n: int):
        import concurrent.futures as cf
        import multiprocessing as mp
        import threading

        from pipeline.locks import for_workers

        # workers are started by the thread that submits: bound to this process's life from the main thread only
        bound = threading.current_thread() is threading.main_thread()
        key = (blob, str(data_dir), str(out_dir), bound)
        if self._pool is not None and self._key == key:
            return self._pool
        self.close()
        if start_method() == "fork":
            stage.preload()  # forked workers inherit what it imports (it may start a thread: checked again below)
        self._pool = cf.ProcessPoolExecutor(n, mp_context=mp.get_context(start_method()), initializer=_pool_init,
                                            initargs=(blob, str(data_dir), str(out_dir), os.getpid(), bound,
                                                      for_workers()))
        self._key = key
        return self._pool

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool, self._key = None, None

    def map(self, stage, data_dir, out_dir, tasks, blob=None, ordered=False):
        import concurrent.futures as cf

        blob = blob or stage_blob(stage)
        pool = self._open(stage, data_dir, out_dir, blob, self.workers if self.keep else max(1, min(self.workers, len(tasks))))
        futures = [pool.submit(_pool_run, t) for t in tasks]
        try:
            for fut in (futures if ordered else cf.as_completed(futures)):
                yield fut.result()
        except BaseException:
            for f in futures:
                f.cancel()
            self.close()
            raise
        if not self.keep:
            self.close()


def start_method() -> str:
    """``fork`` where a fork is safe (Linux, a single thread in this process), else ``spawn``."""
    import sys
    import threading

    return "fork" if sys.platform == "linux" and threading.active_count() == 1 else "spawn"


class RayExecutor(Executor):
    """Chunks on Ray: tasks for stages without a model, a fixed set of actors holding the model otherwise.

    ``ray.init`` is called once per process (``address`` None starts a local instance with ``workers``
    CPUs, or all of them); a cluster is joined with ``address: auto`` from a node of it."""

    name = "ray"

    def __init__(self, params: RayParams, workers: int = 0):
        self.params = params
        self.workers = workers

    def _init(self):
        import ray

        if not ray.is_initialized():
            p = self.params
            kwargs: dict[str, Any] = {"log_to_driver": False, "configure_logging": False}
            from domain.numerics import worker_env  # the same kernels on every node (domain/numerics.py)

            env = {**worker_env(), **{k: os.environ[k] for k in ("HF_HUB_OFFLINE", "TOKENIZERS_PARALLELISM") if k in os.environ}}
            kwargs["runtime_env"] = {"env_vars": env}
            if p.address is None:
                kwargs["include_dashboard"] = p.include_dashboard
                if self.workers:
                    kwargs["num_cpus"] = self.workers
                if p.object_store_mb:
                    kwargs["object_store_memory"] = p.object_store_mb * 1024 * 1024
            else:
                kwargs["address"] = p.address
            ray.init(**kwargs)
        return ray

    def map(self, stage, data_dir, out_dir, tasks, blob=None, ordered=False):
        ray = self._init()
        p = self.params
        blob_ref = ray.put(blob or stage_blob(stage))
        args = (str(data_dir), str(out_dir))
        actors: list = []
        if getattr(stage, "uses_model", False):
            n_actors = min(len(tasks), _actor_count(ray, stage.name, p))
            actor_cls = ray.remote(_RayChunkActor).options(num_cpus=p.num_cpus, num_gpus=p.num_gpus)
            actors = [actor_cls.remote(blob_ref, *args) for _ in range(n_actors)]
            slots = [(a.run.remote, p.max_in_flight or 2) for a in actors]  # a finished chunk frees its actor's slot
        else:
            fn = ray.remote(_ray_task).options(num_cpus=p.num_cpus, max_retries=0)
            cpus = max(1, int(ray.cluster_resources().get("CPU", 1) // p.num_cpus))
            slots = [(lambda task: fn.remote(blob_ref, *args, task), p.max_in_flight or 2 * cpus)]
        try:
            yield from _drain(ray, slots, tasks, ordered)
        finally:
            for actor in actors:  # free the model and the actor's CPUs / GPUs for the next stage
                ray.kill(actor)


def _actor_count(ray, stage: str, p: RayParams) -> int:
    """Model actors for a stage: ``actors_per_node`` on every alive node, each within what the node has
    (its GPUs / num_gpus, or CPUs / num_cpus); 0 = as many as that allows."""
    total = 0
    for node in (n for n in ray.nodes() if n.get("Alive")):
        res = node.get("Resources", {})
        fits = int(res.get("GPU", 0) // p.num_gpus) if p.num_gpus > 0 else int(res.get("CPU", 0) // p.num_cpus)
        total += min(fits, p.actors_per_node) if p.actors_per_node else fits
    if total < 1:
        need = f"{p.num_gpus:g} GPU" if p.num_gpus > 0 else f"{p.num_cpus:g} CPU"
        raise RuntimeError(f"{stage}: no node of the Ray cluster can hold an actor with {need} "
                           f"(executor.ray.num_gpus / num_cpus)")
    return total


def _drain(ray, slots: list[tuple[Callable, int]], tasks: Sequence[Any], ordered: bool = False) -> Iterator[dict]:
    """Submit ``tasks`` through ``slots`` (a submit call and how many tasks it may have in flight: one per
    actor, or one for all tasks), in task order, and yield each result as it finishes (``ordered``: in
    task order, holding those that finish early)."""
    queue = list(enumerate(tasks))
    owner: dict[Any, tuple[int, int]] = {}  # object ref -> (slot, task index)
    busy = [0] * len(slots)
    held: dict[int, dict] = {}
    nxt = 0
    try:
        while queue or owner:
            for i, (submit, cap) in enumerate(slots):
                while queue and busy[i] < cap:
                    j, task = queue.pop(0)
                    owner[submit(task)] = (i, j)
                    busy[i] += 1
            done, _ = ray.wait(list(owner), num_returns=1)
            slot, j = owner.pop(done[0])
            busy[slot] -= 1
            if not ordered:
                yield ray.get(done[0])
                continue
            held[j] = ray.get(done[0])
            while nxt in held:
                yield held.pop(nxt)
                nxt += 1
    except BaseException:
        for ref in owner:
            ray.cancel(ref)
        raise


_RAY_STATES: dict[tuple, WorkerState] = {}


def _ray_task(blob: bytes, data_dir: str, out_dir: str, task: Any) -> dict:
    """A Ray task: the stage is unpickled (and later set up) once per Ray worker process and kept."""
    import hashlib

    key = (hashlib.sha256(blob).hexdigest(), data_dir, out_dir)
    state = _RAY_STATES.get(key)
    if state is None:
        _RAY_STATES.clear()  # one stage per worker process at a time: do not keep old models alive
        state = _RAY_STATES[key] = make_worker_state(blob, data_dir, out_dir)
    return run_task(state, task)


class _RayChunkActor:
    """A Ray actor that holds one stage, and so its model, for all the chunks it is given."""

    def __init__(self, blob: bytes, data_dir: str, out_dir: str):
        self.state = make_worker_state(blob, data_dir, out_dir)

    def run(self, task: Any) -> dict:
        return run_task(self.state, task)


def executor_for(params: ExecutorParams | None, stage: Any, n_tasks: int, keep: bool = False) -> Executor:
    """The executor that runs ``n_tasks`` tasks of ``stage`` under ``params`` (serial when there is nothing
    to spread); ``keep``: a local pool stays up between map calls until closed."""
    if params is None:
        return SerialExecutor()
    params = params.for_stage(stage.name)
    if params.backend == "ray":
        return RayExecutor(params.ray, params.workers) if n_tasks > 0 else SerialExecutor()
    workers = params.workers or available_cores()
    if workers <= 1 or n_tasks <= 1:
        return SerialExecutor()
    return LocalPoolExecutor(workers, keep)
