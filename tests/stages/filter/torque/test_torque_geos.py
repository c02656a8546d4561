"""The GEOS point-to-segment distance replicas (stages/filter/torque/geos.py) are bit-identical to
shapely's distance, and so is R, the centroid-to-closing-segment distance."""

from __future__ import annotations

import numpy as np
from shapely.geometry import LineString, Point

from domain.grasp_rect import closing_segments
from stages.filter.torque.geos import centroid_R, geos_point_segment_distance
from stages.filter.torque.hull import hull_of_mask

from torque_cases import EPS, RECT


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
