"""The per-mask Hull (stages/filter/torque/hull.py): sliver hulls flagged for the exact fallback,
tables built on first use, the inner-polygon test conservative, and the two paths of the clipped
contact query equal to each other and to the brute-force first edge."""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import LineString, Polygon

from domain.grasp_rect import closing_segments
from stages.filter.torque.constants import CONTACT_TOL, INNER_OFFSET
from stages.filter.torque.geos import geos_point_segment_distance
from stages.filter.torque.hull import Hull, hull_of_mask
from stages.filter.torque.kernels import torque_hull
from stages.filter.torque.reference import reference_one

from torque_cases import disc_mask, random_mask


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


def test_per_hull_tables_are_built_on_first_use():
    h = hull_of_mask(disc_mask(60, 60, 25, (128, 128)))
    assert "dirs" not in h.__dict__ and "nix" not in h.__dict__
    assert not h.conflict.any()  # attribute access builds the tables
    assert "dirs" in h.__dict__ and "nb_nx" in h.__dict__
    assert h.inner_ok and "_bands" in h.__dict__


def test_far_inside_is_conservative():
    # a point declared far inside is more than 2e-3 px from every hull edge (so it is no contact)
    rng = np.random.default_rng(16)
    for k in range(12):
        m = random_mask(rng, (160, 180)) if k % 3 else disc_mask(90, 80, 3 + 10 * k, (160, 180))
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
