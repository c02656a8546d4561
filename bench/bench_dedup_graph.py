"""Benchmark: dedup's candidate graph on N template scenes, and what each word-overlap gate makes of it.

Usage (from the repository root)::

    OMP_NUM_THREADS=1 python bench/bench_dedup_graph.py [--n 100000] [--workers 2] [--sizes 25000,50000]
                                                        [--overlaps 0.45,0.5,0.55,0.6] [--save graph.npz]
    python bench/bench_dedup_graph.py --load graph.npz [--sizes ...] [--overlaps ...]

One dedup run (``stages.dedup.keep_first_texts`` on ``bench/bench_dedup.py``'s template scenes and
planted near-copies, the default configuration with ``dedup.overlap`` 0, the word overlap of every pair
measured) scores every pair that the pooled-cosine gate and the top-k retrieve: the reference the overlap
gates are measured against. ``--save`` keeps that graph (pairs, F1, overlaps, pooled embeddings) and
``--load`` analyses a saved one without the run.

Then for each size S (``--sizes`` and N: the first S scenes; a scene's candidates are earlier scenes, so
their pairs are the ones a run on S scenes retrieves) and each overlap gate (0 = none):

- ``pairs/scene``: the pairs the gate keeps, a scene;
- ``in pair``: the share of scenes in some kept pair (what step 3 must encode at the least);
- ``E``: the scenes step 3 encodes, a scene: the pairs grouped as the stage groups them (a k-means of the
  first S scenes' pooled embeddings, as many clusters as a run on S scenes makes, then
  ``spread_labels`` over the kept pairs), each group encoding its pairs' scenes once;
- ``dropped``, and ``recall`` / ``precision`` of the keep-first drops (dropped scene and the kept scene
  it duplicates) against those of every retrieved pair (gate 0);
- ``max F1 cut``: the highest F1 among the pairs the gate removes (the margin under the threshold), and
  ``min dup ov``: the lowest overlap of a pair above the threshold (the margin over the gate);
- ``nearest``: the kept scenes that have a ``nearest_id`` (a kept candidate among the pairs kept).

The run costs what ``bench/bench_dedup.py`` with ``--overlap 0`` costs (at 100,000 scenes about 50
minutes on 2 workers); the analysis is seconds.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
for p in (ROOT, os.path.join(ROOT, "bench")):
    if p not in sys.path:
        sys.path.insert(0, p)

os.environ.setdefault("HF_HUB_OFFLINE", "1")

from stages.dedup import DedupConfig, keep_first, kmeans, nearest_centroid  # noqa: E402
from stages.dedup.steps import cluster_count, score_groups  # noqa: E402

GRAPH_KEYS = ("q", "c", "f1", "ov", "pooled")


def run_graph(n: int, workers: int, seed: int, dup: float, config: DedupConfig) -> tuple[dict, float]:
    """The scored graph of N scenes (every retrieved pair, no overlap gate) and the run's wall time."""
    import torch

    from bench_dedup import make_texts
    from pipeline.executors import LocalPoolExecutor, SerialExecutor
    from stages.dedup import keep_first_texts

    torch.set_num_threads(1)
    texts, _ = make_texts(n, seed, dup)
    graph: dict = {}
    executor = LocalPoolExecutor(workers) if workers > 1 else SerialExecutor()
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="bench-dedup-graph-") as work:
        keep_first_texts(texts, config, executor=executor, work_dir=work, graph=graph)
    return {k: graph[k] for k in GRAPH_KEYS}, time.perf_counter() - t0


def drops(n: int, q, c, f1, threshold: float) -> tuple[dict[int, int], int]:
    """Keep-first over the pairs (sorted by (q, c)): {dropped position: the kept position it duplicates},
    and how many kept scenes have a nearest kept candidate (``nearest_id``)."""
    kept = np.zeros(n, bool)
    decided = keep_first(list(range(n)), q, c, f1, threshold, kept)
    return ({i: d.nearest for i, d in decided.items() if not d.kept},
            sum(1 for d in decided.values() if d.kept and d.nearest is not None))


def step3_encodings(q, c, cluster) -> int:
    """The scenes step 3 encodes (``stages.dedup.steps.run_steps``): pairs in their query's group after
    ``spread_labels``, each group encoding the scenes of its pairs once."""
    if not len(q):
        return 0
    group = score_groups(q, c, cluster).astype(np.int64)
    n = int(max(q.max(), c.max())) + 1
    return len(np.unique(np.concatenate([group * n + q, group * n + c])))


def clusters_of(pooled: np.ndarray, config: DedupConfig) -> np.ndarray:
    """Each scene's cluster as a run on these scenes makes it (``run_steps``)."""
    s = len(pooled)
    m = min(s, config.sample_scenes)
    return nearest_centroid(pooled, kmeans(pooled[:m], cluster_count(s, m, config)))


def analyse(graph: dict, sizes: list[int], overlaps: list[float], config: DedupConfig) -> list[str]:
    q, c, f1, ov = graph["q"], graph["c"], graph["f1"], graph["ov"]
    if np.isnan(ov).any():
        raise SystemExit("the graph has pairs without a measured word overlap")
    thr = config.threshold
    lines = [f"  {'scenes':>7} {'overlap':>7} {'pairs/scene':>11} {'in pair':>7} {'E':>6} {'dropped':>7} "
             f"{'recall':>8} {'precision':>9} {'max F1 cut':>10} {'min dup ov':>10} {'nearest':>7}"]
    for s in sizes:
        within = q < s
        cluster = clusters_of(graph["pooled"][:s], config)
        ref, _ = drops(s, q[within], c[within], f1[within], thr)
        for g in [0.0] + [x for x in overlaps if x > 0]:
            m = within & (ov >= g)
            cut = within & ~m
            got, nearest = drops(s, q[m], c[m], f1[m], thr)
            same = sum(1 for i, j in got.items() if ref.get(i) == j)
            above = m & (f1 > thr)
            lines.append(
                f"  {s:7d} {g:7.2f} {m.sum() / s:11.2f} {len(np.unique(np.concatenate([q[m], c[m]]))) / s:7.3f} "
                f"{step3_encodings(q[m], c[m], cluster) / s:6.3f} {len(got):7d} "
                f"{same / len(ref) if ref else 1.0:8.5f} {same / len(got) if got else 1.0:9.5f} "
                f"{f1[cut].max() if cut.any() else float('nan'):10.3f} "
                f"{ov[above].min() if above.any() else float('nan'):10.3f} {nearest:7d}")
    return lines


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=100_000, help="scenes of the run")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--sizes", default="", help="smaller prefixes to analyse too, comma-separated")
    ap.add_argument("--overlaps", default="0.45,0.5,0.55,0.6", help="overlap gates to analyse, comma-separated")
    ap.add_argument("--gate", type=float, default=DedupConfig.gate)
    ap.add_argument("--candidates", type=int, default=DedupConfig.candidates)
    ap.add_argument("--threshold", type=float, default=DedupConfig.threshold)
    ap.add_argument("--dup", type=float, default=0.1, help="share of planted near-copies")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--save", help="write the scored graph here (.npz)")
    ap.add_argument("--load", help="analyse this saved graph instead of running")
    args = ap.parse_args(argv)
    config = DedupConfig(threshold=args.threshold, gate=args.gate, overlap=0.0, candidates=args.candidates,
                         device="cpu")
    if args.load:
        with np.load(args.load) as z:
            graph = {k: z[k] for k in GRAPH_KEYS}
        head = f"graph of {len(graph['pooled'])} scenes from {args.load}"
    else:
        graph, wall = run_graph(args.n, args.workers, args.seed, args.dup, config)
        head = (f"graph of {args.n} template scenes (seed {args.seed}, {args.dup:.0%} planted near-copies), "
                f"{len(graph['q']):,d} pairs scored in {wall:.1f} s on {args.workers} workers")
        if args.save:
            np.savez(args.save, **graph)
    n = len(graph["pooled"])
    sizes = sorted({int(s) for s in args.sizes.split(",") if s} | {n})
    if sizes[-1] > n:
        raise SystemExit(f"--sizes go up to {n}")
    overlaps = [float(x) for x in args.overlaps.split(",") if x]
    print(f"dedup graph: threshold {config.threshold}, gate {config.gate}, candidates {config.candidates}, "
          f"cluster_scenes {config.cluster_scenes}; {head}")
    print("\n".join(analyse(graph, sizes, overlaps, config)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
