"""Stage 2, dedup: drop scenes whose description is a near-duplicate of an earlier kept one.

Rule (paper Sec. 3.2), keep-first: scenes are taken in index order; a scene is **dropped** iff its
BERTScore F1 against some earlier **kept** scene is above ``dedup.threshold`` (0.85, strict), and it is
then **matched** to the earlier kept scene with the highest F1 (equal F1: the earlier scene). Dropped
scenes never count as earlier scenes, so in a chain A ~ B ~ C where B is dropped, C is compared with A
only. Which of two near-duplicates survives does not depend on chunking.

BERTScore: bert_score's model, tokenizer and idf weights with a local encoder (default: the packaged
all-MiniLM-L6-v2, 6 layers; raw F1, no idf, no baseline rescaling, both available as params), and its
greedy cosine matching, computed by :func:`bertscore_f1` (the library's values: 2e-7 apart measured,
1e-5 checked by the tests).

At scale (1e5-1e6 scenes; N scenes, D = 384 dims, L ~ 50 tokens a scene), in fixed blocks of
``dedup.block`` scenes (positions in index order; the blocks, clusters and tasks, and so every computed
bit, do not depend on the chunk size, the workers or the executor), as tasks the executor spreads
(:mod:`pipeline.stage`; a local pool, or Ray actors that keep the encoder):

1. **Encode** each block (:class:`EncodeTask`): the mean-pooled sentence embeddings (unit norm, float32),
   the wordpieces as sorted int32 keys (:func:`wordpiece_keys`, about 0.2 KB) and the texts go to the
   scratch folder: about 2.1 KB a scene (no token embeddings). Sentences of the same token length share
   a batch, unpadded, so a sentence's embeddings do not depend on the others in its batch.
2. **Retrieve** for each block (:class:`RetrieveTask`): a scene's candidates are the ``candidates``
   earlier scenes (kept or not: the decision comes later) with the highest pooled cosine among those
   whose cosine reaches ``dedup.gate`` (equal cosines: the earlier scene; ``candidates = 0``: all that
   reach the gate). The block is compared with every block up to it, tile by tile: N^2 D / 2
   multiply-adds in all, spread over the blocks; no N x N matrix. Of those, a pair is kept only if the
   two descriptions' wordpiece multisets overlap by at least ``dedup.overlap`` (Dice: 2 |A & B| / (|A| +
   |B|), CLS and SEP left out; :func:`word_overlap`), a few microseconds a pair: a description whose
   BERTScore F1 against another is above 0.85 shares most of its wordpieces with it, while the pooled
   cosine alone lets through many pairs that share a topic and few words (below); and only if the word
   overlap plus the pooled cosine reaches ``dedup.joint``: the two gates alone are each set under the
   lowest near-duplicate, but no near-duplicate is low on both (below). The task also gives
   each scene its cluster: the nearest of ``N / cluster_scenes`` centroids of a spherical k-means on the pooled
   embeddings of the first ``sample_scenes`` scenes (:func:`kmeans`, run here with no random draw).
3. **Score** each group (:class:`ScoreTask`): the exact BERTScore F1 of every pair whose scene is in
   it. A scene's group is its cluster, moved by three rounds of label propagation over the candidate
   pairs (:func:`spread_labels`, in the stage's process, O(P log P) for P pairs) towards the group of its
   partners. The scenes of a group's pairs, its own and the candidates from other groups, are encoded
   here, token embeddings and all, each once per group, and no token embedding is stored. Near
   neighbours by pooled cosine do not all share a cluster: on 24,576 template scenes (12 clusters) the
   step encodes 0.88 scenes a scene with the k-means clusters alone, 0.78 after the rounds, against
   0.67 (the scenes in any pair) with a single group.
4. **Decide** (:func:`keep_first`, in the stage's process): in index order, a scene is dropped iff a
   *kept* candidate scores above the threshold, matched to the best-scoring kept candidate (equal: the
   earliest). A kept scene's ``nearest_id`` / ``nearest_score`` are its best kept candidate's (null when
   none of its candidates is kept: no earlier scene reaches the gates, or every one retrieved was itself
   dropped). O(N + pairs) time and memory.

Exactness: the rule is applied exactly to the retrieved pairs; the clusters only group the work. A
near-duplicate pair is missed only if its pooled cosine is below the gate, if more than ``candidates``
earlier scenes are closer, if its word overlap is below ``overlap``, or if its word overlap plus pooled
cosine is below ``joint``. The word gates are set for the 0.85 threshold: lower them with the threshold
(0 turns one off). On 100,000 template scenes (``bench/bench_dedup.py``'s, 10% planted near-copies) the
11,501 retrieved pairs above F1 0.85 had pooled cosines from 0.755 up (0.1% of them below 0.785, 1% below
0.840), so the 0.75 gate sits just under the lowest: raising it to 0.77 would have cost 2 of the 9,317
drops and a third of step 3's encodings, to 0.80 20 drops (an ad-hoc count from that run's scored pairs).
Of the 418,777 pairs retrieved there (4.2 a scene), 97% scored below 0.85; the 11,501 above had a word
overlap from 0.606 up, and no pair below 0.55 scored above 0.823 (below 0.5: 0.803). The 0.55 overlap
gate keeps 45,427 of the pairs (11%), in which 45% of the scenes take part instead of 86%. Three in four
of those still score below 0.85, and they sit near both gates at once, where no near-duplicate does: the word overlap plus the pooled cosine of the pairs above 0.85 was 1.521 at the least (overlap 0.606,
cosine 0.915 there; 1.367 for the pairs above 0.80), and the 1.47 joint gate keeps 14,893 pairs, in which
20% of the scenes take part; no pair it cuts scored above 0.812. With both gates, keep-first drops the
same 9,317 scenes against the same sources as over every retrieved pair (recall and precision 1.0), and
step 3 encodes 0.20 scenes a scene: 0.188, 0.194, 0.202 at 25,000, 50,000, 100,000 scenes, against 0.297,
0.377, 0.481 with the overlap gate alone and 0.81, 1.04, 1.33 with neither, so that step no longer grows
with N on this text. ``bench/bench_dedup_graph.py`` gives these figures: it scores every retrieved pair
once and applies each gate to that graph. The price: a kept scene's ``nearest_id`` is its best kept
candidate among the pairs kept, so 1,917 of the 90,683 kept scenes have one, against 18,585 with the
overlap gate alone and 60,428 with neither. The margins are the text's: the stage logs a warning when a
run's closest near-duplicate (the lowest word overlap, and the lowest word overlap plus pooled cosine, of
a scored pair above the threshold, :func:`~stages.dedup.steps.closest_duplicate`) is within 0.05 of its
gate, the sign that pairs below the gate may be near-duplicates too (0.606 against 0.55, 1.521 against
1.47 here); text that paraphrases more than the templates may need the gates lower.
``bench/bench_dedup.py`` measures recall and precision against the previous implementation
(top-16 earlier kept scenes, no gate) and against all pairs. ``gate = -1, overlap = 0, joint = 0,
candidates = 0`` scores every earlier scene: the all-pairs rule itself, O(N^2) pairs.

The scratch folder (``_work/`` in the stage's output folder, on storage every worker sees) keeps
finished encode and retrieve tasks, so a killed run resumes them; it is removed once the decisions are
made. A killed run's scratch is at most the 2.1 KB a scene above plus its candidate pairs.

Files: ``encoder.py`` (the encoder, exact F1), ``retrieval.py`` (candidates, k-means), ``tasks.py``
(the tasks and their scratch), ``steps.py`` (the steps in order and the decision); here, the config, the
stage and :func:`find_duplicates`.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import schemas
from pipeline.chunk import ChunkContext, Reject
from pipeline.config import require
from pipeline.stage import WholeContext, WholeInputStage
from pipeline.store import fingerprint
from stages.dedup.encoder import Encoded, Encoder, bertscore_f1
from stages.dedup.retrieval import kmeans, nearest_centroid, retrieve, spread_labels, word_overlap, wordpiece_keys
from stages.dedup.steps import Decision, gate_warnings, keep_first, run_steps, steps_line
from stages.dedup.tasks import BlockSource

__all__ = ["DedupConfig", "DedupStage", "Decision", "Encoded", "Encoder", "bertscore_f1", "find_duplicates",
           "keep_first", "keep_first_texts", "kmeans", "nearest_centroid", "retrieve",
           "spread_labels", "word_overlap", "wordpiece_keys"]


@dataclass(frozen=True)
class DedupConfig:
    threshold: float = 0.85
    model: str | None = None  # local encoder path; null = packaged all-MiniLM-L6-v2
    num_layers: int = 6
    idf: bool = False
    baseline_path: str | None = None  # a bert_score baseline TSV: rescale scores with it
    candidates: int = 16  # exact BERTScore on at most the k nearest earlier scenes; 0 = all that reach the gate
    gate: float = 0.75  # ... whose pooled cosine is at least this; -1 = no gate (with candidates 0: all pairs)
    overlap: float = 0.55  # ... and whose wordpiece multisets' Dice coefficient is at least this; 0 = no such gate
    joint: float = 1.47  # ... and whose Dice coefficient plus pooled cosine is at least this; 0 = no such gate
    block: int = 1024  # scenes per encode / retrieve task
    cluster_scenes: int = 2048  # scenes per cluster of the exact scoring (k-means on the pooled embeddings)
    sample_scenes: int = 32768  # k-means runs on the first this many scenes
    batch_size: int = 64  # sentences (of one token length) per encoder forward pass
    device: str = "auto"  # auto (cuda when there is one) | cpu | cuda[:N]

    def __post_init__(self) -> None:
        from pipeline.devices import DEVICES, valid_device

        require(0.0 < self.threshold <= 1.0, "threshold", f"must be in (0, 1], got {self.threshold}")
        require(1 <= self.num_layers <= 48, "num_layers", f"must be in [1, 48], got {self.num_layers}")
        require(self.candidates >= 0, "candidates", f"must be >= 0, got {self.candidates}")
        require(-1.0 <= self.gate <= 1.0, "gate", f"must be in [-1, 1], got {self.gate}")
        require(0.0 <= self.overlap <= 1.0, "overlap", f"must be in [0, 1], got {self.overlap}")
        require(0.0 <= self.joint <= 2.0, "joint", f"must be in [0, 2], got {self.joint}")
        require(self.block >= 1, "block", f"must be >= 1, got {self.block}")
        require(self.cluster_scenes >= 1, "cluster_scenes", f"must be >= 1, got {self.cluster_scenes}")
        require(self.sample_scenes >= 1, "sample_scenes", f"must be >= 1, got {self.sample_scenes}")
        require(self.batch_size >= 1, "batch_size", f"must be >= 1, got {self.batch_size}")
        require(valid_device(self.device), "device", f"must be {DEVICES}, got {self.device!r}")


def keep_first_texts(texts: Sequence[str], config: DedupConfig, *, encoder: Encoder | None = None, executor=None,
                     work_dir: str | None = None, stats: dict | None = None, graph: dict | None = None
                     ) -> list[Decision]:
    """The keep-first decision of every text (module docstring), in blocks of ``config.block``: what the
    stage decides for the same texts. ``encoder``: used in this process (default: one built from
    ``config``; with ``idf``, weights over ``texts``); ``executor``: a :mod:`pipeline.executors` executor
    for the tasks, whose workers build their own encoder from ``config`` (default: this process).
    ``work_dir``: where the scratch folder is made (default: the system temp dir). ``stats``, if given,
    receives ``retrieved_pairs``, ``exact_pairs``, ``encoded``, ``rescored`` (scenes encoded again to
    score), ``clusters``, ``score_tasks``, ``duplicate_overlap`` and ``duplicate_joint`` (:func:`~stages.dedup.steps.closest_duplicate`),
    ``kept`` and ``steps`` (each step's wall time and its tasks' busy seconds); ``graph``, if given, the scored pairs (:func:`~stages.dedup.steps.run_steps`)."""
    from pipeline.config import RunParams
    from pipeline.executors import SerialExecutor

    stage = DedupStage(config, RunParams())
    executor = executor or SerialExecutor()
    texts = list(texts)
    idf = (encoder or Encoder(config)).idf_of(texts) if config.idf else None
    if encoder is not None and executor.name == "serial":
        stage.encoder, stage._ready = encoder, True
    with tempfile.TemporaryDirectory(prefix="dedup-", dir=work_dir) as tmp:
        sources = [BlockSource(texts=tuple(texts[s:s + config.block])) for s in range(0, len(texts), config.block)]

        def run_map(tasks):
            return executor.map(stage, Path(tmp), Path(tmp), tasks, ordered=True)

        decided = run_steps(sources, len(texts), config, Path(tmp) / "work", run_map, idf, "keep_first_texts",
                            range(len(texts)), np.zeros(len(texts), bool), stats, graph)
    return [decided[i] for i in range(len(texts))]


def find_duplicates(texts: Sequence[str], threshold: float = 0.85, *, candidates: int = DedupConfig.candidates,
                    gate: float = DedupConfig.gate, overlap: float = DedupConfig.overlap,
                    joint: float = DedupConfig.joint, block_size: int = DedupConfig.block,
                    config: DedupConfig | None = None, **kwargs) -> dict[int, tuple[int, float]]:
    """Keep-first near-duplicates of ``texts``: {dropped index: (index of the kept text it duplicates,
    their BERTScore F1)}. ``config`` (default: ``DedupConfig`` with the given threshold, candidates, gate,
    overlap, joint and block); ``kwargs``: those of :func:`keep_first_texts`."""
    config = config or DedupConfig(threshold=threshold, candidates=candidates, gate=gate, overlap=overlap,
                                   joint=joint, block=block_size)
    decisions = keep_first_texts(texts, config, **kwargs)
    return {i: (d.nearest, d.score) for i, d in enumerate(decisions) if not d.kept}


class DedupStage(WholeInputStage):
    """Whole-input (prefix): chunk k's decisions depend on the scenes of chunks <= k. :meth:`prepare` runs
    steps 1-3 for every chunk to compute, as tasks on the executor (a model stage: Ray keeps the encoder
    in actors); the status of scenes in up-to-date chunks comes from their outputs."""

    name = "dedup"
    upstream = "scenes"
    config_cls = DedupConfig
    schema = schemas.DEDUP
    code = ("stages/__init__.py", "stages/dedup")

    @property
    def uses_model(self) -> bool:
        return True

    @property
    def scope(self) -> str:  # idf weights are computed over every scene description
        return "all" if self.config.idf else "prefix"

    def setup(self) -> None:
        # oneDNN caches a primitive per batch shape (up to 1024), and with a shape per token length that
        # grew an encoding process past 1.5 GB; uncached it stays near 0.8 GB for ~5% more time. Read when
        # the process first runs a oneDNN primitive: set here, before this process's first encoding,
        # unless the caller set it.
        os.environ.setdefault("ONEDNN_PRIMITIVE_CACHE_CAPACITY", "0")
        self.encoder = Encoder(self.config)

    def preload(self) -> None:
        super().preload()
        import bert_score  # noqa: F401

    def prepare(self, ctx: WholeContext) -> None:
        self._decided: dict[str, dict | Reject] = {}
        if not ctx.todo:
            return
        chunks = ctx.chunks[: ctx.chunks.index(ctx.todo[-1]) + 1]
        todo = set(ctx.todo)
        ids: list[str] = []
        segments: list[tuple[int, list[str], int]] = []  # (chunk, ids, first position)
        for k in chunks:
            rows = [r["id"] for r in ctx.rows(k)]
            segments.append((k, rows, len(ids)))
            ids += rows
        n, block = len(ids), self.config.block
        sources = []
        for s in range(0, n, block):
            parts = []
            for k, rows, first in segments:
                lo, hi = max(s, first), min(s + block, first + len(rows))
                if lo < hi:
                    parts.append((k, tuple(rows[lo - first:hi - first])))
            sources.append(BlockSource(segments=tuple(parts)))
        kept = np.zeros(n, bool)
        decide = []
        for k, rows, first in segments:
            if k in todo:
                decide += range(first, first + len(rows))
            else:
                own = set(ctx.read_own(k, ["id"]).column("id").to_pylist())
                kept[first:first + len(rows)] = [i in own for i in rows]
        idf = None
        if self.config.idf:
            sents = [d for t in ctx.read_all(["description"]) for d in t.column("description").to_pylist()]
            idf = Encoder(self.config).idf_of(sents)
        work = ctx.out_dir / "_work"
        from pipeline.store import ChunkStore

        up = ChunkStore(ctx.data_dir / self.upstream)
        base = fingerprint({**self.identity(), "inputs": [up.manifest(k)["fingerprint"] for k in chunks], "ids": ids})
        stats: dict = {}
        decisions = run_steps(sources, n, self.config, work, ctx.map, idf, base, decide, kept, stats)
        ctx.log(f"dedup: {n} scenes, {stats['exact_pairs']} exact pairs, {stats['rescored']} scenes encoded again "
                f"for scoring")
        ctx.log(f"dedup: steps (wall/tasks' busy seconds): {steps_line(stats['steps'])}")
        for warning in gate_warnings(stats, self.config):
            ctx.log(warning)
        for i, d in decisions.items():
            nearest = None if d.nearest is None else ids[d.nearest]
            if d.kept:
                self._decided[ids[i]] = {"nearest_id": nearest, "nearest_score": d.score}
            else:
                self._decided[ids[i]] = Reject(
                    ids[i], "near_duplicate",
                    f"BERTScore F1 {d.score:.4f} > {self.config.threshold} against kept scene {nearest}")
        shutil.rmtree(work, ignore_errors=True)

    def process(self, rows: list[dict], ctx: ChunkContext) -> list[dict | Reject]:
        out: list[dict | Reject] = []
        for row in rows:
            d = self._decided[row["id"]]
            out.append(d if isinstance(d, Reject) else {**row, **d})
        return out


STAGE = DedupStage
