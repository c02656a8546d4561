"""The entry point of the vectorised T~: :func:`torque_surrogate`.

It checks the input, computes the hull once per mask with shapely from the
mask's candidate points (:mod:`stages.filter.torque.candidates`,
:mod:`stages.filter.torque.hull`) and scores the closing segments
(:func:`domain.grasp_rect.closing_segments`) with the numpy kernels
(:mod:`stages.filter.torque.kernels`) or, for ``boundary="contour"``, on the
mask's contours (:mod:`stages.filter.torque.contour`).  The definition it
reproduces: :mod:`stages.filter.torque.reference`.
"""

from __future__ import annotations

import numpy as np

from domain.grasp_rect import as_grasps, closing_segments_unchecked
from stages.filter.torque.candidates import as_mask
from stages.filter.torque.contour import torque_contour
from stages.filter.torque.hull import hull_of_mask
from stages.filter.torque.kernels import torque_hull

__all__ = ["torque_surrogate"]


def torque_surrogate(mask, grasps, *, boundary: str = "hull") -> np.ndarray:
    """Torque surrogate ``T~ = (cos a1 + cos a2) / R`` of N grasps on one mask.

    Parameters
    ----------
    mask : array-like, shape (H, W)
        Object mask (bool or numeric; non-zero = object).  Pixel (row, col)
        is the point (x, y) = (col, row) in pixels.
    grasps : array-like, shape (N, 5)
        Rows ``(cx, cy, w, h, theta)``: centre [px], opening width along the
        closing direction [px], jaw size [px], angle [degrees] (positive turns
        +x toward +y).  ``h`` does not enter T~.
    boundary : {"hull", "contour"}, keyword-only
        ``"hull"`` (default): the anchor's filter, exactly as defined in the
        docstring of :mod:`stages.filter.torque.reference`, equal to
        :func:`torque_surrogate_reference` to 1e-6 (in practice bit for bit:
        the same ``R`` and the same terms).
        ``"contour"``: optional variant using the real mask boundary: the
        external contours of ``cv2.findContours(..., RETR_EXTERNAL,
        CHAIN_APPROX_NONE)`` as closed polygons (vertices at boundary pixel
        coordinates, holes ignored).  Contacts are where the segment first
        and last meets a contour edge (the outermost contacts, as closing
        jaws; the ends of an overlap with a collinear edge count); a segment
        endpoint inside the contour region (even-odd rule) is not a contact
        unless that first/last crossing is within 1e-3 px of it, and a single
        touching point is one contact.  The term is ``|sin|`` of the angle
        to the contour tangent at the crossing, smoothed over 5 pixel steps
        (``P[k+3] - P[k-2]`` for the unit step ``k`` crossed).  ``q`` as for
        the hull; ``R`` still from the hull centroid.  Vectorised
        (N x contour edges, in blocks); not the anchor's definition, no
        shapely oracle, never the default.

    Returns
    -------
    np.ndarray, float64, shape (N,)
        ``T~`` in 1/px: ``q / R`` with ``q`` in {-1, 0} or in [0, 2]; a grasp is
        positive iff ``T~ > 0``.  ``N = 0`` gives an empty array.

    Raises
    ------
    ValueError
        Mask not 2-D, empty, or degenerate (fewer than 3 non-collinear object
        pixels: zero-area hull), also when ``N = 0``; grasps not of shape
        (N, 5) or not finite; unknown ``boundary``.
    """
    if boundary not in ("hull", "contour"):
        raise ValueError(f"boundary must be 'hull' or 'contour', got {boundary!r}")
    m = as_mask(mask)
    g = as_grasps(grasps)
    hull = hull_of_mask(m)
    if g.shape[0] == 0:
        return np.empty(0, dtype=np.float64)
    p1, p2 = closing_segments_unchecked(g)
    if boundary == "hull":
        return torque_hull(hull, p1, p2)[0]
    return torque_contour(m, hull, p1, p2)
