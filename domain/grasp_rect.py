"""Grasp-rectangle geometry: closing segments and corner points of grasps ``(cx, cy, w, h, theta)``.

The grasp -> points conversion that the torque surrogate (:mod:`stages.filter.torque`), the ownership
check (:mod:`stages.filter.cleaning`), the grasp-map encoder (:mod:`graspnet.decode`) and the
rectangle metric (:mod:`stages.grasp.metric`) share, so that all of them see bit-identical points.

Public API: :func:`closing_segments` (the grasp -> segment conversion), :func:`grasp_corners` (the
rectangle's corners), :func:`as_grasps` (the input check they apply) and
:func:`closing_segments_unchecked` (:func:`closing_segments` of rows already checked).

Conventions (those of ``schemas/README.md``, Grasp)
---------------------------------------------------
* Points are **pixel coordinates** ``(x, y)`` with ``x`` = column and
  ``y`` = row (image frame: +x to the right, +y downwards).  All lengths are
  in pixels.
* A grasp is a row ``(cx, cy, w, h, theta)``: centre ``(cx, cy)`` [px],
  opening width ``w`` [px] along the closing direction, jaw size ``h`` [px]
  across it and ``theta`` in **degrees**.  The closing direction is
  ``u = (cos t, sin t)`` with ``t = radians(theta)``: the +x axis rotated by
  ``theta`` in the (x, y) frame, positive ``theta`` turning +x toward +y
  (clockwise on screen, since +y points down).  The closing segment runs from
  ``p1 = c - (w/2) u`` to ``p2 = c + (w/2) u`` (see :func:`closing_segments`).

Nothing here imports :mod:`pipeline` or :mod:`stages`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["as_grasps", "closing_segments", "closing_segments_unchecked", "grasp_corners"]


def as_grasps(grasps) -> np.ndarray:
    """Validate grasps: (N, 5) finite floats -> float64 array."""
    try:
        g = np.asarray(grasps, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"grasps must be numeric, shape (N, 5): {exc}") from None
    if g.ndim != 2 or g.shape[1] != 5:
        raise ValueError(f"grasps must have shape (N, 5) as (cx, cy, w, h, theta_deg); got {g.shape}")
    if not np.isfinite(g).all():
        raise ValueError("grasps must be finite (found NaN or inf)")
    return g



def closing_segments(grasps) -> tuple[np.ndarray, np.ndarray]:
    """Closing segments of grasps.

    Parameters
    ----------
    grasps : array-like, shape (N, 5)
        Rows ``(cx, cy, w, h, theta)``: pixels and degrees (see module doc).

    Returns
    -------
    p1, p2 : np.ndarray, float64, shape (N, 2) each
        Segment endpoints in (x, y) pixel coordinates,
        ``p1 = c - (w/2) (cos t, sin t)``, ``p2 = c + (w/2) (cos t, sin t)``,
        ``t = radians(theta)``.  Evaluated exactly in this order of floating-point
        operations (``half = 0.5 * w``; ``dx = half * cos t``; ``dy = half * sin t``)
        so that every implementation gets bit-identical inputs.  No special
        casing of multiples of 90 degrees (``cos(radians(90))`` is 6.1e-17).

    Raises
    ------
    ValueError
        grasps not of shape (N, 5) or not finite.
    """
    return closing_segments_unchecked(as_grasps(grasps))


def closing_segments_unchecked(g: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`closing_segments` of validated grasps (see :func:`as_grasps`)."""
    t = np.radians(g[:, 4])
    half = 0.5 * g[:, 2]
    dx = half * np.cos(t)
    dy = half * np.sin(t)
    p1 = np.empty((g.shape[0], 2), dtype=np.float64)
    p2 = np.empty((g.shape[0], 2), dtype=np.float64)
    p1[:, 0] = g[:, 0] - dx
    p1[:, 1] = g[:, 1] - dy
    p2[:, 0] = g[:, 0] + dx
    p2[:, 1] = g[:, 1] + dy
    return p1, p2


def grasp_corners(grasps) -> np.ndarray:
    """Corner points of the grasp rectangles.

    Parameters
    ----------
    grasps : array-like, shape (N, 5)
        Rows ``(cx, cy, w, h, theta)``: pixels and degrees (see module doc).

    Returns
    -------
    np.ndarray, float64, shape (N, 4, 2)
        Corners in (x, y) pixel coordinates.  With ``u = (cos t, sin t)`` the
        closing direction and ``v = (-sin t, cos t)`` the jaw direction
        (``u`` rotated by +90 degrees in the (x, y) frame):

        0. ``c - (w/2) u - (h/2) v``   (p1 side)
        1. ``c + (w/2) u - (h/2) v``   (p2 side)
        2. ``c + (w/2) u + (h/2) v``   (p2 side)
        3. ``c - (w/2) u + (h/2) v``   (p1 side)

        Consecutive corners are adjacent (a closed polygon 0-1-2-3).  For
        ``theta = 0`` this is top-left, top-right, bottom-right, bottom-left
        on screen (+y down).  Corners 0-3 are the jaw at ``p1`` and 1-2 the jaw
        at ``p2`` of :func:`closing_segments`; their midpoints equal ``p1`` and
        ``p2`` up to rounding.

    Raises
    ------
    ValueError
        grasps not of shape (N, 5) or not finite.
    """
    g = as_grasps(grasps)
    t = np.radians(g[:, 4])
    c, s = np.cos(t), np.sin(t)
    hw = 0.5 * g[:, 2]
    hh = 0.5 * g[:, 3]
    ux, uy = hw * c, hw * s  # (w/2) u
    vx, vy = -hh * s, hh * c  # (h/2) v
    cx, cy = g[:, 0], g[:, 1]
    out = np.empty((g.shape[0], 4, 2), dtype=np.float64)
    out[:, 0, 0] = cx - ux - vx
    out[:, 0, 1] = cy - uy - vy
    out[:, 1, 0] = cx + ux - vx
    out[:, 1, 1] = cy + uy - vy
    out[:, 2, 0] = cx + ux + vx
    out[:, 2, 1] = cy + uy + vy
    out[:, 3, 0] = cx - ux + vx
    out[:, 3, 1] = cy - uy + vy
    return out

