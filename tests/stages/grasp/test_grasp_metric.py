"""Grasp metric (IoU > 0.25 and angle < 30 deg mod 180) and the min-area-rectangle baseline.

Every expected value is worked out by hand in the comments. Shift test: two axis-aligned w x h
rectangles, one shifted by d along w (0 <= d <= w), overlap in a (w - d) x h rectangle and their union
is (w + d) x h, so IoU = (w - d) / (w + d). With w = 40 the threshold 0.25 sits at d = 24
(16 / 64); d = 23 gives 17 / 63 = 0.2698, d = 25 gives 15 / 65 = 0.2308.
"""

import math

import cv2
import numpy as np
import pytest

from stages.grasp.baselines import min_area_rect_grasp
from stages.grasp.metric import angle_difference, grasp_success, harmonic_mean, rect_iou

G = np.array([100.0, 100.0, 40.0, 20.0, 0.0])  # 40 px opening along x, 20 px jaws along y
SQ = np.array([100.0, 100.0, 30.0, 30.0, 0.0])  # a square grasp


def _moved(g, **kw):
    g = np.array(g, float)
    for k, v in kw.items():
        g["cx cy w h theta".split().index(k)] = v
    return g


# --------------------------------------------------------------------------- rect_iou / angle_difference
def test_identical_rectangles_have_iou_one_and_succeed():
    assert rect_iou(G, G) == pytest.approx(1.0, abs=1e-12)
    assert grasp_success(G, G[None, :])
    # theta + 180 is the same rectangle and the same grasp
    assert rect_iou(G, _moved(G, theta=180.0)) == pytest.approx(1.0, abs=1e-9)
    assert grasp_success(G, _moved(G, theta=180.0)[None, :])


@pytest.mark.parametrize("d, iou", [(23.0, 17 / 63), (24.0, 16 / 64), (25.0, 15 / 65), (0.0, 1.0), (40.0, 0.0)])
def test_iou_of_rectangles_shifted_along_the_opening(d, iou):
    assert rect_iou(G, _moved(G, cx=100.0 + d)) == pytest.approx(iou, abs=1e-9)
    assert rect_iou(_moved(G, cx=100.0 + d), G) == pytest.approx(iou, abs=1e-9)  # symmetric


def test_shift_just_above_and_just_below_the_iou_threshold():
    assert grasp_success(G, _moved(G, cx=123.0)[None, :])  # IoU 17/63 = 0.270 > 0.25
    assert not grasp_success(G, _moved(G, cx=125.0)[None, :])  # IoU 15/65 = 0.231
    assert grasp_success(G, _moved(G, cx=77.0)[None, :])  # same, shifted the other way


def test_theta_90_puts_the_opening_along_y():
    g = _moved(G, theta=90.0)  # 40 px along y, 20 px along x
    assert rect_iou(g, _moved(g, cy=123.0)) == pytest.approx(17 / 63, abs=1e-9)
    # along x the extent is only 20 px: a 23 px shift leaves no overlap
    assert rect_iou(g, _moved(g, cx=123.0)) == 0.0
    # a 10 px shift along x: overlap 10 x 40 over union 30 x 40 -> 1/3
    assert rect_iou(g, _moved(g, cx=110.0)) == pytest.approx(1 / 3, abs=1e-9)


def test_angle_difference_mod_180():
    assert angle_difference(89.0, -89.0) == pytest.approx(2.0)
    assert angle_difference(0.0, 180.0) == 0.0
    assert angle_difference(90.0, -90.0) == 0.0
    assert angle_difference(0.0, 90.0) == 90.0
    assert angle_difference(10.0, 200.0) == pytest.approx(10.0)  # 190 mod 180
    assert angle_difference(-30.0, 30.0) == pytest.approx(60.0)
    assert angle_difference(0.0, 120.0) == pytest.approx(60.0)
    np.testing.assert_allclose(angle_difference(0.0, np.array([29.0, 31.0, 179.0])), [29.0, 31.0, 1.0])


# --------------------------------------------------------------------------- grasp_success
# For two same-centre squares of side s, each contains the inscribed disc of radius s/2, so their
# intersection is at least pi s^2 / 4 and their union at most 2 s^2: IoU >= pi / 8 = 0.39 > 0.25 at ANY
# rotation. So for the square only the angle decides.
@pytest.mark.parametrize("theta, ok", [(29.0, True), (31.0, False), (-29.0, True), (-31.0, False), (30.0, False),
                                       (151.0, True), (149.0, False)])
def test_rotation_about_the_same_centre_decided_by_angle(theta, ok):
    t = _moved(SQ, theta=theta)
    assert rect_iou(SQ, t) >= math.pi / 8 - 1e-9
    assert grasp_success(SQ, t[None, :]) is ok  # 151 mod 180 is 29 away from 0; exactly 30 is not < 30


def test_angle_wraps_at_180():
    p = _moved(SQ, theta=89.0)
    t = _moved(SQ, theta=-89.0)  # 2 degrees away mod 180 (178 without the wrap)
    assert grasp_success(p, t[None, :])
    assert grasp_success(t, p[None, :])
    # the same for the 40 x 20 bar: turning by 2 degrees about the centre keeps it nearly identical
    assert grasp_success(_moved(G, theta=89.0), _moved(G, theta=-89.0)[None, :])


def test_only_the_second_truth_row_matches():
    truth = np.array([
        _moved(SQ, theta=45.0),  # IoU >= pi/8 but 45 degrees off
        _moved(SQ, cx=110.0, theta=10.0),  # the match: 10 px shift (IoU > 1/2 unrotated), 10 deg
        _moved(SQ, cx=200.0),  # right angle, no overlap
        _moved(SQ, w=3.0, h=3.0),  # right angle and centre, IoU <= 9/900
    ])
    assert rect_iou(SQ, truth[1]) > 0.25
    assert grasp_success(SQ, truth)
    assert not grasp_success(SQ, np.delete(truth, 1, axis=0))


def test_empty_truth_is_a_failure():
    assert grasp_success(G, np.zeros((0, 5))) is False


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("col", [0, 2, 4])
def test_non_finite_prediction_is_a_failure(bad, col):
    p = G.copy()
    p[col] = bad
    assert grasp_success(p, G[None, :]) is False


@pytest.mark.parametrize("pred, truth", [
    (np.zeros(4), np.zeros((1, 5))),  # pred too short
    (np.zeros((1, 5)), np.zeros((1, 5))),  # pred must be (5,), not (1, 5)
    (G, G),  # truth must be (M, 5), not (5,)
    (G, np.zeros((3, 4))),
    (G, np.zeros((2, 5, 1))),
    (G, np.array([[np.nan, 0, 1, 1, 0]])),  # non-finite truth is bad data, not a failure
    ("abc", np.zeros((1, 5))),
])
def test_bad_shapes_raise(pred, truth):
    with pytest.raises(ValueError):
        grasp_success(pred, truth)


def test_rect_iou_rejects_bad_input():
    with pytest.raises(ValueError):
        rect_iou(G[:4], G)
    with pytest.raises(ValueError):
        rect_iou(G, _moved(G, cx=np.nan))


def test_degenerate_rectangles_overlap_nothing():
    z = _moved(G, w=0.0)
    assert rect_iou(z, z) == 0.0
    assert not grasp_success(z, z[None, :])


def test_prefilters_do_not_change_the_rule():
    """grasp_success equals the brute-force rule (rect_iou and angle_difference on every row)."""
    rng = np.random.default_rng(0)
    n_true = 0
    for _ in range(300):
        pred = np.array([rng.uniform(80, 120), rng.uniform(80, 120), rng.uniform(5, 60), rng.uniform(3, 30),
                         rng.uniform(-180, 180)])
        truth = np.column_stack([rng.uniform(60, 140, 8), rng.uniform(60, 140, 8), rng.uniform(5, 60, 8),
                                 rng.uniform(3, 30, 8), rng.uniform(-180, 180, 8)])
        brute = any(rect_iou(pred, t) > 0.25 and angle_difference(pred[4], t[4]) < 30.0 for t in truth)
        assert grasp_success(pred, truth) is brute
        n_true += brute
    assert 20 < n_true < 280  # the sample exercises both outcomes


# --------------------------------------------------------------------------- harmonic_mean
def test_harmonic_mean():
    assert harmonic_mean(0.5, 0.5) == pytest.approx(0.5)
    assert harmonic_mean(0.6, 0.4) == pytest.approx(0.48)  # 2 * 0.24 / 1.0
    assert harmonic_mean(80.0, 40.0) == pytest.approx(160 / 3)  # 2 * 3200 / 120
    assert harmonic_mean(0.0, 0.9) == 0.0
    assert harmonic_mean(0.9, 0.0) == 0.0
    assert harmonic_mean(0.0, 0.0) == 0.0
    with pytest.raises(ValueError):
        harmonic_mean(-0.1, 0.5)
    with pytest.raises(ValueError):
        harmonic_mean(float("nan"), 0.5)


# --------------------------------------------------------------------------- min_area_rect_grasp
def test_baseline_on_a_horizontal_bar():
    m = np.zeros((100, 100), np.uint8)
    m[20:30, 10:50] = 1  # 40 columns (x 10..49) x 10 rows (y 20..29)
    g = min_area_rect_grasp(m)
    assert g.shape == (5,) and g.dtype == np.float64
    cx, cy, w, h, th = g
    assert (cx, cy) == pytest.approx((29.5, 24.5))  # (10 + 49) / 2, (20 + 29) / 2
    assert th == -90.0  # across the short side: along y, normalised to [-90, 90)
    # minAreaRect of the pixel coordinates spans 49 - 10 = 39 by 29 - 20 = 9; the opening counts pixels: 10
    assert w == pytest.approx(10 * 1.2 + 2)  # 14, the antipodal proposer's opening across a 10-row bar
    assert h == pytest.approx(0.5 * 14)  # 7, inside [4, 40]


def test_baseline_on_a_vertical_bar_closes_along_x():
    m = np.zeros((100, 100), bool)
    m[10:50, 20:30] = True
    assert min_area_rect_grasp(m) == pytest.approx([24.5, 29.5, 14.0, 7.0, 0.0])


def test_baseline_on_a_bar_rotated_by_30_degrees():
    m = np.zeros((400, 400), np.uint8)
    t = math.radians(30.0)
    u = np.array([math.cos(t), math.sin(t)])  # long axis at +30 degrees (+x toward +y)
    v = np.array([-u[1], u[0]])  # short axis at 120 degrees
    c = np.array([200.0, 200.0])
    corners = np.array([c - 20 * u - 5 * v, c + 20 * u - 5 * v, c + 20 * u + 5 * v, c - 20 * u + 5 * v])
    cv2.fillPoly(m, [np.round(corners * 16).astype(np.int32)], 1, shift=4)  # 4 fractional bits
    cx, cy, w, h, th = min_area_rect_grasp(m)
    assert -90.0 <= th < 90.0
    assert angle_difference(th, 120.0) < 2.0  # i.e. theta ~ -60
    assert math.hypot(cx - 200.0, cy - 200.0) < 1.0
    assert 10.0 * 1.2 + 2 - 1e-6 < w < 12.0 * 1.2 + 2  # short side ~ 10-11 px once rasterised
    # and the grasp is a success against the ideal one (same centre, short side 10, angle 120)
    assert grasp_success(np.array([cx, cy, w, h, th]), np.array([[200.0, 200.0, 14.0, 7.0, 120.0]]))


def test_baseline_on_a_disc():
    m = np.zeros((300, 300), np.uint8)
    cv2.circle(m, (150, 120), 30, 1, -1)  # pixels x 120..180, y 90..150: a coordinate span of 60
    cx, cy, w, h, th = min_area_rect_grasp(m)
    assert (cx, cy) == pytest.approx((150.0, 120.0), abs=0.5)
    # any angle, but the short side is the disc's width in some direction: 61 px, minus at most ~1 px
    assert w == pytest.approx(61 * 1.2 + 2, abs=1.5)  # 75.2
    assert -90.0 <= th < 90.0


def test_baseline_jaw_clipping_and_single_pixel():
    m = np.zeros((300, 300), bool)
    m[50:150, 20:280] = True  # 100 rows -> w = 122, 0.5 w = 61 clipped to 40
    assert min_area_rect_grasp(m)[2:4] == pytest.approx([122.0, 40.0])
    one = np.zeros((5, 5), bool)
    one[2, 3] = True  # zero-size rectangle: w = 1 * 1.2 + 2 = 3.2, h = max(1.6, 4) = 4, theta 0
    assert min_area_rect_grasp(one) == pytest.approx([3.0, 2.0, 3.2, 4.0, 0.0])


def test_baseline_rejects_bad_masks():
    with pytest.raises(ValueError, match="no object pixels"):
        min_area_rect_grasp(np.zeros((10, 10), bool))
    with pytest.raises(ValueError):
        min_area_rect_grasp(np.ones((4, 4, 3), np.uint8))
    with pytest.raises(ValueError):
        min_area_rect_grasp(np.ones((4, 4), bool), min_jaw=10.0, max_jaw=5.0)
