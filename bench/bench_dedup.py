"""Benchmark: dedup scoring with each sentence encoded once vs bert_score's per-call scoring.

Usage (from the repository root)::

    OMP_NUM_THREADS=1 python bench/bench_dedup.py [--scenes N] [--candidates K]

Generates N template scenes, then decides near-duplicates in order the way the dedup stage does
(each scene against up to K earlier kept scenes), once with ``BERTScorer.score`` called per scene on
its (scene, candidate) pairs — which encodes both sides of every pair — and once with the stage's
``BertScore`` (every sentence encoded once, bert_score's own greedy matching). Prints both timings,
the ratio, and the largest score difference, all from the same run.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

os.environ.setdefault("HF_HUB_OFFLINE", "1")

from stages.dedup import BertScore, DedupConfig, deduplicate  # noqa: E402
from stages.scenes import ScenesConfig  # noqa: E402
from stages.scenes.template import TemplateBackend  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scenes", type=int, default=120)
    ap.add_argument("--candidates", type=int, default=32)
    args = ap.parse_args(argv)
    import torch

    torch.set_num_threads(int(os.environ.get("OMP_NUM_THREADS", "1")))
    backend = TemplateBackend.from_config(ScenesConfig())
    texts = [backend.generate(i, np.random.default_rng(i))["description"] for i in range(args.scenes)]
    # plant near-duplicates so that some scenes are dropped
    for i in range(5, args.scenes, 10):
        texts[i] = texts[i - 5].replace(" a ", " one ", 1)
    scenes = [(f"s{i:04d}", t) for i, t in enumerate(texts)]
    bert = BertScore(DedupConfig())
    k = args.candidates

    def window(scene, refs):  # the same candidate rule for both: the k most recent kept scenes
        return refs[-k:]

    def per_call(scene, refs):
        refs = window(scene, refs)
        _, _, f = bert.scorer.score([scene[1]] * len(refs), [t for _, t in refs], batch_size=64)
        return f.numpy().astype(np.float64)

    cache = {}

    def cached(scene, refs):
        refs = window(scene, refs)
        for sid, t in [scene, *refs]:
            if sid not in cache:
                cache[sid] = bert.encode(t)
        return np.array([bert.f1(cache[scene[0]], cache[r]) for r, _ in refs])

    def run(score):
        t0 = time.perf_counter()
        # deduplicate() passes every earlier kept scene; the scorers keep the last k of them
        pool_scores = []

        def wrapped(scene, refs):
            s = score(scene, refs)
            pool_scores.append(s)
            return np.concatenate([np.full(len(refs) - len(s), -np.inf), s])

        d = deduplicate(scenes, [], wrapped, 0.85)
        return time.perf_counter() - t0, d, pool_scores

    t_call, d_call, s_call = run(per_call)
    t_cache, d_cache, s_cache = run(cached)
    diff = max((float(np.abs(a - b).max()) for a, b in zip(s_call, s_cache) if len(a)), default=0.0)
    pairs = sum(len(s) for s in s_call)
    same = [x.kept for x in d_call] == [x.kept for x in d_cache]
    print(f"dedup scoring benchmark: {args.scenes} scenes, up to {k} candidates each, {pairs} pairs, "
          f"OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS', 'unset')}")
    print(f"BERTScorer.score per scene: {t_call:.2f} s ({pairs / t_call:,.0f} pairs/s)")
    print(f"encode once + greedy match: {t_cache:.2f} s ({pairs / t_cache:,.0f} pairs/s)")
    print(f"speed-up: {t_call / t_cache:.1f}x   max |F1 diff|: {diff:.2e}   same decisions: {same}   "
          f"dropped: {sum(not x.kept for x in d_cache)}")
    return 0 if same and diff < 1e-4 else 1


if __name__ == "__main__":
    raise SystemExit(main())
