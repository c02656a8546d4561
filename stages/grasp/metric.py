"""Grasp evaluation: the rectangle metric of Jacquard / GR-ConvNet and the base/new harmonic mean.

A predicted grasp succeeds iff some ground-truth rectangle has

* Jaccard index (IoU) of the two rotated rectangles ``> iou_threshold`` (0.25), and
* angle difference ``< angle_threshold`` (30 degrees), angles taken mod 180 (a parallel-jaw grasp and
  the same grasp turned by 180 degrees are the same grasp),

the rule of the Jacquard dataset and of GR-ConvNet's evaluation (DESIGN.md section 4). Both comparisons
are strict.

Conventions
-----------
A grasp is a row ``(cx, cy, w, h, theta)`` in the project convention (``schemas/README.md``): centre in
pixels (``cx`` = column, ``cy`` = row), opening width ``w`` [px] along the closing direction
``(cos theta, sin theta)`` in (x, y), jaw size ``h`` [px] across it, ``theta`` in **degrees** (positive
turns +x toward +y). The rectangle is the polygon of :func:`domain.grasp_rect.grasp_corners`; a
rectangle with ``w == 0`` or ``h == 0`` has no area and overlaps nothing (IoU 0).

Public API: :func:`rect_iou`, :func:`angle_difference`, :func:`grasp_success`, :func:`harmonic_mean`.
"""

from __future__ import annotations

import math

import numpy as np
import shapely

from domain.grasp_rect import grasp_corners

IOU_THRESHOLD = 0.25
ANGLE_THRESHOLD_DEG = 30.0

# Slack for the conservative prefilters of grasp_success: a truth row is skipped without shapely only
# when it fails by more than this, so rounding in the bounds can never drop a row shapely would accept.
_PREFILTER_SLACK = 1e-9


def _as_grasp(g, name: str) -> np.ndarray:
    """One grasp as a (5,) float64 array; ValueError when it is not numeric or not of shape (5,)."""
    try:
        a = np.asarray(g, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be numeric (cx, cy, w, h, theta_deg): {exc}") from None
    if a.shape != (5,):
        raise ValueError(f"{name} must have shape (5,) as (cx, cy, w, h, theta_deg); got {a.shape}")
    return a


def _polygons(grasps: np.ndarray) -> np.ndarray:
    """(N, 5) finite grasps -> (N,) array of shapely Polygons (corners of ``grasp_corners``)."""
    return shapely.polygons(grasp_corners(grasps))


def _iou_one_to_many(pred: np.ndarray, truth: np.ndarray) -> np.ndarray:
    """IoU of one finite (5,) grasp with each row of a finite (K, 5) array -> (K,) float64.

    Union area = area(a) + area(b) - area(a & b) (one overlay per pair instead of two); a pair with
    no union area (both degenerate) gets IoU 0.
    """
    p = _polygons(pred[None, :])[0]
    q = _polygons(truth)
    inter = shapely.area(shapely.intersection(p, q))
    union = shapely.area(p) + shapely.area(q) - inter
    out = np.zeros(len(truth), dtype=np.float64)
    ok = union > 0
    out[ok] = inter[ok] / union[ok]
    return out


def rect_iou(a, b) -> float:
    """Intersection over union of two grasp rectangles.

    Parameters
    ----------
    a, b : array-like, shape (5,)
        Grasps ``(cx, cy, w, h, theta_deg)`` (pixels, degrees; module doc). Must be finite.

    Returns
    -------
    float
        ``area(A & B) / area(A | B)`` in [0, 1], areas in square pixels, of the rotated rectangles
        with the corners of :func:`domain.grasp_rect.grasp_corners`. 0 when neither has area.
        Symmetric; unchanged by ``theta += 180``.

    Raises
    ------
    ValueError
        Either argument not numeric, not of shape (5,), or not finite.
    """
    a = _as_grasp(a, "a")
    b = _as_grasp(b, "b")
    if not (np.isfinite(a).all() and np.isfinite(b).all()):
        raise ValueError("rect_iou needs finite grasps (found NaN or inf)")
    return float(_iou_one_to_many(a, b[None, :])[0])


def angle_difference(a_deg, b_deg):
    """Difference of two grasp angles mod 180, in degrees.

    Parameters
    ----------
    a_deg, b_deg : float or array-like (broadcastable)
        Angles in degrees (any range).

    Returns
    -------
    float or np.ndarray
        ``min(d, 180 - d)`` with ``d = |a - b| mod 180``: in [0, 90]. A float for scalar inputs, else
        an array of the broadcast shape. E.g. ``angle_difference(89, -89) == 2``,
        ``angle_difference(0, 180) == 0``. NaN in, NaN out.
    """
    d = np.mod(np.abs(np.asarray(a_deg, dtype=np.float64) - np.asarray(b_deg, dtype=np.float64)), 180.0)
    d = np.minimum(d, 180.0 - d)
    return float(d) if d.ndim == 0 else d


def grasp_success(pred, truth, iou_threshold: float = IOU_THRESHOLD,
                  angle_threshold: float = ANGLE_THRESHOLD_DEG) -> bool:
    """Whether a predicted grasp matches any ground-truth grasp (Jacquard / GR-ConvNet rule).

    Parameters
    ----------
    pred : array-like, shape (5,)
        The predicted grasp ``(cx, cy, w, h, theta_deg)`` (pixels, degrees; module doc).
    truth : array-like, shape (M, 5)
        Ground-truth grasps in the same convention and frame. ``M`` may be 0. Must be finite.
    iou_threshold : float
        A match needs IoU strictly greater than this (default 0.25).
    angle_threshold : float
        A match needs an angle difference mod 180 strictly below this, in degrees (default 30).

    Returns
    -------
    bool
        True iff some truth row has ``rect_iou(pred, row) > iou_threshold`` and
        ``angle_difference(pred[4], row[4]) < angle_threshold``. False for an empty ``truth`` and
        False (not an error) when ``pred`` contains NaN or inf: a network that outputs garbage has
        simply failed that grasp.

    Raises
    ------
    ValueError
        ``pred`` not of shape (5,), ``truth`` not of shape (M, 5), either not numeric, ``truth`` not
        finite, ``iou_threshold`` negative or NaN, or ``angle_threshold`` NaN.

    Notes
    -----
    Cost: the angle test and two exact bounds discard most truth rows before any polygon overlay, so
    shapely only sees plausible rows (all at once, vectorised). A row is skipped without shapely only
    if it certainly fails: rectangles whose centres are farther apart than the sum of their
    half-diagonals are disjoint (IoU 0), and ``IoU <= min(area) / max(area)`` since the intersection
    is at most the smaller and the union at least the larger rectangle. Both are applied with a
    1e-9 slack so the result equals the unfiltered rule.
    """
    p = _as_grasp(pred, "pred")
    try:
        t = np.asarray(truth, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"truth must be numeric, shape (M, 5): {exc}") from None
    if t.ndim != 2 or t.shape[1] != 5:
        raise ValueError(f"truth must have shape (M, 5) as (cx, cy, w, h, theta_deg); got {t.shape}")
    if not np.isfinite(t).all():
        raise ValueError("truth must be finite (found NaN or inf)")
    if not iou_threshold >= 0 or math.isnan(angle_threshold):
        raise ValueError(f"iou_threshold must be >= 0 and angle_threshold not NaN; got {iou_threshold}, "
                         f"{angle_threshold}")
    if not np.isfinite(p).all() or len(t) == 0:
        return False

    # 1. angle (the rule itself, not a bound)
    keep = angle_difference(p[4], t[:, 4]) < angle_threshold
    # 2. disjoint: centre distance beyond the sum of half-diagonals
    pw, ph = abs(p[2]), abs(p[3])
    tw, th = np.abs(t[:, 2]), np.abs(t[:, 3])
    reach = 0.5 * (math.hypot(pw, ph) + np.hypot(tw, th))
    dist = np.hypot(t[:, 0] - p[0], t[:, 1] - p[1])
    keep &= dist <= reach * (1.0 + _PREFILTER_SLACK) + _PREFILTER_SLACK
    # 3. area ratio bound on the IoU
    pa, ta = pw * ph, tw * th
    big = np.maximum(pa, ta)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(big > 0, np.minimum(pa, ta) / big, 0.0)
    keep &= ratio > iou_threshold - _PREFILTER_SLACK
    if not keep.any():
        return False
    return bool((_iou_one_to_many(p, t[keep]) > iou_threshold).any())


def harmonic_mean(a: float, b: float) -> float:
    """Harmonic mean ``H = 2ab / (a + b)`` of two non-negative scores (the base/new ``H`` figure).

    Parameters
    ----------
    a, b : float
        Scores on the same scale (success rates in [0, 1], or percentages), e.g. base and new accuracy.

    Returns
    -------
    float
        ``2ab / (a + b)``, and 0 when either is 0 (so also for ``a = b = 0``).

    Raises
    ------
    ValueError
        ``a`` or ``b`` negative, NaN or infinite.
    """
    a, b = float(a), float(b)
    if not (math.isfinite(a) and math.isfinite(b)) or a < 0 or b < 0:
        raise ValueError(f"harmonic_mean needs finite non-negative scores; got {a}, {b}")
    if a == 0.0 or b == 0.0:
        return 0.0
    return 2.0 * a * b / (a + b)
