"""The angle lookup table (stages/filter/torque/angles.py) equals searchsorted on the periodic
extension, also for queries and table angles at or within 2e-9 of the bin edges."""

from __future__ import annotations

import numpy as np

from stages.filter.torque.angles import ANGLE_BINS, AngleTable, LUT_LO, LUT_SCALE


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
