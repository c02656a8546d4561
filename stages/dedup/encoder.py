"""The encoder of the dedup stage and the exact BERTScore F1 (bert_score's greedy matching, unpadded).

``Encoder`` wraps bert_score's model, tokenizer, idf weights and baseline; ``bertscore_f1`` scores one
sentence against many. About 1 GFLOP an encoding of a 50-token sentence: the bulk of the stage's time.
"""

from __future__ import annotations

import os
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from stages.dedup import DedupConfig


@dataclass(frozen=True)
class Encoded:
    """n sentences through the encoder, one after the other.

    ``tokens`` (T, D) float32: every token's embedding (CLS and SEP included) divided by its norm, as
    bert_score's matching does; sentence i is rows ``offsets[i]:offsets[i + 1]``. ``weights`` (T,)
    float32: its idf weights (CLS and SEP 0) divided by their sum. ``pooled`` (n, D) float32: the mean of
    its raw token embeddings, unit norm (for retrieval).
    """

    tokens: np.ndarray
    weights: np.ndarray
    offsets: np.ndarray  # (n + 1,) int64
    pooled: np.ndarray
    ids: np.ndarray | None = None  # (T,) int64: the wordpiece ids the encoder read (CLS and SEP included)

    def __len__(self) -> int:
        return len(self.pooled)

    def sentence(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        """(tokens (L, D), weights (L,)) of sentence i."""
        a, b = self.offsets[i], self.offsets[i + 1]
        return self.tokens[a:b], self.weights[a:b]


def _forward(model, ids: np.ndarray, device: str = "cpu") -> tuple[np.ndarray, np.ndarray]:
    """One unpadded batch (b, L) of token ids -> unit token embeddings (b, L, D), pooled (b, D)."""
    import torch
    from bert_score.utils import bert_encode

    x = torch.from_numpy(ids).to(device)
    emb = bert_encode(model, x, attention_mask=torch.ones_like(x))
    pooled = torch.nn.functional.normalize(emb.mean(1), dim=-1)
    return (emb / torch.norm(emb, dim=-1, keepdim=True)).cpu().numpy(), pooled.cpu().numpy()


class Encoder:
    """bert_score's encoder (model cut to ``num_layers``, tokenizer, idf weights, baseline), batched by
    token length, on ``config.device`` (pipeline/devices.py). ``idf_sents``: the corpus of the idf weights
    (``idf=True``; or set :attr:`idf_dict` from :meth:`idf_of`). About 1 GFLOP per 50-token sentence:
    ~10-17 ms on one core here, the bulk of the stage's time."""

    def __init__(self, config: DedupConfig, idf_sents: list[str] | None = None):
        os.environ.setdefault("HF_HUB_OFFLINE", "1")
        from bert_score import BERTScorer
        from transformers.utils import logging as hf_logging

        from domain.text_embed import resolve_model

        hf_logging.disable_progress_bar()
        self.path = resolve_model(config.model)
        self.num_layers = config.num_layers
        self.batch_size = config.batch_size
        from pipeline.devices import placement

        self.device, _ = placement(config.device, "float32", "dedup")
        self.scorer = BERTScorer(model_type=self.path, num_layers=config.num_layers,
                                 idf=config.idf and idf_sents is not None, idf_sents=idf_sents,
                                 rescale_with_baseline=config.baseline_path is not None,
                                 baseline_path=config.baseline_path, lang="en", device=self.device)
        tok = self.scorer._tokenizer
        if config.idf and idf_sents is not None:
            self.idf_dict = self.scorer._idf_dict
        else:  # what BERTScorer.score uses without idf: uniform weights, special tokens excluded
            self.idf_dict = defaultdict(lambda: 1.0)
            self.idf_dict[tok.sep_token_id] = 0
            self.idf_dict[tok.cls_token_id] = 0
        self.baseline = float(self.scorer.baseline_vals[2]) if config.baseline_path is not None else None
        self.dim = int(self.scorer._model.config.hidden_size)
        self.special_ids = (int(tok.cls_token_id), int(tok.sep_token_id))  # left out of the word overlap

    def idf_of(self, sents: Sequence[str]) -> tuple[dict[int, float], float]:
        """bert_score's idf weights of a corpus, as (token id -> weight, the weight of unseen tokens):
        picklable, for workers (:meth:`set_idf`)."""
        from bert_score.utils import get_idf_dict

        idf = get_idf_dict(list(sents), self.scorer._tokenizer, nthreads=1)
        unseen = idf[-1]  # the defaultdict's default: log((M + 1) / 1)
        return {int(t): float(w) for t, w in idf.items() if t != -1}, float(unseen)

    def set_idf(self, idf: tuple[dict[int, float], float]) -> None:
        weights, unseen = idf
        d = defaultdict(lambda: unseen)
        d.update(weights)
        tok = self.scorer._tokenizer
        d[tok.sep_token_id] = 0  # as BERTScorer does for its idf dict
        d[tok.cls_token_id] = 0
        self.idf_dict = d

    def encode(self, texts: Sequence[str]) -> Encoded:
        return self._collect(self._submit(texts))

    def _submit(self, texts: Sequence[str]):
        from bert_score.utils import sent_encode

        tok = self.scorer._tokenizer
        # bert_score's sent_encode; for an empty text it calls a tokenizer method transformers 5 dropped
        ids = [sent_encode(tok, t) if t.strip() else tok.encode("", add_special_tokens=True) for t in texts]
        order = sorted(range(len(ids)), key=lambda i: (len(ids[i]), i))
        batches: list[list[int]] = []
        for i in order:
            if batches and len(batches[-1]) < self.batch_size and len(ids[batches[-1][0]]) == len(ids[i]):
                batches[-1].append(i)
            else:
                batches.append([i])
        arrays = [np.array([ids[i] for i in b], dtype=np.int64) for b in batches]
        return ids, batches, arrays

    def _collect(self, submitted) -> Encoded:
        ids, batches, arrays = submitted
        lens = np.array([len(x) for x in ids], dtype=np.int64)
        offsets = np.concatenate([[0], np.cumsum(lens)]).astype(np.int64)
        tokens = np.empty((offsets[-1], self.dim), np.float32)
        pooled = np.empty((len(ids), self.dim), np.float32)
        for batch, a in zip(batches, arrays):  # each batch's output goes to its place at once: one copy in memory
            tok, pool = _forward(self.scorer._model, a, self.device)
            for j, i in enumerate(batch):
                tokens[offsets[i]:offsets[i + 1]] = tok[j]
                pooled[i] = pool[j]
        weights = np.array([self.idf_dict[t] for x in ids for t in x], dtype=np.float32)
        if len(ids):
            with np.errstate(invalid="ignore", divide="ignore"):  # all weights 0: NaN, F1 0 as in bert_score
                weights /= np.repeat(np.add.reduceat(weights, offsets[:-1]), lens)
        flat = np.fromiter((t for x in ids for t in x), np.int64, count=int(offsets[-1]))
        return Encoded(tokens, weights, offsets, pooled, flat)


def dot_t(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a @ b.T`` in float32 through torch (its MKL kernels run ~1.7x numpy's OpenBLAS here)."""
    import torch

    return (torch.from_numpy(a) @ torch.from_numpy(b).T).numpy()


def bertscore_f1(q_tokens: np.ndarray, q_weights: np.ndarray, c_tokens: np.ndarray, c_weights: np.ndarray,
                 starts: np.ndarray) -> np.ndarray:
    """Raw BERTScore F1 of one sentence against m others (bert_score's ``greedy_cos_idf``, unpadded).

    ``q_tokens`` (Lq, D) and ``c_tokens`` (Lc, D): unit token embeddings, the m candidates one after the
    other, candidate j starting at row ``starts[j]`` (increasing, ``starts[0] = 0``); ``q_weights`` (Lq,)
    and ``c_weights`` (Lc,): idf weights normalised per sentence. Each token is matched to its most
    similar token of the other sentence (CLS and SEP take part, with weight 0); P and R are the weighted
    means of those cosines, F1 = 2PR / (P + R), and NaN (an empty sentence) becomes 0. F1 is symmetric
    (up to rounding).
    One (Lq x D) @ (D x Lc) product: O(Lq Lc D). Returns (m,) float64.
    """
    sim = dot_t(q_tokens, c_tokens)
    p = q_weights @ np.maximum.reduceat(sim, starts, axis=1)
    r = np.add.reduceat(sim.max(axis=0) * c_weights, starts)
    with np.errstate(invalid="ignore", divide="ignore"):
        f = 2 * p * r / (p + r)
    return np.where(np.isnan(f), 0.0, f).astype(np.float64)
