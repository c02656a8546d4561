"""Candidate retrieval by pooled cosine and word overlap, and the k-means that groups the exact scoring
(steps 2 and 3 of the module docstring of :mod:`stages.dedup`)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from stages.dedup.encoder import dot_t

TILE_ELEMENTS = 1 << 24  # cosines per retrieval tile (B x T float32, 64 MB)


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


def retrieve(q: np.ndarray, start: int, load_block, b: int, block: int, k: int, gate: float
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The candidates of the scenes ``start .. start + len(q)`` (pooled embeddings ``q``, block ``b``): for
    each, the k earlier positions with the highest cosine among those >= ``gate`` (k = 0: all of them),
    equal cosines the earlier position. ``load_block(p)`` gives block p's pooled embeddings (p <= b).
    Returns (query positions, candidate positions, their cosines float32), sorted by query then candidate.
    O(len(q) start D)."""
    n = len(q)
    tile = max(1, TILE_ELEMENTS // max(1, n))
    if k:
        vals = np.full((n, k), -np.inf, np.float32)
        pos = np.full((n, k), -1, np.int64)
    found_r, found_c, found_v = [], [], []
    for p in range(b + 1):
        kept = q if p == b else load_block(p)
        for t0 in range(0, len(kept), tile):
            part = kept[t0:t0 + tile]
            sim = dot_t(q, part)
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
                found_v.append(sim[r, c])
    if k:
        r, j = np.nonzero(pos >= 0)
        rows, cols, cos = r, pos[r, j], vals[r, j]
    else:
        rows = np.concatenate(found_r) if found_r else np.zeros(0, np.int64)
        cols = np.concatenate(found_c) if found_c else np.zeros(0, np.int64)
        cos = np.concatenate(found_v) if found_v else np.zeros(0, np.float32)
    order = np.lexsort((cols, rows))
    return (rows[order] + start).astype(np.int64), cols[order].astype(np.int64), cos[order].astype(np.float32)


def wordpiece_keys(ids: np.ndarray, offsets: np.ndarray, special: Sequence[int]) -> tuple[np.ndarray, np.ndarray]:
    """Each sentence's wordpieces as a sorted set of int32 keys, ``id * 256 + occurrence`` (a wordpiece's
    k-th occurrence in the sentence is its k-th key; the 256th and later count as the 255th), so the size
    of two sentences' key-set intersection is the size of the intersection of their wordpiece multisets.
    ``ids``/``offsets``: :class:`~stages.dedup.encoder.Encoded`'s; ``special`` ids (CLS, SEP) are left
    out. Returns (keys, offsets (n + 1,) int64)."""
    out, offs = [], [0]
    drop = np.asarray(special, np.int64)
    for a, b in zip(offsets[:-1].tolist(), offsets[1:].tolist()):
        x = ids[a:b]
        x = np.sort(x[~np.isin(x, drop)])
        first = np.searchsorted(x, x, side="left")
        occ = np.minimum(np.arange(len(x)) - first, 255)
        keys = np.unique(x * 256 + occ).astype(np.int32)
        out.append(keys)
        offs.append(offs[-1] + len(keys))
    keys = np.concatenate(out) if out else np.zeros(0, np.int32)
    return keys, np.asarray(offs, np.int64)


def word_overlap(a: np.ndarray, b: np.ndarray) -> float:
    """Dice coefficient of two sentences' wordpiece multisets from their :func:`wordpiece_keys`:
    2 |A & B| / (|A| + |B|) (1.0 for two empty sentences)."""
    total = len(a) + len(b)
    return 2.0 * len(np.intersect1d(a, b, assume_unique=True)) / total if total else 1.0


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
    return np.argmax(dot_t(np.ascontiguousarray(x, np.float32), centroids), axis=1).astype(np.int64)


def spread_labels(q: np.ndarray, c: np.ndarray, label: np.ndarray, iterations: int = 3) -> np.ndarray:
    """Labels of the scenes after ``iterations`` rounds of label propagation over the candidate pairs
    (``q``, ``c``): each round, every scene in a pair takes the label most common among itself and its
    partners (equal counts: the lower label), all at once; -1 (no label) neither votes nor is taken, a
    scene with no vote keeps its own. A copy; ``label`` is unchanged. Pure, deterministic, and
    O(iterations P log P) for P pairs.

    The score step encodes every scene of its group's pairs once per group, so a pair whose scenes carry
    different labels costs an extra encoding; the k-means clusters cut many such pairs (near neighbours
    by pooled cosine are not all in one cluster), and the rounds move scenes to their partners' group."""
    label = np.asarray(label, np.int64).copy()
    if not len(q):
        return label
    q, c = np.asarray(q, np.int64), np.asarray(c, np.int64)
    scene = np.unique(np.concatenate([q, c]))
    who = np.concatenate([q, c, scene])  # a scene, and whose label it sees: partners both ways, and itself
    sees = np.concatenate([c, q, scene])
    width = int(label.max()) + 2
    for _ in range(iterations):
        vote = label[sees]
        has = vote >= 0
        keys, counts = np.unique(who[has] * width + vote[has], return_counts=True)
        s, v = keys // width, keys % width
        order = np.lexsort((v, -counts, s))  # per scene: the most votes first, then the lower label
        s, v = s[order], v[order]
        first = np.flatnonzero(np.diff(np.concatenate([[-1], s])))
        new = label.copy()
        new[s[first]] = v[first]
        if np.array_equal(new, label):
            break
        label = new
    return label
