"""The optional contour variant of T~ (stages/filter/torque/contour.py, never the default)."""

from __future__ import annotations

import numpy as np
import pytest

from stages.filter.torque import torque_surrogate

from torque_cases import EPS, RECT, disc_mask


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
