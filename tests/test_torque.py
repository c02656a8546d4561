"""Torque surrogate T~ = q / R (stages/filter/torque/): hand-worked values, tie rules at vertices,
vectorised == per-grasp shapely reference, hull/distance exactness against shapely, input errors.

Geometry reminders: points are (x = column, y = row) pixel coordinates; a mask with rows r0..r1 and
columns c0..c1 set has the hull [c0, c1] x [r0, r1] (pixel centres, no half-pixel offset).  shapely
returns the rectangle's ring as (c0,r0) -> (c0,r1) -> (c1,r1) -> (c1,r0): edge 0 is the left side,
edge 1 the side y = r1, edge 2 the right side, edge 3 the side y = r0.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, MultiPoint, Point, Polygon

from domain.grasp_rect import closing_segments, grasp_corners
from stages.filter.torque import candidates, torque_surrogate, torque_surrogate_reference
from stages.filter.torque.angles import ANGLE_BINS, AngleTable, LUT_LO, LUT_SCALE
from stages.filter.torque.candidates import candidate_hull, candidate_points, prune_chains, ROW_WINDOW
from stages.filter.torque.constants import CONTACT_TOL, INNER_OFFSET
from stages.filter.torque.geos import centroid_R, geos_point_segment_distance
from stages.filter.torque.hull import Hull, hull_of_mask
from stages.filter.torque.kernels import DENSE_WORK, hull_block, hull_block_dense, torque_hull
from stages.filter.torque.reference import reference_one, reference_q

EPS = 1e-5


def rect_mask(c0, c1, r0, r1, shape=(64, 64)):
    m = np.zeros(shape, bool)
    m[r0 : r1 + 1, c0 : c1 + 1] = True
    return m


def disc_mask(cx, cy, r, shape=(416, 416)):
    yy, xx = np.mgrid[: shape[0], : shape[1]]
    return (xx - cx) ** 2 + (yy - cy) ** 2 <= r * r


def both(mask, grasps):
    """T~ from both implementations; they must agree to 1e-6 (abs, rel for large values)."""
    g = np.asarray(grasps, float).reshape(-1, 5)
    v = torque_surrogate(mask, g)
    r = torque_surrogate_reference(mask, g)
    assert v.dtype == np.float64 and v.shape == (len(g),)
    np.testing.assert_allclose(v, r, rtol=1e-6, atol=1e-6)
    return v


# --------------------------------------------------------------------------------------------------- #
# hand-worked values
# --------------------------------------------------------------------------------------------------- #
RECT = rect_mask(10, 30, 10, 20)  # hull x 10..30, y 10..20, centroid (20, 15)


def test_rectangle_hull_ring_and_centroid_as_documented():
    h = hull_of_mask(RECT)
    assert h.ring.tolist() == [[10, 10], [10, 20], [30, 20], [30, 10], [10, 10]]
    assert (h.cx, h.cy) == (20.0, 15.0)
    assert h.sgn == -1.0  # clockwise in a y-up frame (shapely: is_ccw False)


def test_horizontal_grasp_through_the_centroid_spanning_the_rectangle():
    # contacts (10,15) and (30,15) on the vertical sides: both terms |sin 90| = 1 -> q = 2; R = 0 + 1e-5
    t = both(RECT, [20, 15, 30, 5, 0])
    assert t[0] == pytest.approx(2.0 / EPS, rel=1e-12)


@pytest.mark.parametrize("d", [0.25, 1.0, 2.5, 4.0, 4.75])
def test_vertical_offset_gives_two_over_d(d):
    t = both(RECT, [20, 15 + d, 30, 5, 0])
    assert t[0] == pytest.approx(2.0 / (d + EPS), rel=1e-12)
    t = both(RECT, [20, 15 - d, 30, 5, 0])
    assert t[0] == pytest.approx(2.0 / (d + EPS), rel=1e-12)


def test_jaws_exactly_on_the_sides_still_span():
    # segment (10,15)-(30,15): both ends on the hull boundary -> two contacts
    assert both(RECT, [20, 15, 20, 5, 0])[0] == pytest.approx(2.0 / EPS, rel=1e-12)


def test_too_short_inside_and_missing_give_minus_one_over_r():
    t = both(RECT, [[20, 15, 10, 5, 0], [20, 15.5, 4, 5, 0], [20, 40, 30, 5, 0], [60, 15, 10, 5, 0]])
    assert t[0] == pytest.approx(-1.0 / EPS, rel=1e-12)  # (15,15)-(25,15) wholly inside, R = 0
    assert t[1] == pytest.approx(-1.0 / (0.5 + EPS), rel=1e-12)
    assert t[2] == pytest.approx(-1.0 / (25 + EPS), rel=1e-12)  # y = 40 misses; R = 40 - 15
    # (55,15)-(65,15) misses; R = 55 - 20
    assert t[3] == pytest.approx(-1.0 / (35 + EPS), rel=1e-12)


def test_one_jaw_inside_gives_zero():
    # (25,15)-(35,15): the intersection (25,15)-(30,15) has one end inside, one on the right side
    t = both(RECT, [[30, 15, 10, 5, 0], [10, 12, 8, 5, 0], [20, 10, 6, 5, 90]])
    assert np.all(t == 0.0)


def test_thirty_degrees_across_the_vertical_sides():
    # hull x 10..50, y 10..40, centroid (30, 25). The 30 deg line through the centroid crosses x = 10 at
    # y = 25 - 20 tan 30 = 13.45 and x = 50 at y = 36.55: both vertical sides; angle between the segment
    # (30 deg) and a vertical edge (90 deg) is 60 deg -> q = 2 |sin 60| = sqrt(3); R = ~0 + 1e-5.
    m = rect_mask(10, 50, 10, 40)
    t = both(m, [[30, 25, 60, 5, 30], [30, 25, 60, 5, -30], [30, 25, 60, 5, 150]])
    np.testing.assert_allclose(t * EPS, math.sqrt(3.0), rtol=1e-8)


def test_thirty_degrees_across_the_horizontal_sides():
    # hull 10..30 x 10..20: the 30 deg line through (20,15) crosses y = 10 and y = 20 (at x = 11.34 and
    # 28.66): |sin 30| = 0.5 each -> q = 1
    t = both(RECT, [20, 15, 40, 5, 30])
    assert t[0] * EPS == pytest.approx(1.0, rel=1e-8)


def test_vertical_grasp_through_the_centroid():
    # theta = 90: contacts on the sides y = 10 and y = 20, terms 1 -> q = 2 (cos(pi/2) = 6e-17 tilts the
    # segment by ~1e-16 rad only, so R is ~1e-15 + 1e-5)
    t = both(RECT, [20, 15, 20, 5, 90])
    assert t[0] * EPS == pytest.approx(2.0, rel=1e-8)


def test_disc_grasps_through_the_centre_hit_the_hull_nearly_perpendicularly():
    # A chord through an interior point O meets edge e at X with cos(a) = h_e(O) / |OX|, where h_e(O) is
    # the distance from O to the edge's line; so each term >= r_in / R_max, with r_in the smallest such
    # distance over the edges and R_max the largest vertex distance from O (the polygonal hull of a
    # digital disc, r = 100: about 0.998).
    m = disc_mask(200, 200, 100)
    h = hull_of_mask(m)
    assert (h.cx, h.cy) == pytest.approx((200.0, 200.0), abs=1e-9)
    r_in = float(np.min(h.nix * h.cx + h.niy * h.cy - h.c0))
    r_max = float(np.max(np.hypot(h.ax - h.cx, h.ay - h.cy)))
    theta = np.linspace(-180, 180, 721)
    one = np.ones_like(theta)
    g = np.column_stack([h.cx * one, h.cy * one, 260 * one, 9 * one, theta])
    q = both(m, g) * EPS  # R = ~1e-14 + 1e-5
    assert np.all(q <= 2.0 + 1e-9)
    assert np.all(q >= 2.0 * r_in / r_max - 1e-6)
    assert r_in / r_max > 0.99


# --------------------------------------------------------------------------------------------------- #
# tie rules at vertices (integer coordinates, theta = 0 so that the segment coordinates are exact)
# --------------------------------------------------------------------------------------------------- #
DIAMOND = np.abs(np.arange(41)[None, :] - 20) + np.abs(np.arange(41)[:, None] - 20) <= 5


def test_diamond_ring():
    h = hull_of_mask(DIAMOND)
    assert h.ring.tolist() == [[20, 15], [15, 20], [20, 25], [25, 20], [20, 15]]


def test_touching_a_vertex_is_one_contact():
    # y = 15 meets the diamond only at its vertex (20,15): the intersection is a Point -> q = 0
    # a segment ending exactly on the vertex (15,20) from outside: a Point too -> q = 0
    t = both(DIAMOND, [[20, 15, 10, 5, 0], [12.5, 20, 5, 5, 0], [20, 14, 10, 5, 0]])
    assert t[0] == 0.0 and t[1] == 0.0
    assert t[2] == pytest.approx(-1.0 / (6 + EPS), rel=1e-12)  # y = 14 misses


def test_through_two_vertices():
    # (10,20)-(30,20) enters at vertex (15,20) (edges 0 and 1, first = edge 0, direction (-5,5)) and
    # leaves at (25,20) (edges 2 and 3, first = edge 2): |sin 45| each -> q = sqrt(2), R = 0 + 1e-5
    t = both(DIAMOND, [20, 20, 20, 5, 0])
    assert t[0] * EPS == pytest.approx(math.sqrt(2.0), rel=1e-12)


def test_collinear_with_an_edge_inside_it_gives_terms_zero():
    # (15,10)-(25,10) lies on edge 3 (y = 10), away from the vertices: two contacts, terms 0 -> q = 0
    assert both(RECT, [20, 10, 10, 5, 0])[0] == 0.0
    # partly along the edge, one end inside it and one end beyond the vertex (30,10): the ends of the
    # intersection are (25,10) on edge 3 (term 0) and the vertex (30,10), whose first edge in ring
    # order is edge 2 (vertical, term 1) -> q = 1; R = |(25,10) - (20,15)| = 5 sqrt(2)
    assert both(RECT, [30, 10, 10, 5, 0])[0] == pytest.approx(1.0 / (math.hypot(5, 5) + EPS), rel=1e-12)


def test_collinear_spanning_an_edge_follows_the_first_edge_rule():
    # y = 10 from x = 5 to 35: intersection (10,10)-(30,10), both ends vertices. (10,10) is on edges 0
    # (vertical) and 3 -> edge 0, term 1; (30,10) is on edges 2 (vertical) and 3 -> edge 2, term 1.
    # q = 2, R = 5.
    assert both(RECT, [20, 10, 30, 5, 0])[0] == pytest.approx(2.0 / (5 + EPS), rel=1e-12)
    # y = 20 from 5 to 35: (10,20) on edges 0 and 1 -> edge 0, term 1; (30,20) on edges 1 and 2 ->
    # edge 1 (horizontal), term 0.  q = 1, R = 5.
    assert both(RECT, [20, 20, 30, 5, 0])[0] == pytest.approx(1.0 / (5 + EPS), rel=1e-12)


def test_segment_through_a_lattice_vertex_follows_geos():
    # The 45 deg segment below passes exactly through the hull vertex (2, 4).  GEOS 3.14 returns
    # MULTILINESTRING ((p1, ~(2, 4)), (~(2, 4), (6, 0))) -- its first piece lies outside the hull -- so
    # the intersection's extreme ends are p1 (no contact) and (6, 0): one contact, q = 0, whereas the
    # geometric answer is two contacts.  The vectorised path flags ends this close to a vertex and
    # defers to the shapely routine, so both implementations report what GEOS computes.
    m = np.zeros((5, 40), bool)
    for row, (c0, c1) in enumerate([(5, 8), (4, 8), (4, 7), (3, 6), (2, 5)]):
        m[row, c0 : c1 + 1] = True
    g = np.array([[3.0, 3.0, 78.0, 5.0, -45.0], [3.0, 3.0, 10.0, 5.0, -45.0]])
    h = hull_of_mask(m)
    assert [2.0, 4.0] in h.ring.tolist()
    p1, p2 = closing_segments(g)
    assert torque_hull(h, p1, p2, exact=False)[1].all()
    both(m, g)


def test_zero_width_grasp_is_minus_one():
    # GEOS returns an empty intersection for a degenerate (p1 == p2) segment, wherever the point is
    t = both(RECT, [[20, 15, 0, 5, 0], [10, 15, 0, 5, 0], [10, 10, 0, 5, 37], [50, 50, 0, 5, 0]])
    assert t[0] == pytest.approx(-1.0 / EPS) and t[1] == pytest.approx(-1.0 / (10 + EPS))
    assert t[2] == pytest.approx(-1.0 / (math.hypot(10, 5) + EPS)) and t[3] < 0


def test_negative_width_is_the_reversed_segment():
    g = np.array([[20, 15.5, 30, 5, 0], [26, 14, 9, 5, 33]])
    g2 = g.copy()
    g2[:, 2] *= -1
    np.testing.assert_allclose(both(RECT, g2), both(RECT, g), rtol=1e-12)


def test_integer_grasps_on_vertices_and_edges_agree_with_the_reference():
    rng = np.random.default_rng(7)
    m = np.zeros((60, 60), bool)
    pts = np.array([[12, 8], [40, 11], [52, 30], [33, 50], [9, 37]])
    import cv2

    cv2.fillPoly(m.view(np.uint8), [pts.astype(np.int32)], 1)
    h = hull_of_mask(m)
    v = h.ring[:-1]
    i, j = rng.integers(0, len(v), (2, 600))
    a, b = v[i], v[j]
    c = (a + b) / 2
    length = np.hypot(*(b - a).T)
    ang = np.degrees(np.arctan2(b[:, 1] - a[:, 1], b[:, 0] - a[:, 0]))
    scale = rng.choice([0.5, 1.0, 1.0, 2.0], len(c))
    g = np.column_stack([c, length * scale, np.full(len(c), 5.0), ang])
    grid = np.column_stack(
        [*rng.integers(0, 60, (3, 600)), np.full(600, 5), rng.choice([0, 90, 180, -90, 45], 600)]
    )
    both(m, np.vstack([g, grid]))


# --------------------------------------------------------------------------------------------------- #
# vectorised == reference on random masks and grasps
# --------------------------------------------------------------------------------------------------- #
def _random_mask(rng, shape=(120, 140)):
    import cv2

    m = np.zeros(shape, np.uint8)
    kind = rng.integers(0, 4)
    if kind == 0:
        centre = (int(rng.integers(30, 110)), int(rng.integers(30, 90)))
        axes = (int(rng.integers(3, 40)), int(rng.integers(3, 40)))
        cv2.ellipse(m, centre, axes, float(rng.uniform(0, 180)), 0, 360, 1, -1)
    elif kind == 1:
        pts = (rng.uniform(20, 100, 2) + rng.normal(0, 25, (rng.integers(3, 9), 2))).astype(np.int32)
        cv2.fillPoly(m, [pts], 1)
    elif kind == 2:
        size = (float(rng.uniform(3, 90)), float(rng.uniform(3, 60)))
        box = cv2.boxPoints(((70.0, 60.0), size, float(rng.uniform(-90, 90))))
        cv2.fillPoly(m, [box.astype(np.int32)], 1)
    else:
        m[:] = rng.random(shape) < 0.01
    return m.astype(bool)


def _random_grasps(rng, m, n):
    ys, xs = np.nonzero(m)
    g = np.empty((n, 5))
    g[:, 0] = rng.uniform(xs.min() - 10, xs.max() + 10, n)
    g[:, 1] = rng.uniform(ys.min() - 10, ys.max() + 10, n)
    g[:, 2] = rng.uniform(0.5, 1.5 * max(np.ptp(xs), np.ptp(ys)) + 1, n)
    g[:, 3] = rng.uniform(2, 20, n)
    g[:, 4] = rng.uniform(-360, 360, n)
    k = n // 4  # through the centroid
    g[:k, 0] = xs.mean() + rng.normal(0, 0.5, k)
    g[:k, 1] = ys.mean() + rng.normal(0, 0.5, k)
    k2 = n // 8  # narrow jaws on object pixels
    i = rng.integers(0, xs.size, k2)
    g[k : k + k2, 0], g[k : k + k2, 1], g[k : k + k2, 2] = xs[i], ys[i], rng.uniform(0.5, 6, k2)
    k3 = n // 8  # integer grasps: degenerate configurations
    s = slice(k + k2, k + k2 + k3)
    g[s, 0] = rng.integers(xs.min() - 3, xs.max() + 4, k3)
    g[s, 1] = rng.integers(ys.min() - 3, ys.max() + 4, k3)
    g[s, 2] = rng.integers(0, 2 * max(np.ptp(xs), np.ptp(ys)) + 2, k3)
    g[s, 4] = rng.choice([0, 45, 90, 135, 180, -90], k3)
    return g


def test_vectorised_equals_reference_on_random_masks():
    rng = np.random.default_rng(2024)
    total = flagged = 0
    for _ in range(8):
        m = _random_mask(rng)
        if m.sum() < 3:
            continue
        try:
            h = hull_of_mask(m)
        except ValueError:
            continue
        g = _random_grasps(rng, m, 700)
        ref = torque_surrogate_reference(m, g)
        vec = torque_surrogate(m, g)
        assert np.all(np.abs(vec - ref) <= 1e-6 * np.maximum(1.0, np.abs(ref)))
        assert np.array_equal(vec > 0, ref > 0)
        # the numpy path alone (no fallback) is exact on every row it does not flag
        p1, p2 = closing_segments(g)
        raw, amb = torque_hull(h, p1, p2, exact=False, kernel=hull_block)
        assert np.all(np.abs(raw - ref)[~amb] <= 1e-9 * np.maximum(1.0, np.abs(ref[~amb])))
        # and so is the independent dense O(N x E) kernel
        dense, amb_d = torque_hull(h, p1, p2, exact=False, kernel=hull_block_dense)
        assert np.all(np.abs(dense - ref)[~amb_d] <= 1e-9 * np.maximum(1.0, np.abs(ref[~amb_d])))
        float_rows = np.ones(len(g), bool)
        float_rows[len(g) // 4 + len(g) // 8 : len(g) // 4 + len(g) // 4] = False  # the integer grasps
        flagged += int(amb[float_rows].sum())
        total += int(float_rows.sum())
    assert total > 0 and flagged <= 0.01 * total  # fallback is rare for float grasps


def test_random_float_grasps_on_a_large_ellipse_are_bit_identical():
    import cv2

    m = np.zeros((416, 416), np.uint8)
    cv2.ellipse(m, (208, 200), (150, 80), 25.0, 0, 360, 1, -1)
    m = m.astype(bool)
    rng = np.random.default_rng(3)
    g = _random_grasps(rng, m, 1500)
    ref = torque_surrogate_reference(m, g)
    vec = torque_surrogate(m, g)
    assert np.array_equal(vec, ref)


def test_empty_grasp_array():
    out = torque_surrogate(RECT, np.zeros((0, 5)))
    assert out.dtype == np.float64 and out.shape == (0,)
    out = torque_surrogate_reference(RECT, np.zeros((0, 5)))
    assert out.dtype == np.float64 and out.shape == (0,)


def test_mask_dtypes_and_lists_are_accepted():
    g = [[20, 15.5, 30, 5, 0]]
    expect = 2.0 / (0.5 + EPS)
    assert torque_surrogate(RECT.astype(np.uint8) * 255, g)[0] == pytest.approx(expect, rel=1e-12)
    assert torque_surrogate(RECT.tolist(), np.array(g, np.float32))[0] == pytest.approx(expect, rel=1e-12)


# --------------------------------------------------------------------------------------------------- #
# the building blocks against shapely
# --------------------------------------------------------------------------------------------------- #
def test_pruned_candidates_give_exactly_shapelys_hull_of_all_pixels():
    rng = np.random.default_rng(11)
    for k in range(40):
        m = _random_mask(rng, shape=(90, 100)) if k % 4 else rng.random((30, 40)) < 0.3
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


def test_geos_point_segment_distance_is_bit_identical_to_shapely():
    rng = np.random.default_rng(5)
    n = 400
    p = rng.uniform(0, 100, (n, 2))
    a = rng.uniform(0, 100, (n, 2))
    b = a + rng.normal(0, 20, (n, 2))
    b[:20] = a[:20]  # A == B
    b[20:40] = np.round(b[20:40])
    a[20:40] = np.round(a[20:40])
    p[20:40] = np.round(p[20:40])
    got = geos_point_segment_distance(p[:, 0], p[:, 1], a[:, 0], a[:, 1], b[:, 0], b[:, 1])
    want = np.array([Point(p[i]).distance(LineString([a[i], b[i]])) for i in range(n)])
    assert np.array_equal(got, want)
    # R: the centroid-to-closing-segment distance used by T~
    h = hull_of_mask(RECT)
    g = np.column_stack([rng.uniform(0, 40, (n, 3)), np.ones(n), rng.uniform(-180, 180, n)])
    g[:10, 2] = 0
    p1, p2 = closing_segments(g)
    r = centroid_R(h, p1, p2)
    c = h.polygon.centroid
    want = np.array([c.distance(LineString([p1[i], p2[i]])) + EPS for i in range(n)])
    assert np.array_equal(r, want)


def test_angle_table_matches_searchsorted():
    rng = np.random.default_rng(9)
    for _ in range(30):
        om = np.sort(rng.uniform(0, 2 * np.pi - 1e-3, rng.integers(3, 120)))
        om = om - om[0] + rng.uniform(-np.pi, np.pi)
        if np.any(np.diff(om) < 1e-7):
            continue
        tab = AngleTable(om)
        near = [om, np.nextafter(om, -10), np.nextafter(om, 10)]
        phi = np.concatenate([rng.uniform(-2, 2, 2000) * np.pi, *near])
        phi = phi[np.abs(phi) <= 2 * np.pi]
        assert np.array_equal(tab.first_after(phi), np.searchsorted(tab.ext, phi, side="right") % om.size)


def test_sliver_hull_uses_the_exact_fallback():
    # a float-coordinate sliver: its two long edges are 5e-4 px apart (non-adjacent edges within 1e-3),
    # and no inner parallel polygon exists.  The kernel must flag what it cannot decide and agree with
    # the reference routine on this hull.
    poly = Polygon([(0, 0), (0, 5e-4), (100, 5e-4), (100, 0)]).convex_hull
    h = Hull(poly)
    long_edges = h.elen > 1
    assert h.conflict[long_edges].all() and not h.inner_ok
    rng = np.random.default_rng(1)
    n = 300
    g = np.column_stack([rng.uniform(-5, 105, n), rng.uniform(-0.01, 0.01, n), rng.uniform(0, 120, n)])
    g = np.column_stack([g, np.ones(n), rng.uniform(-180, 180, n)])
    g[:100, 4] = rng.uniform(80, 100, 100)
    p1, p2 = closing_segments(g)
    got, amb = torque_hull(h, p1, p2)
    ring = list(poly.exterior.coords)
    edges = [LineString([ring[i], ring[i + 1]]) for i in range(len(ring) - 1)]
    c = poly.centroid
    want = np.array([reference_one(poly, edges, c, tuple(p1[i]), tuple(p2[i])) for i in range(n)])
    np.testing.assert_allclose(got, want, rtol=1e-6, atol=1e-6)
    # lattice hulls in images of this size never have such conflicts (minimum gap 1 / longest edge)
    assert not hull_of_mask(disc_mask(200, 200, 150)).find_conflicts(force=True).any()


# --------------------------------------------------------------------------------------------------- #
# grasp geometry
# --------------------------------------------------------------------------------------------------- #
def test_closing_segments_by_hand():
    p1, p2 = closing_segments([[10, 20, 8, 4, 0], [10, 20, 8, 4, 90], [0, 0, 2, 1, 45]])
    np.testing.assert_allclose(p1, [[6, 20], [10, 16], [-math.sqrt(0.5), -math.sqrt(0.5)]], atol=1e-12)
    np.testing.assert_allclose(p2, [[14, 20], [10, 24], [math.sqrt(0.5), math.sqrt(0.5)]], atol=1e-12)
    assert p1.dtype == np.float64 and p1.shape == (3, 2)


def test_grasp_corners_by_hand():
    c = grasp_corners([[10, 20, 8, 4, 0], [10, 20, 8, 4, 90]])
    assert c.shape == (2, 4, 2) and c.dtype == np.float64
    # theta = 0: u = (1, 0), v = (0, 1); corners c -/+ 4u -/+ 2v in the documented order
    np.testing.assert_allclose(c[0], [[6, 18], [14, 18], [14, 22], [6, 22]], atol=1e-12)
    # theta = 90: u = (0, 1), v = (-1, 0): c - 4u - 2v = (12, 16), c + 4u - 2v = (12, 24), ...
    np.testing.assert_allclose(c[1], [[12, 16], [12, 24], [8, 24], [8, 16]], atol=1e-12)


def test_grasp_corners_jaw_midpoints_are_the_closing_segment():
    rng = np.random.default_rng(0)
    g = np.column_stack([rng.uniform(0, 400, (50, 4)), rng.uniform(-180, 180, 50)])
    c = grasp_corners(g)
    p1, p2 = closing_segments(g)
    np.testing.assert_allclose((c[:, 0] + c[:, 3]) / 2, p1, atol=1e-9)
    np.testing.assert_allclose((c[:, 1] + c[:, 2]) / 2, p2, atol=1e-9)
    np.testing.assert_allclose(np.hypot(*(c[:, 1] - c[:, 0]).T), np.abs(g[:, 2]), atol=1e-9)
    np.testing.assert_allclose(np.hypot(*(c[:, 3] - c[:, 0]).T), np.abs(g[:, 3]), atol=1e-9)


# --------------------------------------------------------------------------------------------------- #
# errors
# --------------------------------------------------------------------------------------------------- #
def _line_mask():
    m = np.zeros((20, 20), bool)
    m[np.arange(3, 15), np.arange(3, 15)] = True  # a diagonal: collinear pixels
    return m


@pytest.mark.parametrize(
    "mask",
    [
        np.zeros((10, 10), bool),
        rect_mask(4, 4, 4, 4, (10, 10)),
        rect_mask(2, 3, 5, 5, (10, 10)),
        rect_mask(2, 8, 5, 5, (10, 10)),
        _line_mask(),
    ],
    ids=["empty", "one-pixel", "two-pixels", "row", "diagonal"],
)
@pytest.mark.parametrize("fn", [torque_surrogate, torque_surrogate_reference])
def test_degenerate_masks_raise(mask, fn):
    with pytest.raises(ValueError, match="mask"):
        fn(mask, [[5, 5, 4, 2, 0]])
    with pytest.raises(ValueError, match="mask"):
        fn(mask, np.zeros((0, 5)))


@pytest.mark.parametrize(
    "grasps",
    [
        np.zeros(5),
        np.zeros((3, 4)),
        np.zeros((2, 5, 1)),
        [[1, 2, 3, 4, float("nan")]],
        [[1, 2, np.inf, 4, 0]],
        [["a", 1, 2, 3, 4]],
    ],
    ids=["1d", "4-cols", "3d", "nan", "inf", "text"],
)
@pytest.mark.parametrize(
    "fn", [torque_surrogate, torque_surrogate_reference, closing_segments, grasp_corners]
)
def test_bad_grasps_raise(grasps, fn):
    args = (grasps,) if fn in (closing_segments, grasp_corners) else (RECT, grasps)
    with pytest.raises(ValueError, match="grasps"):
        fn(*args)


def test_bad_mask_shape_and_boundary_raise():
    with pytest.raises(ValueError, match="2-D"):
        torque_surrogate(np.ones((4, 4, 3), bool), [[1, 1, 1, 1, 0]])
    with pytest.raises(ValueError, match="boundary"):
        torque_surrogate(RECT, [[20, 15, 30, 5, 0]], boundary="mesh")


# --------------------------------------------------------------------------------------------------- #
# optional contour variant (never the default)
# --------------------------------------------------------------------------------------------------- #
def test_contour_variant_basic_cases():
    g = np.array(
        [[20, 15, 30, 5, 0], [20, 15, 10, 5, 0], [20, 40, 30, 5, 0], [30, 15, 10, 5, 0], [20, 15, 20, 5, 90]]
    )
    t = torque_surrogate(RECT, g, boundary="contour")
    assert t[0] == pytest.approx(2.0 / EPS, rel=1e-9)  # straight sides: same as the hull
    assert t[1] == pytest.approx(-1.0 / EPS, rel=1e-9)  # inside
    assert t[2] == pytest.approx(-1.0 / (25 + EPS), rel=1e-9)  # miss
    assert t[3] == 0.0  # one jaw inside
    assert t[4] * EPS == pytest.approx(2.0, rel=1e-8)
    # the default is the hull
    np.testing.assert_array_equal(torque_surrogate(RECT, g), torque_surrogate(RECT, g, boundary="hull"))


def test_contour_variant_on_a_disc_and_a_concave_shape():
    m = disc_mask(100, 100, 60, (200, 200))
    theta = np.linspace(0, 180, 37)
    g = np.column_stack([np.full(37, 100.0), np.full(37, 100.0), np.full(37, 150.0), np.full(37, 5.0), theta])
    q = torque_surrogate(m, g, boundary="contour") * EPS
    assert np.all(q > 1.9) and np.all(q <= 2.0 + 1e-9)
    # U shape: a grasp across the notch closes on the outer sides (outermost contacts), like the jaws
    u = np.zeros((100, 100), bool)
    u[20:80, 20:80] = True
    u[20:60, 40:60] = False
    t = torque_surrogate(u, [[50, 40, 70, 5, 0], [50, 30, 10, 5, 0]], boundary="contour")
    assert t[0] > 0  # spans x = 20 .. 79
    assert t[1] < 0  # (45,30)-(55,30) lies in the notch: crosses nothing


# --------------------------------------------------------------------------------------------------- #
# the fast paths: bounding-box crop, LineString hull, lazy tables, small-N dense kernel, lean fallback
# --------------------------------------------------------------------------------------------------- #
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
            m = _random_mask(rng, (120, 140))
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


def test_per_hull_tables_are_built_on_first_use():
    h = hull_of_mask(disc_mask(60, 60, 25, (128, 128)))
    assert "dirs" not in h.__dict__ and "nix" not in h.__dict__
    assert not h.conflict.any()  # attribute access builds the tables
    assert "dirs" in h.__dict__ and "nb_nx" in h.__dict__
    assert h.inner_ok and "_bands" in h.__dict__


def test_angle_table_near_bin_edges_matches_searchsorted():
    rng = np.random.default_rng(15)
    edges = LUT_LO + np.arange(ANGLE_BINS + 1) / LUT_SCALE
    offsets = np.array([-2e-9, -1e-9, -5e-10, -1e-12, -1e-15, 0.0, 1e-15, 1e-12, 5e-10, 1e-9, 2e-9])
    grid = (edges[(edges > -2 * np.pi + 1e-8) & (edges < 2 * np.pi - 1e-8)][:, None] + offsets).ravel()
    tested = 0
    for _ in range(200):
        e = int(rng.integers(3, 150))
        om = np.sort(rng.uniform(0, 2 * np.pi - 1e-3, e))
        om = om - om[0] + rng.uniform(-np.pi, np.pi)
        for j in rng.integers(0, e, 5):  # table angles at (or within 2e-9 of) bin edges
            om[j] = edges[np.argmin(np.abs(edges - om[j]))] + rng.choice(offsets)
        om = np.sort(om)
        if np.any(np.diff(om) < 1e-7) or om[-1] - om[0] >= 2 * np.pi or not -np.pi <= om[0] <= np.pi:
            continue
        tab = AngleTable(om)
        near = np.concatenate([om + d for d in offsets] + [om + 2 * np.pi * k for k in (-1, 1)])
        phi = np.concatenate([grid, near, rng.uniform(-2 * np.pi, 2 * np.pi, 500)])
        phi = phi[np.abs(phi) <= 2 * np.pi]
        assert np.array_equal(tab.first_after(phi), np.searchsorted(tab.ext, phi, side="right") % e)
        tested += 1
    assert tested > 100


def test_far_inside_is_conservative():
    # a point declared far inside is more than 2e-3 px from every hull edge (so it is no contact)
    rng = np.random.default_rng(16)
    for k in range(12):
        m = _random_mask(rng, (160, 180)) if k % 3 else disc_mask(90, 80, 3 + 10 * k, (160, 180))
        try:
            h = hull_of_mask(m)
        except ValueError:
            continue
        x0, y0 = h.rx.min(), h.ry.min()
        x1, y1 = h.rx.max(), h.ry.max()
        jitter = rng.normal(0, 0.01, (2, 8 * h.n_edges))  # and points next to the vertices
        px = np.concatenate([rng.uniform(x0 - 2, x1 + 2, 4000), np.repeat(h.ax, 8) + jitter[0]])
        py = np.concatenate([rng.uniform(y0 - 2, y1 + 2, 4000), np.repeat(h.ay, 8) + jitter[1]])
        far = h.far_inside(px, py)
        d = geos_point_segment_distance(px[:, None], py[:, None], h.ax, h.ay, h.bx, h.by).min(axis=1)
        inside = shapely.contains_xy(h.polygon, px, py)
        assert np.all(inside[far]) and np.all(d[far] > INNER_OFFSET - 1e-9)
        deep = inside & (d > 1.5)
        if h.inner_ok and deep.sum() > 20:  # and it decides most points well inside
            assert far[deep].mean() > 0.8


def _part_masks():
    import cv2

    parts = []
    boxes = (
        ((150.0, 220.0), (120.0, 10.0), 28.0),
        ((380.0, 60.0), (40.0, 6.0), -70.0),
        ((2.0, 200.0), (30, 12), 0),
    )
    for box in boxes:  # a 10 x 120 bar, a thin pin, a bar cut by the left border
        m = np.zeros((416, 416), np.uint8)
        cv2.fillPoly(m, [cv2.boxPoints(box).astype(np.int32)], 1)
        parts.append(m.astype(bool))
    parts.append(disc_mask(300, 120, 20))
    parts.append(disc_mask(410, 410, 14))  # touching two borders
    m = np.zeros((416, 416), np.uint8)
    cv2.ellipse(m, (230, 330), (30, 14), 62.0, 0, 360, 1, -1)
    parts.append(m.astype(bool))
    m = np.zeros((416, 416), bool)
    m[20:45, 0:31] = True
    m[20:91, 0:11] = True
    parts.append(m)
    return parts


def _degenerate_grasps(rng, h, n):
    """Integer grasps on and through hull vertices and along edges (0/45/90 degrees), zero widths."""
    v = h.ring[:-1]
    i, j = rng.integers(0, len(v), (2, n))
    a, b = v[i], v[j]
    c = np.where(rng.random((n, 1)) < 0.5, (a + b) / 2, a)
    length = np.hypot(*(b - a).T)
    ang = np.degrees(np.arctan2(b[:, 1] - a[:, 1], b[:, 0] - a[:, 0]))
    w = length * rng.choice([0.0, 0.5, 1.0, 1.0, 2.0], n)
    ang = np.where(rng.random(n) < 0.3, rng.choice([0, 45, 90, -90, 180], n), ang)
    g = np.column_stack([c, w, np.full(n, 5.0), ang])
    return np.round(g) if rng.random() < 0.5 else g


def _part_grasps(rng, m, n):
    """Grasps across a part (antipodal, with jitter), as the pipeline scores them; some random."""
    ys, xs = np.nonzero(m)
    pts = np.stack([xs, ys], 1).astype(float)
    c = pts.mean(0)
    evec = np.linalg.eigh(np.cov((pts - c).T))[1]
    thick = np.ptp((pts - c) @ evec[:, 0]) + 1
    length = np.ptp((pts - c) @ evec[:, 1]) + 1
    t = rng.uniform(-0.4, 0.4, n) * length
    g = np.column_stack(
        [
            c[0] + t * evec[0, 1] + rng.normal(0, 1, n),
            c[1] + t * evec[1, 1] + rng.normal(0, 1, n),
            thick * rng.uniform(1.1, 1.8, n),
            rng.uniform(5, 20, n),
            np.degrees(np.arctan2(evec[1, 0], evec[0, 0])) + rng.normal(0, 8, n) + rng.choice([0, 180], n),
        ]
    )
    k = rng.random(n) < 0.2
    g[k, 2] = rng.uniform(3, 1.3 * length, k.sum())
    g[k, 4] = rng.uniform(-180, 180, k.sum())
    return g


def test_small_batches_take_the_dense_kernel_and_equal_the_reference_bit_for_bit():
    rng = np.random.default_rng(17)
    calls = 0
    for m in _part_masks():
        h = hull_of_mask(m)
        for n in (1, 2, 6, 6, 6, 20):
            assert n * h.n_edges <= DENSE_WORK  # the dense kernel's regime
            for g in (_part_grasps(rng, m, n), _random_grasps(rng, m, n), _degenerate_grasps(rng, h, n)):
                assert np.array_equal(torque_surrogate(m, g), torque_surrogate_reference(m, g))
                calls += 1
    assert calls > 100


def test_both_kernels_equal_the_reference_on_small_and_large_batches():
    rng = np.random.default_rng(18)
    for m in _part_masks()[:4] + [RECT, DIAMOND]:
        h = hull_of_mask(m)
        g = np.vstack([_random_grasps(rng, m, 150), _degenerate_grasps(rng, h, 100)])
        ref = torque_surrogate_reference(m, g)
        p1, p2 = closing_segments(g)
        for kernel in (hull_block, hull_block_dense):
            for sl in (slice(0, 3), slice(0, 40), slice(None)):
                got = torque_hull(hull_of_mask(m), p1[sl], p2[sl], kernel=kernel)[0]
                assert np.array_equal(got, ref[sl])


def test_segments_inside_the_inner_polygon_take_the_early_exit():
    m = disc_mask(200, 200, 80)
    rng = np.random.default_rng(19)
    n = 500
    r = rng.uniform(0, 60, n)
    a = rng.uniform(0, 2 * np.pi, n)
    g = np.column_stack([200 + r * np.cos(a), 200 + r * np.sin(a), rng.uniform(0, 30, n), np.full(n, 5.0),
                         rng.uniform(-180, 180, n)])
    h = hull_of_mask(m)
    p1, p2 = closing_segments(g)
    far = h.far_inside(p1[:, 0], p1[:, 1]) & h.far_inside(p2[:, 0], p2[:, 1])
    assert far.mean() > 0.9
    q, _, amb = hull_block(h, p1, p2)
    assert np.all(q[far] == -1.0) and not amb[far].any()
    assert np.array_equal(torque_surrogate(m, g), torque_surrogate_reference(m, g))


def test_reference_q_for_few_and_many_rows_equals_the_loop():
    # _reference_q (the fallback) must give the loop's q for single rows (the scalar distance path),
    # for batches (the numpy path), and on GEOS's multi-part results at lattice vertices
    import cv2

    rng = np.random.default_rng(20)
    m = np.zeros((60, 60), np.uint8)
    cv2.fillPoly(m, [np.array([[12, 8], [40, 11], [52, 30], [33, 50], [9, 37]], np.int32)], 1)
    m = m.astype(bool)
    for mask in (m, RECT, DIAMOND):
        h = hull_of_mask(mask)
        g = np.vstack([_degenerate_grasps(rng, h, 120), _random_grasps(rng, mask, 60)])
        p1, p2 = closing_segments(g)
        ring = list(h.polygon.exterior.coords)
        edges = [LineString([ring[i], ring[i + 1]]) for i in range(len(ring) - 1)]
        c = h.polygon.centroid
        want = np.array([reference_one(h.polygon, edges, c, tuple(p1[i]), tuple(p2[i])) for i in range(len(g))])
        r = centroid_R(h, p1, p2)
        assert np.array_equal(reference_q(h, p1, p2) / r, want)
        for i in range(0, len(g), 7):
            assert np.array_equal(reference_q(h, p1[i : i + 2], p2[i : i + 2]) / r[i : i + 2], want[i : i + 2])


def test_clipped_contacts_scalar_and_vector_paths_agree():
    # ends on hull edges near vertices: few near points take the Python-float path, many the numpy path
    h = hull_of_mask(disc_mask(60, 60, 40, (128, 128)))
    h.prepare()
    rng = np.random.default_rng(21)
    k = rng.integers(0, h.n_edges, 400)
    lam = np.concatenate([rng.uniform(0, 1e-3, 200), rng.uniform(0, 1, 150), np.zeros(25), np.ones(25)])
    px = h.ax[k] + lam * h.ex[k]
    py = h.ay[k] + lam * h.ey[k]
    e_all, a_all = h.contacts_clipped(px, py, k)
    for i in range(0, 400, 5):
        e_one, a_one = h.contacts_clipped(px[i : i + 5], py[i : i + 5], k[i : i + 5])
        assert np.array_equal(e_one, e_all[i : i + 5]) and np.array_equal(a_one, a_all[i : i + 5])
    # and both match the brute-force first edge in ring order within 1e-3 px
    d = geos_point_segment_distance(px[:, None], py[:, None], h.ax, h.ay, h.bx, h.by)
    first = np.where((d < CONTACT_TOL).any(axis=1), (d < CONTACT_TOL).argmax(axis=1), -1)
    assert np.array_equal(e_all[~a_all], first[~a_all])
