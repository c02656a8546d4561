"""Stage 2, dedup: drop scenes whose description is a near-duplicate of an earlier kept one.

Rule (paper Sec. 3.2): a scene whose BERTScore F1 against an earlier *kept* scene is above
``dedup.threshold`` (0.85) is dropped; the reject names that kept scene and the score. Scenes are taken in
index order, so which of two near-duplicates survives does not depend on chunking.

BERTScore comes from the ``bert_score`` library with a local encoder (default: the packaged
all-MiniLM-L6-v2, 6 layers; raw F1, no idf, no baseline rescaling — both available as params). Each
sentence is encoded once; scoring all earlier scenes still costs O(n^2) pairs, so with
``dedup.candidates = k > 0`` only the k earlier kept scenes nearest by sentence embedding (the same
encoder's mean-pooled output, cosine) are scored exactly; ``0`` scores them all.
"""

from __future__ import annotations

import os
from collections import defaultdict
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

import schemas
from pipeline.config import require
from pipeline.runner import ChunkContext, Reject, Stage

Score = Callable[[tuple[str, str], list[tuple[str, str]]], np.ndarray]


@dataclass(frozen=True)
class DedupConfig:
    threshold: float = 0.85
    model: str | None = None  # local encoder path; null = packaged all-MiniLM-L6-v2
    num_layers: int = 6
    idf: bool = False
    baseline_path: str | None = None  # a bert_score baseline TSV: rescale scores with it
    candidates: int = 64  # exact BERTScore on the k nearest earlier kept scenes; 0 = all of them
    batch_size: int = 64

    def __post_init__(self) -> None:
        require(0.0 < self.threshold <= 1.0, "threshold", f"must be in (0, 1], got {self.threshold}")
        require(1 <= self.num_layers <= 48, "num_layers", f"must be in [1, 48], got {self.num_layers}")
        require(self.candidates >= 0, "candidates", f"must be >= 0, got {self.candidates}")
        require(self.batch_size >= 1, "batch_size", f"must be >= 1, got {self.batch_size}")


@dataclass(frozen=True)
class Decision:
    id: str
    kept: bool
    nearest_id: str | None
    score: float | None


def deduplicate(
    new: Sequence[tuple[str, str]],
    kept: Sequence[tuple[str, str]],
    score: Score,
    threshold: float,
    candidates: int = 0,
    embeddings: Mapping[str, np.ndarray] | None = None,
) -> list[Decision]:
    """Decide, in order, which of the ``new`` (id, text) scenes to keep.

    ``kept`` are earlier kept scenes. A new scene is dropped iff ``score`` against some earlier kept
    scene (including ones kept earlier in ``new``) is ``> threshold``; ``score(scene, refs)`` returns
    one score per ref. With ``candidates = k > 0`` and unit-norm ``embeddings`` by id, only the k kept
    scenes with the highest cosine are scored (ties keep the earlier scene).
    """
    pool = list(kept)
    use_knn = candidates > 0 and embeddings is not None
    pool_emb = [embeddings[i] for i, _ in pool] if use_knn else []
    decisions = []
    for scene in new:
        refs = pool
        if use_knn and len(pool) > candidates:
            sims = np.stack(pool_emb) @ embeddings[scene[0]]
            refs = [pool[j] for j in np.sort(np.argsort(-sims, kind="stable")[:candidates])]
        if not refs:
            decisions.append(Decision(scene[0], True, None, None))
        else:
            scores = np.asarray(score(scene, refs), dtype=np.float64)
            b = int(np.argmax(scores))
            best = float(scores[b])
            decisions.append(Decision(scene[0], not best > threshold, refs[b][0], best))
        if decisions[-1].kept:
            pool.append(scene)
            if use_knn:
                pool_emb.append(embeddings[scene[0]])
    return decisions


@dataclass(frozen=True)
class Encoded:
    """One sentence through the encoder: bert_score's token embeddings, mask and idf weights, and the
    L2-normalised mean-pooled sentence embedding used for candidate retrieval."""

    embedding: "torch.Tensor"  # (1, L, D)
    mask: "torch.Tensor"  # (1, L)
    idf: "torch.Tensor"  # (1, L)
    pooled: np.ndarray  # (D,) float32, unit norm


class BertScore:
    """BERTScore F1 from the ``bert_score`` library, with every sentence encoded once and on its own.

    ``bert_score.BERTScorer.score`` re-encodes both sides of every pair, so scoring a scene against its
    candidates costs a forward pass per candidate. Here each sentence is encoded once (``encode``) with
    bert_score's own ``get_bert_embedding``, and pairs are matched with its ``greedy_cos_idf``, so the
    scores are the library's; encoding each sentence alone (batch of one, no padding) also makes them
    independent of how scenes fall into chunks, which keeps resumed runs byte-identical.
    """

    def __init__(self, config: DedupConfig, idf_sents: list[str] | None = None):
        os.environ.setdefault("HF_HUB_OFFLINE", "1")
        import torch
        from bert_score import BERTScorer
        from transformers.utils import logging as hf_logging

        from pipeline.text_embed import resolve_model

        hf_logging.disable_progress_bar()
        self._torch = torch
        self.path = resolve_model(config.model)
        self.scorer = BERTScorer(
            model_type=self.path,
            num_layers=config.num_layers,
            idf=config.idf,
            idf_sents=idf_sents,
            rescale_with_baseline=config.baseline_path is not None,
            baseline_path=config.baseline_path,
            lang="en",
            device="cpu",
        )
        tok = self.scorer._tokenizer
        if config.idf:
            self.idf_dict = self.scorer._idf_dict
        else:  # what BERTScorer.score uses without idf: uniform weights, special tokens excluded
            self.idf_dict = defaultdict(lambda: 1.0)
            self.idf_dict[tok.sep_token_id] = 0
            self.idf_dict[tok.cls_token_id] = 0
        self.baseline = float(self.scorer.baseline_vals[2]) if config.baseline_path is not None else None

    def encode(self, text: str) -> Encoded:
        from bert_score.utils import get_bert_embedding

        emb, mask, idf = get_bert_embedding([text], self.scorer._model, self.scorer._tokenizer, self.idf_dict,
                                            device="cpu")
        m = mask.unsqueeze(-1).to(emb.dtype)
        pooled = (emb * m).sum(1) / m.sum(1)
        pooled = self._torch.nn.functional.normalize(pooled, dim=-1)[0].numpy().astype(np.float32)
        return Encoded(emb, mask, idf, pooled)

    def f1(self, cand: Encoded, ref: Encoded) -> float:
        from bert_score.utils import greedy_cos_idf

        # greedy_cos_idf normalises its embedding AND idf arguments in place: hand it copies, or a cached
        # encoding drifts (in the last float bits) with every use, and a resumed run, which uses each
        # cached scene fewer times, would not give the uninterrupted run's bytes
        _, _, f = greedy_cos_idf(ref.embedding.clone(), ref.mask, ref.idf.clone(), cand.embedding.clone(), cand.mask,
                                 cand.idf.clone())
        f = float(f[0])
        if self.baseline is not None:
            f = (f - self.baseline) / (1 - self.baseline)
        return f

    def __call__(self, cands: list[str], refs: list[str]) -> np.ndarray:
        """F1 of each (candidate, reference) pair of texts."""
        return np.array([self.f1(self.encode(c), self.encode(r)) for c, r in zip(cands, refs)])


class DedupStage(Stage):
    name = "dedup"
    upstream = "scenes"
    chained = True
    config_cls = DedupConfig
    schema = schemas.DEDUP
    code = ("stages/__init__.py", "stages/dedup.py")

    @property
    def needs_all_inputs(self) -> bool:  # idf weights are computed over every scene description
        return self.config.idf

    def setup(self) -> None:
        self.bert = BertScore(self.config, getattr(self, "_idf_sents", None))
        self._cache: dict[str, Encoded] = {}  # kept scenes, by id
        self._pool: list[tuple[str, str]] = []  # (id, text) of kept scenes of the chunks in self._pooled
        self._pooled: list[int] = []

    def prepare(self, read_all) -> None:
        self._idf_sents = [d for t in read_all(["description"]) for d in t.column("description").to_pylist()]

    def _encoded(self, sid: str, text: str) -> Encoded:
        if sid not in self._cache:
            self._cache[sid] = self.bert.encode(text)
        return self._cache[sid]

    def _previous(self, ctx: ChunkContext) -> list[tuple[str, str]]:
        """Kept scenes of every earlier chunk, read from disk once per run and then extended in memory."""
        if self._pooled != ctx.earlier[: len(self._pooled)]:
            self._pool, self._pooled = [], []
        for j in ctx.earlier[len(self._pooled):]:
            self._pool += [(r["id"], r["description"]) for r in ctx.read_own(j)]
            self._pooled.append(j)
        return self._pool

    def process(self, rows: list[dict], ctx: ChunkContext) -> Iterable[dict | Reject]:
        kept = self._previous(ctx)
        new = [(r["id"], r["description"]) for r in rows]
        enc = {sid: self._encoded(sid, text) for sid, text in kept + new}

        def score(scene, refs):
            return np.array([self.bert.f1(enc[scene[0]], enc[r]) for r, _ in refs])

        embeddings = {sid: e.pooled for sid, e in enc.items()} if self.config.candidates > 0 else None
        decisions = deduplicate(new, kept, score, self.config.threshold, self.config.candidates, embeddings)
        for row, d in zip(rows, decisions):
            if d.kept:
                yield {**row, "nearest_id": d.nearest_id, "nearest_score": d.score}
            else:
                self._cache.pop(row["id"], None)
                yield Reject(row["id"], "near_duplicate",
                             f"BERTScore F1 {d.score:.4f} > {self.config.threshold} against kept scene {d.nearest_id}")


STAGE = DedupStage
