"""Grasp cleaning checks applied after T~: jaw collisions and part ownership.

T~ (:mod:`stages.filter.torque`) looks at one part's convex hull only, so it passes grasps that a real
gripper could not execute or that do not grasp the part they are labelled with. Two mask checks remove
them (the filter stage applies them in this order to T~-positive grasps, see ``negative_reason`` in
``schemas/README.md``):

* **ownership** (:func:`owned`): the closing segment must cross its own part, and the grasp centre must
  not lie on another object (the grasp would then be labelled with the wrong object);
* **jaw collision** (:func:`jaw_collision`): neither jaw may land on an object, the grasp's own object
  included (a grasp across a wallet's clasp whose jaws come down on the wallet body).

Conventions (those of :mod:`domain.grasp_rect` and ``schemas/README.md``, Grasp)
--------------------------------------------------------------------------------
* Points are pixel coordinates ``(x, y)``, ``x`` = column, ``y`` = row, in pixels of the stored image.
  Pixel ``(row, col)`` is the unit square centred on the point ``(col, row)``: a point ``(x, y)`` lies on
  pixel ``(floor(y + 0.5), floor(x + 0.5))``. A point outside the image lies on no mask.
* A grasp is a row ``(cx, cy, w, h, theta)``: centre [px], opening ``w`` [px] along the closing direction
  ``u = (cos t, sin t)``, jaw size ``h`` [px] along ``v = (-sin t, cos t)``, ``theta`` in degrees.
* Masks are 2-D arrays of shape (H, W); every non-zero entry is an object pixel.

Everything is vectorised over grasps: sample points of all grasps are laid out in one flat (ragged)
array, looked up in the mask at once and summed per grasp with ``np.bincount``.
"""

from __future__ import annotations

import numpy as np

from domain.grasp_rect import closing_segments

__all__ = ["SAMPLE_SPACING", "jaw_footprints", "jaw_overlap", "jaw_collision", "owned", "on_mask"]

SAMPLE_SPACING = 0.5  # px: the largest spacing of the sample points along any direction


def _grasps(grasps) -> np.ndarray:
    g = np.asarray(grasps, dtype=np.float64)
    if g.ndim == 1 and g.size == 0:
        g = g.reshape(0, 5)
    if g.ndim != 2 or g.shape[1] != 5:
        raise ValueError(f"grasps must have shape (N, 5) (cx, cy, w, h, theta_deg), got {g.shape}")
    if not np.isfinite(g).all():
        raise ValueError("grasps must be finite")
    if (g[:, 2] < 0).any() or (g[:, 3] < 0).any():
        raise ValueError("grasp w and h must be >= 0")
    return g


def _mask(mask, name: str) -> np.ndarray:
    m = np.asarray(mask)
    if m.ndim != 2:
        raise ValueError(f"{name} must be 2-D (H, W), got shape {m.shape}")
    return m.astype(bool, copy=False)


def on_mask(mask: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Whether points lie on a mask pixel.

    Parameters
    ----------
    mask : (H, W) array, non-zero = on.
    x, y : float arrays of one shape [px]; ``x`` = column, ``y`` = row, pixel centres at integers.

    Returns
    -------
    bool array of the shape of ``x``: ``mask[floor(y + 0.5), floor(x + 0.5)]``, false out of the image.
    """
    m = _mask(mask, "mask")
    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    h, w = m.shape
    col = np.floor(x + 0.5)
    row = np.floor(y + 0.5)
    inside = (col >= 0) & (col < w) & (row >= 0) & (row < h)
    # clip into the image for a branch-free lookup; points outside are then masked off
    hit = m[np.clip(row, 0, h - 1).astype(np.intp), np.clip(col, 0, w - 1).astype(np.intp)]
    return hit & inside


def jaw_footprints(grasps, thickness: float) -> np.ndarray:
    """Corner points of the two jaw footprints of each grasp.

    Each jaw is a rectangle ``h`` px long across the closing direction (along ``v``) and ``thickness``
    px deep along it (along ``u``), lying outside the opening: its inner face is at the end of the closing
    segment (``w/2`` from the centre) and its outer face ``w/2 + thickness`` from the centre.

    Parameters
    ----------
    grasps : array-like, shape (N, 5)
        Rows ``(cx, cy, w, h, theta_deg)`` [px, px, px, px, degrees].
    thickness : float
        Jaw depth along the closing direction [px], >= 0.

    Returns
    -------
    np.ndarray, float64, shape (N, 2, 4, 2)
        ``[n, j, k]`` = corner ``k`` ``(x, y)`` of jaw ``j`` of grasp ``n``. Jaw 0 is on the ``p1 = c - (w/2) u``
        side, jaw 1 on the ``p2 = c + (w/2) u`` side (:func:`domain.grasp_rect.closing_segments`). With
        ``[a, b]`` the jaw's range along ``u`` (``[-(w/2 + thickness), -w/2]`` for jaw 0,
        ``[w/2, w/2 + thickness]`` for jaw 1), the corners are, in the order of
        :func:`domain.grasp_rect.grasp_corners`: 0 ``c + a u - (h/2) v``, 1 ``c + b u - (h/2) v``,
        2 ``c + b u + (h/2) v``, 3 ``c + a u + (h/2) v`` (a closed polygon 0-1-2-3). So jaw 0's corners 1, 2 are
        grasp corners 0, 3 and jaw 1's corners 0, 3 are grasp corners 1, 2 (its inner faces).
    """
    g = _grasps(grasps)
    thickness = float(thickness)
    if not np.isfinite(thickness) or thickness < 0:
        raise ValueError(f"thickness must be a finite number >= 0, got {thickness}")
    t = np.radians(g[:, 4])
    u = np.stack([np.cos(t), np.sin(t)], axis=-1)  # (N, 2)
    v = np.stack([-u[:, 1], u[:, 0]], axis=-1)
    c = g[:, :2]
    hw, hh = 0.5 * g[:, 2], 0.5 * g[:, 3]
    a = np.stack([-(hw + thickness), hw], axis=1)  # (N, 2 jaws): near end along u
    b = np.stack([-hw, hw + thickness], axis=1)  # far end along u
    along = np.stack([a, b, b, a], axis=2)  # (N, 2, 4) offsets along u
    across = np.broadcast_to(np.array([-1.0, -1.0, 1.0, 1.0]), (2, 4))[None] * hh[:, None, None]
    return c[:, None, None, :] + along[..., None] * u[:, None, None, :] + across[..., None] * v[:, None, None, :]


def _ragged(counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(owner, local index) of a flat layout with ``counts[i]`` consecutive entries for item ``i``."""
    owner = np.repeat(np.arange(len(counts)), counts)
    starts = np.cumsum(counts) - counts
    return owner, np.arange(int(counts.sum())) - starts[owner]


def jaw_overlap(grasps, obstacle_mask: np.ndarray, thickness: float) -> np.ndarray:
    """Share of each jaw footprint's area that lies on the obstacle mask.

    The footprint (:func:`jaw_footprints`) is divided into an ``n_u x n_v`` grid of equal cells with
    ``n_u = max(1, ceil(thickness / 0.5))`` and ``n_v = max(1, ceil(h / 0.5))`` (cells at most 0.5 px on a
    side); the share is the fraction of cell centres that lie on a mask pixel (pixels as unit squares, see
    the module doc; out of the image = free). It converges to the exact area fraction of the footprint
    covered by mask pixels as the cells shrink.

    Parameters
    ----------
    grasps : array-like, shape (N, 5)
        Rows ``(cx, cy, w, h, theta_deg)``.
    obstacle_mask : (H, W) array
        Non-zero where a jaw must not land.
    thickness : float
        Jaw depth along the closing direction [px], >= 0.

    Returns
    -------
    np.ndarray, float64, shape (N, 2), values in [0, 1]: the share for jaw 0 (``p1`` side) and jaw 1.
    """
    corners = jaw_footprints(grasps, thickness)  # validates
    m = _mask(obstacle_mask, "obstacle_mask")
    n = corners.shape[0]
    if n == 0:
        return np.zeros((0, 2))
    g = _grasps(grasps)
    n_u = max(1, int(np.ceil(float(thickness) / SAMPLE_SPACING)))
    n_v = np.maximum(1, np.ceil(g[:, 3] / SAMPLE_SPACING).astype(np.intp))  # (N,)
    fp = corners.reshape(2 * n, 4, 2)  # footprint f = 2 n + j
    o = fp[:, 0]  # (F, 2) corner 0, and the edges to corners 1 (along u) and 3 (along v)
    eu = fp[:, 1] - o
    ev = fp[:, 3] - o
    nv_f = np.repeat(n_v, 2)
    owner, local = _ragged(n_u * nv_f)
    nv_s = nv_f[owner]
    su = (local // nv_s + 0.5) / n_u  # (S,) in (0, 1) along corner 0 -> 1 (u)
    sv = (local % nv_s + 0.5) / nv_s  # (S,) in (0, 1) along corner 0 -> 3 (v)
    px = o[owner, 0] + su * eu[owner, 0] + sv * ev[owner, 0]
    py = o[owner, 1] + su * eu[owner, 1] + sv * ev[owner, 1]
    hits = np.bincount(owner, weights=on_mask(m, px, py), minlength=2 * n)
    return (hits / (n_u * nv_f)).reshape(n, 2)


def jaw_collision(grasps, obstacle_mask: np.ndarray, thickness: float, max_overlap: float) -> np.ndarray:
    """Whether either jaw of each grasp lands on an obstacle.

    Parameters
    ----------
    grasps : array-like, shape (N, 5)
        Rows ``(cx, cy, w, h, theta_deg)``.
    obstacle_mask : (H, W) array
        The union of all object masks of the scene, the grasp's own object included.
    thickness : float
        Jaw depth along the closing direction [px], >= 0.
    max_overlap : float
        Tolerated share of a footprint's area on the mask, in [0, 1] (rasterisation slack).

    Returns
    -------
    np.ndarray, bool, shape (N,): true where :func:`jaw_overlap` of either jaw is ``> max_overlap``.
    """
    max_overlap = float(max_overlap)
    if not 0.0 <= max_overlap <= 1.0:
        raise ValueError(f"max_overlap must be in [0, 1], got {max_overlap}")
    return (jaw_overlap(grasps, obstacle_mask, thickness) > max_overlap).any(axis=1)


def owned(grasps, part_mask: np.ndarray, other_objects_mask: np.ndarray) -> np.ndarray:
    """Whether each grasp grasps its own part.

    True iff the closing segment crosses the part (one of ``max(2, ceil(w / 0.5) + 1)`` evenly spaced
    points from ``p1`` to ``p2``, endpoints included, spacing <= 0.5 px, lies on a part pixel) and the
    centre ``(cx, cy)`` does not lie on a pixel of ``other_objects_mask``.

    Parameters
    ----------
    grasps : array-like, shape (N, 5)
        Rows ``(cx, cy, w, h, theta_deg)``, all proposed on the part of ``part_mask``.
    part_mask : (H, W) array
        The grasp's own part.
    other_objects_mask : (H, W) array
        The union of the masks of every other object of the scene (not the grasp's own object).

    Returns
    -------
    np.ndarray, bool, shape (N,).
    """
    g = _grasps(grasps)
    part = _mask(part_mask, "part_mask")
    other = _mask(other_objects_mask, "other_objects_mask")
    if len(g) == 0:
        return np.zeros(0, dtype=bool)
    p1, p2 = closing_segments(g)
    k = np.maximum(2, np.ceil(g[:, 2] / SAMPLE_SPACING).astype(np.intp) + 1)
    owner, local = _ragged(k)
    s = local / (k[owner] - 1)
    pts = p1[owner] + s[:, None] * (p2 - p1)[owner]
    crosses = np.bincount(owner, weights=on_mask(part, pts[:, 0], pts[:, 1]), minlength=len(g)) > 0
    return crosses & ~on_mask(other, g[:, 0], g[:, 1])
