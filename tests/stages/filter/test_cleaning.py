"""Grasp cleaning after T~ (stages/filter/cleaning.py): jaw footprints, jaw collisions, part ownership, and
the filter stage's negative_reason. Every expectation is worked out by hand on hand-made masks; pixel
(row, col) is the unit square centred on the point (x = col, y = row)."""

import time

import numpy as np
import pytest

from pipeline.config import ConfigError, RunParams, build
from domain.grasp_rect import grasp_corners
from domain.masks import encode_mask
from pipeline.runner import ChunkContext, Reject
from stages.filter import FilterConfig, FilterStage
from stages.filter.cleaning import jaw_collision, jaw_footprints, jaw_overlap, owned

H = W = 96
EMPTY = np.zeros((H, W), bool)


def _rect(r0, r1, c0, c1):
    """Mask with rows r0..r1 and columns c0..c1 (inclusive) set."""
    m = np.zeros((H, W), bool)
    m[r0:r1 + 1, c0:c1 + 1] = True
    return m


# a bar 10 px tall along x: rows 20..29 cover y in [19.5, 29.5]
BAR = _rect(20, 29, 10, 69)
# across the bar at x = 30: closing segment y 17.5..31.5; jaws y [13.5, 17.5] and [31.5, 35.5], x [26, 34]
ACROSS = np.array([[30.0, 24.5, 14.0, 8.0, 90.0]])


def test_footprint_corners_theta_0():
    f = jaw_footprints([[10.0, 20.0, 6.0, 4.0, 0.0]], thickness=2.0)
    assert f.shape == (1, 2, 4, 2)
    # u = (1, 0), v = (0, 1): jaw 0 spans x 10-3-2 .. 10-3, jaw 1 x 13 .. 15, both y 18 .. 22
    np.testing.assert_allclose(f[0, 0], [[5, 18], [7, 18], [7, 22], [5, 22]], atol=1e-12)
    np.testing.assert_allclose(f[0, 1], [[13, 18], [15, 18], [15, 22], [13, 22]], atol=1e-12)


def test_footprint_corners_theta_90_and_inner_faces_are_the_grasp_rectangle_ends():
    g = np.array([[10.0, 20.0, 6.0, 4.0, 90.0]])
    f = jaw_footprints(g, thickness=2.0)
    # u = (0, 1), v = (-1, 0): corner = c + a u -+ 2 v; jaw 0 a, b = -5, -3; jaw 1 a, b = 3, 5
    np.testing.assert_allclose(f[0, 0], [[12, 15], [12, 17], [8, 17], [8, 15]], atol=1e-12)
    np.testing.assert_allclose(f[0, 1], [[12, 23], [12, 25], [8, 25], [8, 23]], atol=1e-12)
    rng = np.random.default_rng(0)
    many = np.column_stack([rng.uniform(0, 90, 50), rng.uniform(0, 90, 50), rng.uniform(1, 30, 50),
                            rng.uniform(1, 20, 50), rng.uniform(-180, 180, 50)])
    f, c = jaw_footprints(many, 3.0), grasp_corners(many)
    np.testing.assert_allclose(f[:, 0, [1, 2]], c[:, [0, 3]], atol=1e-9)
    np.testing.assert_allclose(f[:, 1, [0, 3]], c[:, [1, 2]], atol=1e-9)
    depth = np.linalg.norm(f[:, :, 1] - f[:, :, 0], axis=-1)
    size = np.linalg.norm(f[:, :, 3] - f[:, :, 0], axis=-1)
    np.testing.assert_allclose(depth, 3.0)
    np.testing.assert_allclose(size, np.repeat(many[:, 3:4], 2, axis=1))


def test_grasp_across_a_bar_with_free_jaws_is_owned_and_collision_free():
    np.testing.assert_array_equal(jaw_overlap(ACROSS, BAR, 4.0), [[0.0, 0.0]])
    assert not jaw_collision(ACROSS, BAR, 4.0, 0.05)[0]
    assert owned(ACROSS, BAR, EMPTY)[0]


def test_a_second_object_under_a_jaw_is_a_collision():
    other = _rect(32, 35, 20, 40)  # covers y [31.5, 35.5]: all of jaw 1
    obstacles = BAR | other
    np.testing.assert_allclose(jaw_overlap(ACROSS, obstacles, 4.0), [[0.0, 1.0]])
    assert jaw_collision(ACROSS, obstacles, 4.0, 0.05)[0]
    assert owned(ACROSS, BAR, other)[0]  # the centre (30, 24.5) is on the bar, not on the other object
    # rows 35.. cover y >= 34.5: the last 1 of the jaw's 4 px of depth (cell centres 34.75, 35.25 of 8)
    edge = BAR | _rect(35, 40, 20, 40)
    np.testing.assert_allclose(jaw_overlap(ACROSS, edge, 4.0), [[0.0, 0.25]])
    assert jaw_collision(ACROSS, edge, 4.0, 0.05)[0] and not jaw_collision(ACROSS, edge, 4.0, 0.3)[0]
    # rows 36.. start at y 35.5, the jaw's outer face: no overlap
    assert not jaw_collision(ACROSS, BAR | _rect(36, 40, 20, 40), 4.0, 0.0)[0]


def test_jaws_on_the_grasps_own_object_body_collide():
    wallet = _rect(50, 89, 10, 49)  # the object: body and clasp
    clasp = _rect(66, 73, 26, 33)  # the part, inside the body
    g = np.array([[29.5, 69.5, 12.0, 8.0, 90.0]])  # segment y 63.5..75.5; jaws y [59.5, 63.5], [75.5, 79.5]
    assert owned(g, clasp, EMPTY)[0]
    np.testing.assert_allclose(jaw_overlap(g, wallet, 4.0), [[1.0, 1.0]])
    assert jaw_collision(g, wallet, 4.0, 0.05)[0]


def test_a_segment_missing_its_part_is_not_owned():
    # below the bar: segment y 33..47
    assert not owned([[30.0, 40.0, 14.0, 8.0, 90.0]], BAR, EMPTY)[0]
    # two blobs of one part on a diagonal: the closing segment crosses the hull between them but no pixel
    blobs = _rect(50, 54, 60, 64) | _rect(75, 79, 85, 89)
    assert not owned([[74.5, 64.5, 20.0, 6.0, -45.0]], blobs, EMPTY)[0]
    # a segment just touching the bar's last row: y 29.4 lies on row 29
    assert owned([[30.0, 36.4, 14.0, 8.0, 90.0]], BAR, EMPTY)[0]
    assert not owned([[30.0, 36.6, 14.0, 8.0, 90.0]], BAR, EMPTY)[0]


def test_a_centre_on_another_object_is_not_owned():
    other = _rect(23, 26, 28, 31)  # covers the centre pixel (row 24 or 25, col 30)
    assert not owned(ACROSS, BAR, other)[0]
    assert owned(ACROSS, BAR, _rect(23, 26, 32, 35))[0]  # next to it: owned


def test_points_out_of_the_image_are_on_no_mask():
    full = np.ones((H, W), bool)
    g = np.array([[2.0, 48.0, 6.0, 8.0, 0.0],  # jaw 0 x [-5, -1]: wholly out of the image
                  [-20.0, -20.0, 6.0, 8.0, 0.0]])  # everything out of the image
    np.testing.assert_allclose(jaw_overlap(g, full, 4.0), [[0.0, 1.0], [0.0, 0.0]])
    np.testing.assert_array_equal(owned(g, full, EMPTY), [True, False])
    assert jaw_overlap(np.zeros((0, 5)), full, 4.0).shape == (0, 2)
    assert owned(np.zeros((0, 5)), full, EMPTY).shape == (0,)


def test_bad_inputs_raise():
    with pytest.raises(ValueError):
        jaw_footprints([[0.0, 0.0, 1.0, 1.0]], 4.0)
    with pytest.raises(ValueError):
        jaw_footprints(ACROSS, -1.0)
    with pytest.raises(ValueError):
        jaw_collision(ACROSS, BAR, 4.0, 1.5)
    with pytest.raises(ValueError):
        owned(ACROSS, BAR[0], EMPTY)


def test_thousands_of_grasps_per_second():
    rng = np.random.default_rng(1)
    n = 5000
    g = np.column_stack([rng.uniform(0, W, n), rng.uniform(0, H, n), rng.uniform(5, 40, n),
                         rng.uniform(4, 20, n), rng.uniform(-90, 90, n)])
    t0 = time.perf_counter()
    jaw_collision(g, BAR, 4.0, 0.05)
    owned(g, BAR, EMPTY)
    assert time.perf_counter() - t0 < 5.0  # > 1000 grasps/s with a wide margin (tens of thousands here)


# --------------------------------------------------------------------------- filter stage on a ground record
RUN = RunParams(seed=0, chunk_size=8)


def _ground():
    wallet = _rect(50, 89, 10, 49)
    clasp = _rect(66, 73, 26, 33)
    blobs = _rect(50, 54, 60, 64) | _rect(75, 79, 85, 89)
    objects = [  # (object mask, part masks)
        (BAR, [BAR]),
        (_rect(32, 35, 50, 69), None),  # a block right under jaw 1 of a grasp across the bar at x = 60
        (wallet, [clasp, wallet & ~clasp]),
        (blobs, [blobs]),
        (_rect(23, 26, 38, 41), None),  # a small object on top of the bar around x = 40
    ]

    def rec(m, j=None):
        r = {"mask": encode_mask(m), "bbox": [0.0] * 4, "area": int(m.sum()), "score": 1.0}
        if j is not None:
            r.update(part_index=j, name=f"p{j}")
        return r

    return {"id": "s0", "backend": "h", "model": None,
            "objects": [{"object_index": i, "name": f"o{i}", **rec(m),
                         "parts": [rec(p, j) for j, p in enumerate(parts if parts is not None else [m])]}
                        for i, (m, parts) in enumerate(objects)]}


def _candidates():
    def g(i, j, cx, cy, w, h, th):
        return {"object_index": i, "part_index": j, "cx": cx, "cy": cy, "w": w, "h": h, "theta": th,
                "proposal_score": 1.0}

    return {"id": "s0", "backend": "h", "model": None, "grasps": [
        g(0, 0, 30.0, 24.5, 14.0, 8.0, 90.0),  # across the bar, jaws free: positive
        g(0, 0, 60.0, 24.5, 14.0, 8.0, 90.0),  # jaw 1 (y 31.5..35.5, x 56..64) on the block: jaw_collision
        g(0, 0, 30.0, 50.0, 14.0, 8.0, 90.0),  # below the bar, misses its hull: T~ = -1, torque
        g(2, 0, 29.5, 69.5, 12.0, 8.0, 90.0),  # across the clasp (T~ = 2 / 1e-5), jaws on the body: jaw_collision
        g(3, 0, 74.5, 64.5, 20.0, 6.0, -45.0),  # between the blobs: T~ > 0 on the hull, no pixel: not_owned
        g(0, 0, 40.0, 24.5, 14.0, 8.0, 90.0),  # centre on the small object: not_owned
    ]}


def _run(config):
    ctx = ChunkContext(stage="filter", chunk=0, run=RUN, lookups={"ground": {"s0": _ground()}}, uses_seed=False)
    return list(FilterStage(config, RUN).process([_candidates()], ctx))


def test_filter_stage_negative_reasons():
    (out,) = _run(FilterConfig())
    gs = out["grasps"]
    assert [g["negative_reason"] for g in gs] == [None, "jaw_collision", "torque", "jaw_collision", "not_owned",
                                                  "not_owned"]
    assert [g["positive"] for g in gs] == [True, False, False, False, False, False]
    assert (out["n_grasps"], out["n_positive"]) == (6, 1)
    assert gs[2]["torque"] < 0 and all(g["torque"] > 0 for k, g in enumerate(gs) if k != 2)
    assert gs[3]["torque"] == 2 / 1e-5


def test_filter_stage_without_cleaning_is_the_anchors_filter():
    (out,) = _run(FilterConfig(clean=False))
    assert [g["negative_reason"] for g in out["grasps"]] == [None, None, "torque", None, None, None]
    assert out["n_positive"] == 5


def test_filter_stage_keeps_min_positive_and_keep_negatives():
    (rej,) = _run(FilterConfig(min_positive=2))
    assert isinstance(rej, Reject) and rej.reason == "no_positive_grasp"
    assert "jaw_collision 2" in rej.detail and "not_owned 2" in rej.detail and "torque 1" in rej.detail
    (out,) = _run(FilterConfig(keep_negatives=False))
    assert (out["n_grasps"], out["n_positive"]) == (1, 1) and out["grasps"][0]["negative_reason"] is None


def test_filter_params_are_range_checked():
    assert build(FilterConfig, {"jaw_thickness": 6, "max_jaw_overlap": 0.1, "clean": False}, "filter").jaw_thickness == 6.0
    for bad in ({"jaw_thickness": 0}, {"max_jaw_overlap": 1.0}, {"max_jaw_overlap": -0.1}, {"clean": "yes"}):
        with pytest.raises(ConfigError, match="filter."):
            build(FilterConfig, bad, "filter")
