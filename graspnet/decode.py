"""Grasp maps <-> rectangles: the one encoder that draws training targets and the one decoder.

Maps are (N, N) float32 arrays in the net's input frame (:mod:`graspnet.geometry` maps rectangles
between that frame and the image):

- ``q``: 1 inside the central region of every target grasp (``region`` of its opening along the closing
  direction, its full jaw size h across it), 0 elsewhere;
- ``cos``, ``sin``: cos(2t), sin(2t) of the grasp angle t (radians, this project's convention: +x toward
  +y), 0 outside the grasps;
- ``width``: the opening w in map pixels divided by ``width_scale``, 0 outside the grasps.

Decoding a pixel: angle ``t = atan2(sin, cos) / 2`` (times ``angle_sign``, -1 for weights whose angles
take y up), opening ``w = width * width_scale`` — the same scale that encoded it (upstream GR-ConvNet code
encodes with ``w / (size / 2)`` and decodes with ``x 150``, which agree only at 300 px; here the scale is
one number stored with the weights) — and jaw size ``h = jaw_ratio * w``.
"""

from __future__ import annotations

import math

import cv2
import numpy as np
from scipy import ndimage

from domain.grasp_rect import grasp_corners


def draw_grasp_maps(rects: np.ndarray, size: int, width_scale: float, region: float = 1.0 / 3.0):
    """Training targets ``(q, cos, sin, width)``, each (size, size) float32, from (M, 5) rectangles in
    map pixels. Later rectangles overwrite earlier ones where their regions overlap."""
    q = np.zeros((size, size), np.float32)
    cos2 = np.zeros_like(q)
    sin2 = np.zeros_like(q)
    width = np.zeros_like(q)
    rects = np.asarray(rects, np.float64).reshape(-1, 5)
    if len(rects) == 0:
        return q, cos2, sin2, width
    core = rects.copy()
    core[:, 2] = np.maximum(rects[:, 2] * region, 1.0)
    corners = grasp_corners(core)
    buf = np.zeros((size, size), np.uint8)
    for r, c in zip(rects, corners):
        buf[:] = 0
        cv2.fillConvexPoly(buf, np.round(c * 16).astype(np.int32), 1, lineType=cv2.LINE_8, shift=4)
        sel = buf.astype(bool)
        if not sel.any():  # smaller than a pixel: mark the centre pixel
            x, y = int(round(r[0])), int(round(r[1]))
            if not (0 <= x < size and 0 <= y < size):
                continue
            sel[y, x] = True
        t = math.radians(r[4])
        q[sel] = 1.0
        cos2[sel] = math.cos(2 * t)
        sin2[sel] = math.sin(2 * t)
        width[sel] = r[2] / width_scale
    return q, cos2, sin2, width


def gaussian_radius(sigma: float) -> int:
    """The half-width of scipy's Gaussian filter of ``sigma`` (its default truncation at 4 sigma)."""
    return int(4.0 * sigma + 0.5) if sigma > 0 else 0


def decode_margin(sigma_q: float = 1.0, min_distance: int = 2, average_sigma: float = 0.0) -> int:
    """How far from the mask :func:`decode_maps` reads the maps: its picks are mask pixels, the peak test
    reads the smoothed quality ``min_distance`` around them, the smoothing ``gaussian_radius(sigma_q)``
    further, the averages ``gaussian_radius(average_sigma)`` around the picks. Decoding the maps of a
    window that holds the mask's box widened by this margin (or reaches the map's edge) gives the same
    grasps, shifted, as decoding the whole maps (:func:`mask_window`)."""
    return max(min_distance + gaussian_radius(sigma_q), gaussian_radius(average_sigma) if average_sigma > 0 else 0)


def mask_window(mask: np.ndarray, margin: int, step: int = 1) -> tuple[tuple[int, int], tuple[int, int]] | None:
    """``((r0, r1), (c0, c1))``: the mask's box widened by ``margin`` pixels, inside the map, each side
    then grown to a multiple of ``step`` pixels (or the map's side) and moved back inside the map where it
    overhangs (fewer distinct window shapes: each new shape costs a convolution its set-up); None for an
    empty mask."""
    rows, cols = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))
    if not len(rows):
        return None

    def span(lo: int, hi: int, n: int) -> tuple[int, int]:
        lo, hi = max(0, lo - margin), min(n, hi + 1 + margin)
        size = min(n, -(-(hi - lo) // step) * step)
        lo = min(lo, n - size)
        return lo, lo + size

    h, w = mask.shape
    return span(int(rows[0]), int(rows[-1]), h), span(int(cols[0]), int(cols[-1]), w)


def weighted_averages(weight: np.ndarray, maps, ys: np.ndarray, xs: np.ndarray, sigma: float):
    """At each point ``(ys[i], xs[i])``, the ``weight``-weighted Gaussian average (``sigma`` px, cut at
    :func:`gaussian_radius`, the edge pixel repeated beyond the map) of each of ``maps``: ``G(weight * m) /
    G(weight)``, in float64, at the points only (rather than filtering whole maps)."""
    r = gaussian_radius(sigma)
    t = np.arange(-r, r + 1)
    k = np.exp(-0.5 * (t / sigma) ** 2)
    k /= k.sum()
    h, w = weight.shape
    rows = np.clip(ys[:, None] + t, 0, h - 1)[:, :, None]
    cols = np.clip(xs[:, None] + t, 0, w - 1)[:, None, :]
    kw = (k[:, None] * k[None, :]) * weight[rows, cols].astype(np.float64)  # (K, 2r + 1, 2r + 1)
    norm = kw.sum(axis=(1, 2)) + 1e-12
    return tuple((kw * m[rows, cols]).sum(axis=(1, 2)) / norm for m in maps)


def decode_maps(q: np.ndarray, cos2: np.ndarray, sin2: np.ndarray, width: np.ndarray, width_scale: float, *,
                jaw_ratio: float = 0.5, angle_sign: int = 1, mask: np.ndarray | None = None, k: int = 1,
                min_distance: int = 2, threshold: float | None = None, sigma_q: float = 1.0,
                average_sigma: float = 0.0):
    """The ``k`` best grasps of a set of maps: (K, 5) rectangles (cx, cy, w, h, theta_deg) in map pixels
    and (K,) qualities, best first (K <= k).

    ``q`` is smoothed with a Gaussian of ``sigma_q`` px (0: none). Grasps are picked inside ``mask`` (the
    target; None = everywhere), where ``q >= threshold`` when given, best quality first, each at least
    ``min_distance`` px (in x or y) from those picked before: first among the local maxima of the quality
    (in a window of ``2 * min_distance + 1`` px, flat ground excluded), then, when there are fewer than
    ``k`` of them, among the remaining pixels (non-maximum suppression), so a long part yields several
    grasps along it and a non-empty mask always at least one; the picks are returned best first. With ``average_sigma`` > 0 the angle and width at a pick are the
    quality-weighted Gaussian averages (that sigma, px) of cos, sin and width around it, which steadies
    them where neighbouring pixels disagree."""
    q = np.asarray(q, np.float32)
    qs = ndimage.gaussian_filter(q, sigma_q, mode="nearest") if sigma_q > 0 else q
    allowed = np.ones(q.shape, bool) if mask is None else np.asarray(mask, bool)
    if threshold is not None:
        allowed = allowed & (qs >= threshold)
    window = 2 * min_distance + 1
    peaks = ((qs == ndimage.maximum_filter(qs, size=window, mode="nearest"))
             & (qs > ndimage.minimum_filter(qs, size=window, mode="nearest")) & allowed)  # not flat ground
    ys, xs = [], []
    for pool in (peaks, allowed):
        free = np.where(pool, qs, -np.inf)
        for y, x in zip(ys, xs):  # suppress around the picks so far
            free[max(0, y - min_distance):y + min_distance + 1, max(0, x - min_distance):x + min_distance + 1] = -np.inf
        while len(ys) < k:
            i = int(np.argmax(free))  # first in raster order among ties
            y, x = divmod(i, free.shape[1])
            if not np.isfinite(free[y, x]):
                break
            ys.append(y)
            xs.append(x)
            free[max(0, y - min_distance):y + min_distance + 1, max(0, x - min_distance):x + min_distance + 1] = -np.inf
    if not ys:
        return np.zeros((0, 5)), np.zeros((0,), np.float32)
    ys, xs = np.array(ys), np.array(xs)
    order = np.argsort(-qs[ys, xs], kind="stable")  # best first
    ys, xs = ys[order], xs[order]
    if average_sigma > 0:
        c, s, wd = weighted_averages(np.clip(q, 0.0, None), (cos2, sin2, width), ys, xs, average_sigma)
    else:
        c, s, wd = cos2[ys, xs], sin2[ys, xs], width[ys, xs]
    t = 0.5 * np.arctan2(s, c) * angle_sign
    w = np.maximum(np.asarray(wd, np.float64) * width_scale, 0.0)
    theta = (np.degrees(t) + 90.0) % 180.0 - 90.0
    rects = np.stack([xs.astype(np.float64), ys.astype(np.float64), w, jaw_ratio * w, theta], axis=1)
    return rects, qs[ys, xs].astype(np.float32)
