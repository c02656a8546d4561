"""GEOS's point-to-segment distance, replicated operation for operation (bit-identical to shapely).

GEOS ``Distance::pointToSegment(p, A, B)``: ``A == B``: ``|p - A|``;
``r = ((p - A).(B - A)) / len2``; ``r <= 0``: ``|p - A|``; ``r >= 1``:
``|p - B|``; else
``|((A.y - p.y)(B.x - A.x) - (A.x - p.x)(B.y - A.y)) / len2| * sqrt(len2)``.

:func:`geos_point_segment_distance` evaluates it elementwise in numpy,
:func:`point_segment_distance` for one point in Python floats (the same
operations, hence the same bits).  The vectorised path takes its contact
distances from these and ``R`` (rule 6 of :mod:`stages.filter.torque.reference`)
from :func:`centroid_R` / :func:`centroid_dist`, so an unflagged row is
bit-identical to the shapely reference.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from stages.filter.torque.constants import R_EPS

if TYPE_CHECKING:  # annotations only: hull.py imports this module
    from stages.filter.torque.hull import Hull

__all__ = ["centroid_R", "centroid_dist", "geos_point_segment_distance", "point_segment_distance"]


def geos_point_segment_distance(px, py, ax, ay, bx, by) -> np.ndarray:
    """GEOS ``Distance::pointToSegment(p, A, B)`` evaluated elementwise.

    Same floating-point operations in the same order as GEOS, so the result is
    bit-identical to shapely's ``Point(p).distance(LineString([A, B]))``
    (checked in the tests):

    * ``A == B``: ``|p - A|``;
    * ``r = ((p - A) . (B - A)) / len2``; ``r <= 0``: ``|p - A|``;
      ``r >= 1``: ``|p - B|``;
    * otherwise ``s = ((A.y - p.y)(B.x - A.x) - (A.x - p.x)(B.y - A.y)) / len2``
      and the distance is ``|s| sqrt(len2)``.

    All arguments broadcast against each other; returns float64.
    """
    ex = bx - ax
    ey = by - ay
    len2 = ex * ex + ey * ey
    dxa = px - ax
    dya = py - ay
    dist_a = np.sqrt(dxa * dxa + dya * dya)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = (dxa * ex + dya * ey) / len2
        s = ((ay - py) * ex - (ax - px) * ey) / len2
        perp = np.abs(s) * np.sqrt(len2)
    dxb = px - bx
    dyb = py - by
    dist_b = np.sqrt(dxb * dxb + dyb * dyb)
    dist = np.where(r <= 0.0, dist_a, np.where(r >= 1.0, dist_b, perp))
    same = (ex == 0.0) & (ey == 0.0)  # A == B (exact, like GEOS)
    if same.any():
        dist = np.where(same, dist_a, dist)
    return dist


def point_segment_distance(x: float, y: float, ax: float, ay: float, bx: float, by: float) -> float:
    """:func:`geos_point_segment_distance` for one point and one segment, in
    Python floats (the same operations, hence the same bits)."""
    ex, ey = bx - ax, by - ay
    len2 = ex * ex + ey * ey
    dxa, dya = x - ax, y - ay
    if len2 == 0.0:
        return math.sqrt(dxa * dxa + dya * dya)
    r = (dxa * ex + dya * ey) / len2
    if r <= 0.0:
        return math.sqrt(dxa * dxa + dya * dya)
    if r >= 1.0:
        dxb, dyb = x - bx, y - by
        return math.sqrt(dxb * dxb + dyb * dyb)
    return abs(((ay - y) * ex - (ax - x) * ey) / len2) * math.sqrt(len2)


def centroid_R(
    hull: Hull, p1: np.ndarray, p2: np.ndarray, ex=None, ey=None, len2=None, seglen=None
) -> np.ndarray:
    """R = GEOS distance(centroid, segment p1 -> p2) + 1e-5, bit-identical to
    shapely's ``centroid.distance(LineString([p1, p2]))`` (see
    :func:`centroid_dist`).  ``ex, ey = p2 - p1``, ``len2 = ex * ex + ey * ey``
    and ``seglen = sqrt(len2)`` where the caller has them (the same bits)."""
    ax, ay, bx, by = p1[:, 0], p1[:, 1], p2[:, 0], p2[:, 1]
    if ex is None:
        ex = bx - ax
        ey = by - ay
        len2 = ex * ex + ey * ey
        seglen = np.sqrt(len2)
    return centroid_dist(hull.cx, hull.cy, ax, ay, bx, by, ex, ey, len2, seglen)


def centroid_dist(px: float, py: float, ax, ay, bx, by, ex, ey, len2, seglen) -> np.ndarray:
    """GEOS distance of the point (px, py) to the segments A -> B, + 1e-5 (the
    formula of :func:`geos_point_segment_distance`, endpoint branches
    evaluated only where taken); ``e = B - A``, ``len2 = |e|^2``, ``seglen =
    sqrt(len2)``."""
    dxa = px - ax
    dya = py - ay
    with np.errstate(divide="ignore", invalid="ignore"):
        r = dxa * ex
        r += dya * ey
        r /= len2
        # ((A.y - p.y) ex - (A.x - p.x) ey) / len2; the negations are exact
        dist = dxa * ey
        dist -= dya * ex
        dist /= len2
    np.abs(dist, out=dist)
    dist *= seglen
    lo = (~(r > 0.0)).nonzero()[0]  # r <= 0, or NaN: A == B (len2 == 0)
    if lo.size:
        dist[lo] = np.sqrt(dxa[lo] * dxa[lo] + dya[lo] * dya[lo])
    hi = (r >= 1.0).nonzero()[0]
    if hi.size:
        dxb = px - bx[hi]
        dyb = py - by[hi]
        dist[hi] = np.sqrt(dxb * dxb + dyb * dyb)
    dist += R_EPS
    return dist
