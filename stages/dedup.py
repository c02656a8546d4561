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

1. **Encode** each block (:class:`EncodeTask`): the mean-pooled sentence embeddings (unit norm, float32)
   and the texts go to the scratch folder: 1.5 KB + the text, about 1.9 KB a scene (no token
   embeddings). Sentences of the same token length share a batch, unpadded, so a sentence's embeddings
   do not depend on the others in its batch.
2. **Retrieve** for each block (:class:`RetrieveTask`): a scene's candidates are the ``candidates``
   earlier scenes (kept or not: the decision comes later) with the highest pooled cosine among those
   whose cosine reaches ``dedup.gate`` (equal cosines: the earlier scene; ``candidates = 0``: all that
   reach the gate). The block is compared with every block up to it, tile by tile: N^2 D / 2
   multiply-adds in all, spread over the blocks; no N x N matrix. The task also gives each scene its
   cluster: the nearest of ``N / cluster_scenes`` centroids of a spherical k-means on the pooled
   embeddings of the first ``sample_scenes`` scenes (:func:`kmeans`, run here with no random draw).
3. **Score** each cluster (:class:`ScoreTask`): the exact BERTScore F1 of every pair whose scene is in
   it. The scenes of those pairs, the cluster's own and the candidates from other clusters, are encoded
   here, token embeddings and all, each once per cluster: since near neighbours mostly share a cluster,
   a scene is encoded about twice in all (step 1 and here), whatever N, and no token embedding is stored.
4. **Decide** (:func:`keep_first`, in the stage's process): in index order, a scene is dropped iff a
   *kept* candidate scores above the threshold, matched to the best-scoring kept candidate (equal: the
   earliest). A kept scene's ``nearest_id`` / ``nearest_score`` are its best kept candidate's (null when
   no earlier scene reaches the gate). O(N + pairs) time and memory.

Exactness: the rule is applied exactly to the retrieved pairs; the clusters only group the work. A
near-duplicate pair is missed only if its pooled cosine is below the gate (pairs of template scenes above
F1 0.85 were measured at pooled cosine >= 0.83; the gate is 0.75) or if more than ``candidates`` earlier
scenes are closer. ``bench/bench_dedup.py`` measures recall and precision against the previous
implementation (top-16 earlier kept scenes, no gate) and against all pairs. ``gate = -1, candidates = 0``
scores every earlier scene: the all-pairs rule itself, O(N^2) pairs.

The scratch folder (``_work/`` in the stage's output folder, on storage every worker sees) keeps
finished encode and retrieve tasks, so a killed run resumes them; it is removed once the decisions are
made. A killed run's scratch is at most the 1.9 KB a scene above plus its candidate pairs.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import tempfile
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import schemas
from pipeline.chunk import ChunkContext, Reject, WorkerState
from pipeline.config import require
from pipeline.stage import WholeContext, WholeInputStage
from pipeline.store import fingerprint

_TILE_ELEMENTS = 1 << 24  # cosines per retrieval tile (B x T float32, 64 MB)


@dataclass(frozen=True)
class DedupConfig:
    threshold: float = 0.85
    model: str | None = None  # local encoder path; null = packaged all-MiniLM-L6-v2
    num_layers: int = 6
    idf: bool = False
    baseline_path: str | None = None  # a bert_score baseline TSV: rescale scores with it
    candidates: int = 16  # exact BERTScore on at most the k nearest earlier scenes; 0 = all that reach the gate
    gate: float = 0.75  # ... whose pooled cosine is at least this; -1 = no gate (with candidates 0: all pairs)
    block: int = 2048  # scenes per encode / retrieve task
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
        require(self.block >= 1, "block", f"must be >= 1, got {self.block}")
        require(self.cluster_scenes >= 1, "cluster_scenes", f"must be >= 1, got {self.cluster_scenes}")
        require(self.sample_scenes >= 1, "sample_scenes", f"must be >= 1, got {self.sample_scenes}")
        require(self.batch_size >= 1, "batch_size", f"must be >= 1, got {self.batch_size}")
        require(valid_device(self.device), "device", f"must be {DEVICES}, got {self.device!r}")


# --- encoding ----------------------------------------------------------------------------------------------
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

        from pipeline.text_embed import resolve_model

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
        outs = [_forward(self.scorer._model, a, self.device) for a in arrays]
        lens = np.array([len(x) for x in ids], dtype=np.int64)
        offsets = np.concatenate([[0], np.cumsum(lens)]).astype(np.int64)
        tokens = np.empty((offsets[-1], self.dim), np.float32)
        pooled = np.empty((len(ids), self.dim), np.float32)
        for batch, (tok, pool) in zip(batches, outs):
            for j, i in enumerate(batch):
                tokens[offsets[i]:offsets[i + 1]] = tok[j]
                pooled[i] = pool[j]
        weights = np.array([self.idf_dict[t] for x in ids for t in x], dtype=np.float32)
        if len(ids):
            with np.errstate(invalid="ignore", divide="ignore"):  # all weights 0: NaN, F1 0 as in bert_score
                weights /= np.repeat(np.add.reduceat(weights, offsets[:-1]), lens)
        return Encoded(tokens, weights, offsets, pooled)


def _dot_t(a: np.ndarray, b: np.ndarray) -> np.ndarray:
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
    sim = _dot_t(q_tokens, c_tokens)
    p = q_weights @ np.maximum.reduceat(sim, starts, axis=1)
    r = np.add.reduceat(sim.max(axis=0) * c_weights, starts)
    with np.errstate(invalid="ignore", divide="ignore"):
        f = 2 * p * r / (p + r)
    return np.where(np.isnan(f), 0.0, f).astype(np.float64)



# --- retrieval ------------------------------------------------------------------------------------------------
def _merge_top_k(vals: np.ndarray, pos: np.ndarray, sim: np.ndarray, start: int) -> None:
    """Fold the cosines ``sim`` (B, T) of kept positions ``start..`` into the running top-k ``vals``,
    ``pos`` (B, k; -inf / -1 where a row has fewer), in place. Tiles come in position order and an entry
    must beat its row's k-th value strictly, so equal cosines keep the earlier scene."""
    k = vals.shape[1]
    r, c = np.nonzero(sim > vals.min(axis=1)[:, None])
    if not r.size:
        return
    rows = np.unique(r)
    cr = np.concatenate([np.repeat(rows, k), r])
    cv = np.concatenate([vals[rows].ravel(), sim[r, c]])
    cp = np.concatenate([pos[rows].ravel(), c + start])
    order = np.lexsort((cp, -cv, cr))
    cr, cv, cp = cr[order], cv[order], cp[order]
    first = np.searchsorted(cr, rows)
    rank = np.arange(len(cr)) - np.repeat(first, np.diff(np.append(first, len(cr))))
    top = rank < k  # every touched row has more than k entries: all its k slots are refilled
    vals[cr[top], rank[top]] = cv[top]
    pos[cr[top], rank[top]] = cp[top]


# --- the tasks -------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class BlockSource:
    """Where a block's texts come from: ``texts`` (in memory), or ``segments`` of the stage's input
    chunks: (chunk, ids) for the rows of chunk ``chunk`` with those ids, in chunk order."""

    texts: tuple[str, ...] | None = None
    segments: tuple[tuple[int, tuple[str, ...]], ...] = ()

    def read(self, data_dir: Path, upstream: str) -> list[str]:
        if self.texts is not None:
            return list(self.texts)
        from pipeline.store import ChunkStore

        out: list[str] = []
        store = ChunkStore(Path(data_dir) / upstream)
        for k, ids in self.segments:
            t = store.read(k, ["id", "description"]).to_pylist()
            want = set(ids)
            out += [r["description"] for r in t if r["id"] in want]
        return out


def _commit(path: Path, record: dict) -> None:
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    tmp.write_text(json.dumps(record))
    os.replace(tmp, path)


def _record(path: Path) -> dict:
    try:
        return json.loads(path.read_text())
    except (FileNotFoundError, json.JSONDecodeError):
        return {}


def _save_npy(path: Path, a: np.ndarray) -> None:
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    with open(tmp, "wb") as f:
        np.save(f, a)
    os.replace(tmp, path)


def _save_texts(work: Path, b: int, texts: Sequence[str]) -> None:
    """Block b's texts as UTF-8 bytes and offsets, so a task reads the few it needs without parsing all."""
    data = [t.encode("utf-8") for t in texts]
    _save_npy(work / f"texts-{b:05d}.bytes.npy", np.frombuffer(b"".join(data), np.uint8))
    _save_npy(work / f"texts-{b:05d}.offsets.npy", np.concatenate([[0], np.cumsum([len(d) for d in data])]).astype(np.int64))


class _BlockTexts:
    """Random access to the texts of the blocks in ``work`` (memory-mapped)."""

    def __init__(self, work: Path):
        self.work, self._open = work, {}

    def __call__(self, b: int, i: int) -> str:
        if b not in self._open:
            self._open[b] = (np.load(self.work / f"texts-{b:05d}.bytes.npy", mmap_mode="r"),
                             np.load(self.work / f"texts-{b:05d}.offsets.npy"))
        data, off = self._open[b]
        return bytes(data[off[i]:off[i + 1]]).decode("utf-8")


@dataclass(frozen=True)
class EncodeTask:
    """Step 1 for block ``b``: its pooled embeddings (n, D) float32 and texts into ``work``; skipped when a
    block with this fingerprint is there (a resumed run)."""

    b: int
    fingerprint: str
    work: str
    source: BlockSource

    def run(self, state: WorkerState) -> dict:
        work = Path(self.work)
        done = work / f"block-{self.b:05d}.json"
        if _record(done).get("fingerprint") == self.fingerprint and (work / f"block-{self.b:05d}.npy").exists():
            return {"b": self.b, "encoded": 0}
        texts = self.source.read(state.data_dir, state.stage.upstream)
        state.stage.ensure_setup()
        pooled = state.stage.encoder.encode(texts).pooled
        _save_npy(work / f"block-{self.b:05d}.npy", pooled)
        _save_texts(work, self.b, texts)
        _commit(done, {"fingerprint": self.fingerprint, "n": len(texts)})  # the commit point, written last
        return {"b": self.b, "encoded": len(texts)}


@dataclass(frozen=True)
class RetrieveTask:
    """Step 2 for block ``b``: the candidate pairs of its scenes among the blocks up to it, and the cluster
    of each of its scenes (the nearest of ``centroids``); kept in ``work`` so a resumed run reuses them."""

    b: int
    fingerprint: str
    work: str
    block: int
    candidates: int
    gate: float
    centroids: np.ndarray

    def run(self, state: WorkerState) -> dict:
        work = Path(self.work)
        done = work / f"pairs-{self.b:05d}.json"
        if _record(done).get("fingerprint") == self.fingerprint:
            with np.load(work / f"pairs-{self.b:05d}.npz") as z:
                return {"b": self.b, "q": z["q"], "c": z["c"], "cluster": z["cluster"]}
        q = np.load(work / f"block-{self.b:05d}.npy")
        rows, cols = retrieve(q, self.b * self.block, lambda p: np.load(work / f"block-{p:05d}.npy"), self.b,
                              self.block, self.candidates, self.gate)
        cluster = nearest_centroid(q, self.centroids)
        tmp = work / f".pairs-{self.b:05d}.tmp-{os.getpid()}.npz"
        np.savez(tmp, q=rows, c=cols, cluster=cluster)
        os.replace(tmp, work / f"pairs-{self.b:05d}.npz")
        _commit(done, {"fingerprint": self.fingerprint})
        return {"b": self.b, "q": rows, "c": cols, "cluster": cluster}


@dataclass(frozen=True)
class ScoreTask:
    """Step 3 for one group of clusters: the exact F1 of the pairs ``q``, ``c`` (positions, sorted by
    (q, c)) whose query is in the group; every scene involved is encoded once, here."""

    group: int
    work: str
    block: int
    q: np.ndarray
    c: np.ndarray
    idf: tuple[dict[int, float], float] | None = None

    def run(self, state: WorkerState) -> dict:
        work = Path(self.work)
        stage = state.stage
        stage.ensure_setup()
        if self.idf is not None:
            stage.encoder.set_idf(self.idf)
        f1, encoded = score_pairs(stage.encoder, self.q, self.c, self.block, _BlockTexts(work))
        return {"group": self.group, "f1": f1, "encoded": encoded}


def kmeans(x: np.ndarray, k: int, iterations: int = 10) -> np.ndarray:
    """Spherical k-means of the unit rows of ``x`` (n, D): ``k`` unit centroids (k, D) float32. Starts from
    k rows spread evenly over ``x`` (no random draw: the same x, the same centroids); a centroid that loses
    all its rows keeps its place. O(iterations n k D)."""
    k = max(1, min(k, len(x)))
    cent = x[np.linspace(0, len(x) - 1, k).round().astype(np.int64)].astype(np.float32)
    for _ in range(iterations):
        label = nearest_centroid(x, cent)
        sums = np.zeros_like(cent)
        np.add.at(sums, label, x)
        norm = np.linalg.norm(sums, axis=1, keepdims=True)
        cent = np.where(norm > 0, sums / np.maximum(norm, 1e-12), cent).astype(np.float32)
    return cent


def nearest_centroid(x: np.ndarray, centroids: np.ndarray) -> np.ndarray:
    """The index of each row's most similar centroid (equal: the lower index)."""
    return np.argmax(_dot_t(np.ascontiguousarray(x, np.float32), centroids), axis=1).astype(np.int64)


def retrieve(q: np.ndarray, start: int, load_block, b: int, block: int, k: int, gate: float
             ) -> tuple[np.ndarray, np.ndarray]:
    """The candidates of the scenes ``start .. start + len(q)`` (pooled embeddings ``q``, block ``b``): for
    each, the k earlier positions with the highest cosine among those >= ``gate`` (k = 0: all of them),
    equal cosines the earlier position. ``load_block(p)`` gives block p's pooled embeddings (p <= b).
    Returns (query positions, candidate positions), sorted by query then candidate. O(len(q) start D)."""
    n = len(q)
    tile = max(1, _TILE_ELEMENTS // max(1, n))
    if k:
        vals = np.full((n, k), -np.inf, np.float32)
        pos = np.full((n, k), -1, np.int64)
    found_r, found_c = [], []
    for p in range(b + 1):
        kept = q if p == b else load_block(p)
        for t0 in range(0, len(kept), tile):
            part = kept[t0:t0 + tile]
            sim = _dot_t(q, part)
            first = p * block + t0
            if p == b:  # the block against itself: only earlier positions
                sim[np.arange(n)[:, None] <= np.arange(t0, t0 + len(part))[None, :]] = -np.inf
            sim[sim < gate] = -np.inf
            if k:
                _merge_top_k(vals, pos, sim, first)
            else:
                r, c = np.nonzero(sim > -np.inf)
                found_r.append(r)
                found_c.append(c + first)
    if k:
        r, j = np.nonzero(pos >= 0)
        rows, cols = r, pos[r, j]
    else:
        rows = np.concatenate(found_r) if found_r else np.zeros(0, np.int64)
        cols = np.concatenate(found_c) if found_c else np.zeros(0, np.int64)
    order = np.lexsort((cols, rows))
    return (rows[order] + start).astype(np.int64), cols[order].astype(np.int64)


def score_pairs(encoder: Encoder, rows: np.ndarray, cols: np.ndarray, block: int, text
                ) -> tuple[np.ndarray, int]:
    """Exact F1 of each pair (rows[i], cols[i]) of positions (``rows`` sorted), rescaled when the encoder
    has a baseline; ``text(b, i)`` gives the i-th text of block b. Every scene involved is encoded once,
    in one call (so with the same batches wherever this runs). Returns (f1 float64, scenes encoded)."""
    if not len(rows):
        return np.zeros(0, np.float64), 0
    need = np.unique(np.concatenate([rows, cols]))
    enc = encoder.encode([text(g // block, g % block) for g in need.tolist()])
    local = {g: i for i, g in enumerate(need.tolist())}
    f1 = np.empty(len(rows), np.float64)
    bounds = np.flatnonzero(np.diff(np.concatenate([[-1], rows, [rows[-1] + 1]])))
    for a, z in zip(bounds[:-1], bounds[1:]):
        cand = [local[c] for c in cols[a:z].tolist()]
        tokens = np.concatenate([enc.sentence(c)[0] for c in cand])
        weights = np.concatenate([enc.sentence(c)[1] for c in cand])
        starts = np.concatenate([[0], np.cumsum([enc.offsets[c + 1] - enc.offsets[c] for c in cand])[:-1]]).astype(np.int64)
        f1[a:z] = bertscore_f1(*enc.sentence(local[int(rows[a])]), tokens, weights, starts)
    if encoder.baseline is not None:
        f1 = (f1 - encoder.baseline) / (1 - encoder.baseline)
    return f1, len(need)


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


def _run(sources: list[BlockSource], n: int, config: DedupConfig, work: Path, run_map, idf: tuple | None,
         base_fp: str, decide: Sequence[int], kept: np.ndarray, stats: dict | None = None) -> dict[int, Decision]:
    """Steps 1-4 over blocks of ``config.block`` positions (``sources[b]``: block b's texts), deciding the
    positions ``decide`` (increasing; the others up to the last of them are decided already in ``kept``)."""
    if not len(decide):
        return {}
    work.mkdir(parents=True, exist_ok=True)
    block = config.block
    last = max(decide) // block
    enc_fp = [fingerprint([base_fp, "encode", b, s.texts, s.segments]) for b, s in enumerate(sources[:last + 1])]
    encoded = sum(r["encoded"] for r in run_map([EncodeTask(b, enc_fp[b], str(work), sources[b])
                                                 for b in range(last + 1)]))
    # clusters: k-means on the first sample_scenes pooled embeddings (blocks in order)
    seen = min(n, (last + 1) * block)
    m = min(seen, config.sample_scenes)
    sample = np.concatenate([np.load(work / f"block-{b:05d}.npy") for b in range((m + block - 1) // block)])[:m]
    centroids = kmeans(sample, min(max(1, round(seen / config.cluster_scenes)), max(1, m // 8)))
    blocks = sorted({p // block for p in decide})
    fp = fingerprint([base_fp, "retrieve", config.candidates, config.gate,
                      hashlib.sha256(centroids.tobytes()).hexdigest()])
    found = list(run_map([RetrieveTask(b, fingerprint([fp, enc_fp[: b + 1]]), str(work), block, config.candidates,
                                       config.gate, centroids) for b in blocks]))
    q = np.concatenate([r["q"] for r in found]) if found else np.zeros(0, np.int64)
    c = np.concatenate([r["c"] for r in found]) if found else np.zeros(0, np.int64)
    cluster = np.full(n, -1, np.int64)
    for r in found:
        cluster[r["b"] * block: r["b"] * block + len(r["cluster"])] = r["cluster"]
    # step 3, by cluster of the query: a pair's candidate from another cluster is encoded there too
    group = cluster[q]
    order = np.lexsort((c, q, group))
    q, c, group = q[order], c[order], group[order]
    bounds = np.flatnonzero(np.diff(np.concatenate([[-1], group, [-2]]))) if len(q) else np.zeros(1, np.int64)
    tasks = [ScoreTask(int(group[a]), str(work), block, q[a:z], c[a:z], idf) for a, z in zip(bounds[:-1], bounds[1:])]
    scored = list(run_map(tasks))
    f1 = np.concatenate([r["f1"] for r in scored]) if scored else np.zeros(0)
    order = np.lexsort((c, q))
    q, c, f1 = q[order], c[order], f1[order]
    if stats is not None:
        stats.update(exact_pairs=int(len(q)), encoded=encoded, rescored=sum(r["encoded"] for r in scored),
                     clusters=int(len(centroids)), score_tasks=len(tasks))
    out = keep_first(list(decide), q, c, f1, config.threshold, kept)
    if stats is not None:
        stats["kept"] = int(kept[: n].sum())
    return out


def keep_first_texts(texts: Sequence[str], config: DedupConfig, *, encoder: Encoder | None = None, executor=None,
                     work_dir: str | None = None, stats: dict | None = None) -> list[Decision]:
    """The keep-first decision of every text (module docstring), in blocks of ``config.block``: what the
    stage decides for the same texts. ``encoder``: used in this process (default: one built from
    ``config``; with ``idf``, weights over ``texts``); ``executor``: a :mod:`pipeline.executors` executor
    for the tasks, whose workers build their own encoder from ``config`` (default: this process).
    ``work_dir``: where the scratch folder is made (default: the system temp dir). ``stats``, if given,
    receives ``exact_pairs``, ``encoded``, ``rescored`` (scenes encoded again to score), ``clusters``,
    ``score_tasks`` and ``kept``."""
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

        decided = _run(sources, len(texts), config, Path(tmp) / "work", run_map, idf, "keep_first_texts",
                       range(len(texts)), np.zeros(len(texts), bool), stats)
    return [decided[i] for i in range(len(texts))]


def find_duplicates(texts: Sequence[str], threshold: float = 0.85, *, candidates: int = DedupConfig.candidates,
                    gate: float = DedupConfig.gate, block_size: int = DedupConfig.block,
                    config: DedupConfig | None = None, **kwargs) -> dict[int, tuple[int, float]]:
    """Keep-first near-duplicates of ``texts``: {dropped index: (index of the kept text it duplicates,
    their BERTScore F1)}. ``config`` (default: ``DedupConfig`` with the given threshold, candidates, gate
    and block); ``kwargs``: those of :func:`keep_first_texts`."""
    config = config or DedupConfig(threshold=threshold, candidates=candidates, gate=gate, block=block_size)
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
    code = ("stages/__init__.py", "stages/dedup.py")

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
        decisions = _run(sources, n, self.config, work, ctx.map, idf, base, decide, kept, stats)
        ctx.log(f"dedup: {n} scenes, {stats['exact_pairs']} exact pairs, {stats['rescored']} scenes encoded again "
                f"for scoring")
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
