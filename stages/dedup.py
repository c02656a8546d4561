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

At scale (1e5-1e6 scenes; N scenes, K of them kept, D = 384 dims, L ~ 50 tokens a scene):

1. **Encode** every description once (:class:`Encoder`). Sentences of the same token length share a
   batch, unpadded, so a sentence's embeddings do not depend on the others in its batch: the stage,
   :func:`find_duplicates` and a resumed run get the same bits. ``workers > 1`` spreads the batches
   over that many one-thread processes.
2. **Retrieve** each scene's candidates: the ``candidates`` = k earlier kept scenes whose mean-pooled
   sentence embeddings (same encoder, unit norm) have the highest cosine with it; equal cosines: the
   earlier scene (equal as computed: one cosine from two matrix products of different shapes may differ
   in its last bit, which matters only for identical texts, both kept only at threshold 1). Scenes come
   in blocks of B (a chunk in the stage); a block is compared with the kept scenes on disk tile by tile
   (B x T matrix products, a running top-k per row), then with the kept scenes of its own block, in
   order. O(N K D) multiply-adds, O(B (T + B + k)) memory: no N x N matrix.
3. **Score** exactly, BERTScore F1 against the candidates only: N k pair evaluations instead of ~N^2 / 2,
   each O(L^2 D).
4. **Decide** by the rule above, restricted to the candidates. A scene that all-pairs keeps is always
   kept; a dropped scene gets the all-pairs match and F1 whenever that match is among its candidates,
   so if that holds for every dropped scene the two methods drop the same scenes with the same matches
   and scores. A kept scene's ``nearest_id`` / ``nearest_score`` are its best candidate's.
   ``candidates = 0`` makes every earlier kept scene a candidate: the all-pairs method itself, O(N^2).

The kept scenes' pooled vectors and token embeddings (float32) are appended to two files created in
``TMPDIR`` and unlinked at once (the open descriptors keep them; the kernel frees the space when the
stage ends, however it ends) and read back with positioned reads: RAM
holds one block of encodings plus O(K) integers; the disk holds L (D + 1) 4 bytes a kept scene (about
100 KB at L = 67: 10 GB for 1e5 scenes). The candidate sets depend on the block size only through the
last bit of a cosine at a tie for the k-th place.
"""

from __future__ import annotations

import os
import tempfile
from array import array
from collections import defaultdict
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass

import numpy as np

import schemas
from pipeline.config import require
from pipeline.chunk import ChunkContext, Reject
from pipeline.stage import WholeContext, WholeInputStage

_TILE_ELEMENTS = 1 << 23  # cosines per retrieval tile (B x T float32, 32 MB)


@dataclass(frozen=True)
class DedupConfig:
    threshold: float = 0.85
    model: str | None = None  # local encoder path; null = packaged all-MiniLM-L6-v2
    num_layers: int = 6
    idf: bool = False
    baseline_path: str | None = None  # a bert_score baseline TSV: rescale scores with it
    candidates: int = 16  # exact BERTScore on the k nearest earlier kept scenes; 0 = all of them
    batch_size: int = 64  # sentences (of one token length) per encoder forward pass
    workers: int = 1  # encoder processes; 1 = in this process

    def __post_init__(self) -> None:
        require(0.0 < self.threshold <= 1.0, "threshold", f"must be in (0, 1], got {self.threshold}")
        require(1 <= self.num_layers <= 48, "num_layers", f"must be in [1, 48], got {self.num_layers}")
        require(self.candidates >= 0, "candidates", f"must be >= 0, got {self.candidates}")
        require(self.batch_size >= 1, "batch_size", f"must be >= 1, got {self.batch_size}")
        require(1 <= self.workers <= 256, "workers", f"must be in [1, 256], got {self.workers}")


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


def _forward(model, ids: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """One unpadded batch (b, L) of token ids -> unit token embeddings (b, L, D), pooled (b, D)."""
    import torch
    from bert_score.utils import bert_encode

    x = torch.from_numpy(ids)
    emb = bert_encode(model, x, attention_mask=torch.ones_like(x))
    pooled = torch.nn.functional.normalize(emb.mean(1), dim=-1)
    return (emb / torch.norm(emb, dim=-1, keepdim=True)).numpy(), pooled.numpy()


_WORKER_MODEL = None


def _worker_init(path: str, num_layers: int) -> None:
    global _WORKER_MODEL
    import torch
    from bert_score.utils import get_model
    from transformers.utils import logging as hf_logging

    hf_logging.disable_progress_bar()
    torch.set_num_threads(1)
    _WORKER_MODEL = get_model(path, num_layers)


def _worker_forward(ids: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return _forward(_WORKER_MODEL, ids)


def _spawn_pool(workers: int, path: str, num_layers: int):
    """The encoder processes. oneDNN caches a primitive per batch shape (up to 1024 of them), and with a
    shape per token length that grew a worker past 1.5 GB; uncached (``ONEDNN_PRIMITIVE_CACHE_CAPACITY=0``,
    read at start, so set while they are spawned unless the caller set it) a worker stays under 0.8 GB
    for ~5% more time."""
    import multiprocessing

    key, unset = "ONEDNN_PRIMITIVE_CACHE_CAPACITY", "ONEDNN_PRIMITIVE_CACHE_CAPACITY" not in os.environ
    if unset:
        os.environ[key] = "0"
    try:
        return multiprocessing.get_context("spawn").Pool(workers, initializer=_worker_init,
                                                         initargs=(path, num_layers))
    finally:
        if unset:
            del os.environ[key]


class Encoder:
    """bert_score's encoder (model cut to ``num_layers``, tokenizer, idf weights, baseline), batched by
    token length; with ``workers > 1`` the forward passes run in a pool of one-thread processes (spawned
    on first use, so a script must call it under ``if __name__ == "__main__":``; stopped by
    :meth:`close`). ``idf_sents``: the corpus of the idf weights (``idf=True``). About 1 GFLOP per
    50-token sentence: ~10 ms on one core here, the bulk of the stage's time."""

    def __init__(self, config: DedupConfig, idf_sents: list[str] | None = None):
        os.environ.setdefault("HF_HUB_OFFLINE", "1")
        from bert_score import BERTScorer
        from transformers.utils import logging as hf_logging

        from pipeline.text_embed import resolve_model

        hf_logging.disable_progress_bar()
        self.path = resolve_model(config.model)
        self.num_layers = config.num_layers
        self.batch_size = config.batch_size
        self.workers = config.workers
        self.scorer = BERTScorer(model_type=self.path, num_layers=config.num_layers, idf=config.idf,
                                 idf_sents=idf_sents, rescale_with_baseline=config.baseline_path is not None,
                                 baseline_path=config.baseline_path, lang="en", device="cpu")
        tok = self.scorer._tokenizer
        if config.idf:
            self.idf_dict = self.scorer._idf_dict
        else:  # what BERTScorer.score uses without idf: uniform weights, special tokens excluded
            self.idf_dict = defaultdict(lambda: 1.0)
            self.idf_dict[tok.sep_token_id] = 0
            self.idf_dict[tok.cls_token_id] = 0
        self.baseline = float(self.scorer.baseline_vals[2]) if config.baseline_path is not None else None
        self.dim = int(self.scorer._model.config.hidden_size)
        self._pool = None

    def encode(self, texts: Sequence[str]) -> Encoded:
        return self._collect(self._submit(texts))

    def encode_blocks(self, blocks: Iterable[Sequence[str]]) -> Iterator[Encoded]:
        """Encode block after block; with workers, block b + 1 is encoding while block b is used."""
        pending = None
        for texts in blocks:
            job = self._submit(texts)
            if pending is not None:
                yield self._collect(pending)
            pending = job
        if pending is not None:
            yield self._collect(pending)

    def close(self) -> None:
        if self._pool is not None:
            self._pool.close()
            self._pool.join()
            self._pool = None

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
        job = None
        if self.workers > 1 and arrays:
            if self._pool is None:
                self._pool = _spawn_pool(self.workers, self.path, self.num_layers)
            job = self._pool.map_async(_worker_forward, arrays, chunksize=1)
        return ids, batches, arrays, job

    def _collect(self, submitted) -> Encoded:
        ids, batches, arrays, job = submitted
        outs = job.get() if job is not None else [_forward(self.scorer._model, a) for a in arrays]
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


# --- the kept scenes, on disk ----------------------------------------------------------------------------
class _Spill:
    """An append-only file of float32 values, read back with positioned reads into the caller's arrays,
    so what it holds stays in the page cache and out of this process's resident memory (a memmap would
    count every page it touched)."""

    def __init__(self, path: str):
        self._fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_TRUNC, 0o600)
        os.unlink(path)  # the open descriptor keeps the data; a killed run leaves no scratch on disk
        self.size = 0  # float32 values

    def append(self, *arrays: np.ndarray) -> int:
        """Write the arrays one after the other; returns the offset (in values) of the first."""
        start = self.size
        for a in arrays:
            buf = memoryview(np.ascontiguousarray(a, dtype=np.float32).reshape(-1)).cast("B") if a.size else b""
            while buf:
                buf = buf[os.write(self._fd, buf):]
            self.size += a.size
        return start

    def read_into(self, start: int, *out: np.ndarray) -> None:
        """Fill the (contiguous float32) arrays, one after the other, from value ``start`` on."""
        want = sum(o.nbytes for o in out)
        if os.preadv(self._fd, out, start * 4) != want:
            raise OSError(f"short read from the dedup spill file at value {start}")

    def close(self) -> None:
        os.close(self._fd)


@dataclass(frozen=True)
class Decision:
    kept: bool
    nearest: int | None  # the best-scoring candidate, as a kept position (0 = first kept scene); None: none
    score: float | None  # its BERTScore F1 (rescaled when a baseline is set)


def _top_k(sim: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    """The k largest entries of each row of ``sim`` (B, T > k): (values, columns); equal values, the
    lower column. O(B T)."""
    t = sim.shape[1]
    cols = np.argpartition(sim, t - k, axis=1)[:, t - k:]
    vals = np.take_along_axis(sim, cols, axis=1)
    kth = vals.min(axis=1)
    for r in np.flatnonzero((sim >= kth[:, None]).sum(axis=1) > k):  # a tie for the k-th place
        cols[r] = np.argsort(-sim[r], kind="stable")[:k]
        vals[r] = sim[r, cols[r]]
    return vals, cols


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


class KeepFirst:
    """The keep-first decision over a stream of blocks, with the kept scenes so far spilled to disk.

    :meth:`decide` takes the next block of scenes in index order and returns one :class:`Decision` each
    (module docstring, steps 2-4); kept scenes get the next kept positions. :meth:`add` appends scenes
    as kept without deciding (a resumed stage's earlier output). ``exact_pairs`` counts the BERTScore
    evaluations. Close it (or use ``with``) to delete its files.
    """

    def __init__(self, dim: int, threshold: float, candidates: int, baseline: float | None = None,
                 work_dir: str | None = None):
        self.dim, self.threshold, self.candidates, self.baseline = dim, threshold, candidates, baseline
        self._dir = tempfile.TemporaryDirectory(prefix="dedup-", dir=work_dir)
        self.path = self._dir.name
        self._pooled = _Spill(os.path.join(self.path, "pooled.f32"))  # (kept, D)
        self._tokens = _Spill(os.path.join(self.path, "tokens.f32"))  # per kept scene: weights (L), tokens (L, D)
        self._dir.cleanup()  # both files are open and unlinked: a kill (even SIGKILL) leaves nothing on disk
        self._start = array("q")  # where each kept scene's record starts in tokens.f32 (values)
        self._len = array("q")  # its number of tokens
        self.n_kept = 0
        self.exact_pairs = 0
        self._buf = (np.empty((0, dim), np.float32), np.empty(0, np.float32))  # candidates' tokens, weights

    def __enter__(self) -> "KeepFirst":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        self._pooled.close()
        self._tokens.close()
        self._dir.cleanup()

    def add(self, enc: Encoded, which: Sequence[int] | None = None) -> None:
        which = list(range(len(enc))) if which is None else list(which)
        for i in which:
            tok, w = enc.sentence(i)
            self._start.append(self._tokens.append(w, tok))
            self._len.append(len(w))
        self._pooled.append(enc.pooled[which])
        self.n_kept += len(which)

    def decide(self, enc: Encoded) -> list[Decision]:
        n, base, k = len(enc), self.n_kept, self.candidates
        local = np.empty(n, np.int64)  # block indices of the scenes kept so far in this block
        n_local = 0
        if k and n:
            cross_v, cross_p = self._nearest(enc.pooled, k)
            sim_in = _dot_t(enc.pooled, enc.pooled)
            beats = sim_in > cross_v.min(axis=1)[:, None]  # block scenes come after every stored one: strictly
        out = []
        for i in range(n):
            if k:
                valid = cross_p[i] >= 0
                cv, cp = cross_v[i, valid], cross_p[i, valid]
                m = np.flatnonzero(beats[i, local[:n_local]])
                if m.size:
                    cv = np.concatenate([cv, sim_in[i, local[m]]])
                    cp = np.concatenate([cp, base + m])
                if len(cp) > k:
                    cp = cp[np.lexsort((cp, -cv))[:k]]
                cand = np.sort(cp)
            else:
                cand = np.arange(base + n_local)
            if not cand.size:
                out.append(Decision(True, None, None))
            else:
                f = self._score(enc, i, cand, base, local)
                b = int(np.argmax(f))  # the first maximum: the earliest of equal scores
                best = float(f[b])
                if self.baseline is not None:
                    best = (best - self.baseline) / (1 - self.baseline)
                out.append(Decision(not best > self.threshold, int(cand[b]), best))
            if out[-1].kept:
                local[n_local] = i
                n_local += 1
        self.add(enc, local[:n_local])
        return out

    def _nearest(self, q: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Top-k cosines of each row of ``q`` among the stored kept scenes: (values, positions)."""
        vals = np.full((len(q), k), -np.inf, np.float32)
        pos = np.full((len(q), k), -1, np.int64)
        tile = max(2 * k, _TILE_ELEMENTS // len(q))
        buf = np.empty((min(tile, self.n_kept), self.dim), np.float32)
        for start in range(0, self.n_kept, tile):
            kt = buf[: min(tile, self.n_kept - start)]
            self._pooled.read_into(start * self.dim, kt)
            sim = _dot_t(q, kt)
            if start == 0 and len(kt) > k:
                vals[:], cols = _top_k(sim, k)
                pos[:] = cols
            else:
                _merge_top_k(vals, pos, sim, start)
        return vals, pos

    def _score(self, enc: Encoded, i: int, cand: np.ndarray, base: int, local: np.ndarray) -> np.ndarray:
        """F1 of block scene i against the candidates (sorted kept positions; >= base: in this block)."""
        stored = cand[cand < base]
        fresh = local[cand[cand >= base] - base]
        lens = [self._len[p] for p in stored] + [int(enc.offsets[j + 1] - enc.offsets[j]) for j in fresh]
        starts = np.concatenate([[0], np.cumsum(lens)]).astype(np.int64)
        if len(self._buf[1]) < starts[-1]:  # reused: a fresh array per scene costs its page faults each time
            self._buf = (np.empty((2 * starts[-1], self.dim), np.float32), np.empty(2 * starts[-1], np.float32))
        tokens, weights = self._buf[0][: starts[-1]], self._buf[1][: starts[-1]]
        for j, p in enumerate(stored):
            a, b = starts[j], starts[j + 1]
            self._tokens.read_into(self._start[p], weights[a:b], tokens[a:b])
        for j, s in enumerate(fresh, start=len(stored)):
            a, b = starts[j], starts[j + 1]
            tokens[a:b], weights[a:b] = enc.sentence(s)
        self.exact_pairs += len(cand)
        q_tok, q_w = enc.sentence(i)
        return bertscore_f1(q_tok, q_w, tokens, weights, starts[:-1])


def find_duplicates(texts: Sequence[str], threshold: float = 0.85, *, candidates: int = DedupConfig.candidates,
                    encoder: Encoder | None = None, block_size: int = 4096, work_dir: str | None = None,
                    stats: dict | None = None) -> dict[int, tuple[int, float]]:
    """Keep-first near-duplicates of ``texts`` (module docstring): {dropped index: (index of the kept
    text it duplicates, their BERTScore F1)}.

    ``encoder``: default, an :class:`Encoder` of ``DedupConfig()`` (packaged MiniLM, one process; pass one
    built with ``workers`` or ``idf_sents=texts`` for those). ``block_size``: scenes retrieved and decided
    together (the stage uses its chunk size). ``work_dir``: where the kept embeddings spill (default: the
    system temp dir). ``stats``, if given, receives ``exact_pairs`` and ``kept``.
    """
    config = DedupConfig(threshold=threshold, candidates=candidates)
    require(block_size >= 1, "block_size", f"must be >= 1, got {block_size}")
    own = encoder is None
    encoder = Encoder(config) if own else encoder
    kept: list[int] = []  # text index of each kept position
    found: dict[int, tuple[int, float]] = {}
    blocks = (texts[s:s + block_size] for s in range(0, len(texts), block_size))
    try:
        with KeepFirst(encoder.dim, threshold, candidates, encoder.baseline, work_dir) as index:
            for b, enc in enumerate(encoder.encode_blocks(blocks)):
                for j, d in enumerate(index.decide(enc), start=b * block_size):
                    if d.kept:
                        kept.append(j)
                    else:
                        found[j] = (kept[d.nearest], d.score)
            if stats is not None:
                stats.update(exact_pairs=index.exact_pairs, kept=index.n_kept)
    finally:
        if own:
            encoder.close()
    return found


class DedupStage(WholeInputStage):
    """Whole-input (prefix): chunk k's decisions depend on the scenes of chunks <= k. :meth:`prepare`
    decides every chunk to compute, in order; the kept scenes of up-to-date chunks come from their
    outputs on disk (re-encoded: the same bits)."""

    name = "dedup"
    upstream = "scenes"
    config_cls = DedupConfig
    schema = schemas.DEDUP
    code = ("stages/__init__.py", "stages/dedup.py")

    @property
    def scope(self) -> str:  # idf weights are computed over every scene description
        return "all" if self.config.idf else "prefix"

    def prepare(self, ctx: WholeContext) -> None:
        self._decided: dict[str, dict | Reject] = {}
        if not ctx.todo:
            return
        idf_sents = None
        if self.config.idf:
            idf_sents = [d for t in ctx.read_all(["description"]) for d in t.column("description").to_pylist()]
        self.encoder = Encoder(self.config, idf_sents)
        kept_ids: list[str] = []
        todo = set(ctx.todo)
        try:
            with KeepFirst(self.encoder.dim, self.config.threshold, self.config.candidates,
                           self.encoder.baseline) as index:
                for k in ctx.chunks[: ctx.chunks.index(ctx.todo[-1]) + 1]:
                    if k not in todo:
                        rows = ctx.read_own(k, ["id", "description"]).to_pylist()
                        index.add(self.encoder.encode([r["description"] for r in rows]))
                        kept_ids += [r["id"] for r in rows]
                        continue
                    rows = ctx.rows(k)
                    decisions = index.decide(self.encoder.encode([r["description"] for r in rows]))
                    for row, d in zip(rows, decisions):
                        nearest = None if d.nearest is None else kept_ids[d.nearest]
                        if d.kept:
                            kept_ids.append(row["id"])
                            self._decided[row["id"]] = {"nearest_id": nearest, "nearest_score": d.score}
                        else:
                            self._decided[row["id"]] = Reject(
                                row["id"], "near_duplicate",
                                f"BERTScore F1 {d.score:.4f} > {self.config.threshold} against kept scene {nearest}")
        finally:
            self.encoder.close()

    def process(self, rows: list[dict], ctx: ChunkContext) -> list[dict | Reject]:
        out: list[dict | Reject] = []
        for row in rows:
            d = self._decided[row["id"]]
            out.append(d if isinstance(d, Reject) else {**row, **d})
        return out


STAGE = DedupStage
