"""Grasp-rectangle geometry (domain/grasp_rect.py): closing segments and corners by hand, and the
corners' jaw midpoints equal to the closing segment."""

from __future__ import annotations

import math

import numpy as np

from domain.grasp_rect import closing_segments, grasp_corners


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
