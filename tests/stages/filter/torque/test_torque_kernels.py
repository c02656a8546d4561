"""The numpy kernels (stages/filter/torque/kernels.py): the dense kernel on small batches and the
O(N log E) kernel on large ones equal the reference bit for bit, on part-sized masks with
realistic, random and degenerate grasps; segments inside the inner polygon take the early exit."""

from __future__ import annotations

import numpy as np

from domain.grasp_rect import closing_segments
from stages.filter.torque import torque_surrogate, torque_surrogate_reference
from stages.filter.torque.hull import hull_of_mask
from stages.filter.torque.kernels import DENSE_WORK, hull_block, hull_block_dense, torque_hull

from torque_cases import DIAMOND, RECT, degenerate_grasps, disc_mask, part_grasps, part_masks, random_grasps


def test_small_batches_take_the_dense_kernel_and_equal_the_reference_bit_for_bit():
    rng = np.random.default_rng(17)
    calls = 0
    for m in part_masks():
        h = hull_of_mask(m)
        for n in (1, 2, 6, 6, 6, 20):
            assert n * h.n_edges <= DENSE_WORK  # the dense kernel's regime
            for g in (part_grasps(rng, m, n), random_grasps(rng, m, n), degenerate_grasps(rng, h, n)):
                assert np.array_equal(torque_surrogate(m, g), torque_surrogate_reference(m, g))
                calls += 1
    assert calls > 100


def test_both_kernels_equal_the_reference_on_small_and_large_batches():
    rng = np.random.default_rng(18)
    for m in part_masks()[:4] + [RECT, DIAMOND]:
        h = hull_of_mask(m)
        g = np.vstack([random_grasps(rng, m, 150), degenerate_grasps(rng, h, 100)])
        ref = torque_surrogate_reference(m, g)
        p1, p2 = closing_segments(g)
        for kernel in (hull_block, hull_block_dense):
            for sl in (slice(0, 3), slice(0, 40), slice(None)):
                got = torque_hull(hull_of_mask(m), p1[sl], p2[sl], kernel=kernel)[0]
                assert np.array_equal(got, ref[sl])


def test_segments_inside_the_inner_polygon_take_the_early_exit():
    m = disc_mask(200, 200, 80)
    rng = np.random.default_rng(19)
    n = 500
    r = rng.uniform(0, 60, n)
    a = rng.uniform(0, 2 * np.pi, n)
    g = np.column_stack([200 + r * np.cos(a), 200 + r * np.sin(a), rng.uniform(0, 30, n), np.full(n, 5.0),
                         rng.uniform(-180, 180, n)])
    h = hull_of_mask(m)
    p1, p2 = closing_segments(g)
    far = h.far_inside(p1[:, 0], p1[:, 1]) & h.far_inside(p2[:, 0], p2[:, 1])
    assert far.mean() > 0.9
    q, _, amb = hull_block(h, p1, p2)
    assert np.all(q[far] == -1.0) and not amb[far].any()
    assert np.array_equal(torque_surrogate(m, g), torque_surrogate_reference(m, g))
