"""Benchmark: dedup at scale (candidate retrieval + exact BERTScore) against all-pairs BERTScore.

Usage (from the repository root)::

    OMP_NUM_THREADS=1 python bench/bench_dedup.py [--n 100000] [--ref 2000] [--k 8,16,64] [--workers 2]

Scenes are template scenes (``TemplateBackend``, scene i drawn with ``default_rng([seed, i])``); a share
``--dup`` of them is replaced by an edited copy of an earlier scene (the same text; words swapped,
replaced by another scene's words or deleted; a sentence dropped), so some planted copies fall below the
threshold and some above.

1. Scale (``--n``, first, so the peak memory is its own): ``stages.dedup.find_duplicates`` on N scenes
   with ``--candidates`` and ``--workers``; wall time, peak RSS of this process and of the largest encoder
   worker, exact BERTScore evaluations against N^2.
2. Accuracy (``--ref``): the all-pairs keep-first reference, computed with the exact F1 of every pair
   (``stages.dedup.bertscore_f1`` on the same token embeddings; checked against
   ``bert_score.BERTScorer.score`` on a sample of pairs), against ``find_duplicates`` with each k of
   ``--k``: recall (all-pairs drops found with the same match) and precision (drops that all-pairs makes
   with the same match). Exit status 1 if the F1 check or a target (recall, precision >= 0.99 at the
   default k; 100k: <= 15 min, <= 4 GB) fails.
3. ``--tiles``: the retrieval's tile products in GFLOP/s and what they would take for a million scenes.
"""

from __future__ import annotations

import argparse
import os
import resource
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

os.environ.setdefault("HF_HUB_OFFLINE", "1")

from stages.dedup import DedupConfig, Encoder, bertscore_f1, find_duplicates  # noqa: E402
from stages.scenes import ScenesConfig  # noqa: E402
from stages.scenes.template import TemplateBackend  # noqa: E402


def edit(text: str, donor: str, rng: np.random.Generator) -> str:
    """A near-copy of ``text``: unchanged, or 1-12 word swaps / replacements (by words of ``donor``) /
    deletions, or its last sentence dropped."""
    kind = rng.choice(["copy", "swap", "replace", "delete", "sentence"])
    words, other = text.split(), donor.split()
    if kind == "sentence" and text.count(". ") >= 1:
        return text[: text.rindex(". ") + 1]
    for _ in range(int(rng.integers(1, 13)) if kind != "copy" else 0):
        i = int(rng.integers(len(words)))
        if kind == "swap" and i + 1 < len(words):
            words[i], words[i + 1] = words[i + 1], words[i]
        elif kind == "replace":
            words[i] = other[int(rng.integers(len(other)))]
        elif kind == "delete" and len(words) > 3:
            del words[i]
    return " ".join(words)


def make_texts(n: int, seed: int, dup: float) -> tuple[list[str], dict[int, int]]:
    """n template scene descriptions; ``planted``: {index: the earlier index it is an edited copy of}."""
    backend = TemplateBackend.from_config(ScenesConfig())
    texts = [backend.generate(i, np.random.default_rng([seed, i]))["description"] for i in range(n)]
    planted = {}
    for i in range(1, n):
        rng = np.random.default_rng([seed, i, 1])
        if rng.random() < dup:
            j, donor = int(rng.integers(i)), int(rng.integers(n))
            texts[i] = edit(texts[j], texts[donor], rng)
            planted[i] = j
    return texts, planted


def all_pairs(texts: list[str], encoder: Encoder, threshold: float) -> tuple[dict[int, tuple[int, float]], int]:
    """Keep-first over every earlier kept scene, from the exact F1 of every pair (lower triangle)."""
    enc = encoder.encode(texts)
    kept, out = [0], {}
    for i in range(1, len(texts)):
        tok, w = enc.sentence(i)
        a = enc.offsets[i]
        f = bertscore_f1(tok, w, enc.tokens[:a], enc.weights[:a], enc.offsets[:i])
        b = kept[int(np.argmax(f[kept]))]  # the first maximum: the earliest of equal scores
        if f[b] > threshold:
            out[i] = (b, float(f[b]))
        else:
            kept.append(i)
    return out, len(texts) * (len(texts) - 1) // 2


def check_f1(texts: list[str], planted: dict[int, int], encoder: Encoder, pairs: int,
             rng: np.random.Generator) -> float:
    """Largest |bertscore_f1 - BERTScorer.score F1| over random pairs, half of them planted copies."""
    enc = encoder.encode(texts)
    copies = rng.choice(sorted(planted), size=pairs // 2)
    i = np.concatenate([copies, rng.integers(len(texts), size=pairs - pairs // 2)])
    j = np.concatenate([[planted[c] for c in copies], rng.integers(len(texts), size=pairs - pairs // 2)])
    ours = [bertscore_f1(*enc.sentence(a), *enc.sentence(b), np.array([0]))[0] for a, b in zip(i, j)]
    _, _, lib = encoder.scorer.score([texts[a] for a in i], [texts[b] for b in j], batch_size=64)
    return float(np.abs(np.array(ours) - lib.numpy()).max())


def agreement(found: dict, ref: dict) -> tuple[float, float, float]:
    same = [i for i in found if i in ref and found[i][0] == ref[i][0]]
    recall = len(same) / len(ref) if ref else 1.0
    precision = len(same) / len(found) if found else 1.0
    diff = max((abs(found[i][1] - ref[i][1]) for i in same), default=0.0)
    return recall, precision, diff


def tile_rates(blocks=(64, 1024, 4096), dims: int = 384, seconds: float = 2.0) -> list[str]:
    """The retrieval's matrix product (a block of B pooled vectors against a tile of kept ones, as
    ``stages.dedup`` sizes it) in GFLOP/s on this process's threads, and what the N^2/2 products of a
    million all-kept scenes would take at that rate (the top-k selection over them comes on top)."""
    from stages.dedup import _TILE_ELEMENTS

    rng = np.random.default_rng(0)
    lines = ["", f"retrieval tiles ({dims} dims, {_TILE_ELEMENTS:,d} cosines a tile)",
             f"  {'block':>6} {'tile':>8} {'GFLOP/s':>8} {'1M scenes, h':>13}"]
    for b in blocks:
        t = _TILE_ELEMENTS // b
        q, kept = rng.random((b, dims), dtype=np.float32), rng.random((dims, t), dtype=np.float32)
        n, t0 = 0, time.perf_counter()
        while time.perf_counter() - t0 < seconds:
            q @ kept
            n += 1
        rate = 2 * b * t * dims * n / (time.perf_counter() - t0)
        lines.append(f"  {b:6d} {t:8d} {rate / 1e9:8.0f} {1e12 / 2 * dims * 2 / rate / 3600:13.2f}")
    return lines


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=100_000, help="scenes of the scale run (0: skip it)")
    ap.add_argument("--ref", type=int, default=2000, help="scenes of the all-pairs comparison (0: skip it)")
    ap.add_argument("--k", default="8,16,64", help="candidates per scene for the comparison, comma-separated")
    ap.add_argument("--candidates", type=int, default=DedupConfig.candidates, help="candidates of the scale run")
    ap.add_argument("--workers", type=int, default=2, help="encoder processes of the scale run")
    ap.add_argument("--block", type=int, default=4096, help="block size (scenes decided together)")
    ap.add_argument("--dup", type=float, default=0.1, help="share of planted near-copies")
    ap.add_argument("--tiles", action="store_true", help="also time the retrieval's tile products")
    ap.add_argument("--threshold", type=float, default=DedupConfig.threshold)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    import torch

    torch.set_num_threads(1)
    threads = os.environ.get("OMP_NUM_THREADS", "unset")
    ok = True
    lines = [f"dedup benchmark: threshold {args.threshold}, block {args.block}, OMP_NUM_THREADS={threads}, "
             f"{os.cpu_count()} CPUs"]

    if args.n:
        texts, planted = make_texts(args.n, args.seed, args.dup)
        encoder = Encoder(DedupConfig(workers=args.workers))
        stats: dict = {}
        t0 = time.perf_counter()
        found = find_duplicates(texts, args.threshold, candidates=args.candidates, encoder=encoder,
                                block_size=args.block, stats=stats)
        wall = time.perf_counter() - t0
        encoder.close()
        me, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
        rss, child = me.ru_maxrss / 1024, kids.ru_maxrss / 1024  # Linux: KiB; children: the largest one
        total = rss + args.workers * child if args.workers > 1 else rss
        cpu_main, cpu_workers = me.ru_utime + me.ru_stime, kids.ru_utime + kids.ru_stime
        n2 = args.n * args.n
        hit = sum(1 for i, j in planted.items() if found.get(i, (None,))[0] == j)
        lines += [
            "",
            f"scale: {args.n} template scenes ({len(planted)} planted near-copies), k = {args.candidates}, "
            f"{args.workers} encoder workers, block {args.block}",
            f"  {'wall s':>7} {'CPU s main':>10} {'CPU s workers':>13} {'RSS MB main':>11} {'RSS MB worker':>13} "
            f"{'RSS MB all':>10} {'exact evals':>12} {'N^2':>15} {'evals/N^2':>9} {'dropped':>7} {'planted found':>13}",
            f"  {wall:7.0f} {cpu_main:10.0f} {cpu_workers:13.0f} {rss:11.0f} {child:13.0f} {total:10.0f} "
            f"{stats['exact_pairs']:12,d} {n2:15,d} {stats['exact_pairs'] / n2:9.1e} {len(found):7d} "
            f"{hit:6d} / {len(planted)}",
            "  (RSS: peak resident memory; 'all' = main + every worker at the largest worker's peak)",
        ]
        if args.n >= 100_000:
            ok &= wall <= 15 * 60 and total <= 4096

    if args.ref:
        texts, planted = make_texts(args.ref, args.seed + 1, args.dup)
        encoder = Encoder(DedupConfig())
        f1_diff = check_f1(texts, planted, encoder, 300, np.random.default_rng(args.seed))
        t0 = time.perf_counter()
        ref, pairs = all_pairs(texts, encoder, args.threshold)
        t_ref = time.perf_counter() - t0
        ok &= f1_diff <= 1e-5
        lines += [
            "",
            f"accuracy: {args.ref} template scenes ({len(planted)} planted near-copies); all-pairs keep-first "
            f"drops {len(ref)} ({pairs:,d} pairs scored in {t_ref:.0f} s)",
            f"  exact F1 vs bert_score BERTScorer.score on 300 pairs: max |diff| = {f1_diff:.1e}",
            f"  {'k':>4} {'recall':>8} {'precision':>10} {'max |dF1|':>10} {'exact evals':>12} {'N^2':>12} "
            f"{'evals/N^2':>10} {'s':>6}",
        ]
        for k in [int(x) for x in args.k.split(",")]:
            stats = {}
            t0 = time.perf_counter()
            found = find_duplicates(texts, args.threshold, candidates=k, encoder=encoder, block_size=args.block,
                                    stats=stats)
            dt = time.perf_counter() - t0
            recall, precision, diff = agreement(found, ref)
            if k == DedupConfig.candidates:
                ok &= recall >= 0.99 and precision >= 0.99
            lines.append(f"  {k:4d} {recall:8.4f} {precision:10.4f} {diff:10.1e} {stats['exact_pairs']:12,d} "
                         f"{args.ref ** 2:12,d} {stats['exact_pairs'] / args.ref ** 2:10.2e} {dt:6.1f}")
    if args.tiles:
        lines += tile_rates()
    print("\n".join(lines))
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
