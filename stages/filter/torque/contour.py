"""Optional variant of T~ on the real mask boundary (cv2 contours): ``torque_surrogate(..., boundary="contour")``.

The external contours of the mask as closed polygons replace the hull; the
contacts are where the segment first and last meets a contour edge, the terms
use the contour tangent there, ``R`` still comes from the hull centroid (the
full rules: :func:`stages.filter.torque.torque_surrogate`).  It has no shapely
oracle and is never the default.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from stages.filter.torque.constants import CONTACT_TOL
from stages.filter.torque.geos import centroid_R
from stages.filter.torque.hull import Hull

__all__ = ["torque_contour"]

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


def torque_contour(mask: np.ndarray, hull: Hull, p1: np.ndarray, p2: np.ndarray) -> np.ndarray:
    con = _contour_edges(mask)
    n = p1.shape[0]
    q = np.empty(n, dtype=np.float64)
    for s in range(0, n, _CONTOUR_CHUNK):
        e = min(n, s + _CONTOUR_CHUNK)
        q[s:e] = _contour_block(con, p1[s:e], p2[s:e])
    return q / centroid_R(hull, p1, p2)
