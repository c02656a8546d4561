"""Non-learned grasp baselines for the evaluation (no model, no image: the target mask only).

:func:`min_area_rect_grasp` grasps an object at the centre of the minimum-area rectangle of its mask,
closing across the rectangle's short side: the simplest geometric answer to "grasp the X", and the
floor a learned, language-conditioned grasp net has to beat.

Grasps are ``(cx, cy, w, h, theta_deg)`` in the project convention (``schemas/README.md``): centre in
pixels (``cx`` = column, ``cy`` = row, pixel centres at integers), opening ``w`` [px] along the
closing direction ``(cos theta, sin theta)`` in (x, y), jaw size ``h`` [px] across it, ``theta`` in
degrees with positive ``theta`` turning +x toward +y.
"""

from __future__ import annotations

import math

import cv2
import numpy as np


def _normalise_angle(theta_deg: float) -> float:
    """Angle mod 180 into [-90, 90) degrees."""
    t = (theta_deg + 90.0) % 180.0 - 90.0
    return -90.0 if t >= 90.0 else t  # float rounding of the modulo can give exactly 90


def min_area_rect_grasp(mask, opening_margin: float = 0.2, opening_pad: float = 2.0, jaw_ratio: float = 0.5,
                        min_jaw: float = 4.0, max_jaw: float = 40.0) -> np.ndarray:
    """Geometric baseline: close across the short side of the mask's minimum-area rectangle.

    The rectangle is ``cv2.minAreaRect`` of the object pixels' coordinates ``(x, y) = (column, row)``
    (pixel centres, as the rest of the project; no +0.5 shift), so its sides are coordinate spans:
    a filled block of ``W`` columns x ``H`` rows gives sides ``W - 1`` and ``H - 1``. The opening counts
    pixels, as the antipodal proposer measures a part's extent: ``short + 1`` (a 40 x 10 block: 10 px). The closing direction is taken from the edges of
    ``cv2.boxPoints`` (OpenCV's angle convention for ``minAreaRect`` changed in 4.5.1, so its angle
    is not used).

    Parameters
    ----------
    mask : array-like, shape (H, W)
        The object (or part) mask; every non-zero entry is an object pixel.
    opening_margin, opening_pad : float
        Opening ``w = (short + 1) * (1 + opening_margin) + opening_pad`` [px], ``short`` the rectangle's
        short side [px] (the antipodal proposer's defaults: 20 % wider plus 2 px).
    jaw_ratio, min_jaw, max_jaw : float
        Jaw size ``h = clip(jaw_ratio * w, min_jaw, max_jaw)`` [px].

    Returns
    -------
    np.ndarray, float64, shape (5,)
        ``(cx, cy, w, h, theta_deg)``: ``(cx, cy)`` the rectangle's centre, ``theta`` the direction of its
        short side, normalised to [-90, 90) (a horizontal bar gives ``theta = -90``: closing along y).
        For a square rectangle (e.g. a disc) either side may be chosen. A single pixel gives
        ``w = 1 + opening_margin + opening_pad`` and ``theta = 0``.

    Raises
    ------
    ValueError
        ``mask`` not 2-D or without object pixels; a parameter not finite, ``min_jaw < 0`` or
        ``min_jaw > max_jaw``.
    """
    for name, v in (("opening_margin", opening_margin), ("opening_pad", opening_pad), ("jaw_ratio", jaw_ratio),
                    ("min_jaw", min_jaw), ("max_jaw", max_jaw)):
        if not math.isfinite(v):
            raise ValueError(f"{name} must be finite; got {v}")
    if min_jaw < 0 or min_jaw > max_jaw:
        raise ValueError(f"need 0 <= min_jaw <= max_jaw; got min_jaw={min_jaw}, max_jaw={max_jaw}")
    m = np.asarray(mask)
    if m.ndim != 2:
        raise ValueError(f"mask must be a 2-D array (H, W); got shape {m.shape}")
    pts = np.argwhere(m != 0)[:, ::-1].astype(np.float32)  # (N, 2) as (x, y) = (column, row)
    if len(pts) == 0:
        raise ValueError("mask has no object pixels: no grasp to propose")

    rect = cv2.minAreaRect(pts)
    box = cv2.boxPoints(rect).astype(np.float64)  # (4, 2) consecutive corners
    e1, e2 = box[1] - box[0], box[2] - box[1]  # two adjacent sides
    n1, n2 = math.hypot(*e1), math.hypot(*e2)
    short, e = (n1, e1) if n1 <= n2 else (n2, e2)
    theta = _normalise_angle(math.degrees(math.atan2(e[1], e[0]))) if short > 0 else 0.0
    cx, cy = box.mean(axis=0)

    w = (short + 1.0) * (1.0 + opening_margin) + opening_pad
    h = min(max(jaw_ratio * w, min_jaw), max_jaw)
    return np.array([cx, cy, w, h, theta], dtype=np.float64)
