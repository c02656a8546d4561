"""The object of a mask: validated mask, candidate points and their (shapely) convex hull polygon.

The object is the **convex hull** of the coordinates of all object pixels
(``np.argwhere(mask)[:, ::-1].astype(float)``; conventions:
:mod:`stages.filter.torque.reference`).  :func:`stages.filter.torque.torque_surrogate`
computes that hull once per mask with shapely (so hull, ring order and
centroid are shapely's own) from a pruned candidate set (:func:`candidate_points`):
the row extremes of the mask, read on the object's bounding box only (the
integer offsets added back: the same points as on the whole frame), reduced
towards the vertices of their left / right convex envelopes
(:func:`prune_chains`) -- a subset containing every hull vertex, hence
exactly the same hull; GEOS returns exactly the same ring and centroid
(verified on random masks in the tests), also when given the candidates as
one LineString instead of a MultiPoint (:func:`candidate_hull`: its convex
hull only sees the coordinates).  The reference takes :func:`polygon_hull`
of all object pixels.
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import MultiPoint, Polygon

__all__ = ["PRUNE_MIN", "ROW_WINDOW", "as_mask", "candidate_hull", "candidate_points", "polygon_hull", "prune_chains"]

_PRUNE_PASSES = 12  # convexity-pruning passes over the row-extreme candidates, at most
PRUNE_MIN = 64  # ... and only while more candidates than this remain
ROW_WINDOW = 96  # rows after the first object row searched first for the last one


def as_mask(mask) -> np.ndarray:
    """Validate a mask: 2-D array, non-zero = object -> bool array."""
    m = np.asarray(mask)
    if m.ndim != 2:
        raise ValueError(f"mask must be a 2-D array (H, W); got shape {m.shape}")
    if m.dtype != np.bool_:
        m = m != 0
    return m


def polygon_hull(points: np.ndarray) -> Polygon:
    """Convex hull (shapely Polygon) of (K, 2) points; ValueError if degenerate."""
    if len(points) == 0:
        raise ValueError("empty mask: no object pixels, torque surrogate undefined")
    hull = MultiPoint(points).convex_hull
    if hull.geom_type != "Polygon" or not hull.area > 0.0:
        raise ValueError(
            "degenerate mask: fewer than 3 non-collinear object pixels "
            f"(convex hull is a {hull.geom_type} of zero area)"
        )
    return hull


def candidate_hull(points: np.ndarray) -> Polygon:
    """:func:`polygon_hull` of the candidate points, faster: GEOS's convex hull
    of a LineString through the points instead of a MultiPoint of them (the
    same coordinate set, hence the same hull, ring and centroid -- GEOS's
    ConvexHull only sees the coordinates; verified in the tests -- without
    creating one Point geometry per coordinate)."""
    if len(points) < 3:
        return polygon_hull(points)  # empty or degenerate: the same errors
    hull = shapely.convex_hull(shapely.linestrings(points))
    if hull.geom_type != "Polygon" or not hull.area > 0.0:
        return polygon_hull(points)
    return hull


def prune_chains(pts: np.ndarray, fixed: np.ndarray) -> np.ndarray:
    """Drop non-vertices of the left convex envelopes of y-sorted lattice chains.

    ``pts``: int64 (2, K), rows ``x`` and ``y``: the chains one after the
    other, each sorted by increasing ``y``; ``fixed`` marks the first and last
    point of every chain (never removed, so no point is ever tested against a
    neighbour from another chain).  A right envelope (the chain of row maxima)
    is passed with ``x`` negated.  A point that lies on or to the right of the
    segment joining its two current neighbours is not a vertex of its chain's
    left envelope; all such points are removed at once, and the pass is
    repeated while more than ``PRUNE_MIN`` points remain (at most
    ``_PRUNE_PASSES`` passes).  Stopping early only leaves extra, harmless
    points (a few dozen cost GEOS less than another pass).  Integer
    coordinates: the orientation tests are exact.
    """
    for _ in range(_PRUNE_PASSES):
        if pts.shape[1] <= PRUNE_MIN:
            break
        u = pts[:, 1:] - pts[:, :-1]
        cross = u[0, :-1] * u[1, 1:]
        cross -= u[1, :-1] * u[0, 1:]
        keep_mid = cross < 0  # (b - a) x (c - b) < 0: b is a strict vertex of the left envelope
        keep_mid |= fixed[1:-1]
        if keep_mid.all():
            break
        keep = np.concatenate((_TRUE1, keep_mid, _TRUE1))
        pts, fixed = pts[:, keep], fixed[keep]
    return pts


_TRUE1 = np.ones(1, dtype=bool)
_TRUE1.setflags(write=False)


def candidate_points(mask: np.ndarray) -> np.ndarray:
    """Object pixels that include every vertex of the mask's convex hull, (K, 2) as (x, y).

    Start from the leftmost and rightmost object pixel of every non-empty row
    (every object pixel lies between two of these on its row), then drop
    points that are not vertices of the left envelope of the row minima or of
    the right envelope of the row maxima (see :func:`prune_chains`).  A hull
    vertex that is a row minimum but not a row maximum is extreme in a
    direction pointing strictly to the left, hence a vertex of the left
    envelope (and vice versa), so the convex hull of the result is exactly the
    hull of all object pixels; shapely returns it as exactly the same ring
    (verified in tests).  Result: the left chain (increasing y) followed by
    the right chain.

    The row extremes are read on the object's bounding box only: its first
    and last rows from the first object pixel in row-major order of the mask
    and of the mask with its rows reversed (``argmax`` stops there), its
    columns from the rows in between; the integer offsets are added back, so
    the points are exactly those read on the whole frame.
    """
    h, w = mask.shape
    if mask.size == 0:
        return np.empty((0, 2), dtype=np.float64)
    r0, c = divmod(int(mask.argmax()), w)
    if not mask[r0, c]:
        return np.empty((0, 2), dtype=np.float64)
    # one past the last object row: the first object pixel of the rows reversed
    # (for a small object, only the rows of a short window after r0 are copied)
    r1 = min(h, r0 + ROW_WINDOW)
    if mask[r1:].any():
        r1 = h
    r1 -= int(np.ascontiguousarray(mask[r0:r1][::-1]).argmax()) // w
    band = mask[r0:r1]
    cols = band.any(axis=0).nonzero()[0]
    c0, c1 = int(cols[0]), int(cols[-1]) + 1
    sub = band[:, c0:c1]
    n = r1 - r0
    left = sub.argmax(axis=1)
    rows = np.arange(r0, r1, dtype=np.int64)
    if not sub[np.arange(n), left].all():  # empty rows inside the box
        keep = sub[np.arange(n), left].nonzero()[0]
        sub, left, rows, n = sub[keep], left[keep], rows[keep], keep.size
    pts = np.empty((2, 2 * n), dtype=np.int64)
    pts[0, :n] = left
    pts[0, :n] += c0
    pts[0, n:] = sub[:, ::-1].argmax(axis=1)
    pts[0, n:] -= c1 - 1  # minus the row maximum
    pts[1, :n] = rows
    pts[1, n:] = rows
    fixed = np.zeros(2 * n, dtype=bool)
    fixed[[0, n - 1, n, 2 * n - 1]] = True
    pts = prune_chains(pts, fixed)
    out = np.empty((pts.shape[1], 2), dtype=np.float64)
    np.abs(pts[0], out=out[:, 0])  # columns are >= 0: |x| undoes the negation of the right chain
    out[:, 1] = pts[1]
    return out
