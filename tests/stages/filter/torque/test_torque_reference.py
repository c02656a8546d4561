"""The definition of T~ = q / R (stages/filter/torque/reference.py) worked by hand: values on a
rectangle and a disc, the tie rules at hull vertices, each through both implementations
(``torque_cases.both``); and ``reference_q``, the fallback of the vectorised path, equal to the
per-grasp loop.

Geometry reminders: points are (x = column, y = row) pixel coordinates; a mask with rows r0..r1 and
columns c0..c1 set has the hull [c0, c1] x [r0, r1] (pixel centres, no half-pixel offset).  shapely
returns the rectangle's ring as (c0,r0) -> (c0,r1) -> (c1,r1) -> (c1,r0): edge 0 is the left side,
edge 1 the side y = r1, edge 2 the right side, edge 3 the side y = r0.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from shapely.geometry import LineString

from domain.grasp_rect import closing_segments
from stages.filter.torque.geos import centroid_R
from stages.filter.torque.hull import hull_of_mask
from stages.filter.torque.kernels import torque_hull
from stages.filter.torque.reference import reference_one, reference_q

from torque_cases import DIAMOND, EPS, RECT, both, degenerate_grasps, disc_mask, random_grasps, rect_mask


# --------------------------------------------------------------------------------------------------- #
# hand-worked values
# --------------------------------------------------------------------------------------------------- #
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
# the fallback: reference_q for many rows
# --------------------------------------------------------------------------------------------------- #
def test_reference_q_for_few_and_many_rows_equals_the_loop():
    # reference_q (the fallback) must give the loop's q for single rows (the scalar distance path),
    # for batches (the numpy path), and on GEOS's multi-part results at lattice vertices
    import cv2

    rng = np.random.default_rng(20)
    m = np.zeros((60, 60), np.uint8)
    cv2.fillPoly(m, [np.array([[12, 8], [40, 11], [52, 30], [33, 50], [9, 37]], np.int32)], 1)
    m = m.astype(bool)
    for mask in (m, RECT, DIAMOND):
        h = hull_of_mask(mask)
        g = np.vstack([degenerate_grasps(rng, h, 120), random_grasps(rng, mask, 60)])
        p1, p2 = closing_segments(g)
        ring = list(h.polygon.exterior.coords)
        edges = [LineString([ring[i], ring[i + 1]]) for i in range(len(ring) - 1)]
        c = h.polygon.centroid
        want = np.array([reference_one(h.polygon, edges, c, tuple(p1[i]), tuple(p2[i])) for i in range(len(g))])
        r = centroid_R(h, p1, p2)
        assert np.array_equal(reference_q(h, p1, p2) / r, want)
        for i in range(0, len(g), 7):
            assert np.array_equal(reference_q(h, p1[i : i + 2], p2[i : i + 2]) / r[i : i + 2], want[i : i + 2])
