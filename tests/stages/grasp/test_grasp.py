import numpy as np
import pytest

from stages.grasp.antipodal import AntipodalParams, principal_axes, propose


def _bar():
    m = np.zeros((416, 416), bool)
    m[100:120, 50:250] = True  # 20 rows x 200 columns
    return m


def test_candidates_close_across_a_horizontal_bar():
    p = AntipodalParams(per_part=6, angle_jitter=0.0)
    g, s = propose(_bar(), p, np.random.default_rng(0))
    assert g.shape == (6, 5) and s.shape == (6,)
    cx, cy, w, h, th = g.T
    # across the bar: theta = +-90 (normalised to [-90, 90)), centred on the bar's mid row 109.5
    assert np.allclose(th, -90.0)
    assert np.allclose(cy, 109.5)
    # the slice spans rows 100..119: extent 20 px -> w = 20 * 1.2 + 2 = 26, h = 0.5 * 26 = 13
    assert np.allclose(w, 26.0) and np.allclose(h, 13.0)
    # stratified along the central 76% of the bar's length (columns 50 + 0.12 * 199 .. 249 - 0.12 * 199)
    assert (cx >= 50 + 0.12 * 199 - 1e-9).all() and (cx <= 249 - 0.12 * 199 + 1e-9).all()
    assert len(np.unique(np.floor((cx - 73.88) / (151.24 / 6)))) == 6  # one per stratum
    assert np.allclose(s, 1.0)


def test_candidates_on_the_bar_are_positive_under_the_torque_surrogate():
    from stages.filter import torque_surrogate

    g, _ = propose(_bar(), AntipodalParams(angle_jitter=0.0), np.random.default_rng(1))
    t = torque_surrogate(_bar(), g)
    # vertical closing through both long edges at right angles: q = 2; R = |cx - 149.5| (hull centroid x)
    assert np.allclose(t, 2.0 / (np.abs(g[:, 0] - 149.5) + 1e-5), rtol=1e-9)


def test_principal_axes_sign_convention_and_ratio():
    pts = np.array([[x, y] for x in range(30) for y in range(3)], float)
    mean, u, v, ratio = principal_axes(pts)
    assert np.allclose(u, [1, 0]) and np.allclose(v, [0, 1])
    assert ratio == pytest.approx(np.sqrt(np.var(np.arange(30)) / np.var(np.arange(3))), rel=1e-9)


def test_round_parts_get_both_directions_and_tiny_parts_none():
    disc = np.hypot(*np.mgrid[-20:21, -20:21]) <= 15
    g, _ = propose(disc, AntipodalParams(per_part=6, angle_jitter=0.0), np.random.default_rng(0))
    assert len(g) == 6
    assert len(np.unique(np.round(g[:, 4]))) == 2  # two orthogonal closing directions
    tiny = np.zeros((5, 5), bool)
    tiny[2, 2] = True
    assert propose(tiny, AntipodalParams(), np.random.default_rng(0))[0].shape == (0, 5)


def test_too_wide_parts_are_skipped():
    g, _ = propose(_bar(), AntipodalParams(max_opening=10.0), np.random.default_rng(0))
    assert len(g) == 0


def test_params_validated():
    with pytest.raises(ValueError, match="per_part"):
        AntipodalParams(per_part=0)


@pytest.mark.parametrize("size", [0, 1, (1 << 20) - 1, 1 << 20, (1 << 20) + 1, 3 << 20])
def test_file_digest_is_the_sha256_of_the_bytes(tmp_path, size):
    import hashlib

    from stages.grasp import file_digest

    p = tmp_path / f"w{size}.safetensors"
    p.write_bytes(np.random.default_rng(size).integers(0, 256, size, dtype=np.uint8).tobytes())
    assert file_digest(p) == hashlib.sha256(p.read_bytes()).hexdigest()  # read in 1 MiB blocks, same digest
