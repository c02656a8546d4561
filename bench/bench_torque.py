"""Benchmark: vectorised torque surrogate vs the per-grasp shapely reference.

Usage (from the repository root)::

    OMP_NUM_THREADS=1 python bench/bench_torque.py [--grasps N] [--repeat K] [--seed S] [--parts G]

Builds a few realistic 416 x 416 object masks (ellipses, rotated rectangles,
irregular blobs), draws ``N`` grasps around each (through-centroid grasps,
random grasps around the object, narrow jaws that stay inside, misses), checks
that both implementations agree (max abs / max rel difference, and the
positive-label agreement), and prints grasps/s of each and the speed-up ratio
measured side by side in the same run.  Both timings are of the full call
``f(mask, grasps)`` (each computes its own hull); the hull computation of the
vectorised path (row extremes, shapely hull, per-edge arrays; the per-hull
tables of the large-N kernel are built on first use and not included) is also
timed on its own.  Timings are the best of ``K`` repeats for the vectorised
path; the reference loop runs once per mask (it is slow) unless
``--ref-repeat`` says otherwise.

Two small-batch sections follow.  ``--batch B``: calls of ``B`` grasps on the
large masks above.  ``--parts G`` (the pipeline's regime): small part masks of
200-3000 pixels in a 416 x 416 frame (a rotated 10 x 120 bar, a 40 px disc, a
25 x 60 rounded rectangle, a thin pin, an ellipse, a blob, an L touching the
border), each scored in ``--part-calls`` calls of ``G`` grasps (mostly across
the part, antipodal with jitter; some random), every call checked bit for bit
against the reference; it prints per-call microseconds, grasps/s and the ratio
of both implementations, measured side by side.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

import cv2  # noqa: E402

from domain.grasp_rect import closing_segments  # noqa: E402
from stages.filter.torque import torque_surrogate, torque_surrogate_reference  # noqa: E402
from stages.filter.torque.hull import hull_of_mask  # noqa: E402
from stages.filter.torque.kernels import torque_hull  # noqa: E402

SIZE = 416


def make_masks(rng: np.random.Generator) -> list[tuple[str, np.ndarray]]:
    """A few 416 x 416 bool masks of different shapes."""
    masks = []
    m = np.zeros((SIZE, SIZE), np.uint8)
    cv2.ellipse(m, (208, 200), (120, 70), 25.0, 0, 360, 1, -1)
    masks.append(("ellipse-large", m.astype(bool)))
    m = np.zeros((SIZE, SIZE), np.uint8)
    cv2.ellipse(m, (150, 260), (35, 22), -40.0, 0, 360, 1, -1)
    masks.append(("ellipse-small", m.astype(bool)))
    for name, (c, size, ang) in {
        "rot-rect-long": ((210, 210), (260, 40), 33.0),
        "rot-rect-box": ((190, 230), (110, 80), -12.5),
    }.items():
        m = np.zeros((SIZE, SIZE), np.uint8)
        box = cv2.boxPoints((c, size, ang)).astype(np.int32)
        cv2.fillPoly(m, [box], 1)
        masks.append((name, m.astype(bool)))
    for k in range(2):  # irregular blobs: random star polygons plus a handle
        m = np.zeros((SIZE, SIZE), np.uint8)
        c = rng.uniform(150, 266, 2)
        ang = np.sort(rng.uniform(0, 2 * np.pi, 14))
        rad = rng.uniform(30, 110, ang.size)
        pts = np.stack([c[0] + rad * np.cos(ang), c[1] + rad * np.sin(ang)], 1).astype(np.int32)
        cv2.fillPoly(m, [pts], 1)
        cv2.circle(m, (int(c[0] + 90), int(c[1] - 60)), 25, 1, -1)
        masks.append((f"irregular-{k}", m.astype(bool)))
    return masks


def make_grasps(mask: np.ndarray, n: int, rng: np.random.Generator) -> np.ndarray:
    """n grasps (cx, cy, w, h, theta_deg) around a mask: a mix of kinds."""
    ys, xs = np.nonzero(mask)
    cx, cy = xs.mean(), ys.mean()
    ext = float(max(xs.max() - xs.min(), ys.max() - ys.min()))
    k = rng.integers(0, 4, n)
    g = np.empty((n, 5))
    g[:, 3] = rng.uniform(5, 40, n)
    g[:, 4] = rng.uniform(-180, 180, n)
    # 0: through the centroid, wide enough to span
    g[:, 0] = cx + rng.normal(0, 0.5, n)
    g[:, 1] = cy + rng.normal(0, 0.5, n)
    g[:, 2] = rng.uniform(0.6, 1.6, n) * ext
    # 1: random centre on the object, random width
    sel = k == 1
    i = rng.integers(0, xs.size, sel.sum())
    g[sel, 0] = xs[i] + rng.uniform(-0.5, 0.5, sel.sum())
    g[sel, 1] = ys[i] + rng.uniform(-0.5, 0.5, sel.sum())
    g[sel, 2] = rng.uniform(5, 1.5 * ext, sel.sum())
    # 2: narrow jaws (mostly inside the object)
    sel = k == 2
    i = rng.integers(0, xs.size, sel.sum())
    g[sel, 0] = xs[i]
    g[sel, 1] = ys[i]
    g[sel, 2] = rng.uniform(1, 15, sel.sum())
    # 3: anywhere near the object, many misses
    sel = k == 3
    g[sel, 0] = cx + rng.normal(0, ext, sel.sum())
    g[sel, 1] = cy + rng.normal(0, ext, sel.sum())
    g[sel, 2] = rng.uniform(5, ext, sel.sum())
    return g


def make_parts(rng: np.random.Generator) -> list[tuple[str, np.ndarray]]:
    """Small part masks (200-3000 pixels) inside a 416 x 416 frame, as the pipeline scores them."""
    parts = []

    def frame():
        return np.zeros((SIZE, SIZE), np.uint8)

    m = frame()
    cv2.fillPoly(m, [cv2.boxPoints(((150.0, 220.0), (120.0, 10.0), 28.0)).astype(np.int32)], 1)
    parts.append(("bar-10x120", m.astype(bool)))
    m = frame()
    cv2.circle(m, (300, 120), 20, 1, -1)
    parts.append(("disc-40", m.astype(bool)))
    m = frame()  # 25 x 60 rectangle with corners rounded (radius 6), rotated by 35 degrees
    r = 6
    cv2.rectangle(m, (60 + r, 300), (84 - r, 359), 1, -1)
    cv2.rectangle(m, (60, 300 + r), (84, 359 - r), 1, -1)
    for cx, cy in ((60 + r, 300 + r), (84 - r, 300 + r), (60 + r, 359 - r), (84 - r, 359 - r)):
        cv2.circle(m, (cx, cy), r, 1, -1)
    rot = cv2.getRotationMatrix2D((72.0, 330.0), -35.0, 1.0)
    m = cv2.warpAffine(m, rot, (SIZE, SIZE), flags=cv2.INTER_NEAREST)
    parts.append(("rrect-25x60", m.astype(bool)))
    m = frame()
    cv2.ellipse(m, (230, 330), (30, 14), 62.0, 0, 360, 1, -1)
    parts.append(("ellipse-60x28", m.astype(bool)))
    m = frame()
    cv2.fillPoly(m, [cv2.boxPoints(((380.0, 60.0), (40.0, 6.0), -70.0)).astype(np.int32)], 1)
    parts.append(("pin-6x40", m.astype(bool)))
    m = frame()
    ang = np.sort(rng.uniform(0, 2 * np.pi, 9))
    rad = rng.uniform(14, 32, ang.size)
    pts = np.stack([210 + rad * np.cos(ang), 200 + rad * np.sin(ang)], 1).astype(np.int32)
    cv2.fillPoly(m, [pts], 1)
    parts.append(("blob", m.astype(bool)))
    m = frame()  # an L touching the left border
    cv2.rectangle(m, (0, 20), (30, 44), 1, -1)
    cv2.rectangle(m, (0, 20), (10, 90), 1, -1)
    parts.append(("L-border", m.astype(bool)))
    return parts


def part_grasps(mask: np.ndarray, n: int, rng: np.random.Generator) -> np.ndarray:
    """n grasps on a part: ~80% across it (centre near the main axis with ~1 px jitter, closing
    direction across the part +- 8 deg, opening 1.1-1.8 x the part's thickness), ~20% random."""
    ys, xs = np.nonzero(mask)
    pts = np.stack([xs, ys], 1).astype(float)
    c = pts.mean(0)
    evec = np.linalg.eigh(np.cov((pts - c).T))[1]
    major, minor = evec[:, 1], evec[:, 0]
    thick = float(np.ptp((pts - c) @ minor)) + 1.0
    length = float(np.ptp((pts - c) @ major)) + 1.0
    across = np.degrees(np.arctan2(minor[1], minor[0]))
    g = np.empty((n, 5))
    t = rng.uniform(-0.4, 0.4, n) * length
    g[:, 0] = c[0] + t * major[0] + rng.normal(0, 1.0, n)
    g[:, 1] = c[1] + t * major[1] + rng.normal(0, 1.0, n)
    g[:, 2] = thick * rng.uniform(1.1, 1.8, n)
    g[:, 3] = rng.uniform(5, 20, n)
    g[:, 4] = across + rng.normal(0, 8, n) + rng.choice([0.0, 180.0], n)
    k = rng.random(n) < 0.2
    i = rng.integers(0, xs.size, int(k.sum()))
    g[k, 0] = xs[i] + rng.uniform(-1, 1, i.size)
    g[k, 1] = ys[i] + rng.uniform(-1, 1, i.size)
    g[k, 2] = rng.uniform(3, 1.3 * length, i.size)
    g[k, 4] = rng.uniform(-180, 180, i.size)
    return g


def best_time(fn, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--grasps", type=int, default=3000, help="grasps per mask (default 3000)")
    ap.add_argument("--repeat", type=int, default=5, help="repeats of the vectorised timing (best of)")
    ap.add_argument("--ref-repeat", type=int, default=1, help="repeats of the reference timing (best of)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--per-grasp-sample", type=int, default=60,
                    help="grasps per mask timed as one call each (hull recomputed per grasp, as a per-grasp "
                         "function T(mask, grasp) does); 0 skips")
    ap.add_argument("--batch", type=int, default=6,
                    help="also time both in calls of this many grasps on the large masks; 0 skips")
    ap.add_argument("--parts", type=int, default=6,
                    help="also time both on small part masks in calls of this many grasps (the pipeline scores "
                         "~6 per part); 0 skips")
    ap.add_argument("--part-calls", type=int, default=20, help="calls (grasp sets) per part mask")
    args = ap.parse_args(argv)

    rng = np.random.default_rng(args.seed)
    masks = make_masks(rng)
    print(f"torque surrogate benchmark: {len(masks)} masks {SIZE}x{SIZE}, {args.grasps} grasps each, "
          f"OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS', 'unset')}")
    hdr = (f"{'mask':16s} {'pix':>6s} {'E':>4s} {'hull ms':>8s} {'ref g/s':>10s} {'vec g/s':>11s} "
           f"{'ratio':>7s} {'max abs':>9s} {'max rel':>9s} {'pos':>5s} {'fallbk':>6s}")
    print(hdr)
    tot_ref = tot_vec = 0.0
    tot_n = 0
    pg_t = pg_n = 0.0
    b_ref = b_vec = 0.0
    b_n = 0
    worst_abs = worst_rel = 0.0
    label_mismatch = 0
    for name, mask in masks:
        g = make_grasps(mask, args.grasps, rng)
        # hull (vectorised path: row extremes + shapely hull + per-mask tables)
        t_hull = best_time(lambda: hull_of_mask(mask), args.repeat)
        hull = hull_of_mask(mask)
        p1, p2 = closing_segments(g)
        amb = torque_hull(hull, p1, p2, exact=False)[1]
        # side by side, same run
        t_ref = best_time(lambda: torque_surrogate_reference(mask, g), args.ref_repeat)
        t_vec = best_time(lambda: torque_surrogate(mask, g), args.repeat)
        ref = torque_surrogate_reference(mask, g)
        vec = torque_surrogate(mask, g)
        d = np.abs(ref - vec)
        rel = d / np.maximum(np.abs(ref), 1e-300)
        rel[d == 0] = 0.0
        worst_abs = max(worst_abs, float(d.max()))
        worst_rel = max(worst_rel, float(rel.max()))
        label_mismatch += int(np.count_nonzero((ref > 0) != (vec > 0)))
        if args.per_grasp_sample:
            sample = g[: args.per_grasp_sample]
            t0 = time.perf_counter()
            for row in sample:
                torque_surrogate_reference(mask, row[None, :])
            pg_t += time.perf_counter() - t0
            pg_n += len(sample)
        if args.batch:
            calls = [g[i : i + args.batch] for i in range(0, min(len(g), 50 * args.batch), args.batch)]
            b_ref += best_time(lambda: [torque_surrogate_reference(mask, c) for c in calls], args.ref_repeat)
            b_vec += best_time(lambda: [torque_surrogate(mask, c) for c in calls], args.repeat)
            b_n += sum(len(c) for c in calls)
        n = g.shape[0]
        tot_ref += t_ref
        tot_vec += t_vec
        tot_n += n
        print(f"{name:16s} {int(mask.sum()):6d} {hull.n_edges:4d} {t_hull * 1e3:8.3f} {n / t_ref:10.0f} "
              f"{n / t_vec:11.0f} {t_ref / t_vec:7.1f} {d.max():9.2e} {rel.max():9.2e} "
              f"{(ref > 0).mean():5.2f} {int(amb.sum()):6d}")
    print(f"{'ALL':16s} {'':6s} {'':4s} {'':8s} {tot_n / tot_ref:10.0f} {tot_n / tot_vec:11.0f} "
          f"{tot_ref / tot_vec:7.1f} {worst_abs:9.2e} {worst_rel:9.2e}")
    print(f"reference: {tot_n / tot_ref:,.0f} grasps/s   vectorised: {tot_n / tot_vec:,.0f} grasps/s   "
          f"speed-up: {tot_ref / tot_vec:.1f}x")
    if pg_n:
        print(f"per-grasp calls (hull recomputed each time): {pg_n / pg_t:,.0f} grasps/s   "
              f"vectorised speed-up over them: {(pg_t / pg_n) / (tot_vec / tot_n):.0f}x")
    if b_n:
        print(f"calls of {args.batch} grasps: reference {b_n / b_ref:,.0f} grasps/s   vectorised {b_n / b_vec:,.0f} "
              f"grasps/s   speed-up {b_ref / b_vec:.1f}x")
    print(
        f"max abs diff {worst_abs:.3e}   max rel diff {worst_rel:.3e}   "
        f"positive-label mismatches {label_mismatch}"
    )
    ok = worst_rel <= 1e-6 or worst_abs <= 1e-6
    if args.parts:
        ok &= bench_parts(args, rng)
    if not ok:
        print("MISMATCH: implementations disagree beyond 1e-6")
    return 0 if ok else 1


def bench_parts(args, rng: np.random.Generator) -> bool:
    """The small-part section: per-call time of both implementations on part masks."""
    parts = make_parts(rng)
    n, k = args.parts, args.part_calls
    print(f"\nsmall parts: {len(parts)} part masks {SIZE}x{SIZE}, {k} calls of {n} grasps each")
    print(f"{'part':16s} {'pix':>6s} {'E':>4s} {'ref us/call':>12s} {'vec us/call':>12s} {'ratio':>7s} "
          f"{'pos':>5s} {'identical':>9s}")
    t_ref = t_vec = 0.0
    calls = 0
    identical = True
    for name, mask in parts:
        sets = [part_grasps(mask, n, rng) for _ in range(k)]
        same = all(
            np.array_equal(torque_surrogate(mask, g), torque_surrogate_reference(mask, g)) for g in sets
        )
        identical &= same
        tr = best_time(lambda: [torque_surrogate_reference(mask, g) for g in sets], args.ref_repeat)
        tv = best_time(lambda: [torque_surrogate(mask, g) for g in sets], args.repeat)
        pos = float(np.mean([(torque_surrogate(mask, g) > 0).mean() for g in sets]))
        t_ref += tr
        t_vec += tv
        calls += k
        print(f"{name:16s} {int(mask.sum()):6d} {hull_of_mask(mask).n_edges:4d} {tr / k * 1e6:12.1f} "
              f"{tv / k * 1e6:12.1f} {tr / tv:7.1f} {pos:5.2f} {str(same):>9s}")
    print(f"parts, calls of {n} grasps: reference {t_ref / calls * 1e6:,.0f} us/call "
          f"({calls * n / t_ref:,.0f} grasps/s)   vectorised {t_vec / calls * 1e6:,.0f} us/call "
          f"({calls * n / t_vec:,.0f} grasps/s)   speed-up {t_ref / t_vec:.1f}x   bit-identical: {identical}")
    if not identical:
        print("MISMATCH: implementations differ on the part masks")
    return identical


if __name__ == "__main__":
    raise SystemExit(main())
