"""The hull of one mask as the kernels see it: :class:`Hull` and :func:`hull_of_mask`.

:class:`Hull` holds the shapely polygon with its ring, centroid and per-edge
arrays (built at once: all that the dense kernel and the fallback need), the
tables of the O(N log E) kernel and the bands of the inner parallel polygon
(both built on first use), and the contact queries of intersection ends
(:meth:`Hull.contacts_clipped`, :meth:`Hull.contacts_dense`,
:meth:`Hull.contacts_near`) with their ambiguity flags.
:func:`hull_of_mask` builds it from the candidate points of a mask
(:mod:`stages.filter.torque.candidates`).
"""

from __future__ import annotations

import functools
import math

import numpy as np
import shapely
from shapely.geometry import Polygon

from stages.filter.torque.angles import AngleTable, monotone_angles
from stages.filter.torque.candidates import candidate_hull, candidate_points
from stages.filter.torque.constants import CONTACT_TOL, DENSE_CHUNK, INNER_OFFSET, NEAR_TOL, THRESH_TOL, VERTEX_TOL
from stages.filter.torque.geos import geos_point_segment_distance, point_segment_distance

__all__ = ["Hull", "hull_of_mask"]

_BANDS = 256  # at most this many bands of the inner parallel polygon


class Hull:
    """Per-mask precomputation for the vectorised kernels (built once per mask).

    Built at once (all that the dense kernel and the fallback need; cheap):

    * ``polygon`` (shapely hull), ``ring`` ((E + 1, 2) closed ring in shapely's
      order; ``rx, ry`` its columns), ``cx, cy`` (area centroid, shapely's
      ``hull.centroid``);
    * per-edge arrays (edge ``i`` runs from ring vertex ``i`` to ``i + 1``):
      ``ax, ay, bx, by``, ``ex, ey``, ``len2``, ``elen``, and ``sgn`` (+1 if
      the ring is counter-clockwise in the (x, y) frame taken as y-up, -1
      otherwise; GEOS gives -1), ``sex, sey = sgn * (ex, ey)``.

    Built on first use (:meth:`prepare`, called by
    :func:`~stages.filter.torque.kernels.hull_block`; reading any of these
    attributes also triggers it), the tables of the O(log E) kernel:

    * unit inward normals ``nix, niy`` and offsets ``c0`` so that
      ``h_i(P) = n_i . P - c0_i`` is the signed distance of P to the line of
      edge ``i`` (>= 0 inside); ``prev``, ``next``, ``nb`` (both, (E, 2)) and
      the neighbours' lines ``nb_nx, nb_ny, nb_c0``; ``vx2, vy2, vc2`` (vertices
      twice over, ``vc2`` as complex ``x + iy``) and ``nix2, niy2, c02``;
    * ``dirs``: table of edge directions (``sgn * atan2(e_i)`` increase along
      the ring) used to find support vertices;
    * ``conflict[i]``: some edge not adjacent to edge ``i`` comes within
      ~1e-3 px of it (thin slivers only; such contacts go to the fallback);
      never for lattice hulls of images below ~990 px (see :meth:`find_conflicts`);

    and, on first use of :attr:`inner_ok` / :meth:`far_inside`, the bands of the
    inner parallel polygon at ``INNER_OFFSET`` px (:meth:`_inner`) for the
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
        if name in Hull._LAZY and not self.__dict__.get("_prepared", True):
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
        om = monotone_angles(sgn * np.arctan2(ey, ex))
        if om is None:  # pragma: no cover - GEOS hulls are strictly convex
            raise ValueError("hull ring is not strictly convex")
        self.dirs = AngleTable(om)
        self.conflict = self.find_conflicts(force=False)
        self._inner_built = False

    @property
    def inner_ok(self) -> bool:
        """Whether the inner parallel polygon is usable (built on first use)."""
        if not self._inner_built:
            self._inner()
        return self._inner_ok

    # ------------------------------------------------------------------ #
    def find_conflicts(self, force: bool = False) -> np.ndarray:
        """conflict[i]: a non-adjacent edge lies within NEAR_TOL of edge i.

        Skipped (all False) for lattice hulls whose longest edge L is below
        ~1/NEAR_TOL px: a lattice point off a lattice line of length L is at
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
        if not force and lattice and float(self.elen.max()) * (NEAR_TOL + 2e-6) < 0.99:
            return out
        x0 = np.minimum(self.ax, self.bx)
        x1 = np.maximum(self.ax, self.bx)
        y0 = np.minimum(self.ay, self.by)
        y1 = np.maximum(self.ay, self.by)
        gapx = np.maximum(x0[:, None] - x1[None, :], x0[None, :] - x1[:, None])
        gapy = np.maximum(y0[:, None] - y1[None, :], y0[None, :] - y1[:, None])
        near = (gapx < NEAR_TOL) & (gapy < NEAR_TOL)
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
                    geos_point_segment_distance(self.ax[i], self.ay[i], *seg_j),
                    geos_point_segment_distance(self.bx[i], self.by[i], *seg_j),
                    geos_point_segment_distance(self.ax[j], self.ay[j], *seg_i),
                    geos_point_segment_distance(self.bx[j], self.by[j], *seg_i),
                ]
            )
            hit = d < NEAR_TOL + 1e-6
            out[i[hit]] = True
            out[j[hit]] = True
        return out

    def _inner(self) -> None:
        """Bands of the inner parallel polygon {P: h_i(P) >= INNER_OFFSET for all i}.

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
        d = INNER_OFFSET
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
        point within ``VERTEX_TOL`` of the vertex shared with a neighbour is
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
        near = (h < NEAR_TOL).ravel().nonzero()[0]
        if near.size > 16:
            sel, side = near >> 1, near & 1
            ks = k[sel]
            j = self.nb[ks, side]
            qx, qy = px[sel], py[sel]
            dist = geos_point_segment_distance(qx, qy, self.ax[j], self.ay[j], self.bx[j], self.by[j])
            close = (dist < CONTACT_TOL).nonzero()[0]
            np.minimum.at(edge, sel[close], j[close])
            # the vertex shared by edge k and this neighbour: A_k (prev) or B_k (next)
            vx = np.where(side == 0, self.ax[ks], self.bx[ks])
            vy = np.where(side == 0, self.ay[ks], self.by[ks])
            at_vertex = np.hypot(qx - vx, qy - vy) < VERTEX_TOL
            flag = (np.abs(dist - CONTACT_TOL) <= THRESH_TOL) | at_vertex
            amb[sel[flag]] = True
        elif near.size:  # the same in Python floats (a few points: no numpy call overhead)
            ax, ay, bx, by = self.ax, self.ay, self.bx, self.by
            for f in near.tolist():
                i, side = f >> 1, f & 1
                kk = int(k[i])
                j = int(self.nb[kk, side])
                x, y = float(px[i]), float(py[i])
                dist = point_segment_distance(x, y, float(ax[j]), float(ay[j]), float(bx[j]), float(by[j]))
                if dist < CONTACT_TOL and j < edge[i]:
                    edge[i] = j
                vx, vy = (float(ax[kk]), float(ay[kk])) if side == 0 else (float(bx[kk]), float(by[kk]))
                if abs(dist - CONTACT_TOL) <= THRESH_TOL or math.hypot(x - vx, y - vy) < VERTEX_TOL:
                    amb[i] = True
        return edge, amb

    def contacts_dense(self, px, py, clipped=None):
        """Contact edge (-1: none) of arbitrary points: exact (GEOS) distances
        to all edges, the first edge in ring order within ``CONTACT_TOL``.
        Ambiguous: some distance within ``THRESH_TOL`` of ``CONTACT_TOL``, or,
        where ``clipped`` (a clipped intersection end), the point within
        ``VERTEX_TOL`` of a hull vertex (see :meth:`contacts_clipped`).
        Returns (edge, ambiguous)."""
        n = px.size
        if n > DENSE_CHUNK:
            edge = np.empty(n, dtype=np.intp)
            amb = np.empty(n, dtype=bool)
            for s in range(0, n, DENSE_CHUNK):
                sl = slice(s, s + DENSE_CHUNK)
                edge[sl], amb[sl] = self.contacts_dense(px[sl], py[sl], None if clipped is None else clipped[sl])
            return edge, amb
        # geos_point_segment_distance for all (point, edge) pairs, the distances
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
        amb = (np.abs(dist, out=dist) <= THRESH_TOL).any(axis=1)
        if clipped is not None:
            amb |= clipped & (vd < VERTEX_TOL).any(axis=1)
        return edge, amb

    def contacts_near(self, px, py):
        """Contact edge (-1: none) of unclipped intersection ends (inside the
        hull) not known to be far inside.  Returns (edge, ambiguous).  Points
        farther than ``INNER_OFFSET`` from every edge line are no contact;
        the others go to :meth:`contacts_dense`."""
        edge = np.full(px.size, -1, dtype=np.intp)
        amb = np.zeros(px.size, dtype=bool)
        h = self.nix * px[:, None]
        h += self.niy * py[:, None]
        h -= self.c0
        und = (~(h > INNER_OFFSET + 1e-9).all(axis=1)).nonzero()[0]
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


def hull_of_mask(mask: np.ndarray) -> Hull:
    """Hull of a validated bool mask (from the pruned row extremes)."""
    return Hull(candidate_hull(candidate_points(mask)), lattice=True)  # GEOS keeps input coordinates
