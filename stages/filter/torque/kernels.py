"""The numpy kernels of the vectorised T~ on a hull, and :func:`torque_hull`, which runs them.

Per grasp :func:`torque_hull` uses one of two numpy kernels with the same
decision rules and exactness guards:

- small calls (N x E <= :data:`DENSE_WORK`, e.g. the pipeline's ~6 grasps per
  part): :func:`hull_block_dense`, a dense O(N x E) kernel that needs only the
  per-edge arrays -- offsets of all vertices from each segment's line,
  Cyrus-Beck clipping against every edge, contacts from exact (GEOS-formula)
  distances of both ends to every edge;
- large calls: :func:`hull_block` (and its core ``_hull_block_rows``), O(log E)
  per grasp, with per-hull tables built on first use: support vertices of the
  segment's line from a table of edge directions
  (:class:`~stages.filter.torque.angles.AngleTable`), a binary search of the
  two monotone vertex chains for the crossing edges, Cyrus-Beck parameters
  clipped to [0, 1], contacts from the crossing edge and its two neighbours
  (clipped ends) or a test against bands of the inner parallel polygon
  (unclipped ends; segments with both ends there need no crossing at all:
  q = -1).

Both compute ``R`` with GEOS's point-to-segment formula replicated operation
for operation (:mod:`stages.filter.torque.geos`; bit-identical to shapely's
``distance``) and the terms with the reference's formula (rule 4 of
:mod:`stages.filter.torque.reference`), so an unflagged row is bit-identical
to the reference.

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
intersection, the same distances and terms:
:func:`~stages.filter.torque.reference.reference_q`), so exactness also holds
on degenerate integer-coordinate configurations.  For random float grasps
this is essentially no row; for integer grasps a fraction of a percent.  The
tolerances are in :mod:`stages.filter.torque.constants`.
"""

from __future__ import annotations

import numpy as np

from stages.filter.torque.constants import DENSE_CHUNK, LEN_TOL, SIN_TOL
from stages.filter.torque.geos import centroid_dist, centroid_R
from stages.filter.torque.hull import Hull
from stages.filter.torque.reference import reference_q

__all__ = ["DENSE_WORK", "hull_block", "hull_block_dense", "torque_hull"]

_CHUNK = 16384  # grasps per block in the vectorised kernels (bounds memory)
DENSE_WORK = 4096  # N x E up to which a call takes the dense kernel (no per-hull tables)
_INNER_MIN = 64  # grasps per block from which the large-N kernel builds and uses the inner-polygon bands


def _q_from_contacts(hull: Hull, edge: np.ndarray, dx, dy, nd) -> np.ndarray:
    """q from the contact edges ``edge`` ((2, M): entry and exit end, -1 = no
    contact) of M segments ``d = (dx, dy)``, ``nd = sqrt(dx * dx + dy * dy)``:
    the terms ``|d x e| / (|d| |e|)`` exactly as
    :func:`~stages.filter.torque.reference.sin_term`."""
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


def _resolve_contacts(hull: Hull, px, py, k, clipped, far):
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


def hull_block(hull: Hull, p1: np.ndarray, p2: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Vectorised q for a block of segments, O(N log E).  Returns (q, R, ambiguous).

    Computes the segment vectors and R for all rows, and which endpoints lie
    inside the inner parallel polygon (:meth:`Hull.far_inside`: more than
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
    R = centroid_dist(hull.cx, hull.cy, g[0], g[1], g[2], g[3], g[4], g[5], len2, g[6])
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


def _hull_block_rows(hull: Hull, g: np.ndarray, far) -> tuple[np.ndarray, np.ndarray]:
    """The O(N log E) kernel proper (see :func:`hull_block`): ``g`` the packed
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
    tol = LEN_TOL * dlen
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
    ill = np.abs(rate) < SIN_TOL * rlen  # ill-conditioned crossing
    ta, tb = tk[0], tk[1]
    first_a = ta <= tb
    tt = np.empty((2, m))  # t_in, t_out
    np.minimum(ta, tb, out=tt[0])
    np.maximum(ta, tb, out=tt[1])
    np.maximum(tt[0], 0.0, out=tt[0])
    np.minimum(tt[1], 1.0, out=tt[1])
    length = (tt[1] - tt[0]) * rlen
    amb_r = ill[0] | ill[1] | (np.abs(length) <= LEN_TOL)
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


def hull_block_dense(hull: Hull, p1: np.ndarray, p2: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """O(N x E) variant of :func:`hull_block`, for small N: no per-hull tables
    (only the per-edge arrays), few numpy calls.  Returns (q, R, ambiguous).

    The same decisions and the same ambiguity flags as :func:`hull_block`,
    each taken over all edges / vertices at once: the line (nearly) supports
    or misses the hull (``s`` = offsets ``d x (V_j - p1)`` of all vertices),
    Cyrus-Beck clipping against every edge (entry = largest entering
    parameter, exit = smallest leaving one; the crossing edges are those),
    an ill-conditioned crossing, an intersection shorter than 1e-6 px; the
    contacts of both ends from exact (GEOS) distances to every edge (the first
    in ring order within 1e-3 px: no neighbour or conflict reasoning needed),
    flagged within 1e-7 px of the threshold or, for clipped ends, of a hull
    vertex.  Also the independent cross-check of :func:`hull_block` in the
    tests."""
    n = p1.shape[0]
    p1x, p1y = p1[:, 0], p1[:, 1]
    dx = p2[:, 0] - p1x
    dy = p2[:, 1] - p1y
    len2 = dx * dx + dy * dy
    dlen = np.sqrt(len2)
    R = centroid_R(hull, p1, p2, dx, dy, len2, dlen)
    wx = p1x[:, None] - hull.ax  # (n, E): p1 - V_j
    wy = p1y[:, None] - hull.ay
    dxc, dyc = dx[:, None], dy[:, None]
    s = dyc * wx
    s -= dxc * wy  # d x (V_j - p1), as s in hull_block
    s_max = s.max(axis=1)
    s_min = s.min(axis=1)
    tol = LEN_TOL * dlen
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
    # ill-conditioned crossing: |sin(d, e_k)| = |den_k| / (|d| |e_k|) < SIN_TOL
    lim = SIN_TOL * dlen
    elen = hull.elen
    amb_r = (np.abs(den[ar, k_in]) < lim * elen[k_in]) | (np.abs(den[ar, k_out]) < lim * elen[k_out])
    amb_r |= np.abs(length) <= LEN_TOL
    ok = (length > 0.0) & ~amb_r
    ambiguous[rows] = amb_r
    if not ok.all():
        sub = ok.nonzero()[0]
        rows, t_in, t_out, dlen = rows[sub], t_in[sub], t_out[sub], dlen[sub]
        m = rows.size
        if m == 0:
            return q, R, ambiguous
    sdx, sdy = dx[rows], dy[rows]
    # ends: t_in == 0 gives p1 and t_out == 1 gives p2, exactly (as in hull_block)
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


def torque_hull(
    hull: Hull, p1: np.ndarray, p2: np.ndarray, *, exact: bool = True, kernel=None
) -> tuple[np.ndarray, np.ndarray]:
    """T~ of the closing segments p1 -> p2 on a hull; returns (T, ambiguous).

    ``kernel`` (default: :func:`hull_block_dense` while N x E <=
    ``DENSE_WORK``, else :func:`hull_block`) gives q per block of grasps;
    when ``exact``, rows it flags ambiguous get q from the reference rules
    (:func:`reference_q`); R is computed once for all rows."""
    n = p1.shape[0]
    if kernel is None:
        kernel = hull_block_dense if n * hull.n_edges <= DENSE_WORK else hull_block
    chunk = _CHUNK if kernel is hull_block else DENSE_CHUNK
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
            q[idx] = reference_q(hull, p1[idx], p2[idx])
    q /= r
    return q, amb
