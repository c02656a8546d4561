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
  the row extremes of the mask, read on the object's bounding box only (the
  integer offsets added back: the same points as on the whole frame), reduced
  towards the vertices of their left / right convex envelopes -- a subset
  containing every hull vertex, hence exactly the same hull; GEOS returns
  exactly the same ring and centroid (verified on random masks in the tests),
  also when given the candidates as one LineString instead of a MultiPoint (its
  convex hull only sees the coordinates).  Per grasp it uses one of two numpy
  kernels with the same decision rules and exactness guards:

  - small calls (N x E <= ``_DENSE_WORK``, e.g. the pipeline's ~6 grasps per
    part): a dense O(N x E) kernel that needs only the per-edge arrays --
    offsets of all vertices from each segment's line, Cyrus-Beck clipping
    against every edge, contacts from exact (GEOS-formula) distances of both
    ends to every edge;
  - large calls: O(log E) per grasp, with per-hull tables built on first use:
    support vertices of the segment's line from a table of edge directions, a
    binary search of the two monotone vertex chains for the crossing edges,
    Cyrus-Beck parameters clipped to [0, 1], contacts from the crossing edge
    and its two neighbours (clipped ends) or a test against bands of the inner
    parallel polygon (unclipped ends; segments with both ends there need no
    crossing at all: q = -1).

  Both compute ``R`` with GEOS's point-to-segment formula replicated operation
  for operation (bit-identical to shapely's ``distance``; GEOS: ``A == B``:
  ``|p - A|``; ``r = ((p - A).(B - A)) / len2``; ``r <= 0``: ``|p - A|``;
  ``r >= 1``: ``|p - B|``; else
  ``|((A.y - p.y)(B.x - A.x) - (A.x - p.x)(B.y - A.y)) / len2| * sqrt(len2)``)
  and the terms with the reference's formula (rule 4), so an unflagged row is
  bit-identical to the reference.
  Rows where a floating-point decision could differ from GEOS's exact
  predicates -- the line within 1e-6 px of supporting the hull (touching a
  vertex, collinear with an edge), an intersection shorter than 1e-6 px
  (grazing, zero-width grasps), a crossing at |sin| < 1e-5, a contact distance
  within 1e-7 px of the 1e-3 threshold, the segment entering or leaving the
  hull within 1e-7 px of a vertex (there GEOS's overlay itself can misbehave:
  for a 45 deg segment through a lattice vertex it returned a MultiLineString
  whose first piece lies outside the hull, and the reference -- like the
  anchor -- uses that result as it is), a sliver hull with non-adjacent edges
  within 1e-3 px -- are recomputed with the reference rules (GEOS's own
  intersection, the same distances and terms: :func:`_reference_q`), so
  exactness also holds on degenerate integer-coordinate configurations.  For
  random float grasps this is essentially no row; for integer grasps a
  fraction of a percent.
* ``boundary="contour"`` is an optional variant on the real mask boundary
  (see :func:`torque_surrogate`); it has no shapely oracle and is never the
  default.
"""

from __future__ import annotations

import functools
import math
from typing import NamedTuple

import numpy as np
import shapely
from shapely.geometry import LineString, MultiPoint, Point, Polygon

from domain.grasp_rect import as_grasps, closing_segments, closing_segments_unchecked, grasp_corners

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
_PRUNE_PASSES = 12  # convexity-pruning passes over the row-extreme candidates, at most
_PRUNE_MIN = 64  # ... and only while more candidates than this remain
_ROW_WINDOW = 96  # rows after the first object row searched first for the last one

_CHUNK = 16384  # grasps per block in the vectorised kernels (bounds memory)
_DENSE_CHUNK = 1024  # rows per block where an (rows x E) array is formed
_DENSE_WORK = 4096  # N x E up to which a call takes the dense kernel (no per-hull tables)
_INNER_MIN = 64  # grasps per block from which the large-N kernel builds and uses the inner-polygon bands
_BANDS = 256  # at most this many bands of the inner parallel polygon


# --------------------------------------------------------------------------- #
# Input handling and the hull
# --------------------------------------------------------------------------- #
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


def _candidate_hull(points: np.ndarray) -> Polygon:
    """:func:`_polygon_hull` of the candidate points, faster: GEOS's convex hull
    of a LineString through the points instead of a MultiPoint of them (the
    same coordinate set, hence the same hull, ring and centroid -- GEOS's
    ConvexHull only sees the coordinates; verified in the tests -- without
    creating one Point geometry per coordinate)."""
    if len(points) < 3:
        return _polygon_hull(points)  # empty or degenerate: the same errors
    hull = shapely.convex_hull(shapely.linestrings(points))
    if hull.geom_type != "Polygon" or not hull.area > 0.0:
        return _polygon_hull(points)
    return hull


def _prune_chains(pts: np.ndarray, fixed: np.ndarray) -> np.ndarray:
    """Drop non-vertices of the left convex envelopes of y-sorted lattice chains.

    ``pts``: int64 (2, K), rows ``x`` and ``y``: the chains one after the
    other, each sorted by increasing ``y``; ``fixed`` marks the first and last
    point of every chain (never removed, so no point is ever tested against a
    neighbour from another chain).  A right envelope (the chain of row maxima)
    is passed with ``x`` negated.  A point that lies on or to the right of the
    segment joining its two current neighbours is not a vertex of its chain's
    left envelope; all such points are removed at once, and the pass is
    repeated while more than ``_PRUNE_MIN`` points remain (at most
    ``_PRUNE_PASSES`` passes).  Stopping early only leaves extra, harmless
    points (a few dozen cost GEOS less than another pass).  Integer
    coordinates: the orientation tests are exact.
    """
    for _ in range(_PRUNE_PASSES):
        if pts.shape[1] <= _PRUNE_MIN:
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


def _candidate_points(mask: np.ndarray) -> np.ndarray:
    """Object pixels that include every vertex of the mask's convex hull, (K, 2) as (x, y).

    Start from the leftmost and rightmost object pixel of every non-empty row
    (every object pixel lies between two of these on its row), then drop
    points that are not vertices of the left envelope of the row minima or of
    the right envelope of the row maxima (see :func:`_prune_chains`).  A hull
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
    r1 = min(h, r0 + _ROW_WINDOW)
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
    pts = _prune_chains(pts, fixed)
    out = np.empty((pts.shape[1], 2), dtype=np.float64)
    np.abs(pts[0], out=out[:, 0])  # columns are >= 0: |x| undoes the negation of the right chain
    out[:, 1] = pts[1]
    return out


class _AngleTable:
    """First index, cyclically, of a strictly increasing angle table > a query.

    ``om``: (E,) strictly increasing angles spanning less than 2 pi, starting
    in [-pi, pi].  For a query ``phi`` in [-2 pi, 2 pi], :meth:`first_after`
    returns the index ``i`` of the smallest ``om[i] + 2 pi k`` that is
    > ``phi`` -- the same as ``searchsorted(ext, phi, "right") % E`` with
    ``ext`` the periodic extension -- from a table of ``_ANGLE_BINS`` bins:
    the answer itself for a bin that no table angle comes within 2e-9 of
    (the same for every query in it), ``searchsorted`` for the few queries in
    the other bins (much faster than ``searchsorted`` on all the unsorted
    queries).
    """

    def __init__(self, om: np.ndarray):
        n = self.n = om.size
        ext = np.concatenate([om - 2.0 * _TWO_PI, om - _TWO_PI, om, om + _TWO_PI, _INF1])
        self.ext = ext
        # lut[i] = (entries <= lower edge of bin i - 1e-9) % E = searchsorted(ext, b[i] - 1e-9, "right") % E:
        # entry j is counted from bin pos[j] on (pos sorted), so value v holds on bins [pos[v-1], pos[v])
        pos = np.searchsorted(_LUT_EDGES, ext[:-1], side="left")
        np.minimum(pos, _ANGLE_BINS, out=pos)
        runs = np.empty(pos.size + 1, dtype=pos.dtype)
        runs[0] = pos[0]
        np.subtract(pos[1:], pos[:-1], out=runs[1:-1])
        runs[-1] = _ANGLE_BINS - pos[-1]
        lut = np.repeat(np.arange(ext.size) % n, runs)
        # bins whose queries an entry v can separate (v in (b[i] - 1e-9, phi] for
        # phi in bin i; the bin index of a query is exact up to ~1e-15): with
        # b[pos - 1] - 1e-9 < v <= b[pos] - 1e-9 this is bin pos - 1, and also
        # bin pos - 2 when v is within ~1e-9 above b[pos - 1] - 1e-9.  Their
        # queries go to searchsorted.  (Indices -1, -2 only mark the last bins,
        # which no query in [-2 pi, 2 pi] reaches.)
        pos -= 1
        lut[pos] = -1
        low = pos[ext[:-1] < _LUT_EDGES.take(pos) + 2e-9]
        lut[low - 1] = -1
        self.lut = lut

    def first_after(self, phi: np.ndarray) -> np.ndarray:
        b = phi - _LUT_LO
        b *= _LUT_SCALE
        idx = self.lut.take(b.astype(np.intp))
        bad = (idx < 0).ravel().nonzero()[0]  # phi may be 2-D
        if bad.size:
            idx.flat[bad] = np.searchsorted(self.ext, phi.flat[bad], side="right") % self.n
        return idx


_TWO_PI = 2.0 * np.pi
_INF1 = np.array([np.inf])
_LUT_LO = -_TWO_PI - 0.25  # range of the angle lookup tables: [-2 pi, 2 pi] and a margin
_LUT_SCALE = _ANGLE_BINS / ((_TWO_PI + 0.25) - _LUT_LO)
_LUT_EDGES = (_LUT_LO + np.arange(_ANGLE_BINS + 1) / _LUT_SCALE) - 1e-9  # lower bin edges - 1e-9


def _monotone_angles(ang: np.ndarray) -> np.ndarray | None:
    """Unwrap cyclic angles to start at ang[0]; None unless strictly increasing."""
    om = ang[0] + np.mod(ang - ang[0], 2.0 * np.pi)
    if om.size > 1 and not (om[1:] > om[:-1]).all():
        return None
    return om


class _Hull:
    """Per-mask precomputation for the vectorised kernels (built once per mask).

    Built at once (all that the dense kernel and the fallback need; cheap):

    * ``polygon`` (shapely hull), ``ring`` ((E + 1, 2) closed ring in shapely's
      order; ``rx, ry`` its columns), ``cx, cy`` (area centroid, shapely's
      ``hull.centroid``);
    * per-edge arrays (edge ``i`` runs from ring vertex ``i`` to ``i + 1``):
      ``ax, ay, bx, by``, ``ex, ey``, ``len2``, ``elen``, and ``sgn`` (+1 if
      the ring is counter-clockwise in the (x, y) frame taken as y-up, -1
      otherwise; GEOS gives -1), ``sex, sey = sgn * (ex, ey)``.

    Built on first use (:meth:`prepare`, called by :func:`_hull_block`; reading
    any of these attributes also triggers it), the tables of the O(log E)
    kernel:

    * unit inward normals ``nix, niy`` and offsets ``c0`` so that
      ``h_i(P) = n_i . P - c0_i`` is the signed distance of P to the line of
      edge ``i`` (>= 0 inside); ``prev``, ``next``, ``nb`` (both, (E, 2)) and
      the neighbours' lines ``nb_nx, nb_ny, nb_c0``; ``vx2, vy2, vc2`` (vertices
      twice over, ``vc2`` as complex ``x + iy``) and ``nix2, niy2, c02``;
    * ``dirs``: table of edge directions (``sgn * atan2(e_i)`` increase along
      the ring) used to find support vertices;
    * ``conflict[i]``: some edge not adjacent to edge ``i`` comes within
      ~1e-3 px of it (thin slivers only; such contacts go to the fallback);
      never for lattice hulls of images below ~990 px (see :meth:`_conflicts`);

    and, on first use of :attr:`inner_ok` / :meth:`far_inside`, the bands of the
    inner parallel polygon at ``_INNER_OFFSET`` px (:meth:`_inner`) for the
    "far from the boundary" test of segment endpoints (``inner_ok`` is False
    when it cannot be used; then no point is declared far).
    """

    _LAZY = frozenset(
        (
            "nix", "niy", "c0", "prev", "next", "vx2", "vy2", "vc2", "nix2", "niy2", "c02", "nb", "nb_nx", "nb_ny",
            "nb_c0", "dirs", "conflict", "_inner_built",
        )
    )

    def __init__(self, polygon: Polygon, lattice: bool | None = None):
        self.polygon = polygon
        self._lattice = lattice  # vertices on the integer lattice (None: not known)
        ring = shapely.get_coordinates(polygon)  # == polygon.exterior.coords (no holes)
        self.ring = ring
        self.rx, self.ry = rx, ry = ring[:, 0].copy(), ring[:, 1].copy()
        c = polygon.centroid
        self.cx, self.cy = float(c.x), float(c.y)
        ax, ay = rx[:-1], ry[:-1]
        bx, by = rx[1:], ry[1:]
        ex, ey = bx - ax, by - ay
        len2 = ex * ex + ey * ey
        self.n_edges = ax.size
        self.ax, self.ay, self.bx, self.by = ax, ay, bx, by
        self.ex, self.ey, self.len2, self.elen = ex, ey, len2, np.sqrt(len2)
        self.sgn = sgn = 1.0 if float(np.dot(ax, by) - np.dot(bx, ay)) > 0.0 else -1.0
        self.sex, self.sey = (ex, ey) if sgn > 0.0 else (-ex, -ey)
        self._prepared = False

    def __getattr__(self, name):  # only called for attributes not set yet
        if name in _Hull._LAZY and not self.__dict__.get("_prepared", True):
            self.prepare()
            return self.__dict__[name]
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    def prepare(self) -> None:
        """Build the tables of the O(log E) kernel (once)."""
        if self._prepared:
            return
        self._prepared = True
        ax, ay, ex, ey, elen, sgn = self.ax, self.ay, self.ex, self.ey, self.elen, self.sgn
        e = self.n_edges
        # rows: vertex x, y, unit inward normal x, y, offset c0 -- twice over,
        # so that a chain i..j (j < i + E) indexes directly
        t = np.empty((5, 2 * e))
        np.multiply(ey, -sgn, out=t[2, :e])
        t[2, :e] /= elen
        np.multiply(ex, sgn, out=t[3, :e])
        t[3, :e] /= elen
        np.multiply(t[2, :e], ax, out=t[4, :e])
        t[4, :e] += t[3, :e] * ay
        t[0, :e] = ax
        t[1, :e] = ay
        t[:, e:] = t[:, :e]
        self.vx2, self.vy2, self.nix2, self.niy2, self.c02 = t
        self.vc2 = t[0] + 1j * t[1]  # vertices as complex numbers
        self.nix, self.niy, self.c0 = t[2, :e], t[3, :e], t[4, :e]
        self.prev, self.next, nb = _ring_indices(e)
        self.nb = nb
        # lines of the two neighbours of each edge (prev, next), (E, 2) each
        self.nb_nx, self.nb_ny, self.nb_c0 = t[2:].take(nb, axis=1)
        om = _monotone_angles(sgn * np.arctan2(ey, ex))
        if om is None:  # pragma: no cover - GEOS hulls are strictly convex
            raise ValueError("hull ring is not strictly convex")
        self.dirs = _AngleTable(om)
        self.conflict = self._conflicts(force=False)
        self._inner_built = False

    @property
    def inner_ok(self) -> bool:
        """Whether the inner parallel polygon is usable (built on first use)."""
        if not self._inner_built:
            self._inner()
        return self._inner_ok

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
        lattice = self._lattice
        if lattice is None:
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
        """Bands of the inner parallel polygon {P: h_i(P) >= _INNER_OFFSET for all i}.

        The inner polygon's vertex ``k`` is where the offset lines of edges
        ``k - 1`` and ``k`` meet (valid while no offset edge vanishes or turns
        round; else ``inner_ok`` is False).  The hull's height is cut into at
        most ``_BANDS`` bands of (about) 1 px between lines ``y_r``; on each
        line the polygon's chord ``[XL_r, XR_r]`` is interpolated along its two
        chains between its lowest and highest vertex (NaN off the polygon).  By
        convexity the rectangle ``[max(XL_r, XL_(r+1)), min(XR_r, XR_(r+1))] x
        [y_r, y_(r+1)]`` lies inside the inner polygon; it is kept 1e-9 px
        narrower (rounding: ~1e-13 px).
        """
        self._inner_built = True
        self._inner_ok = False
        d = _INNER_OFFSET
        nx, ny = self.nix, self.niy
        pnx, pny = nx[self.prev], ny[self.prev]
        denom = 1.0 + pnx * nx + pny * ny
        if not (denom > 1e-9).all():
            return
        wx = self.ax + d * (pnx + nx) / denom
        wy = self.ay + d * (pny + ny) / denom
        # every offset edge keeps its direction (no edge vanishes)
        wnx, wny = wx[self.next], wy[self.next]
        if not ((wnx - wx) * self.ex + (wny - wy) * self.ey > 0.0).all():
            return
        e = self.n_edges
        i0 = int(np.argmin(wy))
        k = (int(np.argmax(wy)) - i0) % e
        wx, wy = np.concatenate([wx[i0:], wx[:i0]]), np.concatenate([wy[i0:], wy[:i0]])  # vertex 0: the lowest
        chains = (np.arange(k + 1), np.concatenate([[0], np.arange(e - 1, k - 1, -1)]))
        y_lo, y_hi = float(self.ry.min()), float(self.ry.max())
        nb = max(1, min(_BANDS, int(math.ceil(y_hi - y_lo))))
        step = (y_hi - y_lo) / nb
        ys = y_lo + step * np.arange(nb + 1)
        xa, xb = (
            np.interp(ys, np.maximum.accumulate(wy[c]), wx[c], left=np.nan, right=np.nan) for c in chains
        )
        xl, xr = np.minimum(xa, xb), np.maximum(xa, xb)  # NaN (off the polygon) propagates
        x0 = np.maximum(xl[:-1], xl[1:])
        x0 += 1e-9
        x1 = np.minimum(xr[:-1], xr[1:])
        x1 -= 1e-9
        self._bands = (y_lo, 1.0 / step, nb - 1, x0, x1)
        self._inner_ok = bool((x0 <= x1).any())

    # ------------------------------------------------------------------ #
    def far_inside(self, px: np.ndarray, py: np.ndarray) -> np.ndarray:
        """True where P is certainly inside the inner polygon, hence more than
        1e-3 px from every hull edge (no contact): P in the rectangle of its
        band (see :meth:`_inner`).  False = undecided."""
        if not self.inner_ok:
            return np.zeros(px.shape, dtype=bool)
        y_lo, inv_step, last, x0, x1 = self._bands
        r = py - y_lo
        r *= inv_step
        r = r.astype(np.intp)
        # points off the hull's height go to the first / last band, which are
        # empty (their outer line lies off the inner polygon: NaN bounds)
        np.maximum(r, 0, out=r)
        np.minimum(r, last, out=r)
        return (px >= x0.take(r)) & (px <= x1.take(r))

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
        # distances to the lines of both neighbours, (M, 2): prev, next
        h = self.nb_nx.take(k, axis=0)  # take: much faster than fancy indexing of rows
        h *= px[:, None]
        hy = self.nb_ny.take(k, axis=0)
        hy *= py[:, None]
        h += hy
        h -= self.nb_c0.take(k, axis=0)
        np.abs(h, out=h)
        near = (h < _NEAR_TOL).ravel().nonzero()[0]
        if near.size > 16:
            sel, side = near >> 1, near & 1
            ks = k[sel]
            j = self.nb[ks, side]
            qx, qy = px[sel], py[sel]
            dist = _geos_point_segment_distance(qx, qy, self.ax[j], self.ay[j], self.bx[j], self.by[j])
            close = (dist < CONTACT_TOL).nonzero()[0]
            np.minimum.at(edge, sel[close], j[close])
            # the vertex shared by edge k and this neighbour: A_k (prev) or B_k (next)
            vx = np.where(side == 0, self.ax[ks], self.bx[ks])
            vy = np.where(side == 0, self.ay[ks], self.by[ks])
            at_vertex = np.hypot(qx - vx, qy - vy) < _VERTEX_TOL
            flag = (np.abs(dist - CONTACT_TOL) <= _THRESH_TOL) | at_vertex
            amb[sel[flag]] = True
        elif near.size:  # the same in Python floats (a few points: no numpy call overhead)
            ax, ay, bx, by = self.ax, self.ay, self.bx, self.by
            for f in near.tolist():
                i, side = f >> 1, f & 1
                kk = int(k[i])
                j = int(self.nb[kk, side])
                x, y = float(px[i]), float(py[i])
                dist = _point_segment_distance(x, y, float(ax[j]), float(ay[j]), float(bx[j]), float(by[j]))
                if dist < CONTACT_TOL and j < edge[i]:
                    edge[i] = j
                vx, vy = (float(ax[kk]), float(ay[kk])) if side == 0 else (float(bx[kk]), float(by[kk]))
                if abs(dist - CONTACT_TOL) <= _THRESH_TOL or math.hypot(x - vx, y - vy) < _VERTEX_TOL:
                    amb[i] = True
        return edge, amb

    def contacts_dense(self, px, py, clipped=None):
        """Contact edge (-1: none) of arbitrary points: exact (GEOS) distances
        to all edges, the first edge in ring order within ``CONTACT_TOL``.
        Ambiguous: some distance within ``_THRESH_TOL`` of ``CONTACT_TOL``, or,
        where ``clipped`` (a clipped intersection end), the point within
        ``_VERTEX_TOL`` of a hull vertex (see :meth:`contacts_clipped`).
        Returns (edge, ambiguous)."""
        n = px.size
        if n > _DENSE_CHUNK:
            edge = np.empty(n, dtype=np.intp)
            amb = np.empty(n, dtype=bool)
            for s in range(0, n, _DENSE_CHUNK):
                sl = slice(s, s + _DENSE_CHUNK)
                edge[sl], amb[sl] = self.contacts_dense(px[sl], py[sl], None if clipped is None else clipped[sl])
            return edge, amb
        # _geos_point_segment_distance for all (point, edge) pairs, the distances
        # to the ring vertices computed once: B_i = A_(i+1) exactly, so |P - B_i| is |P - A_(i+1)|
        vdx = px[:, None] - self.rx  # (n, E + 1)
        vdy = py[:, None] - self.ry
        dxa, dya = vdx[:, :-1], vdy[:, :-1]
        ex, ey, len2 = self.ex, self.ey, self.len2
        r = dxa * ex
        r += dya * ey
        r /= len2
        dist = dxa * ey
        dist -= dya * ex
        dist /= len2
        np.abs(dist, out=dist)
        dist *= self.elen
        vd = vdx * vdx
        vd += vdy * vdy
        np.sqrt(vd, out=vd)
        np.copyto(dist, vd[:, :-1], where=r <= 0.0)
        np.copyto(dist, vd[:, 1:], where=r >= 1.0)
        close = dist < CONTACT_TOL
        edge = np.where(close.any(axis=1), close.argmax(axis=1), -1)
        dist -= CONTACT_TOL
        amb = (np.abs(dist, out=dist) <= _THRESH_TOL).any(axis=1)
        if clipped is not None:
            amb |= clipped & (vd < _VERTEX_TOL).any(axis=1)
        return edge, amb

    def contacts_near(self, px, py):
        """Contact edge (-1: none) of unclipped intersection ends (inside the
        hull) not known to be far inside.  Returns (edge, ambiguous).  Points
        farther than ``_INNER_OFFSET`` from every edge line are no contact;
        the others go to :meth:`contacts_dense`."""
        edge = np.full(px.size, -1, dtype=np.intp)
        amb = np.zeros(px.size, dtype=bool)
        h = self.nix * px[:, None]
        h += self.niy * py[:, None]
        h -= self.c0
        und = (~(h > _INNER_OFFSET + 1e-9).all(axis=1)).nonzero()[0]
        if und.size:
            edge[und], amb[und] = self.contacts_dense(px[und], py[und])
        return edge, amb


@functools.lru_cache(maxsize=256)
def _ring_indices(e: int):
    """prev, next and their (E, 2) stack for a ring of E edges (read-only, cached)."""
    idx = np.arange(e)
    prev = np.roll(idx, 1)
    nxt = np.roll(idx, -1)
    nb = np.stack([prev, nxt], axis=1)
    for a in (prev, nxt, nb):
        a.setflags(write=False)
    return prev, nxt, nb


def _hull_of_mask(mask: np.ndarray) -> _Hull:
    """Hull of a validated bool mask (from the pruned row extremes)."""
    return _Hull(_candidate_hull(_candidate_points(mask)), lattice=True)  # GEOS keeps input coordinates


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


def _reference_q(hull: _Hull, p1: np.ndarray, p2: np.ndarray) -> np.ndarray:
    """q of :func:`_reference_one` (rules 1-5) for many segments at once (the
    fallback of the vectorised path), with the same rules and the same values
    (checked against the loop in the tests): the intersections are GEOS's
    own, through shapely's vectorised ``intersection`` with ``hull.polygon``;
    the end-to-edge distances replicate GEOS's point-to-segment formula
    operation for operation (:func:`_first_contacts`), bit-identical to
    ``shapely.distance``, and the terms are the same :func:`_sin_term`.  R is
    not computed here (the caller has it)."""
    n = p1.shape[0]
    if n == 0:
        return np.empty(0, dtype=np.float64)
    inter = shapely.intersection(shapely.linestrings(np.stack([p1, p2], axis=1)), hull.polygon)
    coords, idx = shapely.get_coordinates(inter, return_index=True)
    counts = np.bincount(idx, minlength=n).tolist()
    kinds = shapely.get_type_id(inter).tolist()
    cl = coords.tolist()
    d = (p2 - p1).tolist()
    owner, ends = [], []
    pos = 0
    for i in range(n):
        c = counts[i]
        if c == 0:  # empty intersection (a non-empty geometry has coordinates): no ends
            continue
        if kinds[i] == 0:  # Point: one end
            e = [cl[pos]]
        elif kinds[i] == 1:  # LineString: its first and last coordinates
            e = [cl[pos], cl[pos + c - 1]]
        else:  # multi-part / collection: extreme coordinates along d
            cs = coords[pos : pos + c]
            proj = (cs[:, 0] - p1[i, 0]) * d[i][0] + (cs[:, 1] - p1[i, 1]) * d[i][1]
            e = [cl[pos + int(np.argmin(proj))], cl[pos + int(np.argmax(proj))]]
        if len(e) == 2 and e[0][0] == e[1][0] and e[0][1] == e[1][1]:
            e = e[:1]
        owner.extend([i] * len(e))
        ends.extend(e)
        pos += c
    q = [-1.0] * n
    if ends:
        pe = np.asarray(ends, dtype=np.float64)
        first = _first_contacts(hull, pe[:, 0].copy(), pe[:, 1].copy())  # first edge within CONTACT_TOL
        ex, ey = hull.ex.tolist(), hull.ey.tolist()  # bx - ax, by - ay of edge.coords
        terms: list[list[float]] = [[] for _ in range(n)]
        for i, k in zip(owner, first):
            if k >= 0:
                terms[i].append(_sin_term(d[i][0], d[i][1], ex[k], ey[k]))
        for i in set(owner):
            t = terms[i]
            q[i] = t[0] + t[1] if len(t) == 2 else (0.0 if len(t) == 1 else -1.0)
    return np.array(q, dtype=np.float64)


def _point_segment_distance(x: float, y: float, ax: float, ay: float, bx: float, by: float) -> float:
    """:func:`_geos_point_segment_distance` for one point and one segment, in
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


def _first_contacts(hull: _Hull, px: np.ndarray, py: np.ndarray) -> list[int]:
    """First edge in ring order within ``CONTACT_TOL`` of each point (-1: none),
    by exact GEOS distances (as :meth:`_Hull.contacts_dense`).  Up to 64 points:
    only the edges whose line is within ``_NEAR_TOL`` (a superset of those
    within ``CONTACT_TOL``) get the distance, evaluated in Python floats with
    the operations of :func:`_geos_point_segment_distance` (the same bits)."""
    if px.size > 64:
        return hull.contacts_dense(px, py)[0].tolist()
    f = hull.ex * (py[:, None] - hull.ay)
    f -= hull.ey * (px[:, None] - hull.ax)  # e x (P - A): distance to the edge line times |e|, signed
    np.abs(f, out=f)
    near_p, near_e = np.nonzero(f < _NEAR_TOL * hull.elen)
    first = [-1] * px.size
    ax, ay, bx, by = hull.ax, hull.ay, hull.bx, hull.by
    for i, k in zip(near_p.tolist(), near_e.tolist()):
        if first[i] >= 0:
            continue  # an earlier edge in ring order already qualifies (near_e is sorted per point)
        x, y = float(px[i]), float(py[i])
        d = _point_segment_distance(x, y, float(ax[k]), float(ay[k]), float(bx[k]), float(by[k]))
        if d < CONTACT_TOL:
            first[i] = k
    return first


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
    g = as_grasps(grasps)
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
    if same.any():
        dist = np.where(same, dist_a, dist)
    return dist


def _q_from_contacts(hull: _Hull, edge: np.ndarray, dx, dy, nd) -> np.ndarray:
    """q from the contact edges ``edge`` ((2, M): entry and exit end, -1 = no
    contact) of M segments ``d = (dx, dy)``, ``nd = sqrt(dx * dx + dy * dy)``:
    the terms ``|d x e| / (|d| |e|)`` exactly as :func:`_sin_term`."""
    # edge -1 gives an unused term
    term = hull.ey.take(edge)
    term *= dx
    t2 = hull.ex.take(edge)
    t2 *= dy
    term -= t2
    np.abs(term, out=term)
    t2 = hull.elen.take(edge)
    t2 *= nd
    term /= t2
    c = edge >= 0
    return np.where(c[0] & c[1], term[0] + term[1], np.where(c[0] ^ c[1], 0.0, -1.0))


def _centroid_R(
    hull: _Hull, p1: np.ndarray, p2: np.ndarray, ex=None, ey=None, len2=None, seglen=None
) -> np.ndarray:
    """R = GEOS distance(centroid, segment p1 -> p2) + 1e-5, bit-identical to
    shapely's ``centroid.distance(LineString([p1, p2]))`` (see
    :func:`_centroid_dist`).  ``ex, ey = p2 - p1``, ``len2 = ex * ex + ey * ey``
    and ``seglen = sqrt(len2)`` where the caller has them (the same bits)."""
    ax, ay, bx, by = p1[:, 0], p1[:, 1], p2[:, 0], p2[:, 1]
    if ex is None:
        ex = bx - ax
        ey = by - ay
        len2 = ex * ex + ey * ey
        seglen = np.sqrt(len2)
    return _centroid_dist(hull.cx, hull.cy, ax, ay, bx, by, ex, ey, len2, seglen)


def _centroid_dist(px: float, py: float, ax, ay, bx, by, ex, ey, len2, seglen) -> np.ndarray:
    """GEOS distance of the point (px, py) to the segments A -> B, + 1e-5 (the
    formula of :func:`_geos_point_segment_distance`, endpoint branches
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


def _resolve_contacts(hull: _Hull, px, py, k, clipped, far):
    """Contact edges (-1 = none) and ambiguity of intersection ends: clipped
    ends lie on edge ``k``; unclipped ends are segment endpoints inside the
    hull, no contact where ``far`` (inside the inner parallel polygon)."""
    edge = np.full(px.size, -1, dtype=np.intp)
    amb = np.zeros(px.size, dtype=bool)
    ic = clipped.nonzero()[0]
    if ic.size:
        edge[ic], amb[ic] = hull.contacts_clipped(px[ic], py[ic], k[ic])
    iu = (~(clipped | far)).nonzero()[0]
    if iu.size:
        edge[iu], amb[iu] = hull.contacts_near(px[iu], py[iu])
    return edge, amb


def _hull_block(hull: _Hull, p1: np.ndarray, p2: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Vectorised q for a block of segments, O(N log E).  Returns (q, R, ambiguous).

    Computes the segment vectors and R for all rows, and which endpoints lie
    inside the inner parallel polygon (:meth:`_Hull.far_inside`: more than
    2e-3 px from every edge).  A segment with both endpoints there lies inside
    the hull away from its boundary: q = -1 (no contact) at once.  The other
    rows go to :func:`_hull_block_rows`.
    """
    hull.prepare()
    n = p1.shape[0]
    # per-row quantities packed in one array (one gather per subset): p1x, p1y, p2x, p2y, dx, dy, |d|
    g = np.empty((7, n))
    g[0:2] = p1.T
    g[2:4] = p2.T
    np.subtract(g[2:4], g[0:2], out=g[4:6])
    len2 = g[4] * g[4]
    len2 += g[5] * g[5]
    np.sqrt(len2, out=g[6])
    R = _centroid_dist(hull.cx, hull.cy, g[0], g[1], g[2], g[3], g[4], g[5], len2, g[6])
    far = None
    if n >= _INNER_MIN and hull.inner_ok:
        far = hull.far_inside(g[0:4:2], g[1:4:2])  # (2, n): p1, p2
        both = far[0] & far[1]
        if both.any():
            q = np.full(n, -1.0)
            amb = np.zeros(n, dtype=bool)
            sel = (~both).nonzero()[0]
            if sel.size:
                q[sel], amb[sel] = _hull_block_rows(hull, g.take(sel, axis=1), far.take(sel, axis=1))
            return q, R, amb
    q, amb = _hull_block_rows(hull, g, far)
    return q, R, amb


def _hull_block_rows(hull: _Hull, g: np.ndarray, far) -> tuple[np.ndarray, np.ndarray]:
    """The O(N log E) kernel proper (see :func:`_hull_block`): ``g`` the packed
    per-row quantities (p1x, p1y, p2x, p2y, dx, dy, |d|), ``far`` (2, N)
    whether p1 / p2 is far inside (None: not known).  Returns (q, ambiguous).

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
       inside the inner parallel polygon at 2e-3 px or farther than that from
       every edge line, else all edges are tested.
    4. Rows where a rounding error could flip a discrete outcome are flagged
       ambiguous (line within 1e-6 px of supporting the hull, intersection
       shorter than 1e-6 px, crossing angle with |sin| < 1e-5, a contact
       distance within 1e-7 px of 1e-3, a clipped end within 1e-7 px of a hull
       vertex, or a sliver hull with non-adjacent edges within 1e-3 px).
    """
    n = g.shape[1]
    e = hull.n_edges
    p1x, p1y, dx, dy, dlen = g[0], g[1], g[4], g[5], g[6]

    # ---- 1. support vertices: row 0 of jj is j_min, row 1 j_max
    th = np.arctan2(dy, dx)
    phi = np.empty((2, n))
    if hull.sgn > 0.0:
        phi[0] = th
        np.add(th, np.pi, out=phi[1])
    else:
        np.subtract(-np.pi, th, out=phi[0])
        np.negative(th, out=phi[1])
    jj = hull.dirs.first_after(phi)
    s = hull.vy2.take(jj)
    s -= p1y
    s *= dx
    t = hull.vx2.take(jj)
    t -= p1x
    t *= dy
    s -= t  # s[0] = s_min, s[1] = s_max: d x (V - p1) at j_min, j_max
    s_min, s_max = s[0], s[1]
    tol = _LEN_TOL * dlen
    crosses = (s_max > tol) & (s_min < -tol)
    ambiguous = ~crosses & (s_max >= -tol) & (s_min <= tol)  # (nearly) supporting line, or w == 0
    q = np.full(n, -1.0)
    rows = crosses.nonzero()[0]
    m = rows.size
    if m == 0:
        return q, ambiguous
    if m == n:
        gr, lo = g, jj
    else:
        gr, lo = g.take(rows, axis=1), jj.take(rows, axis=1)
    rp1x, rp1y, rdx, rdy, rlen = gr[0], gr[1], gr[4], gr[5], gr[6]
    # ---- 2. bisection, both chains at once: row 0 on the rising chain
    # a -> b, row 1 on the falling chain b -> a with the sign of s flipped, so
    # that both keep  s(lo) <= 0 < s(hi).  Binary lifting: lo <- largest index
    # of the chain with s <= 0 (s is monotone on [lo, hi]; probes are clamped
    # to hi, where s > 0).  s(j) <= 0  <=>  Im(V_j w) <= c, w = dx - i dy.
    a, b = lo[0], lo[1]
    hi = np.empty((2, m), dtype=np.intp)
    np.add(b, e * (b <= a), out=hi[0])
    np.add(a, e * (a <= b), out=hi[1])
    w2 = np.empty((2, m), dtype=np.complex128)
    w2.real[0] = rdx
    w2.imag[0] = rdy
    np.negative(w2[0], out=w2[1])
    np.conjugate(w2, out=w2)
    c2 = np.empty((2, m))
    np.subtract(rdx * rp1y, rdy * rp1x, out=c2[0])
    np.negative(c2[0], out=c2[1])
    probe = np.empty((2, m), dtype=np.intp)
    step = np.empty((2, m), dtype=np.intp)
    t1 = np.empty((2, m), dtype=np.complex128)
    below = np.empty((2, m), dtype=bool)
    vc2 = hull.vc2
    np.subtract(hi, lo, out=probe)
    n_iter = max(1, int(probe.max() - 1).bit_length())  # lo ends within [lo, hi - 1]: offsets < 2^n_iter
    for it in range(n_iter - 1, -1, -1):
        np.add(lo, 1 << it, out=probe)
        np.minimum(probe, hi, out=probe)
        np.take(vc2, probe, out=t1, mode="wrap")  # indices are valid: "wrap" only avoids buffering
        t1 *= w2
        np.less_equal(t1.imag, c2, out=below)
        np.multiply(below, 1 << it, out=step)
        lo += step  # below implies that probe was not clamped (s(hi) > 0)
    kk = lo  # crossing edge of each chain (lo < 2E; the per-edge tables are doubled)
    # crossing parameter of each chain: h_k(p1 + t d) = h_k(p1) + t (n_k . d) = 0
    nkx, nky = hull.nix2[kk], hull.niy2[kk]
    rate = nkx * rdx
    rate += nky * rdy
    nkx *= rp1x
    nky *= rp1y
    tk = hull.c02[kk]
    tk -= nkx
    tk -= nky
    with np.errstate(divide="ignore", invalid="ignore"):
        tk /= rate
    ill = np.abs(rate) < _SIN_TOL * rlen  # ill-conditioned crossing
    ta, tb = tk[0], tk[1]
    first_a = ta <= tb
    tt = np.empty((2, m))  # t_in, t_out
    np.minimum(ta, tb, out=tt[0])
    np.maximum(ta, tb, out=tt[1])
    np.maximum(tt[0], 0.0, out=tt[0])
    np.minimum(tt[1], 1.0, out=tt[1])
    length = (tt[1] - tt[0]) * rlen
    amb_r = ill[0] | ill[1] | (np.abs(length) <= _LEN_TOL)
    ambiguous[rows] = amb_r
    ok = (length > 0.0) & ~amb_r
    if not ok.all():
        sub = ok.nonzero()[0]
        if sub.size == 0:
            return q, ambiguous
        rows, first_a = rows[sub], first_a[sub]
        gr, tt, kk = gr.take(sub, axis=1), tt.take(sub, axis=1), kk.take(sub, axis=1)
    ms = rows.size
    sp1x, sp1y, sp2x, sp2y, sdx, sdy, slen = gr
    t_in, t_out = tt[0], tt[1]
    # ends (row 0 entry, row 1 exit): t_in == 0 gives p1 and t_out == 1 gives p2, exactly
    px = np.empty((2, ms))
    py = np.empty((2, ms))
    np.multiply(t_in, sdx, out=px[0])
    px[0] += sp1x
    np.multiply(t_in, sdy, out=py[0])
    py[0] += sp1y
    back = 1.0 - t_out
    np.multiply(back, sdx, out=px[1])
    np.subtract(sp2x, px[1], out=px[1])
    np.multiply(back, sdy, out=py[1])
    np.subtract(sp2y, py[1], out=py[1])
    ks = np.where(first_a, kk, kk[::-1])  # entry edge, exit edge
    ks -= e * (ks >= e)
    clipped = np.empty((2, ms), dtype=bool)
    np.greater(t_in, 0.0, out=clipped[0])
    np.less(t_out, 1.0, out=clipped[1])
    # an unclipped end is p1 (entry) or p2 (exit): is it far inside?
    far_e = np.zeros((2, ms), dtype=bool) if far is None else far.take(rows, axis=1)
    # ---- 3. contacts of both ends at once
    edge, amb_c = _resolve_contacts(
        hull, px.reshape(-1), py.reshape(-1), ks.reshape(-1), clipped.reshape(-1), far_e.reshape(-1)
    )
    q[rows] = _q_from_contacts(hull, edge.reshape(2, ms), sdx, sdy, slen)
    ambiguous[rows] |= amb_c[:ms] | amb_c[ms:]
    return q, ambiguous


def _hull_block_dense(hull: _Hull, p1: np.ndarray, p2: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """O(N x E) variant of :func:`_hull_block`, for small N: no per-hull tables
    (only the per-edge arrays), few numpy calls.  Returns (q, R, ambiguous).

    The same decisions and the same ambiguity flags as :func:`_hull_block`,
    each taken over all edges / vertices at once: the line (nearly) supports
    or misses the hull (``s`` = offsets ``d x (V_j - p1)`` of all vertices),
    Cyrus-Beck clipping against every edge (entry = largest entering
    parameter, exit = smallest leaving one; the crossing edges are those),
    an ill-conditioned crossing, an intersection shorter than 1e-6 px; the
    contacts of both ends from exact (GEOS) distances to every edge (the first
    in ring order within 1e-3 px: no neighbour or conflict reasoning needed),
    flagged within 1e-7 px of the threshold or, for clipped ends, of a hull
    vertex.  Also the independent cross-check of :func:`_hull_block` in the
    tests."""
    n = p1.shape[0]
    p1x, p1y = p1[:, 0], p1[:, 1]
    dx = p2[:, 0] - p1x
    dy = p2[:, 1] - p1y
    len2 = dx * dx + dy * dy
    dlen = np.sqrt(len2)
    R = _centroid_R(hull, p1, p2, dx, dy, len2, dlen)
    wx = p1x[:, None] - hull.ax  # (n, E): p1 - V_j
    wy = p1y[:, None] - hull.ay
    dxc, dyc = dx[:, None], dy[:, None]
    s = dyc * wx
    s -= dxc * wy  # d x (V_j - p1), as s in _hull_block
    s_max = s.max(axis=1)
    s_min = s.min(axis=1)
    tol = _LEN_TOL * dlen
    crosses = (s_max > tol) & (s_min < -tol)
    ambiguous = ~crosses & (s_max >= -tol) & (s_min <= tol)  # (nearly) supporting line, or w == 0
    q = np.full(n, -1.0)
    rows = crosses.nonzero()[0]
    m = rows.size
    if m == 0:
        return q, R, ambiguous
    if m < n:
        wx, wy, dxc, dyc, dlen = wx[rows], wy[rows], dxc[rows], dyc[rows], dlen[rows]
    # Cyrus-Beck: f_i(p1 + t d) = f_i(p1) + t den_i >= 0 inside, f_i(P) = sgn e_i x (P - A_i)
    den = hull.sex * dyc
    den -= hull.sey * dxc
    tq = hull.sey * wx
    tq -= hull.sex * wy  # -f_i(p1)
    with np.errstate(divide="ignore", invalid="ignore"):
        tq /= den
    t_ent = np.where(den > 0.0, tq, -np.inf)
    t_ext = np.where(den < 0.0, tq, np.inf)
    k_in = t_ent.argmax(axis=1)
    k_out = t_ext.argmin(axis=1)
    ar = np.arange(m)
    t_in = np.maximum(t_ent[ar, k_in], 0.0)
    t_out = np.minimum(t_ext[ar, k_out], 1.0)
    length = (t_out - t_in) * dlen
    # ill-conditioned crossing: |sin(d, e_k)| = |den_k| / (|d| |e_k|) < _SIN_TOL
    lim = _SIN_TOL * dlen
    elen = hull.elen
    amb_r = (np.abs(den[ar, k_in]) < lim * elen[k_in]) | (np.abs(den[ar, k_out]) < lim * elen[k_out])
    amb_r |= np.abs(length) <= _LEN_TOL
    ok = (length > 0.0) & ~amb_r
    ambiguous[rows] = amb_r
    if not ok.all():
        sub = ok.nonzero()[0]
        rows, t_in, t_out, dlen = rows[sub], t_in[sub], t_out[sub], dlen[sub]
        m = rows.size
        if m == 0:
            return q, R, ambiguous
    sdx, sdy = dx[rows], dy[rows]
    # ends: t_in == 0 gives p1 and t_out == 1 gives p2, exactly (as in _hull_block)
    px = np.empty(2 * m)
    py = np.empty(2 * m)
    px[:m] = p1x[rows] + t_in * sdx
    py[:m] = p1y[rows] + t_in * sdy
    back = 1.0 - t_out
    px[m:] = p2[rows, 0] - back * sdx
    py[m:] = p2[rows, 1] - back * sdy
    edge, amb_c = hull.contacts_dense(px, py, np.concatenate([t_in > 0.0, t_out < 1.0]))
    q[rows] = _q_from_contacts(hull, edge.reshape(2, m), sdx, sdy, dlen)
    ambiguous[rows] |= amb_c[:m] | amb_c[m:]
    return q, R, ambiguous


def _torque_hull(
    hull: _Hull, p1: np.ndarray, p2: np.ndarray, *, exact: bool = True, kernel=None
) -> tuple[np.ndarray, np.ndarray]:
    """T~ of the closing segments p1 -> p2 on a hull; returns (T, ambiguous).

    ``kernel`` (default: :func:`_hull_block_dense` while N x E <=
    ``_DENSE_WORK``, else :func:`_hull_block`) gives q per block of grasps;
    when ``exact``, rows it flags ambiguous get q from the reference rules
    (:func:`_reference_q`); R is computed once for all rows."""
    n = p1.shape[0]
    if kernel is None:
        kernel = _hull_block_dense if n * hull.n_edges <= _DENSE_WORK else _hull_block
    chunk = _CHUNK if kernel is _hull_block else _DENSE_CHUNK
    if n <= chunk:
        q, r, amb = kernel(hull, p1, p2)
    else:
        q = np.empty(n, dtype=np.float64)
        r = np.empty(n, dtype=np.float64)
        amb = np.empty(n, dtype=bool)
        for s in range(0, n, chunk):
            e = min(n, s + chunk)
            q[s:e], r[s:e], amb[s:e] = kernel(hull, p1[s:e], p2[s:e])
    if exact:
        idx = amb.nonzero()[0]
        if idx.size:
            q[idx] = _reference_q(hull, p1[idx], p2[idx])
    q /= r
    return q, amb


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
        1e-6 (in practice bit for bit: the same ``R`` and the same terms).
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
    g = as_grasps(grasps)
    hull = _hull_of_mask(m)
    if g.shape[0] == 0:
        return np.empty(0, dtype=np.float64)
    p1, p2 = closing_segments_unchecked(g)
    if boundary == "hull":
        return _torque_hull(hull, p1, p2)[0]
    return _torque_contour(m, hull, p1, p2)
