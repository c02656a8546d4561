"""Antipodal grasp proposer on part masks (the offline ``grasp`` backend).

For a part mask, the principal axes of its pixel coordinates give the part's long axis ``u`` and its
cross axis ``v``. Candidates are taken at stratified positions along ``u`` (inside the central
``1 - 2*end_margin`` of the part): at each position the slice of mask pixels across the part gives its
local extent along ``v``; the closing line runs along ``v`` through the middle of that extent, the
opening ``w`` is the extent times ``1 + opening_margin`` plus ``opening_pad`` px (a little wider than the
part), the jaw size ``h = clip(jaw_ratio * w, min_jaw, max_jaw)``, and ``theta`` is jittered by a normal
with ``angle_jitter`` degrees so that candidates range from antipodal to poor. Rounder parts (axis ratio
below ``round_ratio``) also get closings along ``u``. Grasps are ``(cx, cy, w, h, theta_deg)`` in pixels,
the project convention (``schemas`` docstring).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipeline.config import require


@dataclass(frozen=True)
class AntipodalParams:
    per_part: int = 6
    opening_margin: float = 0.2
    opening_pad: float = 2.0
    jaw_ratio: float = 0.5
    min_jaw: float = 4.0
    max_jaw: float = 40.0
    angle_jitter: float = 8.0
    end_margin: float = 0.12
    round_ratio: float = 1.6
    max_opening: float = 200.0

    def __post_init__(self) -> None:
        require(1 <= self.per_part <= 1000, "per_part", f"must be in [1, 1000], got {self.per_part}")
        require(self.opening_margin >= 0, "opening_margin", "must be >= 0")
        require(self.opening_pad >= 0, "opening_pad", "must be >= 0")
        require(self.jaw_ratio > 0, "jaw_ratio", "must be > 0")
        require(0 < self.min_jaw <= self.max_jaw, "max_jaw", f"must be >= min_jaw={self.min_jaw}")
        require(0 <= self.angle_jitter <= 90, "angle_jitter", "must be in [0, 90] degrees")
        require(0 <= self.end_margin < 0.5, "end_margin", "must be in [0, 0.5)")
        require(self.round_ratio >= 1, "round_ratio", "must be >= 1")
        require(self.max_opening > 0, "max_opening", "must be > 0")


def principal_axes(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """(mean, u, v, axis ratio) of (N, 2) x/y points; u = long axis, v = u turned +90 deg."""
    mean = points.mean(axis=0)
    cov = np.cov((points - mean).T) if len(points) > 1 else np.eye(2)
    evals, evecs = np.linalg.eigh(cov)  # ascending
    u = evecs[:, 1]
    if u[0] < 0 or (u[0] == 0 and u[1] < 0):
        u = -u  # a sign convention, so the result does not depend on the eigen-solver's sign
    v = np.array([-u[1], u[0]])
    ratio = float(np.sqrt(max(evals[1], 1e-12) / max(evals[0], 1e-12)))
    return mean, u, v, ratio


def _slices(points, mean, axis, across, positions, half_width=0.75):
    """For each position along ``axis``: (centre xy, extent across, fill ratio) or None if the slice is empty."""
    s = (points - mean) @ axis
    r = (points - mean) @ across
    out = []
    for t in positions:
        sel = np.abs(s - t) <= half_width
        if not sel.any():
            out.append(None)
            continue
        rs = r[sel]
        lo, hi = float(rs.min()), float(rs.max())
        extent = hi - lo + 1.0
        # share of the slice line that lies in the mask (1 for a convex cross-section)
        fill = min(1.0, len(np.unique(np.floor(rs - lo))) / extent)
        centre = mean + t * axis + 0.5 * (lo + hi) * across
        out.append((centre, extent, fill))
    return out


def propose(mask: np.ndarray, params: AntipodalParams, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Candidate grasps on one part mask.

    Args:
        mask: (H, W) bool part mask.
        params: proposer settings.
        rng: the generator for this sample/part.
    Returns:
        ``grasps`` (N, 5) float64 rows (cx, cy, w, h, theta_deg), and ``scores`` (N,) float32 in [0, 1]
        (the fill ratio of the slice: 1 when the closing line crosses the part in one piece). N may be 0.
    """
    ys, xs = np.nonzero(mask)
    pts = np.stack([xs, ys], axis=1).astype(np.float64)
    if len(pts) < 3:
        return np.zeros((0, 5)), np.zeros((0,), np.float32)
    mean, u, v, ratio = principal_axes(pts)
    plans = [(u, v, params.per_part)]
    if ratio < params.round_ratio:
        n_cross = params.per_part // 2
        plans = [(u, v, params.per_part - n_cross), (v, u, n_cross)]
    grasps, scores = [], []
    for axis, across, n in plans:
        if n <= 0:
            continue
        s = (pts - mean) @ axis
        lo, hi = float(s.min()), float(s.max())
        length = hi - lo
        a, b = lo + params.end_margin * length, hi - params.end_margin * length
        edges = np.linspace(a, b, n + 1)
        positions = edges[:-1] + rng.random(n) * (edges[1:] - edges[:-1])
        base_theta = float(np.degrees(np.arctan2(across[1], across[0])))
        for res in _slices(pts, mean, axis, across, positions):
            if res is None:
                continue
            centre, extent, fill = res
            w = extent * (1.0 + params.opening_margin) + params.opening_pad
            if w > params.max_opening:
                continue
            h = float(np.clip(params.jaw_ratio * w, params.min_jaw, params.max_jaw))
            theta = base_theta + float(rng.normal(0.0, params.angle_jitter))
            theta = (theta + 90.0) % 180.0 - 90.0  # a closing line is the same at theta and theta + 180
            grasps.append([float(centre[0]), float(centre[1]), float(w), h, theta])
            scores.append(fill)
    if not grasps:
        return np.zeros((0, 5)), np.zeros((0,), np.float32)
    return np.asarray(grasps, dtype=np.float64), np.asarray(scores, dtype=np.float32)
