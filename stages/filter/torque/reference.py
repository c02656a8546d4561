"""The definition of T~ and its straightforward per-grasp shapely implementation (the oracle).

:func:`torque_surrogate_reference` is the straightforward per-grasp shapely
loop (the benchmark baseline and the test oracle): the hull of all object
pixels, ``LineString.intersection(hull)``, ``Point.distance(edge)`` over the
hull edges in ring order (first hit wins), ``centroid.distance(segment)``.
:func:`reference_q` applies the same rules (1-5) to many segments at once,
with GEOS's own intersections: the vectorised path
(:mod:`stages.filter.torque.kernels`) sends the rows it flags ambiguous to it.

Conventions (shared by every file of :mod:`stages.filter.torque`)
------------------------------------------------------------------
* Points are **pixel coordinates** ``(x, y)`` with ``x`` = column and
  ``y`` = row (image frame: +x to the right, +y downwards).  All lengths are
  in pixels.  Pixel ``(row, col)`` sits at the point ``(col, row)`` (pixel
  centres on the integer lattice; no +0.5 shift).
* A mask is a 2-D array; every non-zero entry is an object pixel.  The object
  is the **convex hull** of the coordinates of all object pixels, i.e. of
  ``np.argwhere(mask)[:, ::-1].astype(float)``.
* A grasp is a row ``(cx, cy, w, h, theta)``: centre [px], opening width
  ``w`` [px], jaw size ``h`` [px], ``theta`` in **degrees**, with the closing
  segment ``p1 = c - (w/2) u`` -> ``p2 = c + (w/2) u``,
  ``u = (cos t, sin t)``, ``t = radians(theta)``: see :mod:`domain.grasp_rect`
  (:func:`~domain.grasp_rect.closing_segments`).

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
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry import LineString, Point, Polygon

from domain.grasp_rect import as_grasps, closing_segments
from stages.filter.torque.candidates import as_mask, polygon_hull
from stages.filter.torque.constants import CONTACT_TOL, NEAR_TOL, R_EPS
from stages.filter.torque.geos import point_segment_distance
from stages.filter.torque.hull import Hull

__all__ = ["reference_one", "reference_q", "sin_term", "torque_surrogate_reference"]


def sin_term(dx: float, dy: float, ex: float, ey: float) -> float:
    """|sin| of the angle between vectors d and e: |d x e| / (|d| |e|)."""
    return abs(dx * ey - dy * ex) / (math.sqrt(dx * dx + dy * dy) * math.sqrt(ex * ex + ey * ey))


def reference_one(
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
                terms.append(sin_term(dx, dy, bx - ax, by - ay))
                break

    if len(terms) == 2:
        q = terms[0] + terms[1]
    elif len(terms) == 1:
        q = 0.0
    else:
        q = -1.0
    r = centroid.distance(seg) + R_EPS
    return q / r


def reference_q(hull: Hull, p1: np.ndarray, p2: np.ndarray) -> np.ndarray:
    """q of :func:`reference_one` (rules 1-5) for many segments at once (the
    fallback of the vectorised path), with the same rules and the same values
    (checked against the loop in the tests): the intersections are GEOS's
    own, through shapely's vectorised ``intersection`` with ``hull.polygon``;
    the end-to-edge distances replicate GEOS's point-to-segment formula
    operation for operation (:func:`_first_contacts`), bit-identical to
    ``shapely.distance``, and the terms are the same :func:`sin_term`.  R is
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
                terms[i].append(sin_term(d[i][0], d[i][1], ex[k], ey[k]))
        for i in set(owner):
            t = terms[i]
            q[i] = t[0] + t[1] if len(t) == 2 else (0.0 if len(t) == 1 else -1.0)
    return np.array(q, dtype=np.float64)


def _first_contacts(hull: Hull, px: np.ndarray, py: np.ndarray) -> list[int]:
    """First edge in ring order within ``CONTACT_TOL`` of each point (-1: none),
    by exact GEOS distances (as :meth:`Hull.contacts_dense`).  Up to 64 points:
    only the edges whose line is within ``NEAR_TOL`` (a superset of those
    within ``CONTACT_TOL``) get the distance, evaluated in Python floats with
    the operations of :func:`~stages.filter.torque.geos.geos_point_segment_distance`
    (the same bits)."""
    if px.size > 64:
        return hull.contacts_dense(px, py)[0].tolist()
    f = hull.ex * (py[:, None] - hull.ay)
    f -= hull.ey * (px[:, None] - hull.ax)  # e x (P - A): distance to the edge line times |e|, signed
    np.abs(f, out=f)
    near_p, near_e = np.nonzero(f < NEAR_TOL * hull.elen)
    first = [-1] * px.size
    ax, ay, bx, by = hull.ax, hull.ay, hull.bx, hull.by
    for i, k in zip(near_p.tolist(), near_e.tolist()):
        if first[i] >= 0:
            continue  # an earlier edge in ring order already qualifies (near_e is sorted per point)
        x, y = float(px[i]), float(py[i])
        d = point_segment_distance(x, y, float(ax[k]), float(ay[k]), float(bx[k]), float(by[k]))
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
    m = as_mask(mask)
    g = as_grasps(grasps)
    pts = np.argwhere(m)[:, ::-1].astype(float)
    hull = polygon_hull(pts)
    ring = list(hull.exterior.coords)
    edges = [LineString([ring[i], ring[i + 1]]) for i in range(len(ring) - 1)]
    centroid = hull.centroid
    p1, p2 = closing_segments(g)
    out = np.empty(g.shape[0], dtype=np.float64)
    for i in range(g.shape[0]):
        out[i] = reference_one(
            hull, edges, centroid, (float(p1[i, 0]), float(p1[i, 1])), (float(p2[i, 0]), float(p2[i, 1]))
        )
    return out
