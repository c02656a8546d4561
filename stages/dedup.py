"""Stage 2, dedup: drop scenes whose description is a near-duplicate of an earlier kept one.

Rule (paper Sec. 3.2): a scene whose BERTScore F1 against an earlier *kept* scene is above
``dedup.threshold`` (0.85) is dropped; the reject names that kept scene and the score. Scenes are taken in
index order, so which of two near-duplicates survives does not depend on chunking.

BERTScore comes from the ``bert_score`` library with a local encoder (default: the packaged
all-MiniLM-L6-v2, 6 layers; raw F1, no idf, no baseline rescaling — both available as params). Scoring
all earlier scenes costs O(n^2) pairs, so with ``dedup.candidates = k > 0`` only the k earlier kept scenes
nearest by sentence embedding (mean-pooled MiniLM, cosine) are scored exactly; ``0`` scores them all.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

import numpy as np

import schemas
from pipeline.config import require
from pipeline.runner import ChunkContext, Reject, Stage

ScorePairs = Callable[[list[str], list[str]], np.ndarray]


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
    score_pairs: ScorePairs,
    threshold: float,
    candidates: int = 0,
    new_embeddings: np.ndarray | None = None,
    kept_embeddings: np.ndarray | None = None,
) -> list[Decision]:
    """Decide, in order, which of ``new`` (id, text) pairs to keep.

    ``kept`` are earlier kept scenes. A new scene is dropped iff its score against some earlier kept scene
    (including ones kept earlier in ``new``) is ``> threshold``. With ``candidates > 0`` and unit-norm
    embeddings of both lists, only the ``candidates`` kept scenes with the highest cosine are scored.
    """
    pool_ids = [i for i, _ in kept]
    pool_texts = [t for _, t in kept]
    use_knn = candidates > 0 and new_embeddings is not None and kept_embeddings is not None
    if use_knn:
        pool_emb = list(kept_embeddings)
        new_emb = new_embeddings
    decisions = []
    for n, (sid, text) in enumerate(new):
        idx = np.arange(len(pool_ids))
        if use_knn and len(idx) > candidates:
            sims = np.stack(pool_emb) @ new_emb[n]
            idx = np.sort(np.argsort(-sims, kind="stable")[:candidates])
        if len(idx) == 0:
            decisions.append(Decision(sid, True, None, None))
        else:
            scores = np.asarray(score_pairs([text] * len(idx), [pool_texts[j] for j in idx]), dtype=np.float64)
            b = int(np.argmax(scores))
            best, nearest = float(scores[b]), pool_ids[int(idx[b])]
            decisions.append(Decision(sid, not best > threshold, nearest, best))
        if decisions[-1].kept:
            pool_ids.append(sid)
            pool_texts.append(text)
            if use_knn:
                pool_emb.append(new_emb[n])
    return decisions


class BertScorePairs:
    """``bert_score.BERTScorer`` over a local encoder; returns F1 per (candidate, reference) pair."""

    def __init__(self, config: DedupConfig, idf_sents: list[str] | None = None):
        os.environ.setdefault("HF_HUB_OFFLINE", "1")
        from bert_score import BERTScorer
        from transformers.utils import logging as hf_logging

        hf_logging.disable_progress_bar()

        from pipeline.text_embed import resolve_model

        self.path = resolve_model(config.model)
        self.scorer = BERTScorer(
            model_type=self.path,
            num_layers=config.num_layers,
            batch_size=config.batch_size,
            idf=config.idf,
            idf_sents=idf_sents,
            rescale_with_baseline=config.baseline_path is not None,
            baseline_path=config.baseline_path,
            lang="en",
            device="cpu",
        )

    def __call__(self, cands: list[str], refs: list[str]) -> np.ndarray:
        _, _, f1 = self.scorer.score(cands, refs, batch_size=len(cands) or 1)
        return f1.numpy()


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
        from pipeline.text_embed import shared_encoder

        self._idf_sents = getattr(self, "_idf_sents", None)
        self.score_pairs = BertScorePairs(self.config, self._idf_sents)
        self.encoder = shared_encoder(self.config.model) if self.config.candidates > 0 else None
        self._emb_cache: dict[str, np.ndarray] = {}
        self._pool: list[dict] = []  # kept scenes of the chunks in self._pooled, in chunk order
        self._pooled: list[int] = []

    def prepare(self, read_all) -> None:
        self._idf_sents = [d for t in read_all(["description"]) for d in t.column("description").to_pylist()]
        if self._ready:
            self.score_pairs = BertScorePairs(self.config, self._idf_sents)

    def _embeddings(self, rows: list[dict]) -> np.ndarray | None:
        if self.encoder is None:
            return None
        missing = [r for r in rows if r["id"] not in self._emb_cache]
        if missing:
            for r, e in zip(missing, self.encoder.encode([r["description"] for r in missing])):
                self._emb_cache[r["id"]] = e
        dim = self.encoder.model.config.hidden_size
        return np.stack([self._emb_cache[r["id"]] for r in rows]) if rows else np.zeros((0, dim), np.float32)

    def _previous(self, ctx: ChunkContext) -> list[dict]:
        """Kept scenes of every earlier chunk, read from disk once per run and then extended in memory."""
        if self._pooled != ctx.earlier[: len(self._pooled)]:
            self._pool, self._pooled = [], []
        for j in ctx.earlier[len(self._pooled):]:
            self._pool += [{"id": r["id"], "description": r["description"]} for r in ctx.read_own(j)]
            self._pooled.append(j)
        return self._pool

    def process(self, rows: list[dict], ctx: ChunkContext) -> Iterable[dict | Reject]:
        previous = self._previous(ctx)
        decisions = deduplicate(
            [(r["id"], r["description"]) for r in rows],
            [(r["id"], r["description"]) for r in previous],
            self.score_pairs,
            self.config.threshold,
            self.config.candidates,
            new_embeddings=self._embeddings(rows),
            kept_embeddings=self._embeddings(previous),
        )
        for row, d in zip(rows, decisions):
            if d.kept:
                yield {**row, "nearest_id": d.nearest_id, "nearest_score": d.score}
            else:
                yield Reject(row["id"], "near_duplicate",
                             f"BERTScore F1 {d.score:.4f} > {self.config.threshold} against kept scene {d.nearest_id}")


STAGE = DedupStage
