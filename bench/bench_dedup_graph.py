"""Benchmark: dedup's candidate graph on N template scenes, and what each word gate makes of it.

Usage (from the repository root)::

    OMP_NUM_THREADS=1 python bench/bench_dedup_graph.py [--n 100000] [--workers 2] [--sizes 25000,50000]
                                                        [--overlaps 0.45,0.5,0.55,0.6] [--joints 1.45,1.47,1.5]
                                                        [--save graph.npz]
    python bench/bench_dedup_graph.py --load graph.npz [--sizes ...] [--overlaps ...] [--joints ...]

One dedup run (``stages.dedup.keep_first_texts`` on ``bench/bench_dedup.py``'s template scenes and
planted near-copies, the default configuration with ``dedup.overlap`` and ``dedup.joint`` 0, the word
overlap of every pair measured) scores every pair that the pooled-cosine gate and the top-k retrieve: the
reference the word gates are measured against. ``--save`` keeps that graph (pairs, F1, overlaps, pooled
cosines, pooled embeddings) and ``--load`` analyses a saved one without the run (a graph saved without
the cosines gets them from the pooled embeddings).

Then for each size S (``--sizes`` and N: the first S scenes; a scene's candidates are earlier scenes, so
their pairs are the ones a run on S scenes retrieves), each overlap gate and each joint gate (word overlap
plus pooled cosine; 0 = none; every joint gate with every overlap gate):

- ``pairs/scene``: the pairs the gate keeps, a scene;
- ``in pair``: the share of scenes in some kept pair (what step 3 must encode at the least);
- ``E``: the scenes step 3 encodes, a scene: the pairs grouped as the stage groups them (a k-means of the
  first S scenes' pooled embeddings, as many clusters as a run on S scenes makes, then
  ``spread_labels`` over the kept pairs), each group encoding its pairs' scenes once;
- ``dropped``, and ``recall`` / ``precision`` of the keep-first drops (dropped scene and the kept scene
  it duplicates) against those of every retrieved pair (gate 0);
- ``max F1 cut``: the highest F1 among the pairs the gate removes (the margin under the threshold), and
  ``min dup ov`` and ``min dup joint``: the lowest overlap, and overlap plus cosine, of a pair above the
  threshold that the gates keep (the margins over the gates);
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

GRAPH_KEYS = ("q", "c", "f1", "ov", "cos", "pooled")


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


def analyse(graph: dict, sizes: list[int], overlaps: list[float], config: DedupConfig,
            joints: list[float] = ()) -> list[str]:
    q, c, f1, ov = graph["q"], graph["c"], graph["f1"], graph["ov"]
    if np.isnan(ov).any():
        raise SystemExit("the graph has pairs without a measured word overlap")
    cos = graph.get("cos")
    if cos is None:
        cos = np.einsum("nd,nd->n", graph["pooled"][q], graph["pooled"][c])
    joint = ov.astype(np.float64) + cos
    thr = config.threshold
    gates = [(0.0, 0.0)] + [(g, j) for g in overlaps if g > 0 for j in [0.0] + [x for x in joints if x > 0]]
    lines = [f"  {'scenes':>7} {'overlap':>7} {'joint':>5} {'pairs/scene':>11} {'in pair':>7} {'E':>6} {'dropped':>7} "
             f"{'recall':>8} {'precision':>9} {'max F1 cut':>10} {'min dup ov':>10} {'min dup joint':>13} {'nearest':>7}"]
    for s in sizes:
        within = q < s
        cluster = clusters_of(graph["pooled"][:s], config)
        ref, _ = drops(s, q[within], c[within], f1[within], thr)
        for g, j in gates:
            m = within & (ov >= g) & ((joint >= j) if j > 0 else True)
            cut = within & ~m
            got, nearest = drops(s, q[m], c[m], f1[m], thr)
            same = sum(1 for i, d in got.items() if ref.get(i) == d)
            above = m & (f1 > thr)
            lines.append(
                f"  {s:7d} {g:7.2f} {j:5.2f} {m.sum() / s:11.2f} {len(np.unique(np.concatenate([q[m], c[m]]))) / s:7.3f} "
                f"{step3_encodings(q[m], c[m], cluster) / s:6.3f} {len(got):7d} "
                f"{same / len(ref) if ref else 1.0:8.5f} {same / len(got) if got else 1.0:9.5f} "
                f"{f1[cut].max() if cut.any() else float('nan'):10.3f} "
                f"{ov[above].min() if above.any() else float('nan'):10.3f} "
                f"{joint[above].min() if above.any() else float('nan'):13.3f} {nearest:7d}")
    return lines


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=100_000, help="scenes of the run")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--sizes", default="", help="smaller prefixes to analyse too, comma-separated")
    ap.add_argument("--overlaps", default="0.45,0.5,0.55,0.6", help="overlap gates to analyse, comma-separated")
    ap.add_argument("--joints", default="1.45,1.47,1.5", help="joint gates to analyse with each, comma-separated")
    ap.add_argument("--gate", type=float, default=DedupConfig.gate)
    ap.add_argument("--candidates", type=int, default=DedupConfig.candidates)
    ap.add_argument("--threshold", type=float, default=DedupConfig.threshold)
    ap.add_argument("--dup", type=float, default=0.1, help="share of planted near-copies")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--save", help="write the scored graph here (.npz)")
    ap.add_argument("--load", help="analyse this saved graph instead of running")
    args = ap.parse_args(argv)
    config = DedupConfig(threshold=args.threshold, gate=args.gate, overlap=0.0, joint=0.0, candidates=args.candidates,
                         device="cpu")
    if args.load:
        with np.load(args.load) as z:
            graph = {k: z[k] for k in GRAPH_KEYS if k in z.files}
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
    joints = [float(x) for x in args.joints.split(",") if x]
    print("\n".join(analyse(graph, sizes, overlaps, config, joints)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
