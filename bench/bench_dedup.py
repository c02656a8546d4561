"""Benchmark: dedup at scale (``stages.dedup``: encode, retrieve, cluster, score, decide) on 1 and 2
workers side by side, against a reference keep-first result and against all-pairs BERTScore.

Usage (from the repository root)::

    OMP_NUM_THREADS=1 python bench/bench_dedup.py [--n 100000] [--workers 1,2] [--reference bbc70d1]
                                                  [--growth 200000] [--ref 2000] [--tiles]
                                                  [--overlap 0.55] [--joint 1.47]
                                                  [--baseline-overlap 0] [--baseline-joint 0]

Scenes are template scenes (``TemplateBackend``, scene i drawn with ``default_rng([seed, i])``); a share
``--dup`` of them is replaced by an edited copy of an earlier scene (the same text; words swapped,
replaced by another scene's words or deleted; a sentence dropped), so some planted copies fall below the
threshold and some above.

1. Scale (``--n``): ``stages.dedup.keep_first_texts`` on N scenes with each worker count of
   ``--workers`` (the local pool executor; 1 = in the process), each in a fresh process of its own, one
   after the other: wall time, peak RSS of the process and of its largest worker, the peak memory of the
   run (the sum of the proportional set sizes of the process and its workers, sampled every 0.2 s: a
   page the forked workers share counts once), peak scratch (the
   work folder, sampled every 0.2 s), exact BERTScore evaluations, scenes encoded again to score; the
   decisions of every worker count must be identical (exit status 1 otherwise). Under each run, its
   steps: the wall time of each and, for the steps run as tasks (encode, retrieve, score), the tasks'
   summed busy seconds, so what each step costs a scene and how well it kept the workers busy are read
   off directly (``stats["steps"]``).
   ``--baseline-overlap X`` (``--baseline-joint X``): then the same N scenes once more on the most workers
   with ``dedup.overlap`` (``dedup.joint``) X (0: that gate off): its time against the first run's, and
   the recall and precision of the first run's drops against its drops.
   ``--growth M``: then M scenes once with the largest worker count: (time ratio) / (size ratio) from N,
   peak memory of the run, scratch, kept count.
2. Reference (``--reference REV``): the keep-first implementation of commit REV (before the stage ran on
   the executors: top-``--ref-k`` earlier *kept* scenes by pooled cosine, no gate, exact F1; measured
   equal to all-pairs) on the same N scenes: recall and precision of (1) against it, and its wall time.
3. Accuracy (``--ref``): the all-pairs keep-first reference, computed with the exact F1 of every pair
   (``stages.dedup.bertscore_f1``; checked against ``bert_score.BERTScorer.score`` on a sample), against
   the default configuration and the all-pairs configuration of the stage (``gate -1, overlap 0, joint 0,
   candidates 0``).
4. ``--tiles``: the retrieval's tile products in GFLOP/s and what they would take for a million scenes.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

os.environ.setdefault("HF_HUB_OFFLINE", "1")

from stages.dedup import DedupConfig, Encoder, bertscore_f1, find_duplicates  # noqa: E402
from stages.dedup.steps import steps_line  # noqa: E402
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


def tile_rates(blocks=(1024, 2048, 4096), dims: int = 384, seconds: float = 2.0) -> list[str]:
    """The retrieval's matrix product (a block of B pooled vectors against a tile of earlier ones, as
    ``stages.dedup`` sizes it) in GFLOP/s on this process's threads, and what the N^2/2 products of a
    million scenes would take at that rate (the gate and top-k selection over them come on top)."""
    from stages.dedup.retrieval import TILE_ELEMENTS

    rng = np.random.default_rng(0)
    lines = ["", f"retrieval tiles ({dims} dims, {TILE_ELEMENTS:,d} cosines a tile)",
             f"  {'block':>6} {'tile':>8} {'GFLOP/s':>8} {'1M scenes, h':>13}"]
    for b in blocks:
        t = TILE_ELEMENTS // b
        q, kept = rng.random((b, dims), dtype=np.float32), rng.random((dims, t), dtype=np.float32)
        n, t0 = 0, time.perf_counter()
        while time.perf_counter() - t0 < seconds:
            q @ kept
            n += 1
        rate = 2 * b * t * dims * n / (time.perf_counter() - t0)
        lines.append(f"  {b:6d} {t:8d} {rate / 1e9:8.0f} {1e12 / 2 * dims * 2 / rate / 3600:13.2f}")
    return lines


# A separate process samples the work folder's size, so the run keeps a single thread (and forks its pool).
SAMPLER = """
import os, sys, time
root, stop, out = sys.argv[1:4]
run = os.getppid()  # the process of the run: it and its workers are measured


def tree(pid):
    try:
        kids = [int(c) for t in os.listdir(f"/proc/{pid}/task")
                for c in open(f"/proc/{pid}/task/{t}/children").read().split()]
    except OSError:
        return []
    return [pid] + [p for k in kids if k != os.getpid() for p in tree(k)]


def pss(pid):  # proportional set size, kB: a page shared by forked workers counts once in the sum
    try:
        for line in open(f"/proc/{pid}/smaps_rollup"):
            if line.startswith("Pss:"):
                return int(line.split()[1])
    except OSError:
        pass
    return 0


peak = peak_mem = 0
while not os.path.exists(stop):
    total = 0
    for d, _, files in os.walk(root):
        for f in files:
            try:
                total += os.path.getsize(os.path.join(d, f))
            except OSError:
                pass
    peak = max(peak, total)
    peak_mem = max(peak_mem, sum(pss(p) for p in tree(run)))
    time.sleep(0.2)
open(out, "w").write(f"{peak} {peak_mem * 1024}")
"""


def one_run(n: int, seed: int, dup: float, workers: int, config: DedupConfig, out: str) -> None:
    """Run (1) in this process and write its figures and decisions to ``out`` (JSON)."""
    import torch

    from pipeline.executors import LocalPoolExecutor, SerialExecutor
    from stages.dedup import keep_first_texts

    torch.set_num_threads(1)
    texts, _ = make_texts(n, seed, dup)
    work = tempfile.mkdtemp(prefix="bench-dedup-")
    flags = tempfile.mkdtemp(prefix="bench-dedup-sampler-")
    stop, peak_file = os.path.join(flags, "stop"), os.path.join(flags, "peak")
    sampler = subprocess.Popen([sys.executable, "-c", SAMPLER, work, stop, peak_file])
    executor = LocalPoolExecutor(workers) if workers > 1 else SerialExecutor()
    stats: dict = {}
    t0 = time.perf_counter()
    decisions = keep_first_texts(texts, config, executor=executor, work_dir=work, stats=stats)
    wall = time.perf_counter() - t0
    open(stop, "w").close()
    sampler.wait()
    with open(peak_file) as f:
        peak, peak_mem = (int(v) for v in f.read().split())
    os.rmdir(work)
    me, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    found = {i: [d.nearest, d.score] for i, d in enumerate(decisions) if not d.kept}
    with open(out, "w") as f:
        json.dump({"wall": wall, "rss_main": me.ru_maxrss / 1024, "rss_worker": kids.ru_maxrss / 1024,
                   "scratch_peak": peak, "pss_peak": peak_mem, "stats": stats, "found": found}, f)


def reference_run(n: int, seed: int, dup: float, rev: str, k: int, workers: int, out: str) -> None:
    """(2): the implementation of ``stages/dedup.py`` at commit ``rev`` on the same scenes."""
    import importlib

    import torch

    torch.set_num_threads(1)
    src = subprocess.run(["git", "-C", ROOT, "show", f"{rev}:stages/dedup.py"], capture_output=True, text=True,
                         check=True).stdout
    folder = tempfile.mkdtemp(prefix="dedup-ref-")
    with open(os.path.join(folder, "dedup_reference.py"), "w") as f:
        f.write(src)
    sys.path.insert(0, folder)  # an importable module: its encoder workers (spawned) import it by name
    old = importlib.import_module("dedup_reference")
    texts, _ = make_texts(n, seed, dup)
    encoder = old.Encoder(old.DedupConfig(workers=workers))
    t0 = time.perf_counter()
    found = old.find_duplicates(texts, candidates=k, encoder=encoder, block_size=4096)
    wall = time.perf_counter() - t0
    encoder.close()
    with open(out, "w") as f:
        json.dump({"wall": wall, "found": {i: list(v) for i, v in found.items()}}, f)


def _sub(args: list[str]) -> dict:
    with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as f:
        out = f.name
    subprocess.run([sys.executable, os.path.abspath(__file__), *args, "--out", out], check=True)
    with open(out) as f:
        result = json.load(f)
    os.unlink(out)
    result["found"] = {int(i): tuple(v) for i, v in result["found"].items()}
    return result


def _ov(stats: dict, key: str = "duplicate_overlap") -> str:
    v = stats.get(key)
    return "-" if v is None else f"{v:.3f}"


# the DedupConfig fields the bench sets: (option, field), in the order the header prints them; each run's
# subprocess gets them back as options, so a field is added here once
CONFIG_OPTIONS = (("threshold", "threshold"), ("gate", "gate"), ("overlap", "overlap"), ("joint", "joint"),
                  ("candidates", "candidates"), ("block", "block"), ("batch-size", "batch_size"),
                  ("cluster", "cluster_scenes"))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=100_000, help="scenes of the scale run (0: skip it)")
    ap.add_argument("--workers", default="1,2", help="worker counts of the scale run, comma-separated")
    ap.add_argument("--growth", type=int, default=0,
                    help="also run this many scenes with the largest worker count: time and memory growth from --n")
    ap.add_argument("--reference", default=None, help="commit whose stages/dedup.py is the reference (2)")
    ap.add_argument("--ref-k", type=int, default=16, help="candidates of the reference implementation")
    ap.add_argument("--ref", type=int, default=2000, help="scenes of the all-pairs comparison (0: skip it)")
    for option, field in CONFIG_OPTIONS:
        default = getattr(DedupConfig, field)
        ap.add_argument(f"--{option}", dest=field, type=type(default), default=default, help=f"dedup.{field}")
    ap.add_argument("--baseline-overlap", type=float, default=None,
                    help="also the scale run on the most workers with this dedup.overlap (0: off): its time and "
                         "the recall and precision of the first run's drops against it")
    ap.add_argument("--baseline-joint", type=float, default=None,
                    help="the same with this dedup.joint (0: off)")
    ap.add_argument("--dup", type=float, default=0.1, help="share of planted near-copies")
    ap.add_argument("--tiles", action="store_true", help="also time the retrieval's tile products")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--one", type=int, help=argparse.SUPPRESS)  # internal: one scale run with this many workers
    ap.add_argument("--reference-one", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--out", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    settings = {field: getattr(args, field) for _, field in CONFIG_OPTIONS}
    config = DedupConfig(**settings, device="cpu")
    if args.one is not None:
        one_run(args.n, args.seed, args.dup, args.one, config, args.out)
        return 0
    if args.reference_one:
        reference_run(args.n, args.seed, args.dup, args.reference, args.ref_k, max(int(w) for w in args.workers.split(",")), args.out)
        return 0
    import torch

    torch.set_num_threads(1)
    ok = True
    lines = ["dedup benchmark: " + ", ".join(f"{field} {value}" for field, value in settings.items())
             + f", OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS', 'unset')}, {os.cpu_count()} CPUs"]
    if args.n:
        common = ["--n", str(args.n), "--seed", str(args.seed), "--dup", str(args.dup)]
        for option, field in CONFIG_OPTIONS:
            common += [f"--{option}", str(settings[field])]
        runs = {int(w): _sub(common + ["--one", w]) for w in args.workers.split(",")}
        first = next(iter(runs.values()))
        _, planted = make_texts(args.n, args.seed, args.dup)
        hit = sum(1 for i, j in planted.items() if first["found"].get(i, (None,))[0] == j)
        lines += ["", f"scale: {args.n} template scenes ({len(planted)} planted near-copies, {hit} found with "
                      f"their source)",
                  f"  {'workers':>7} {'wall s':>8} {'speed-up':>8} {'RSS MB main':>11} {'RSS MB worker':>13} {'run MB':>7} "
                  f"{'scratch MB':>10} {'B/scene':>7} {'retrieved':>10} {'exact evals':>11} {'rescored':>9} "
                  f"{'clusters':>8} {'dropped':>7} {'dup ov':>6} {'dup joint':>9} {'same':>5}"]
        base = runs[min(runs)]["wall"]
        for w, r in runs.items():
            same = r["found"] == first["found"]
            ok &= same
            st = r["stats"]
            lines.append(f"  {w:7d} {r['wall']:8.1f} {base / r['wall']:8.2f} {r['rss_main']:11.0f} "
                         f"{r['rss_worker'] if w > 1 else 0:13.0f} {r['pss_peak'] / 2**20:7.0f} {r['scratch_peak'] / 1e6:10.1f} "
                         f"{r['scratch_peak'] / args.n:7.0f} {st['retrieved_pairs']:10,d} {st['exact_pairs']:11,d} {st['rescored']:9,d} "
                         f"{st['clusters']:8d} {len(r['found']):7d} {_ov(st):>6} {_ov(st, 'duplicate_joint'):>9} {str(same):>5}")
        for w, r in runs.items():
            lines.append(f"    steps, {w} worker{'s' if w > 1 else ''}: {steps_line(r['stats']['steps'])}")
        for name, value, mine in (("overlap", args.baseline_overlap, args.overlap),
                                  ("joint", args.baseline_joint, args.joint)):
            if value is None:
                continue
            w = max(runs)
            i = common.index(f"--{name}")
            alt = _sub(common[:i + 1] + [str(value)] + common[i + 2:] + ["--one", str(w)])
            recall, precision, diff = agreement(runs[w]["found"], alt["found"])
            st = alt["stats"]
            lines.append(f"  {name} {value} instead, {w} workers: {alt['wall']:.1f} s "
                         f"({alt['wall'] / runs[w]['wall']:.2f}x the time of {name} {mine}), "
                         f"{st['exact_pairs']:,d} exact evals, {st['rescored']:,d} rescored, {len(alt['found'])} dropped; "
                         f"{name} {mine}'s drops against it: recall {recall:.5f}, precision {precision:.5f}, "
                         f"max |dF1| {diff:.1e}")
            lines.append(f"    steps, {w} workers: {steps_line(st['steps'])}")
            ok &= recall >= 0.999 and precision >= 0.999
        if args.growth:
            w = max(runs)
            big = _sub(["--n", str(args.growth)] + common[2:] + ["--one", str(w)])
            r = runs[w]
            growth = (big["wall"] / r["wall"]) / (args.growth / args.n)
            lines += [f"  growth: {args.growth} scenes on {w} workers in {big['wall']:.1f} s, "
                      f"{big['wall'] / r['wall']:.3f}x the time for {args.growth / args.n:.2f}x the scenes: "
                      f"(time ratio) / (size ratio) = {growth:.3f}; peak memory of the run {big['pss_peak'] / 2**30:.2f} GB "
                      f"(RSS {big['rss_main']:.0f} MB main, {big['rss_worker'] if w > 1 else 0:.0f} MB the largest worker); "
                      f"scratch {big['scratch_peak'] / 1e6:.1f} MB = {big['scratch_peak'] / args.growth:.0f} B/scene; "
                      f"{big['stats']['exact_pairs']:,d} exact evals, {big['stats']['rescored']:,d} rescored, "
                      f"{len(big['found'])} dropped, {args.growth - len(big['found'])} kept, "
                      f"lowest word overlap of a pair above the threshold {_ov(big['stats'])}, "
                      f"lowest word overlap + pooled cosine {_ov(big['stats'], 'duplicate_joint')}",
                      f"    steps, {w} workers: {steps_line(big['stats']['steps'])}"]
        if args.reference:
            ref = _sub(common + ["--reference-one", "--reference", args.reference, "--ref-k", str(args.ref_k),
                                 "--workers", args.workers])
            recall, precision, diff = agreement(first["found"], ref["found"])
            lines += [f"  reference ({args.reference}, top-{args.ref_k} earlier kept scenes, no gate, "
                      f"{max(runs)} encoder workers): {len(ref['found'])} dropped in {ref['wall']:.0f} s; "
                      f"recall {recall:.5f}, precision {precision:.5f}, max |dF1| {diff:.1e}"]
            ok &= recall >= 0.999 and precision >= 0.999

    if args.ref:
        texts, planted = make_texts(args.ref, args.seed + 1, args.dup)
        encoder = Encoder(DedupConfig(device="cpu"))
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
            f"  {'gate':>5} {'overlap':>7} {'joint':>5} {'k':>4} {'recall':>8} {'precision':>10} {'max |dF1|':>10} {'exact evals':>12} "
            f"{'rescored':>9} {'s':>6}",
        ]
        for gate, k, overlap, joint in ((args.gate, args.candidates, args.overlap, args.joint), (-1.0, 0, 0.0, 0.0)):
            stats = {}
            t0 = time.perf_counter()
            found = find_duplicates(texts, args.threshold, candidates=k, gate=gate, overlap=overlap, joint=joint,
                                    encoder=encoder, block_size=args.block, stats=stats)
            dt = time.perf_counter() - t0
            recall, precision, diff = agreement(found, ref)
            ok &= recall >= (1.0 if gate <= -1 else 0.999) and precision >= (1.0 if gate <= -1 else 0.999)
            lines.append(f"  {gate:5.2f} {overlap:7.2f} {joint:5.2f} {k:4d} {recall:8.4f} {precision:10.4f} {diff:10.1e} {stats['exact_pairs']:12,d} "
                         f"{stats['rescored']:9,d} {dt:6.1f}")
    if args.tiles:
        lines += tile_rates()
    print("\n".join(lines))
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
