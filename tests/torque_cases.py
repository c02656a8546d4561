"""Masks, grasps and the two-implementation check shared by the tests of the torque surrogate T~
(``tests/stages/filter/torque/test_*.py``; the code: ``stages/filter/torque/``).

Geometry reminders: points are (x = column, y = row) pixel coordinates; a mask with rows r0..r1 and
columns c0..c1 set has the hull [c0, c1] x [r0, r1] (pixel centres, no half-pixel offset).  shapely
returns the rectangle's ring as (c0,r0) -> (c0,r1) -> (c1,r1) -> (c1,r0): edge 0 is the left side,
edge 1 the side y = r1, edge 2 the right side, edge 3 the side y = r0.
"""

from __future__ import annotations

import numpy as np

from stages.filter.torque import torque_surrogate, torque_surrogate_reference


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


RECT = rect_mask(10, 30, 10, 20)  # hull x 10..30, y 10..20, centroid (20, 15)


DIAMOND = np.abs(np.arange(41)[None, :] - 20) + np.abs(np.arange(41)[:, None] - 20) <= 5


def random_mask(rng, shape=(120, 140)):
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


def random_grasps(rng, m, n):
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


def part_masks():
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


def degenerate_grasps(rng, h, n):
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


def part_grasps(rng, m, n):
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
