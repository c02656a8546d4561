"""The dedup stage's tasks (run by any executor) and the scratch folder they share: a block's pooled
embeddings, wordpiece keys and texts, and its candidate pairs; each written to a temp name and committed by a small
record, so a resumed run reuses finished blocks."""

from __future__ import annotations

import functools
import json
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pipeline.chunk import WorkerState
from stages.dedup.encoder import Encoder, bertscore_f1
from stages.dedup.retrieval import nearest_centroid, retrieve, word_overlap, wordpiece_keys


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


def timed(run: Callable[..., dict]) -> Callable[..., dict]:
    """A task's ``run``, its result carrying ``busy``: the seconds it took, resumed or not (the stage's
    step timings, :class:`~stages.dedup.steps._Clock`)."""

    @functools.wraps(run)
    def wrapper(self, state: WorkerState) -> dict:
        t0 = time.perf_counter()
        out = run(self, state)
        out["busy"] = time.perf_counter() - t0
        return out

    return wrapper


@dataclass(frozen=True)
class EncodeTask:
    """Step 1 for block ``b``: its pooled embeddings (n, D) float32, wordpiece keys
    (:func:`~stages.dedup.retrieval.wordpiece_keys`) and texts into ``work``; skipped when a block with
    this fingerprint is there (a resumed run)."""

    b: int
    fingerprint: str
    work: str
    source: BlockSource

    @timed
    def run(self, state: WorkerState) -> dict:
        work = Path(self.work)
        done = work / f"block-{self.b:05d}.json"
        if _record(done).get("fingerprint") == self.fingerprint and (work / f"block-{self.b:05d}.npy").exists():
            return {"b": self.b, "encoded": 0}
        texts = self.source.read(state.data_dir, state.stage.upstream)
        state.stage.ensure_setup()
        encoder = state.stage.encoder
        enc = encoder.encode(texts)
        keys, offsets = wordpiece_keys(enc.ids, enc.offsets, encoder.special_ids)
        _save_npy(work / f"block-{self.b:05d}.npy", enc.pooled)
        _save_npy(work / f"keys-{self.b:05d}.npy", keys)
        _save_npy(work / f"keys-{self.b:05d}.offsets.npy", offsets)
        _save_texts(work, self.b, texts)
        _commit(done, {"fingerprint": self.fingerprint, "n": len(texts)})  # the commit point, written last
        return {"b": self.b, "encoded": len(texts)}


@dataclass(frozen=True)
class RetrieveTask:
    """Step 2 for block ``b``: the candidate pairs of its scenes among the blocks up to it (the pooled-cosine
    top ``candidates`` at ``gate``, then those whose word overlap reaches ``overlap`` and whose word overlap
    plus pooled cosine reaches ``joint``), and the cluster of each of its scenes (the nearest of
    ``centroids``); kept in ``work`` so a resumed run reuses them. ``retrieved``: the pairs before the word
    gates; ``ov``: each kept pair's word overlap (float32; NaN when neither word gate is on and ``measure``
    is not set: none is computed); ``cos``: its pooled cosine (float32)."""

    b: int
    fingerprint: str
    work: str
    block: int
    candidates: int
    gate: float
    centroids: np.ndarray
    overlap: float = 0.0
    measure: bool = False  # compute every pair's word overlap even when no word gate is on
    joint: float = 0.0

    @timed
    def run(self, state: WorkerState) -> dict:
        work = Path(self.work)
        done = work / f"pairs-{self.b:05d}.json"
        if _record(done).get("fingerprint") == self.fingerprint:
            with np.load(work / f"pairs-{self.b:05d}.npz") as z:
                return {"b": self.b, **{k: z[k] for k in ("q", "c", "ov", "cos", "cluster")},
                        "retrieved": int(z["retrieved"])}
        q = np.load(work / f"block-{self.b:05d}.npy")
        rows, cols, cos = retrieve(q, self.b * self.block, lambda p: np.load(work / f"block-{p:05d}.npy"), self.b,
                                   self.block, self.candidates, self.gate)
        retrieved = len(rows)
        ov = np.full(len(rows), np.nan, np.float32)  # NaN: not computed (no word gate)
        if (self.overlap > 0 or self.joint > 0 or self.measure) and retrieved:
            ov = overlaps(rows, cols, self.block, _BlockKeys(work))
            keep = ov >= self.overlap
            if self.joint > 0:
                keep &= ov + cos >= self.joint
            rows, cols, cos, ov = rows[keep], cols[keep], cos[keep], ov[keep].astype(np.float32)
        cluster = nearest_centroid(q, self.centroids)
        tmp = work / f".pairs-{self.b:05d}.tmp-{os.getpid()}.npz"
        np.savez(tmp, q=rows, c=cols, ov=ov, cos=cos, cluster=cluster, retrieved=np.int64(retrieved))
        os.replace(tmp, work / f"pairs-{self.b:05d}.npz")
        _commit(done, {"fingerprint": self.fingerprint})
        return {"b": self.b, "q": rows, "c": cols, "ov": ov, "cos": cos, "cluster": cluster, "retrieved": retrieved}


class _BlockKeys:
    """The wordpiece keys of the scenes of the blocks in ``work``, by block (loaded once each)."""

    def __init__(self, work: Path):
        self.work, self._open = work, {}

    def __call__(self, b: int, i: int) -> np.ndarray:
        if b not in self._open:
            self._open[b] = (np.load(self.work / f"keys-{b:05d}.npy"), np.load(self.work / f"keys-{b:05d}.offsets.npy"))
        keys, off = self._open[b]
        return keys[off[i]:off[i + 1]]


def overlaps(rows: np.ndarray, cols: np.ndarray, block: int, keys) -> np.ndarray:
    """The word overlap (:func:`~stages.dedup.retrieval.word_overlap`) of each pair of positions;
    ``keys(b, i)`` gives the wordpiece keys of the i-th scene of block b."""
    return np.array([word_overlap(keys(r // block, r % block), keys(c // block, c % block))
                     for r, c in zip(rows.tolist(), cols.tolist())], np.float64)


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

    @timed
    def run(self, state: WorkerState) -> dict:
        work = Path(self.work)
        stage = state.stage
        stage.ensure_setup()
        if self.idf is not None:
            stage.encoder.set_idf(self.idf)
        f1, encoded = score_pairs(stage.encoder, self.q, self.c, self.block, _BlockTexts(work))
        return {"group": self.group, "f1": f1, "encoded": encoded}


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
