"""Torque-surrogate grasp filter  T~ = (cos a1 + cos a2) / R.

This module reproduces the anchor dataset's grasp filter exactly (to 1e-6; in
practice bit for bit) with a numpy implementation vectorised over grasps, and
keeps the straightforward per-grasp shapely loop as the reference.

Public API: :func:`torque_surrogate` (vectorised), :func:`torque_surrogate_reference`
(shapely loop), :func:`closing_segments` (the one grasp -> segment conversion
both use), :func:`grasp_corners` (grasp rectangle corners).

Conventions (shared by every function here)
-------------------------------------------
* Points are **pixel coordinates** ``(x, y)`` with ``x`` = column and
  ``y`` = row (image frame: +x to the right, +y downwards).  All lengths are
  in pixels.  Pixel ``(row, col)`` sits at the point ``(col, row)`` (pixel
  centres on the integer lattice; no +0.5 shift).
* A mask is a 2-D array; every non-zero entry is an object pixel.  The object
  is the **convex hull** of the coordinates of all object pixels, i.e. of
  ``np.argwhere(mask)[:, ::-1].astype(float)``.
* A grasp is a row ``(cx, cy, w, h, theta)``: centre ``(cx, cy)`` [px],
  opening width ``w`` [px] along the closing direction, jaw size ``h`` [px]
  across it and ``theta`` in **degrees**.  The closing direction is
  ``u = (cos t, sin t)`` with ``t = radians(theta)``: the +x axis rotated by
  ``theta`` in the (x, y) frame, positive ``theta`` turning +x toward +y
  (clockwise on screen, since +y points down).  The closing segment runs from
  ``p1 = c - (w/2) u`` to ``p2 = c + (w/2) u`` (see :func:`closing_segments`).

Definition of T~ (hull boundary, the default and the anchor's filter)
--------------------------------------------------------------------
1. Intersect the closing segment with the (closed) hull polygon.
2. Take the endpoints of that intersection.  If the intersection is a
   LineString these are its two ends.  If it is a single Point it yields ONE
   endpoint (touching the hull, e.g. at a vertex: at most one contact).  If
   shapely/GEOS returns a multi-part geometry or a collection, the endpoints
   are the two extreme coordinates along the segment direction
   ``d = p2 - p1`` among all of its coordinates (coinciding extremes count as
   one point).  An empty intersection has no endpoints.
3. An endpoint is a **contact** iff its distance to some hull edge is
   ``< 1e-3`` px.  Its edge is the FIRST edge, in the order of the hull's
   exterior ring exactly as shapely returns it
   (``shapely.MultiPoint(points).convex_hull.exterior.coords``; edge ``i``
   joins ring vertices ``i`` and ``i + 1``), whose distance is ``< 1e-3``.
   At a vertex both adjacent edges qualify and the earlier one in ring order
   wins.
4. The term of a contact is ``|sin|`` of the angle between ``d`` and its
   edge, computed as ``|d x e| / (|d| |e|)`` (= ``|cos a|`` with ``a`` the
   angle between the closing direction and the edge normal).
5. ``q`` = sum of both terms with two contacts, ``0`` with exactly one contact,
   ``-1`` with none (the jaws do not span the object: empty intersection, or a
   segment lying wholly inside the hull away from its boundary).
6. ``R`` = distance from the hull's area centroid (``hull.centroid``) to the
   closing segment (GEOS point-to-segment distance, with ``A = p1`` and
   ``B = p2``) ``+ 1e-5``.
7. ``T~ = q / R``; a grasp is positive iff ``T~ > 0``.

Consequences of these rules worth knowing:

* A segment collinear with a hull edge intersects the hull along that edge:
  two contacts.  Contacts in the interior of the edge (segment ends lying on
  the edge) get term 0, so q = 0; but when the intersection
  ends at hull vertices (segment spanning the whole edge), the first-edge rule
  applies at each vertex and may pick the *adjacent* edge (term ``|sin|`` of
  the corner angle).  E.g. for the rectangle ring that GEOS produces,
  ``(10,10) -> (10,20) -> (30,20) -> (30,10) -> (10,10)``, a segment along
  ``y = 10`` spanning ``x = 5..35`` has contacts (10,10) -> edge 0 and
  (30,10) -> edge 2, both vertical, so ``q = 2``.
* A zero-width grasp (``w == 0``, ``p1 == p2``): GEOS returns an EMPTY
  intersection for a degenerate (two equal points) LineString, even when the
  point lies inside or on the hull, so ``q = -1``.
* shapely/GEOS returns the hull ring starting at the lowest-y (then lowest-x)
  vertex and oriented clockwise in a y-up frame (``is_ccw`` is False); i.e.
  counter-clockwise on screen.  The vectorised code does not assume an
  orientation: it takes it from the signed area.

Implementations
---------------
* :func:`torque_surrogate_reference` is the straightforward per-grasp shapely
  loop (the benchmark baseline and the test oracle): the hull of all object
  pixels, ``LineString.intersection(hull)``, ``Point.distance(edge)`` over the
  hull edges in ring order (first hit wins), ``centroid.distance(segment)``.
* :func:`torque_surrogate` computes the hull once per mask with shapely (so
  hull, ring order and centroid are shapely's own) from a pruned candidate set:
  the row extremes of the mask reduced to the vertices of their left / right
  convex envelopes -- a subset containing every hull vertex, hence exactly the
  same hull; GEOS returns exactly the same ring and centroid (verified on
  random masks in the tests).  Per grasp, vectorised with numpy, O(log E):
  support vertices of the segment's line from a table of edge directions, a
  binary search of the two monotone vertex chains for the crossing edges,
  Cyrus-Beck parameters clipped to [0, 1], contacts from the crossing edge and
  its two neighbours (clipped ends) or an inner-parallel-polygon test
  (unclipped ends), and ``R`` with GEOS's point-to-segment formula replicated
  operation for operation (bit-identical to shapely's ``distance``; GEOS:
  ``A == B``: ``|p - A|``; ``r = ((p - A).(B - A)) / len2``; ``r <= 0``:
  ``|p - A|``; ``r >= 1``: ``|p - B|``; else
  ``|((A.y - p.y)(B.x - A.x) - (A.x - p.x)(B.y - A.y)) / len2| * sqrt(len2)``).
  Rows where a floating-point decision could differ from GEOS's exact
  predicates -- the line within 1e-6 px of supporting the hull (touching a
  vertex, collinear with an edge), an intersection shorter than 1e-6 px
  (grazing, zero-width grasps), a crossing at |sin| < 1e-5, a contact distance
  within 1e-7 px of the 1e-3 threshold, the segment entering or leaving the
  hull within 1e-7 px of a vertex (there GEOS's overlay itself can misbehave:
  for a 45 deg segment through a lattice vertex it returned a MultiLineString
  whose first piece lies outside the hull, and the reference -- like the
  anchor -- uses that result as it is), a sliver hull with non-adjacent edges
  within 1e-3 px -- are recomputed with the reference routine, so exactness
  also holds on degenerate integer-coordinate configurations.  For random
  float grasps this is essentially no row; for integer grasps a fraction of a
  percent.
* ``boundary="contour"`` is an optional variant on the real mask boundary
  (see :func:`torque_surrogate`); it has no shapely oracle and is never the
  default.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import shapely
from shapely.geometry import LineString, MultiPoint, Point, Polygon

__all__ = [
    "CONTACT_TOL",
    "R_EPS",
    "closing_segments",
    "grasp_corners",
    "torque_surrogate",
    "torque_surrogate_reference",
]

#: A point is a contact iff it lies within this distance [px] of a hull edge.
CONTACT_TOL = 1e-3
#: Added to the centroid-to-segment distance [px] so that R > 0.
R_EPS = 1e-5

# Ambiguity filter of the vectorised path: rows for which a rounding error
# could change a discrete outcome are recomputed with the reference routine.
# The numpy path's own errors are ~1e-12 px on 416 x 416 images, far inside
# these bands.
_LEN_TOL = 1e-6  # [px] intersection shorter than this, or line this close to supporting the hull
_SIN_TOL = 1e-5  # |sin| of a crossing angle below this: ill-conditioned crossing parameter
_THRESH_TOL = 1e-7  # [px] a contact distance this close to CONTACT_TOL
_NEAR_TOL = CONTACT_TOL + 1e-6  # [px] line-distance prefilter for exact edge distances
_VERTEX_TOL = 1e-7  # [px] a clipped intersection end this close to a hull vertex (GEOS noding there)
_INNER_OFFSET = 2e-3  # [px] inner parallel polygon: points inside it are > 1e-3 from every edge
_ANGLE_BINS = 4096  # bins of the angle lookup tables
_PRUNE_PASSES = 12  # convexity-pruning passes over the row-extreme candidates

_CHUNK = 16384  # grasps per block in the vectorised kernels (bounds memory)
_DENSE_CHUNK = 1024  # rows per block where an (rows x E) array is formed


# --------------------------------------------------------------------------- #
# Input handling and the hull
# --------------------------------------------------------------------------- #
def _as_grasps(grasps) -> np.ndarray:
    """Validate grasps: (N, 5) finite floats -> float64 array."""
    try:
        g = np.asarray(grasps, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"grasps must be numeric, shape (N, 5): {exc}") from None
    if g.ndim != 2 or g.shape[1] != 5:
        raise ValueError(f"grasps must have shape (N, 5) as (cx, cy, w, h, theta_deg); got {g.shape}")
    if not np.all(np.isfinite(g)):
        raise ValueError("grasps must be finite (found NaN or inf)")
    return g


def _as_mask(mask) -> np.ndarray:
    """Validate a mask: 2-D array, non-zero = object -> bool array."""
    m = np.asarray(mask)
    if m.ndim != 2:
        raise ValueError(f"mask must be a 2-D array (H, W); got shape {m.shape}")
    if m.dtype != np.bool_:
        m = m != 0
    return m


def _polygon_hull(points: np.ndarray) -> Polygon:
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


def _prune_chain(y: np.ndarray, x: np.ndarray, side: int) -> tuple[np.ndarray, np.ndarray]:
    """Vertices of the convex envelope of a y-sorted chain of lattice points.

    ``side = -1``: left envelope (smallest x, the chain of row minima);
    ``side = +1``: right envelope (largest x, the chain of row maxima).
    A point that lies on or inside the segment joining its two current
    neighbours is not a vertex of the envelope; all such points are removed at
    once, and the pass is repeated (at most ``_PRUNE_PASSES`` times; stopping
    early only leaves extra, harmless points).  Integer coordinates: the
    orientation tests are exact.
    """
    for _ in range(_PRUNE_PASSES):
        if y.size < 3:
            break
        ya, yb, yc = y[:-2], y[1:-1], y[2:]
        xa, xb, xc = x[:-2], x[1:-1], x[2:]
        # side * (x_b - interpolated x at y_b) * (y_c - y_a) > 0  <=>  b is a strict vertex
        keep_mid = side * ((xb - xa) * (yc - ya) - (xc - xa) * (yb - ya)) > 0
        if keep_mid.all():
            break
        keep = np.ones(y.size, dtype=bool)
        keep[1:-1] = keep_mid
        y, x = y[keep], x[keep]
    return y, x


def _candidate_points(mask: np.ndarray) -> np.ndarray:
    """Object pixels that include every vertex of the mask's convex hull, (K, 2) as (x, y).

    Start from the leftmost and rightmost object pixel of every non-empty row
    (every object pixel lies between two of these on its row), then keep only
    the vertices of the left envelope of the row minima and of the right
    envelope of the row maxima (see :func:`_prune_chain`).  A hull vertex that
    is a row minimum but not a row maximum is extreme in a direction pointing
    strictly to the left, hence a vertex of the left envelope (and vice
    versa), so the convex hull of the result is exactly the hull of all object
    pixels; shapely returns it as exactly the same ring (verified in tests).
    """
    rows = np.flatnonzero(mask.any(axis=1))
    if rows.size == 0:
        return np.empty((0, 2), dtype=np.float64)
    cols = np.flatnonzero(mask[rows[0] : rows[-1] + 1].any(axis=0))
    c0, c1 = int(cols[0]), int(cols[-1]) + 1
    sub = mask[rows, c0:c1]
    left = sub.argmax(axis=1) + c0
    right = (c1 - 1) - sub[:, ::-1].argmax(axis=1)
    yl, xl = _prune_chain(rows.astype(np.int64), left.astype(np.int64), -1)
    yr, xr = _prune_chain(rows.astype(np.int64), right.astype(np.int64), +1)
    pts = np.empty((yl.size + yr.size, 2), dtype=np.float64)
    pts[: yl.size, 0] = xl
    pts[: yl.size, 1] = yl
    pts[yl.size :, 0] = xr
    pts[yl.size :, 1] = yr
    return pts


class _AngleTable:
    """First index, cyclically, of a strictly increasing angle table > a query.

    ``om``: (E,) strictly increasing angles spanning less than 2 pi, starting
    in [-pi, pi].  For a query ``phi`` in [-2 pi, 2 pi], :meth:`first_after`
    returns the index ``i`` of the smallest ``om[i] + 2 pi k`` that is
    > ``phi`` -- the same as ``searchsorted(ext, phi, "right") % E`` with
    ``ext`` the periodic extension -- through a bin table plus a few fix-up
    steps (much faster than ``searchsorted`` on unsorted queries).
    """

    def __init__(self, om: np.ndarray):
        two_pi = 2.0 * np.pi
        self.n = om.size
        ext = np.concatenate([om - 2.0 * two_pi, om - two_pi, om, om + two_pi, [np.inf]])
        self.ext = ext
        lo, hi = -two_pi - 0.25, two_pi + 0.25
        self.lo = lo
        self.scale = _ANGLE_BINS / (hi - lo)
        b = lo + np.arange(_ANGLE_BINS + 1) / self.scale
        # lut[i]: entries <= (lower bin edge - 1e-9); a query in bin i has at
        # most (entries in the widened bin) more entries below it.  Table
        # angles are >= 1e-9 apart, so widening adds at most one entry.
        # lut[i] = searchsorted(ext, b[i] - 1e-9, "right"), via a histogram
        pos = np.searchsorted(b - 1e-9, ext[:-1], side="left")
        lut = np.cumsum(np.bincount(pos, minlength=b.size + 1)[: b.size]).astype(np.intp)
        self.lut = lut[:-1]
        self.steps = int(np.max(np.diff(lut))) + 1

    def first_after(self, phi: np.ndarray) -> np.ndarray:
        idx = self.lut[((phi - self.lo) * self.scale).astype(np.intp)]
        ext = self.ext
        for _ in range(self.steps):
            idx += ext[idx] <= phi
        return idx % self.n


def _monotone_angles(ang: np.ndarray) -> np.ndarray | None:
    """Unwrap cyclic angles to start at ang[0]; None unless strictly increasing."""
    om = ang[0] + np.mod(ang - ang[0], 2.0 * np.pi)
    if om.size > 1 and not np.all(np.diff(om) > 0.0):
        return None
    return om


class _Hull:
    """Per-mask precomputation for the vectorised kernel (built once per mask).

    * ``polygon`` (shapely hull), ``ring`` ((E + 1, 2) closed ring in shapely's
      order), ``cx, cy`` (area centroid, shapely's ``hull.centroid``);
    * per-edge arrays (edge ``i`` runs from ring vertex ``i`` to ``i + 1``),
      ``sgn`` (+1 if the ring is counter-clockwise in the (x, y) frame taken
      as y-up, -1 otherwise; GEOS gives -1), unit inward normals ``nix, niy``
      and offsets ``c0`` so that ``h_i(P) = n_i . P - c0_i`` is the signed
      distance of P to the line of edge ``i`` (>= 0 inside);
    * ``dirs``: table of edge directions (``sgn * atan2(e_i)`` increase along
      the ring) used to find support vertices;
    * ``conflict[i]``: some edge not adjacent to edge ``i`` comes within
      ~1e-3 px of it (thin slivers only; such contacts go to the fallback);
    * the inner parallel polygon at ``_INNER_OFFSET`` px, kept as the table
      ``wedges`` of its vertex directions seen from the centroid, for the
      "far from the boundary" test of interior points
      (``inner_ok`` is False when it cannot be used; then those points take
      the dense path).
    """

    def __init__(self, polygon: Polygon):
        self.polygon = polygon
        ring = np.asarray(polygon.exterior.coords, dtype=np.float64)
        self.ring = ring
        c = polygon.centroid
        self.cx, self.cy = float(c.x), float(c.y)
        ax, ay = ring[:-1, 0].copy(), ring[:-1, 1].copy()
        bx, by = ring[1:, 0].copy(), ring[1:, 1].copy()
        ex, ey = bx - ax, by - ay
        len2 = ex * ex + ey * ey
        elen = np.sqrt(len2)
        e = ax.size
        self.n_edges = e
        self.ax, self.ay, self.bx, self.by = ax, ay, bx, by
        self.ex, self.ey, self.len2, self.elen = ex, ey, len2, elen
        self.sgn = sgn = 1.0 if float(np.sum(ax * by - bx * ay)) > 0.0 else -1.0
        self.nix = -sgn * ey / elen
        self.niy = sgn * ex / elen
        self.c0 = self.nix * ax + self.niy * ay
        idx = np.arange(e)
        self.prev = idx - 1
        self.prev[0] = e - 1
        self.next = idx + 1
        self.next[-1] = 0
        # vertices twice over, so that a chain i..j (j < i + E) indexes directly
        self.vx2 = np.concatenate([ax, ax])
        self.vy2 = np.concatenate([ay, ay])
        om = _monotone_angles(sgn * np.arctan2(ey, ex))
        if om is None:  # pragma: no cover - GEOS hulls are strictly convex
            raise ValueError("hull ring is not strictly convex")
        self.dirs = _AngleTable(om)
        self.n_iter = max(1, int(math.ceil(math.log2(max(e - 1, 2)))))
        self.conflict = self._conflicts(force=False)
        self._inner()

    # ------------------------------------------------------------------ #
    def _conflicts(self, force: bool = False) -> np.ndarray:
        """conflict[i]: a non-adjacent edge lies within _NEAR_TOL of edge i.

        Skipped (all False) for lattice hulls whose longest edge L is below
        ~1/_NEAR_TOL px: a lattice point off a lattice line of length L is at
        least 1/L away from it, and two distinct lattice points are >= 1
        apart, so non-adjacent edges are >= min(1, 1/L) apart.  ``force``
        computes the distances anyway (tests)."""
        e = self.n_edges
        out = np.zeros(e, dtype=bool)
        if e <= 3:
            return out
        lattice = bool(np.all(self.ax == np.round(self.ax)) and np.all(self.ay == np.round(self.ay)))
        if not force and lattice and float(self.elen.max()) * (_NEAR_TOL + 2e-6) < 0.99:
            return out
        x0 = np.minimum(self.ax, self.bx)
        x1 = np.maximum(self.ax, self.bx)
        y0 = np.minimum(self.ay, self.by)
        y1 = np.maximum(self.ay, self.by)
        gapx = np.maximum(x0[:, None] - x1[None, :], x0[None, :] - x1[:, None])
        gapy = np.maximum(y0[:, None] - y1[None, :], y0[None, :] - y1[:, None])
        near = (gapx < _NEAR_TOL) & (gapy < _NEAR_TOL)
        idx = np.arange(e)
        col = idx[:, None]
        adj = (col == idx[None, :]) | (col == self.prev[None, :]) | (col == self.next[None, :])
        i, j = np.nonzero(near & ~adj)
        if i.size:
            # segment-segment distance (non-adjacent hull edges do not cross)
            seg_i = (self.ax[i], self.ay[i], self.bx[i], self.by[i])
            seg_j = (self.ax[j], self.ay[j], self.bx[j], self.by[j])
            d = np.minimum.reduce(
                [
                    _geos_point_segment_distance(self.ax[i], self.ay[i], *seg_j),
                    _geos_point_segment_distance(self.bx[i], self.by[i], *seg_j),
                    _geos_point_segment_distance(self.ax[j], self.ay[j], *seg_i),
                    _geos_point_segment_distance(self.bx[j], self.by[j], *seg_i),
                ]
            )
            hit = d < _NEAR_TOL + 1e-6
            out[i[hit]] = True
            out[j[hit]] = True
        return out

    def _inner(self) -> None:
        """Inner parallel polygon {P: h_i(P) >= _INNER_OFFSET for all i}."""
        self.inner_ok = False
        d = _INNER_OFFSET
        nx, ny = self.nix, self.niy
        pnx, pny = nx[self.prev], ny[self.prev]
        denom = 1.0 + pnx * nx + pny * ny
        if not np.all(denom > 1e-9):
            return
        # vertex k of the inner polygon: offset lines of edges k-1 and k meet
        wx = self.ax + d * (pnx + nx) / denom
        wy = self.ay + d * (pny + ny) / denom
        # every offset edge keeps its direction (no edge vanishes)
        wnx, wny = wx[self.next], wy[self.next]
        if not np.all((wnx - wx) * self.ex + (wny - wy) * self.ey > 0.0):
            return
        # the centroid is well inside
        if not np.all(nx * self.cx + ny * self.cy - self.c0 > d + 1e-6):
            return
        om = _monotone_angles(self.sgn * np.arctan2(wy - self.cy, wx - self.cx))
        if om is None:
            return
        self.wedges = _AngleTable(om)
        self.inner_ok = True

    # ------------------------------------------------------------------ #
    def far_inside(self, px: np.ndarray, py: np.ndarray) -> np.ndarray:
        """True where P is certainly inside the inner polygon, hence more than
        1e-3 px from every hull edge (no contact).  False = undecided."""
        if not self.inner_ok:
            return np.zeros(px.shape, dtype=bool)
        j = self.wedges.first_after(self.sgn * np.arctan2(py - self.cy, px - self.cx))
        # P lies in the wedge of inner edge j-1 (or, by rounding, a neighbour)
        lim = _INNER_OFFSET + 1e-9
        ok = np.ones(px.shape, dtype=bool)
        for k in (self.prev[self.prev[j]], self.prev[j], j):
            ok &= self.nix[k] * px + self.niy[k] * py - self.c0[k] > lim
        return ok

    def contacts_clipped(self, px, py, k):
        """Contact edge of points on edge k (clipped intersection ends).

        The first edge in ring order within 1e-3 px: k itself or an adjacent
        edge (exact GEOS distances where the line distance is < ~1e-3).  A
        point within ``_VERTEX_TOL`` of the vertex shared with a neighbour is
        flagged: the segment passes (almost) through a hull vertex, where
        GEOS's overlay can return pieces of the segment beyond the vertex
        (e.g. a MultiLineString starting outside the hull), which the
        reference then uses as they are.  Returns (edge, ambiguous)."""
        edge = k.copy()
        amb = self.conflict[k]
        for nb, vx, vy in ((self.prev[k], self.ax, self.ay), (self.next[k], self.bx, self.by)):
            h = self.nix[nb] * px + self.niy[nb] * py - self.c0[nb]
            sel = np.flatnonzero(np.abs(h) < _NEAR_TOL)
            if sel.size:
                j = nb[sel]
                qx, qy = px[sel], py[sel]
                dist = _geos_point_segment_distance(qx, qy, self.ax[j], self.ay[j], self.bx[j], self.by[j])
                close = dist < CONTACT_TOL
                edge[sel] = np.where(close, np.minimum(edge[sel], j), edge[sel])
                ks = k[sel]  # the vertex shared by edge k and this neighbour
                at_vertex = np.hypot(qx - vx[ks], qy - vy[ks]) < _VERTEX_TOL
                amb[sel] |= (np.abs(dist - CONTACT_TOL) <= _THRESH_TOL) | at_vertex
        return edge, amb

    def contacts_dense(self, px, py):
        """Contact edge (-1: none) of arbitrary points, exact distances to all
        edges.  Returns (edge, ambiguous)."""
        edge = np.full(px.size, -1, dtype=np.intp)
        amb = np.zeros(px.size, dtype=bool)
        for s in range(0, px.size, _DENSE_CHUNK):
            sl = slice(s, s + _DENSE_CHUNK)
            edges = (self.ax, self.ay, self.bx, self.by, self.ex, self.ey, self.len2, self.elen)
            dist = _edge_distances_geos(px[sl, None], py[sl, None], *edges)
            close = dist < CONTACT_TOL
            edge[sl] = np.where(close.any(axis=1), close.argmax(axis=1), -1)
            amb[sl] = np.any(np.abs(dist - CONTACT_TOL) <= _THRESH_TOL, axis=1)
        return edge, amb

    def contacts_interior(self, px, py):
        """Contact edge (-1: none) of unclipped intersection ends (inside the
        hull).  Returns (edge, ambiguous)."""
        edge = np.full(px.size, -1, dtype=np.intp)
        amb = np.zeros(px.size, dtype=bool)
        und = np.flatnonzero(~self.far_inside(px, py))
        if und.size:
            edge[und], amb[und] = self.contacts_dense(px[und], py[und])
        return edge, amb


def _hull_of_mask(mask: np.ndarray) -> _Hull:
    """Hull of a validated bool mask (from the pruned row extremes)."""
    return _Hull(_polygon_hull(_candidate_points(mask)))


# --------------------------------------------------------------------------- #
# Grasp geometry
# --------------------------------------------------------------------------- #
def closing_segments(grasps) -> tuple[np.ndarray, np.ndarray]:
    """Closing segments of grasps.

    Parameters
    ----------
    grasps : array-like, shape (N, 5)
        Rows ``(cx, cy, w, h, theta)``: pixels and degrees (see module doc).

    Returns
    -------
    p1, p2 : np.ndarray, float64, shape (N, 2) each
        Segment endpoints in (x, y) pixel coordinates,
        ``p1 = c - (w/2) (cos t, sin t)``, ``p2 = c + (w/2) (cos t, sin t)``,
        ``t = radians(theta)``.  Evaluated exactly in this order of floating-point
        operations (``half = 0.5 * w``; ``dx = half * cos t``; ``dy = half * sin t``)
        so that every implementation gets bit-identical inputs.  No special
        casing of multiples of 90 degrees (``cos(radians(90))`` is 6.1e-17).

    Raises
    ------
    ValueError
        grasps not of shape (N, 5) or not finite.
    """
    g = _as_grasps(grasps)
    t = np.radians(g[:, 4])
    half = 0.5 * g[:, 2]
    dx = half * np.cos(t)
    dy = half * np.sin(t)
    p1 = np.empty((g.shape[0], 2), dtype=np.float64)
    p2 = np.empty((g.shape[0], 2), dtype=np.float64)
    p1[:, 0] = g[:, 0] - dx
    p1[:, 1] = g[:, 1] - dy
    p2[:, 0] = g[:, 0] + dx
    p2[:, 1] = g[:, 1] + dy
    return p1, p2


def grasp_corners(grasps) -> np.ndarray:
    """Corner points of the grasp rectangles.

    Parameters
    ----------
    grasps : array-like, shape (N, 5)
        Rows ``(cx, cy, w, h, theta)``: pixels and degrees (see module doc).

    Returns
    -------
    np.ndarray, float64, shape (N, 4, 2)
        Corners in (x, y) pixel coordinates.  With ``u = (cos t, sin t)`` the
        closing direction and ``v = (-sin t, cos t)`` the jaw direction
        (``u`` rotated by +90 degrees in the (x, y) frame):

        0. ``c - (w/2) u - (h/2) v``   (p1 side)
        1. ``c + (w/2) u - (h/2) v``   (p2 side)
        2. ``c + (w/2) u + (h/2) v``   (p2 side)
        3. ``c - (w/2) u + (h/2) v``   (p1 side)

        Consecutive corners are adjacent (a closed polygon 0-1-2-3).  For
        ``theta = 0`` this is top-left, top-right, bottom-right, bottom-left
        on screen (+y down).  Corners 0-3 are the jaw at ``p1`` and 1-2 the jaw
        at ``p2`` of :func:`closing_segments`; their midpoints equal ``p1`` and
        ``p2`` up to rounding.

    Raises
    ------
    ValueError
        grasps not of shape (N, 5) or not finite.
    """
    g = _as_grasps(grasps)
    t = np.radians(g[:, 4])
    c, s = np.cos(t), np.sin(t)
    hw = 0.5 * g[:, 2]
    hh = 0.5 * g[:, 3]
    ux, uy = hw * c, hw * s  # (w/2) u
    vx, vy = -hh * s, hh * c  # (h/2) v
    cx, cy = g[:, 0], g[:, 1]
    out = np.empty((g.shape[0], 4, 2), dtype=np.float64)
    out[:, 0, 0] = cx - ux - vx
    out[:, 0, 1] = cy - uy - vy
    out[:, 1, 0] = cx + ux - vx
    out[:, 1, 1] = cy + uy - vy
    out[:, 2, 0] = cx + ux + vx
    out[:, 2, 1] = cy + uy + vy
    out[:, 3, 0] = cx - ux + vx
    out[:, 3, 1] = cy - uy + vy
    return out


# --------------------------------------------------------------------------- #
# Reference implementation (per-grasp shapely loop, as the anchor does it)
# --------------------------------------------------------------------------- #
def _sin_term(dx: float, dy: float, ex: float, ey: float) -> float:
    """|sin| of the angle between vectors d and e: |d x e| / (|d| |e|)."""
    return abs(dx * ey - dy * ex) / (math.sqrt(dx * dx + dy * dy) * math.sqrt(ex * ex + ey * ey))


def _reference_one(
    hull: Polygon,
    edges: list[LineString],
    centroid: Point,
    p1: tuple[float, float],
    p2: tuple[float, float],
) -> float:
    """T~ of one closing segment p1 -> p2 against a hull (shapely objects)."""
    seg = LineString([p1, p2])
    dx = p2[0] - p1[0]
    dy = p2[1] - p1[1]

    inter = seg.intersection(hull)
    if inter.is_empty:
        ends = []
    elif inter.geom_type == "Point":
        ends = [(inter.x, inter.y)]
    elif inter.geom_type == "LineString":
        cs = inter.coords
        ends = [cs[0], cs[-1]]
    else:  # multi-part / collection: extreme coordinates along d
        cs = shapely.get_coordinates(inter)
        proj = (cs[:, 0] - p1[0]) * dx + (cs[:, 1] - p1[1]) * dy
        ends = [tuple(cs[int(np.argmin(proj))]), tuple(cs[int(np.argmax(proj))])]
    if len(ends) == 2 and ends[0][0] == ends[1][0] and ends[0][1] == ends[1][1]:
        ends = ends[:1]

    terms = []
    for end in ends:
        pt = Point(end)
        for edge in edges:  # first edge in ring order within tolerance
            if pt.distance(edge) < CONTACT_TOL:
                (ax, ay), (bx, by) = edge.coords
                terms.append(_sin_term(dx, dy, bx - ax, by - ay))
                break

    if len(terms) == 2:
        q = terms[0] + terms[1]
    elif len(terms) == 1:
        q = 0.0
    else:
        q = -1.0
    r = centroid.distance(seg) + R_EPS
    return q / r


def _reference_batch(hull: Polygon, centroid: Point, p1: np.ndarray, p2: np.ndarray) -> np.ndarray:
    """:func:`_reference_one` for many segments at once (the fallback of the
    vectorised path), with the same rules and the same values (checked against
    the loop in the tests): the intersections are GEOS's own, through
    shapely's vectorised ``intersection``; the distances (ends to edges,
    centroid to segment) use the numpy replica of GEOS's point-to-segment
    formula, which is bit-identical to ``shapely.distance``."""
    n = p1.shape[0]
    out = np.empty(n, dtype=np.float64)
    if n == 0:
        return out
    ring = shapely.get_coordinates(hull.exterior)
    eax, eay, ebx, eby = ring[:-1, 0], ring[:-1, 1], ring[1:, 0], ring[1:, 1]
    eex = ebx - eax
    eey = eby - eay
    lines = shapely.linestrings(np.stack([p1, p2], axis=1))
    inter = shapely.intersection(lines, hull)
    dx = p2[:, 0] - p1[:, 0]
    dy = p2[:, 1] - p1[:, 1]
    coords, idx = shapely.get_coordinates(inter, return_index=True)
    counts = np.bincount(idx, minlength=n)
    start = np.cumsum(counts) - counts
    kind = np.where(shapely.is_empty(inter), -1, shapely.get_type_id(inter))
    ends = np.zeros((n, 2, 2))
    nends = np.zeros(n, dtype=np.intp)
    pt = np.flatnonzero(kind == 0)  # Point: one end
    ends[pt, 0] = coords[start[pt]]
    nends[pt] = 1
    ls = np.flatnonzero(kind == 1)  # LineString: first and last coordinates
    ends[ls, 0] = coords[start[ls]]
    ends[ls, 1] = coords[start[ls] + counts[ls] - 1]
    nends[ls] = 2
    for i in np.flatnonzero(kind > 1):  # multi-part / collection: extremes along d
        cs = coords[start[i] : start[i] + counts[i]]
        proj = (cs[:, 0] - p1[i, 0]) * dx[i] + (cs[:, 1] - p1[i, 1]) * dy[i]
        ends[i, 0] = cs[int(np.argmin(proj))]
        ends[i, 1] = cs[int(np.argmax(proj))]
        nends[i] = 2
    same = (nends == 2) & (ends[:, 0, 0] == ends[:, 1, 0]) & (ends[:, 0, 1] == ends[:, 1, 1])
    nends[same] = 1
    # contacts: first edge in ring order within CONTACT_TOL of each end
    rows, slot = np.nonzero(np.arange(2)[None, :] < nends[:, None])
    pe = ends[rows, slot]
    dist = _geos_point_segment_distance(pe[:, 0:1], pe[:, 1:2], eax, eay, ebx, eby)  # == shapely.distance
    close = dist < CONTACT_TOL
    hit = close.any(axis=1)
    first = close.argmax(axis=1)
    r, k = rows[hit], first[hit]
    term = np.abs(dx[r] * eey[k] - dy[r] * eex[k]) / (
        np.sqrt(dx[r] * dx[r] + dy[r] * dy[r]) * np.sqrt(eex[k] * eex[k] + eey[k] * eey[k])
    )
    ncon = np.bincount(r, minlength=n)
    tsum = np.zeros(n)
    first_term = np.full(n, np.nan)
    # q = terms[0] + terms[1] in end order (slot 0 first), as in the loop
    order = np.lexsort((slot[hit], r))
    r_o, t_o = r[order], term[order]
    lead = np.ones(r_o.size, dtype=bool)
    lead[1:] = r_o[1:] != r_o[:-1]
    first_term[r_o[lead]] = t_o[lead]
    tsum[r_o[~lead]] = first_term[r_o[~lead]] + t_o[~lead]
    q = np.where(ncon == 2, tsum, np.where(ncon == 1, 0.0, -1.0))
    r = _geos_point_segment_distance(centroid.x, centroid.y, p1[:, 0], p1[:, 1], p2[:, 0], p2[:, 1])
    out[:] = q / (r + R_EPS)
    return out


def torque_surrogate_reference(mask, grasps) -> np.ndarray:
    """Torque surrogate T~ by a straightforward per-grasp shapely loop.

    The baseline for the benchmark and the oracle for the tests.  The hull is
    ``MultiPoint(np.argwhere(mask)[:, ::-1].astype(float)).convex_hull`` (all
    object pixels); for each grasp, ``LineString(p1, p2).intersection(hull)``,
    ``Point(end).distance(edge)`` for the hull edges in ring order and
    ``hull.centroid.distance(segment)``.  See the module docstring for the
    exact rules.

    Parameters
    ----------
    mask : array-like, shape (H, W)
        Object mask, non-zero = object pixel; pixel (row, col) is point (col, row).
    grasps : array-like, shape (N, 5)
        Rows ``(cx, cy, w, h, theta)`` in pixels and degrees.

    Returns
    -------
    np.ndarray, float64, shape (N,)
        ``T~ = q / R`` in 1/px.

    Raises
    ------
    ValueError
        Empty or degenerate mask (hull of zero area), grasps not (N, 5) finite.
    """
    m = _as_mask(mask)
    g = _as_grasps(grasps)
    pts = np.argwhere(m)[:, ::-1].astype(float)
    hull = _polygon_hull(pts)
    ring = list(hull.exterior.coords)
    edges = [LineString([ring[i], ring[i + 1]]) for i in range(len(ring) - 1)]
    centroid = hull.centroid
    p1, p2 = closing_segments(g)
    out = np.empty(g.shape[0], dtype=np.float64)
    for i in range(g.shape[0]):
        out[i] = _reference_one(
            hull, edges, centroid, (float(p1[i, 0]), float(p1[i, 1])), (float(p2[i, 0]), float(p2[i, 1]))
        )
    return out


# --------------------------------------------------------------------------- #
# Vectorised implementation (hull boundary)
# --------------------------------------------------------------------------- #
def _geos_point_segment_distance(px, py, ax, ay, bx, by) -> np.ndarray:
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
    if np.any(same):
        dist = np.where(same, dist_a, dist)
    return dist


def _edge_distances_geos(px, py, ax, ay, bx, by, ex, ey, len2, sqrt_len2) -> np.ndarray:
    """:func:`_geos_point_segment_distance` for broadcastable points / edges
    without zero-length edges, with the per-edge constants precomputed
    (``ex = bx - ax``, ``ey = by - ay``, ``len2``, ``sqrt(len2)``)."""
    dxa = px - ax
    dya = py - ay
    r = (dxa * ex + dya * ey) / len2
    # s = ((A.y - p.y) ex - (A.x - p.x) ey) / len2 ; the negations are exact.
    s = (dxa * ey - dya * ex) / len2
    dist = np.abs(s) * sqrt_len2
    lo = r <= 0.0
    hi = r >= 1.0
    if lo.any():
        dist = np.where(lo, np.sqrt(dxa * dxa + dya * dya), dist)
    if hi.any():
        dxb = px - bx
        dyb = py - by
        dist = np.where(hi, np.sqrt(dxb * dxb + dyb * dyb), dist)
    return dist


def _q_from_contacts(edge_in, edge_out, dx, dy, ex, ey, elen) -> np.ndarray:
    """q from the contact edges (-1 = no contact) of the two intersection ends."""
    c_in = edge_in >= 0
    c_out = edge_out >= 0
    ei = np.where(c_in, edge_in, 0)
    eo = np.where(c_out, edge_out, 0)
    nd = np.sqrt(dx * dx + dy * dy)
    t_in = np.abs(dx * ey[ei] - dy * ex[ei]) / (nd * elen[ei])
    t_out = np.abs(dx * ey[eo] - dy * ex[eo]) / (nd * elen[eo])
    return np.where(c_in & c_out, t_in + t_out, np.where(c_in ^ c_out, 0.0, -1.0))


def _centroid_R(hull: _Hull, p1: np.ndarray, p2: np.ndarray) -> np.ndarray:
    """R = GEOS distance(centroid, segment p1 -> p2) + 1e-5, bit-identical to
    shapely's ``centroid.distance(LineString([p1, p2]))`` (the formula of
    :func:`_geos_point_segment_distance`, endpoint branches evaluated only
    where taken)."""
    px, py = hull.cx, hull.cy
    ax, ay = p1[:, 0], p1[:, 1]
    ex = p2[:, 0] - ax
    ey = p2[:, 1] - ay
    len2 = ex * ex + ey * ey
    dxa = px - ax
    dya = py - ay
    with np.errstate(divide="ignore", invalid="ignore"):
        r = (dxa * ex + dya * ey) / len2
        dist = np.abs(((ay - py) * ex - (ax - px) * ey) / len2) * np.sqrt(len2)
    lo = np.flatnonzero((r <= 0.0) | (len2 == 0.0))  # A == B  <=>  len2 == 0 here
    if lo.size:
        dist[lo] = np.sqrt(dxa[lo] * dxa[lo] + dya[lo] * dya[lo])
    hi = np.flatnonzero(r >= 1.0)
    if hi.size:
        dxb = px - p2[hi, 0]
        dyb = py - p2[hi, 1]
        dist[hi] = np.sqrt(dxb * dxb + dyb * dyb)
    return dist + R_EPS


def _resolve_contacts(hull: _Hull, px, py, k, clipped):
    """Contact edges (-1 = none) and ambiguity of intersection ends: clipped
    ends lie on edge ``k``; unclipped ends are segment endpoints inside the hull."""
    edge = np.empty(px.size, dtype=np.intp)
    amb = np.empty(px.size, dtype=bool)
    ic = np.flatnonzero(clipped)
    iu = np.flatnonzero(~clipped)
    if ic.size:
        edge[ic], amb[ic] = hull.contacts_clipped(px[ic], py[ic], k[ic])
    if iu.size:
        edge[iu], amb[iu] = hull.contacts_interior(px[iu], py[iu])
    return edge, amb


def _hull_block(hull: _Hull, p1: np.ndarray, p2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Vectorised T~ for a block of segments, O(N log E).  Returns (T, ambiguous).

    1. Support vertices: the signed offsets ``s_j = d x (V_j - p1)`` of the
       ring vertices from the segment's line rise monotonically from vertex
       j_min to j_max (in ring order) and fall back; j_min / j_max come from
       the direction of ``d`` in the monotone table of edge directions.  The
       line misses the hull if ``s_max < 0`` or ``s_min > 0``.
    2. Otherwise each monotone chain holds one sign change of ``s``, found by
       a vectorised binary search; the crossing edge's line gives the
       Cyrus-Beck parameter ``t = -h_k(p1) / (n_k . d)`` (entry = the smaller
       of the two).  The parameters are clipped to [0, 1]; unclipped ends are
       the exact input endpoints.
    3. Contacts (first edge in ring order within 1e-3 px): a clipped end lies
       on its crossing edge, so only that edge and its two neighbours can
       qualify; an unclipped end (inside the hull) is no contact when it lies
       inside the inner parallel polygon at 2e-3 px, else all edges are tested.
    4. Rows where a rounding error could flip a discrete outcome are flagged
       ambiguous (line within 1e-6 px of supporting the hull, intersection
       shorter than 1e-6 px, crossing angle with |sin| < 1e-5, a contact
       distance within 1e-7 px of 1e-3, a clipped end within 1e-7 px of a hull
       vertex, or a sliver hull with non-adjacent edges within 1e-3 px).
    """
    n = p1.shape[0]
    e = hull.n_edges
    p1x, p1y = p1[:, 0], p1[:, 1]
    p2x, p2y = p2[:, 0], p2[:, 1]
    dx = p2x - p1x
    dy = p2y - p1y
    dlen = np.sqrt(dx * dx + dy * dy)
    vx2, vy2 = hull.vx2, hull.vy2

    # ---- 1. support vertices
    th = np.arctan2(dy, dx)
    if hull.sgn > 0.0:
        j_min = hull.dirs.first_after(th)
        j_max = hull.dirs.first_after(th + np.pi)
    else:
        j_min = hull.dirs.first_after(-th - np.pi)
        j_max = hull.dirs.first_after(-th)
    s_min = dx * (vy2[j_min] - p1y) - dy * (vx2[j_min] - p1x)
    s_max = dx * (vy2[j_max] - p1y) - dy * (vx2[j_max] - p1x)
    tol = _LEN_TOL * dlen
    crosses = (s_max > tol) & (s_min < -tol)
    ambiguous = ~crosses & (s_max >= -tol) & (s_min <= tol)  # (nearly) supporting line, or w == 0

    q = np.full(n, -1.0)
    rows = np.flatnonzero(crosses)
    if rows.size:
        rp1x, rp1y, rdx, rdy = p1x[rows], p1y[rows], dx[rows], dy[rows]
        a, b = j_min[rows], j_max[rows]
        m = rows.size
        # ---- 2. bisection, both chains at once: rows [0, m) on the rising
        # chain a -> b, rows [m, 2m) on the falling chain b -> a with the sign
        # of s flipped, so that both keep  s(lo) <= 0 < s(hi).
        # Binary lifting: lo <- largest index of the chain with s <= 0 (s is
        # monotone on [lo, hi]; probes are clamped to hi, where s > 0).
        lo = np.concatenate([a, b])
        hi = np.concatenate([b + e * (b <= a), a + e * (a <= b)])
        bx2 = np.concatenate([rdx, -rdx])
        by2 = np.concatenate([rdy, -rdy])
        c2 = np.concatenate([rdx * rp1y - rdy * rp1x, rdy * rp1x - rdx * rp1y])
        for it in range(hull.n_iter - 1, -1, -1):
            probe = np.minimum(lo + (1 << it), hi)
            np.copyto(lo, probe, where=bx2 * vy2[probe] - by2 * vx2[probe] <= c2)
        kk = lo % e  # crossing edge of each chain
        # crossing parameter of each chain: h_k(p1 + t d) = h_k(p1) + t (n_k . d) = 0
        ux2 = np.concatenate([rp1x, rp1x])
        uy2 = np.concatenate([rp1y, rp1y])
        dx2 = np.concatenate([rdx, rdx])
        dy2 = np.concatenate([rdy, rdy])
        nkx, nky = hull.nix[kk], hull.niy[kk]
        rate = nkx * dx2 + nky * dy2
        with np.errstate(divide="ignore", invalid="ignore"):
            tk = (hull.c0[kk] - nkx * ux2 - nky * uy2) / rate
        rlen = dlen[rows]
        ill2 = np.abs(rate) < _SIN_TOL * np.concatenate([rlen, rlen])  # ill-conditioned crossing
        ta, tb = tk[:m], tk[m:]
        first_a = ta <= tb
        k1, k2 = kk[:m], kk[m:]
        t_in = np.maximum(np.minimum(ta, tb), 0.0)
        t_out = np.minimum(np.maximum(ta, tb), 1.0)
        length = (t_out - t_in) * rlen
        amb_r = ill2[:m] | ill2[m:] | (np.abs(length) <= _LEN_TOL)
        ambiguous[rows] = amb_r
        sub = np.flatnonzero((length > 0.0) & ~amb_r)
        if sub.size:
            r2 = rows[sub]
            ti, to = t_in[sub], t_out[sub]
            sdx, sdy = rdx[sub], rdy[sub]
            fa = first_a[sub]
            k_in = np.where(fa, k1[sub], k2[sub])
            k_out = np.where(fa, k2[sub], k1[sub])
            # ends: t_in == 0 gives p1 and t_out == 1 gives p2, exactly
            pin_x = rp1x[sub] + ti * sdx
            pin_y = rp1y[sub] + ti * sdy
            back = 1.0 - to
            pout_x = p2x[r2] - back * sdx
            pout_y = p2y[r2] - back * sdy
            # ---- 3. contacts of both ends at once
            edge, amb_c = _resolve_contacts(
                hull,
                np.concatenate([pin_x, pout_x]),
                np.concatenate([pin_y, pout_y]),
                np.concatenate([k_in, k_out]),
                np.concatenate([ti > 0.0, to < 1.0]),
            )
            ms = sub.size
            q[r2] = _q_from_contacts(edge[:ms], edge[ms:], sdx, sdy, hull.ex, hull.ey, hull.elen)
            ambiguous[r2] |= amb_c[:ms] | amb_c[ms:]

    return q / _centroid_R(hull, p1, p2), ambiguous


def _hull_block_dense(hull: _Hull, p1: np.ndarray, p2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Plain O(N x E) variant of :func:`_hull_block`: Cyrus-Beck clipping
    against every edge and N x 2 x E distances.  An independent cross-check for
    the tests.  Returns (T, ambiguous) with comparable ambiguity flags."""
    ax, ay, bx, by = hull.ax, hull.ay, hull.bx, hull.by
    ex, ey, len2, elen = hull.ex, hull.ey, hull.len2, hull.elen
    sgn = hull.sgn
    sex, sey = sgn * ex, sgn * ey
    n = p1.shape[0]
    p1x, p1y = p1[:, 0:1], p1[:, 1:2]
    p2x, p2y = p2[:, 0:1], p2[:, 1:2]
    dx = p2[:, 0] - p1[:, 0]
    dy = p2[:, 1] - p1[:, 1]
    seglen = np.sqrt(dx * dx + dy * dy)
    num = sex * (p1y - ay) - sey * (p1x - ax)  # (n, E): f(p1 + t d) = num + t den >= 0 inside
    den = sex * dy[:, None] - sey * dx[:, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        tq = -num / den
    t_enter = np.max(np.where(den > 0.0, tq, 0.0), axis=1, initial=0.0)
    t_exit = np.min(np.where(den < 0.0, tq, 1.0), axis=1, initial=1.0)
    parallel_out = np.any((den == 0.0) & (num < 0.0), axis=1)
    length = (t_exit - t_enter) * seglen
    nonempty = (~parallel_out) & (length > 0.0)
    f2 = sgn * (ex * (p2y - ay) - ey * (p2x - ax))
    tol_c = _LEN_TOL * elen
    collinear = np.any((np.abs(num) <= tol_c) & (np.abs(f2) <= tol_c), axis=1)
    ambiguous = collinear | (np.abs(length) <= _LEN_TOL)
    q = np.full(n, -1.0)
    rows = np.flatnonzero(nonempty & ~ambiguous)
    if rows.size:
        te, tx = t_enter[rows], t_exit[rows]
        rdx, rdy = dx[rows], dy[rows]
        pin_x = np.where(te == 0.0, p1[rows, 0], p1[rows, 0] + te * rdx)
        pin_y = np.where(te == 0.0, p1[rows, 1], p1[rows, 1] + te * rdy)
        pout_x = np.where(tx == 1.0, p2[rows, 0], p1[rows, 0] + tx * rdx)
        pout_y = np.where(tx == 1.0, p2[rows, 1], p1[rows, 1] + tx * rdy)
        ex_, ey_ = np.concatenate([pin_x, pout_x]), np.concatenate([pin_y, pout_y])
        edge, amb_c = hull.contacts_dense(ex_, ey_)
        vd = np.hypot(ex_[:, None] - ax, ey_[:, None] - ay).min(axis=1)
        amb_c |= vd < _VERTEX_TOL  # near a vertex: GEOS's overlay decides (see contacts_clipped)
        m = rows.size
        q[rows] = _q_from_contacts(edge[:m], edge[m:], rdx, rdy, ex, ey, elen)
        ambiguous[rows] |= amb_c[:m] | amb_c[m:]
    return q / _centroid_R(hull, p1, p2), ambiguous


def _torque_hull(
    hull: _Hull, p1: np.ndarray, p2: np.ndarray, *, exact: bool = True, kernel=None
) -> tuple[np.ndarray, np.ndarray]:
    """Blocked vectorised kernel; when ``exact``, rows flagged ambiguous are
    recomputed with the reference routine.  Returns (T, ambiguous)."""
    kernel = _hull_block if kernel is None else kernel
    chunk = _CHUNK if kernel is _hull_block else _DENSE_CHUNK
    n = p1.shape[0]
    out = np.empty(n, dtype=np.float64)
    amb = np.zeros(n, dtype=bool)
    for s in range(0, n, chunk):
        e = min(n, s + chunk)
        out[s:e], amb[s:e] = kernel(hull, p1[s:e], p2[s:e])
    idx = np.flatnonzero(amb)
    if exact and idx.size:
        out[idx] = _reference_batch(hull.polygon, hull.polygon.centroid, p1[idx], p2[idx])
    return out, amb


# --------------------------------------------------------------------------- #
# Optional variant: real mask boundary (cv2 contours)
# --------------------------------------------------------------------------- #
_CONTOUR_SMOOTH = 2  # tangent of unit step k of a contour: P[k+1+s] - P[k-s]
_CONTOUR_EPS = 1e-9  # parametric slack of the segment/edge crossing tests
_CONTOUR_CHUNK = 256  # grasps per (rows x edges) block


class _Contour(NamedTuple):
    """External contours of a mask as closed polygons.

    Runs of equal unit steps of the ``CHAIN_APPROX_NONE`` contour are merged
    into one edge (the same polygon, fewer edges).  Edge ``j`` runs from
    ``(ax, ay)[j]`` to ``(bx, by)[j]`` and consists of ``steps[j]`` unit steps;
    unit step ``i`` of it (0-based) has the smoothed unit tangent
    ``(tx, ty)[base[j] + (local[j] + i) % kc[j]]``.
    """

    ax: np.ndarray
    ay: np.ndarray
    bx: np.ndarray
    by: np.ndarray
    steps: np.ndarray
    base: np.ndarray
    local: np.ndarray
    kc: np.ndarray
    tx: np.ndarray
    ty: np.ndarray


def _contour_edges(mask: np.ndarray) -> _Contour:
    import cv2

    contours, _ = cv2.findContours(mask.astype(np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    runs, tans = [], []
    offset = 0
    for c in contours:
        p = c.reshape(-1, 2).astype(np.float64)
        k = len(p)
        if k < 2:
            continue  # an isolated pixel: no edge
        idx = np.arange(k)
        step = p[(idx + 1) % k] - p
        s = min(_CONTOUR_SMOOTH, (k - 1) // 2)
        tan = p[(idx + 1 + s) % k] - p[(idx - s) % k]
        tl = np.hypot(tan[:, 0], tan[:, 1])
        bad = tl == 0.0
        tan[bad] = step[bad]
        tl[bad] = np.hypot(step[bad, 0], step[bad, 1])
        tans.append(tan / tl[:, None])
        corner = np.flatnonzero(np.any(step != step[(idx - 1) % k], axis=1))
        nxt = np.append(corner[1:], corner[0] + k)
        nc = corner.size
        cols = [p[corner], p[nxt % k], nxt - corner, np.full(nc, offset), corner, np.full(nc, k)]
        runs.append(np.column_stack(cols))
        offset += k
    if not runs:
        raise ValueError("degenerate mask: no contour edges")
    r = np.concatenate(runs, axis=0)
    t = np.concatenate(tans, axis=0)
    i = r[:, 4:8].astype(np.intp)
    ends = (np.ascontiguousarray(r[:, j]) for j in range(4))
    return _Contour(*ends, i[:, 0], i[:, 1], i[:, 2], i[:, 3], t[:, 0].copy(), t[:, 1].copy())


def _inside_even_odd(con: _Contour, px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """Even-odd point-in-polygon test (horizontal ray to +x) for (R,) points."""
    ax, ay, bx, by = con.ax, con.ay, con.bx, con.by
    pyc = py[:, None]
    straddle = (ay > pyc) != (by > pyc)
    with np.errstate(divide="ignore", invalid="ignore"):
        xc = ax + (pyc - ay) * (bx - ax) / (by - ay)
    return (np.count_nonzero(straddle & (px[:, None] < xc), axis=1) & 1) == 1


def _contour_block(con: _Contour, p1: np.ndarray, p2: np.ndarray) -> np.ndarray:
    """q for a block of segments against the contour polygons."""
    n = p1.shape[0]
    p1x, p1y = p1[:, 0:1], p1[:, 1:2]
    dx = (p2[:, 0] - p1[:, 0])[:, None]
    dy = (p2[:, 1] - p1[:, 1])[:, None]
    d2 = dx * dx + dy * dy
    seglen = np.sqrt(d2)
    ex, ey = con.bx - con.ax, con.by - con.ay
    elen = np.sqrt(ex * ex + ey * ey)
    wx, wy = con.ax - p1x, con.ay - p1y  # (n, M)
    denom = dx * ey - dy * ex
    cw_e = wx * ey - wy * ex
    cw_d = wx * dy - wy * dx
    eps = _CONTOUR_EPS
    with np.errstate(divide="ignore", invalid="ignore"):
        t = cw_e / denom
        u = cw_d / denom
    hit = (denom != 0.0) & (t >= -eps) & (t <= 1.0 + eps) & (u >= -eps) & (u <= 1.0 + eps)
    tc = np.clip(t, 0.0, 1.0)
    tmin = np.where(hit, tc, np.inf)
    tmax = np.where(hit, tc, -np.inf)
    # edges collinear with the segment: the overlap's ends are contacts
    colin = (np.abs(denom) <= eps * elen * seglen) & (np.abs(cw_d) <= eps * seglen) & (d2 > 0.0)
    if colin.any():
        with np.errstate(divide="ignore", invalid="ignore"):
            ta = (wx * dx + wy * dy) / d2
            tb = ((con.bx - p1x) * dx + (con.by - p1y) * dy) / d2
        lo = np.maximum(np.minimum(ta, tb), 0.0)
        hi = np.minimum(np.maximum(ta, tb), 1.0)
        ok = colin & (lo <= hi)
        tmin = np.where(ok, np.minimum(tmin, lo), tmin)
        tmax = np.where(ok, np.maximum(tmax, hi), tmax)
    q = np.full(n, -1.0)
    j_first = np.argmin(tmin, axis=1)
    rows = np.flatnonzero(np.isfinite(tmin[np.arange(n), j_first]))
    if rows.size == 0:
        return q
    jf = j_first[rows]
    jl = np.argmax(tmax[rows], axis=1)
    t_first = tmin[rows, jf]
    t_last = tmax[rows, jl]
    rdx, rdy = dx[rows, 0], dy[rows, 0]
    sl = seglen[rows, 0]
    rp1x, rp1y = p1[rows, 0], p1[rows, 1]

    def tangent(j, tt):
        # unit step of run j containing the point p1 + tt d
        qx = rp1x + tt * rdx - con.ax[j]
        qy = rp1y + tt * rdy - con.ay[j]
        uu = np.clip((qx * ex[j] + qy * ey[j]) / (elen[j] * elen[j]), 0.0, 1.0)
        i = np.minimum((uu * con.steps[j]).astype(np.intp), con.steps[j] - 1)
        k = con.base[j] + (con.local[j] + i) % con.kc[j]
        return con.tx[k], con.ty[k]

    in1 = _inside_even_odd(con, rp1x, rp1y)
    in2 = _inside_even_odd(con, p2[rows, 0], p2[rows, 1])
    start_contact = (~in1) | (t_first * sl < CONTACT_TOL)
    end_contact = (~in2) | ((1.0 - t_last) * sl < CONTACT_TOL)
    same_point = (t_last - t_first) * sl < CONTACT_TOL  # touching: one contact
    end_contact &= ~(same_point & start_contact)
    nd = sl
    t1x, t1y = tangent(jf, t_first)
    t2x, t2y = tangent(jl, t_last)
    term1 = np.abs(rdx * t1y - rdy * t1x) / nd
    term2 = np.abs(rdx * t2y - rdy * t2x) / nd
    ncon = start_contact.astype(np.int8) + end_contact.astype(np.int8)
    q[rows] = np.where(ncon == 2, term1 + term2, np.where(ncon == 1, 0.0, -1.0))
    return q


def _torque_contour(mask: np.ndarray, hull: _Hull, p1: np.ndarray, p2: np.ndarray) -> np.ndarray:
    con = _contour_edges(mask)
    n = p1.shape[0]
    q = np.empty(n, dtype=np.float64)
    for s in range(0, n, _CONTOUR_CHUNK):
        e = min(n, s + _CONTOUR_CHUNK)
        q[s:e] = _contour_block(con, p1[s:e], p2[s:e])
    return q / _centroid_R(hull, p1, p2)


# --------------------------------------------------------------------------- #
# Public entry point
# --------------------------------------------------------------------------- #
def torque_surrogate(mask, grasps, *, boundary: str = "hull") -> np.ndarray:
    """Torque surrogate ``T~ = (cos a1 + cos a2) / R`` of N grasps on one mask.

    Parameters
    ----------
    mask : array-like, shape (H, W)
        Object mask (bool or numeric; non-zero = object).  Pixel (row, col)
        is the point (x, y) = (col, row) in pixels.
    grasps : array-like, shape (N, 5)
        Rows ``(cx, cy, w, h, theta)``: centre [px], opening width along the
        closing direction [px], jaw size [px], angle [degrees] (positive turns
        +x toward +y).  ``h`` does not enter T~.
    boundary : {"hull", "contour"}, keyword-only
        ``"hull"`` (default): the anchor's filter, exactly as defined in the
        module docstring, equal to :func:`torque_surrogate_reference` to
        1e-6 (in practice bit-identical ``R`` and identical ``q`` up to
        rounding of the terms).
        ``"contour"``: optional variant using the real mask boundary: the
        external contours of ``cv2.findContours(..., RETR_EXTERNAL,
        CHAIN_APPROX_NONE)`` as closed polygons (vertices at boundary pixel
        coordinates, holes ignored).  Contacts are where the segment first
        and last meets a contour edge (the outermost contacts, as closing
        jaws; the ends of an overlap with a collinear edge count); a segment
        endpoint inside the contour region (even-odd rule) is not a contact
        unless that first/last crossing is within 1e-3 px of it, and a single
        touching point is one contact.  The term is ``|sin|`` of the angle
        to the contour tangent at the crossing, smoothed over 5 pixel steps
        (``P[k+3] - P[k-2]`` for the unit step ``k`` crossed).  ``q`` as for
        the hull; ``R`` still from the hull centroid.  Vectorised
        (N x contour edges, in blocks); not the anchor's definition, no
        shapely oracle, never the default.

    Returns
    -------
    np.ndarray, float64, shape (N,)
        ``T~`` in 1/px: ``q / R`` with ``q`` in {-1, 0} or in [0, 2]; a grasp is
        positive iff ``T~ > 0``.  ``N = 0`` gives an empty array.

    Raises
    ------
    ValueError
        Mask not 2-D, empty, or degenerate (fewer than 3 non-collinear object
        pixels: zero-area hull), also when ``N = 0``; grasps not of shape
        (N, 5) or not finite; unknown ``boundary``.
    """
    if boundary not in ("hull", "contour"):
        raise ValueError(f"boundary must be 'hull' or 'contour', got {boundary!r}")
    m = _as_mask(mask)
    g = _as_grasps(grasps)
    hull = _hull_of_mask(m)
    if g.shape[0] == 0:
        return np.empty(0, dtype=np.float64)
    p1, p2 = closing_segments(g)
    if boundary == "hull":
        return _torque_hull(hull, p1, p2)[0]
    return _torque_contour(m, hull, p1, p2)
