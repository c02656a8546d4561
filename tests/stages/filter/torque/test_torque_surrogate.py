"""torque_surrogate (stages/filter/torque/surrogate.py): equal to the per-grasp shapely reference on
random masks and grasps (bit for bit on float grasps; the numpy kernels alone exact on every row they
do not flag), the inputs it accepts, and its input errors."""

from __future__ import annotations

import numpy as np
import pytest

from domain.grasp_rect import closing_segments, grasp_corners
from stages.filter.torque import torque_surrogate, torque_surrogate_reference
from stages.filter.torque.hull import hull_of_mask
from stages.filter.torque.kernels import hull_block, hull_block_dense, torque_hull

from torque_cases import EPS, RECT, random_grasps, random_mask, rect_mask


# --------------------------------------------------------------------------------------------------- #
# vectorised == reference on random masks and grasps
# --------------------------------------------------------------------------------------------------- #
def test_vectorised_equals_reference_on_random_masks():
    rng = np.random.default_rng(2024)
    total = flagged = 0
    for _ in range(8):
        m = random_mask(rng)
        if m.sum() < 3:
            continue
        try:
            h = hull_of_mask(m)
        except ValueError:
            continue
        g = random_grasps(rng, m, 700)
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
    g = random_grasps(rng, m, 1500)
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
