"""Steps 1-4 of :mod:`stages.dedup` put together: the tasks in order, then the keep-first decision."""

from __future__ import annotations

import hashlib
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from pipeline.store import fingerprint
from stages.dedup.retrieval import kmeans, spread_labels
from stages.dedup.tasks import BlockSource, EncodeTask, RetrieveTask, ScoreTask

if TYPE_CHECKING:
    from stages.dedup import DedupConfig


@dataclass(frozen=True)
class Decision:
    kept: bool
    nearest: int | None  # the best-scoring kept candidate's position; None: no kept candidate
    score: float | None  # its BERTScore F1 (rescaled when a baseline is set)


def keep_first(positions: Sequence[int], q: np.ndarray, c: np.ndarray, f1: np.ndarray, threshold: float,
               kept: np.ndarray) -> dict[int, Decision]:
    """The keep-first decision for ``positions`` (increasing) from the scored pairs (q > c, f1), sorted
    by (q, c). ``kept`` (bool, one per position) holds the decided scenes' status and is updated in place:
    positions not in ``positions`` must already be decided. Pure; O(len(positions) + pairs)."""
    out: dict[int, Decision] = {}
    lo = np.searchsorted(q, positions, side="left")
    hi = np.searchsorted(q, positions, side="right")
    for i, a, z in zip(positions, lo.tolist(), hi.tolist()):
        cand, score = c[a:z], f1[a:z]
        live = kept[cand]
        if not live.any():
            out[i] = Decision(True, None, None)
            kept[i] = True
            continue
        cand, score = cand[live], score[live]
        b = int(np.argmax(score))  # the first maximum: the earliest of equal scores (cand is increasing)
        best = float(score[b])
        out[i] = Decision(not best > threshold, int(cand[b]), best)
        kept[i] = out[i].kept
    return out


def closest_duplicate(gated: np.ndarray, f1: np.ndarray, threshold: float) -> float | None:
    """The lowest value of a gated quantity (``gated``, one per scored pair: the word overlap, or the word
    overlap plus the pooled cosine) among the scored pairs above ``threshold``: how close the closest
    near-duplicate came to that gate (None: no such pair, or nothing computed, NaN). A run whose value sits
    just above the gate may have lost pairs just below it (:data:`GATE_MARGIN`)."""
    above = gated[(f1 > threshold) & ~np.isnan(gated)]
    return float(above.min()) if len(above) else None


# the stage warns when a near-duplicate's word overlap, or its word overlap plus pooled cosine, is within
# this of its gate: on the benchmark's 100,000 template scenes the lowest were 0.606 and 1.521, 0.056 above
# the 0.55 overlap gate and 0.051 above the 1.47 joint gate; no pair the overlap gate cut scored above 0.823,
# and none the joint gate cut above 0.812
GATE_MARGIN = 0.05


def gate_warning(closest: float | None, gate: float, param: str, what: str) -> str | None:
    """The stage's warning when the closest near-duplicate's ``what`` (:func:`closest_duplicate`) is within
    :data:`GATE_MARGIN` of its gate ``param`` = ``gate``; None otherwise (or when the gate is off, 0)."""
    if closest is None or gate <= 0 or closest >= gate + GATE_MARGIN:
        return None
    return (f"dedup: warning: a near-duplicate pair's {what} is only {closest:.3f}, within {GATE_MARGIN} of "
            f"{param} ({gate}): pairs just below the gate may be near-duplicates too; lower {param} for this "
            f"text (0 turns the gate off)")


def gate_warnings(stats: dict, config: DedupConfig) -> list[str]:
    """The warnings of both word gates from a run's ``stats`` (``duplicate_overlap``, ``duplicate_joint``)."""
    found = [gate_warning(stats["duplicate_overlap"], config.overlap, "dedup.overlap", "word overlap"),
             gate_warning(stats["duplicate_joint"], config.joint, "dedup.joint", "word overlap + pooled cosine")]
    return [w for w in found if w]


def cluster_count(seen: int, sample: int, config: DedupConfig) -> int:
    """How many k-means clusters a run that has seen ``seen`` scenes makes from its ``sample`` first ones:
    one per ``config.cluster_scenes`` scenes, at least 1, and at most one per 8 sampled scenes."""
    return min(max(1, round(seen / config.cluster_scenes)), max(1, sample // 8))


def score_groups(q: np.ndarray, c: np.ndarray, cluster: np.ndarray) -> np.ndarray:
    """Step 3's group of each pair (q, c): its query's cluster after :func:`spread_labels` over the pairs."""
    return spread_labels(q, c, cluster)[q]


def run_steps(sources: list[BlockSource], n: int, config: DedupConfig, work: Path, run_map, idf: tuple | None,
         base_fp: str, decide: Sequence[int], kept: np.ndarray, stats: dict | None = None,
         graph: dict | None = None) -> dict[int, Decision]:
    """Steps 1-4 over blocks of ``config.block`` positions (``sources[b]``: block b's texts), deciding the
    positions ``decide`` (increasing; the others up to the last of them are decided already in ``kept``).
    ``graph``, if given, receives the scored pairs sorted by (q, c) (``q``, ``c`` positions, ``f1``, ``ov``:
    their word overlap, computed whatever the word gates, ``cos``: their pooled cosine), each scene's ``cluster`` and ``pooled``
    embeddings (n, D): what ``bench/bench_dedup_graph.py`` analyses."""
    if not len(decide):
        return {}
    work.mkdir(parents=True, exist_ok=True)
    clock = _Clock()
    block = config.block
    last = max(decide) // block
    enc_fp = [fingerprint([base_fp, "encode", b, s.texts, s.segments]) for b, s in enumerate(sources[:last + 1])]
    done = list(run_map([EncodeTask(b, enc_fp[b], str(work), sources[b]) for b in range(last + 1)]))
    encoded = sum(r["encoded"] for r in done)
    clock.lap("encode", done)
    # clusters: k-means on the first sample_scenes pooled embeddings (blocks in order)
    seen = min(n, (last + 1) * block)
    m = min(seen, config.sample_scenes)
    sample = np.concatenate([np.load(work / f"block-{b:05d}.npy") for b in range((m + block - 1) // block)])[:m]
    centroids = kmeans(sample, cluster_count(seen, m, config))
    clock.lap("cluster")
    blocks = sorted({p // block for p in decide})
    measure = graph is not None
    fp = fingerprint([base_fp, "retrieve-ov", config.candidates, config.gate, config.overlap, measure, config.joint,
                      hashlib.sha256(centroids.tobytes()).hexdigest()])
    found = list(run_map([RetrieveTask(b, fingerprint([fp, enc_fp[: b + 1]]), str(work), block, config.candidates,
                                       config.gate, centroids, config.overlap, measure, config.joint) for b in blocks]))
    clock.lap("retrieve", found)
    q = np.concatenate([r["q"] for r in found]) if found else np.zeros(0, np.int64)
    c = np.concatenate([r["c"] for r in found]) if found else np.zeros(0, np.int64)
    ov = np.concatenate([r["ov"] for r in found]) if found else np.zeros(0, np.float32)
    cos = np.concatenate([r["cos"] for r in found]) if found else np.zeros(0, np.float32)
    cluster = np.full(n, -1, np.int64)
    for r in found:
        cluster[r["b"] * block: r["b"] * block + len(r["cluster"])] = r["cluster"]
    # step 3, by group of the query: the clusters, moved towards the scenes' partners (spread_labels); a
    # pair's candidate from another group is encoded there too
    group = score_groups(q, c, cluster)
    order = np.lexsort((c, q, group))
    q, c, ov, cos, group = q[order], c[order], ov[order], cos[order], group[order]
    bounds = np.flatnonzero(np.diff(np.concatenate([[-1], group, [-2]]))) if len(q) else np.zeros(1, np.int64)
    tasks = [ScoreTask(int(group[a]), str(work), block, q[a:z], c[a:z], idf) for a, z in zip(bounds[:-1], bounds[1:])]
    clock.lap("group")
    scored = list(run_map(tasks))
    clock.lap("score", scored)
    f1 = np.concatenate([r["f1"] for r in scored]) if scored else np.zeros(0)
    order = np.lexsort((c, q))
    q, c, ov, cos, f1 = q[order], c[order], ov[order], cos[order], f1[order]
    if stats is not None:
        stats.update(duplicate_overlap=closest_duplicate(ov, f1, config.threshold),
                     duplicate_joint=closest_duplicate(ov + cos.astype(np.float64), f1, config.threshold),
                     retrieved_pairs=sum(r["retrieved"] for r in found), exact_pairs=int(len(q)), encoded=encoded, rescored=sum(r["encoded"] for r in scored),
                     clusters=int(len(centroids)), score_tasks=len(tasks))
    if graph is not None:
        graph.update(q=q, c=c, f1=f1, ov=ov, cos=cos, cluster=cluster,
                     pooled=np.concatenate([np.load(work / f"block-{b:05d}.npy") for b in range(last + 1)])[:n])
    out = keep_first(list(decide), q, c, f1, config.threshold, kept)
    clock.lap("decide")
    if stats is not None:
        stats.update(kept=int(kept[: n].sum()), steps=clock.steps)
    return out


def steps_line(steps: dict[str, dict[str, float]]) -> str:
    """The steps' times (``stats["steps"]``) in one line: ``name wall s`` and, for a step run as tasks,
    ``wall/busy s (tasks, longest s)``: the tasks' summed busy seconds (over the wall time: how many
    workers the step kept busy), how many tasks and the longest one."""
    return ", ".join(f"{k} {v['wall']:.1f} s" if not v["tasks"] else
                     f"{k} {v['wall']:.1f}/{v['busy']:.1f} s ({v['tasks']} task{'s' if v['tasks'] > 1 else ''}, "
                     f"longest {v['longest']:.1f} s)"
                     for k, v in steps.items())


class _Clock:
    """Each step's wall time in the stage's process and, for the steps run as tasks, the tasks' summed
    busy seconds (``busy`` in their results), the longest task's and the number of tasks: ``steps``
    {name: {"wall", "busy", "longest", "tasks"}}. For the steps the stage's process runs itself (cluster,
    group, decide) busy and longest are the wall time and tasks 0. On W workers a step takes at least
    max(busy / W, longest)."""

    def __init__(self):
        self.steps: dict[str, dict[str, float]] = {}
        self._t = time.perf_counter()

    def lap(self, name: str, results: Sequence[dict] | None = None) -> None:
        now = time.perf_counter()
        wall = now - self._t
        busy = [wall] if results is None else [r["busy"] for r in results]
        self.steps[name] = {"wall": wall, "busy": float(sum(busy)), "longest": max(busy, default=0.0),
                            "tasks": 0 if results is None else len(busy)}
        self._t = now
