"""The candidate points of a mask and their hull (stages/filter/torque/candidates.py): the pruned
row extremes, read on the bounding box, give exactly shapely's hull of all object pixels (ring and
centroid), the LineString hull equals the MultiPoint one, and stopping the pruning early only keeps
extra points."""

from __future__ import annotations

import numpy as np
import pytest
from shapely.geometry import MultiPoint

from stages.filter.torque import candidates
from stages.filter.torque.candidates import ROW_WINDOW, candidate_hull, candidate_points, prune_chains
from stages.filter.torque.hull import hull_of_mask

from torque_cases import random_mask


def test_pruned_candidates_give_exactly_shapelys_hull_of_all_pixels():
    rng = np.random.default_rng(11)
    for k in range(40):
        m = random_mask(rng, shape=(90, 100)) if k % 4 else rng.random((30, 40)) < 0.3
        pts = np.argwhere(m)[:, ::-1].astype(float)
        if len(pts) < 3:
            continue
        full = MultiPoint(pts).convex_hull
        if full.geom_type != "Polygon":
            continue
        cand = candidate_points(m)
        assert len(cand) <= len(pts)
        h = hull_of_mask(m)
        assert np.array_equal(h.ring, np.asarray(full.exterior.coords))
        assert (h.cx, h.cy) == (full.centroid.x, full.centroid.y)


def _candidates_full_frame(m):
    """The candidate points read on the whole frame (no bounding-box crop), pruned the same way."""
    rows = np.flatnonzero(m.any(axis=1))
    if rows.size == 0:
        return np.empty((0, 2))
    sub = m[rows]
    w = m.shape[1]
    left = sub.argmax(axis=1)
    right = (w - 1) - sub[:, ::-1].argmax(axis=1)
    n = rows.size
    pts = np.stack([np.concatenate([left, -right]), np.concatenate([rows, rows])]).astype(np.int64)
    fixed = np.zeros(2 * n, bool)
    fixed[[0, n - 1, n, 2 * n - 1]] = True
    pts = prune_chains(pts, fixed)
    return np.column_stack([np.abs(pts[0]), pts[1]]).astype(float)


def _crop_test_masks(rng):
    """Random masks, many touching the image border, with empty rows inside the bounding box, taller
    than the row window, one pixel wide / high, or filling the frame."""
    yield np.ones((7, 9), bool)
    for k in range(160):
        h, w = (int(v) for v in rng.integers(1, 140, 2))
        m = np.zeros((h, w), bool)
        kind = k % 6
        if kind == 0:
            m = rng.random((h, w)) < rng.uniform(0.001, 0.4)
        elif kind == 1:  # a block touching one or more borders
            r0, c0 = int(rng.integers(0, h)), int(rng.integers(0, w))
            m[r0 if rng.random() < 0.5 else 0 :, : c0 + 1 if rng.random() < 0.5 else w] = True
        elif kind == 2:  # two components with empty rows between them
            m[: max(1, h // 4), rng.integers(0, w)] = True
            m[-1, : int(rng.integers(1, w + 1))] = True
        elif kind == 3:
            m = random_mask(rng, (120, 140))
        elif kind == 4:  # one row / one column
            m[int(rng.integers(0, h)), int(rng.integers(0, w)) :] = True
            m[:, int(rng.integers(0, w))] |= rng.random(h) < 0.5
        else:  # tall, thin and slanted, taller than ROW_WINDOW
            h2 = ROW_WINDOW + int(rng.integers(1, 80))
            m = np.zeros((h2, w), bool)
            cols = np.clip((np.arange(h2) * rng.uniform(0, 0.5)).astype(int), 0, w - 1)
            m[np.arange(h2), cols] = True
        yield m


def test_crop_candidates_equal_the_full_frame_ones_and_give_shapelys_hull():
    rng = np.random.default_rng(12)
    hulls = 0
    for m in _crop_test_masks(rng):
        for view in (m, np.asfortranarray(m), m[:, ::-1].copy()[:, ::-1]):
            cand = candidate_points(view)
            assert np.array_equal(cand, _candidates_full_frame(m))
        pts = np.argwhere(m)[:, ::-1].astype(float)
        if len(pts) < 3 or MultiPoint(pts).convex_hull.geom_type != "Polygon":
            continue
        full = MultiPoint(pts).convex_hull
        h = hull_of_mask(m)
        assert np.array_equal(h.ring, np.asarray(full.exterior.coords))
        assert (h.cx, h.cy) == (full.centroid.x, full.centroid.y)
        hulls += 1
    assert hulls > 60


def test_linestring_hull_equals_the_multipoint_hull():
    rng = np.random.default_rng(13)
    for k in range(200):
        n = int(rng.integers(3, 60))
        pts = rng.integers(0, 30, (n, 2)).astype(float) if k % 2 else rng.normal(0, 10, (n, 2))
        mp = MultiPoint(pts).convex_hull
        if mp.geom_type != "Polygon":
            with pytest.raises(ValueError, match="degenerate"):
                candidate_hull(pts)
            continue
        ls = candidate_hull(pts)
        assert np.array_equal(np.asarray(ls.exterior.coords), np.asarray(mp.exterior.coords))
        assert (ls.centroid.x, ls.centroid.y) == (mp.centroid.x, mp.centroid.y)


def test_pruning_stops_early_only_with_extra_points():
    # with PRUNE_MIN = 0 the pruning runs to the convex envelope; stopping early keeps a superset
    rng = np.random.default_rng(14)
    for m in list(_crop_test_masks(rng))[:60]:
        cand = candidate_points(m)
        old = candidates.PRUNE_MIN
        try:
            candidates.PRUNE_MIN = 0
            tight = candidate_points(m)
        finally:
            candidates.PRUNE_MIN = old
        assert {tuple(p) for p in tight} <= {tuple(p) for p in cand}
