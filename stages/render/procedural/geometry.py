"""Catalog shapes as polygons in the object frame, and their rasterisation at a pose.

Geometry: a pose ``{"cx", "cy", "angle_deg", "length_px", "flip"}`` maps an
object-frame point (x, y) (units of the object's length, y down) to image
pixels ``(cx, cy) + length_px * R(angle) @ (x, s*y)`` with ``s = -1`` when
``flip`` else 1 and ``R`` the rotation taking +x to ``(cos a, sin a)`` in image
coordinates (y down, so positive angles turn clockwise on screen).

Polygons are filled with cv2 in fixed point (``_SHIFT`` fractional bits), so a
part's pixels are a function of its shapes and the pose alone.
"""
from __future__ import annotations

import math
from typing import Any, Mapping

import cv2
import numpy as np

from domain.catalog import CatalogObject

__all__ = ["object_geometry", "raster_local", "extents", "rasterize_object"]

_SHIFT = 4                      # fixed-point bits for cv2 polygon coordinates
_ONE = 1 << _SHIFT
_REF_LEN = 320.0                # length (px) that curve sampling is tuned for

_GEOM_CACHE: dict[int, tuple[CatalogObject, list]] = {}  # id(catalog object) -> (object, draw list)


def _n_curve(r: float) -> int:
    return int(min(160, max(16, round(2 * math.pi * r * _REF_LEN / 2.5))))


def _ellipse_pts(cx, cy, rx, ry, angle, a0=0.0, a1=360.0, n=None) -> np.ndarray:
    if n is None:
        n = _n_curve(max(rx, ry))
        n = max(4, int(round(n * (a1 - a0) / 360.0)))
    full = abs((a1 - a0) - 360.0) < 1e-9
    t = np.radians(np.linspace(a0, a1, n, endpoint=not full))
    x, y = rx * np.cos(t), ry * np.sin(t)
    a = math.radians(angle)
    c, s = math.cos(a), math.sin(a)
    return np.stack([cx + c * x - s * y, cy + s * x + c * y], axis=1)


def _rect_pts(cx, cy, w, h, r, angle) -> np.ndarray:
    hw, hh = w / 2, h / 2
    if r <= 1e-9:
        pts = np.array([[-hw, -hh], [hw, -hh], [hw, hh], [-hw, hh]], dtype=np.float64)
    else:
        k = max(3, _n_curve(r) // 4)
        t = np.linspace(0, math.pi / 2, k)
        corners = [(hw - r, hh - r, 0.0), (-hw + r, hh - r, math.pi / 2),
                   (-hw + r, -hh + r, math.pi), (hw - r, -hh + r, 1.5 * math.pi)]
        pts = np.concatenate([np.stack([ox + r * np.cos(t + o), oy + r * np.sin(t + o)], 1)
                              for ox, oy, o in corners])
    a = math.radians(angle)
    c, s = math.cos(a), math.sin(a)
    return np.stack([cx + c * pts[:, 0] - s * pts[:, 1], cy + s * pts[:, 0] + c * pts[:, 1]], 1)


def object_geometry(obj: CatalogObject) -> list[tuple[int, str, Any, float]]:
    """Draw list of ``(part_index, kind, data, width)`` in object units, sorted
    by z (stable).  kind ``fill``: data = list of contours (even-odd filled);
    kind ``line``: data = polyline points, width = stroke width."""
    hit = _GEOM_CACHE.get(id(obj))
    if hit is not None and hit[0] is obj:
        return hit[1]
    items = []
    order = 0
    for pi, part in enumerate(obj.parts):
        for sh in part.shapes:
            p = sh.params
            t = sh.type
            if t == "rect":
                data, kind, w = [_rect_pts(*p["center"], *p["size"], p["radius"], p["angle"])], "fill", 0.0
            elif t == "ellipse":
                data, kind, w = [_ellipse_pts(*p["center"], *p["radii"], p["angle"])], "fill", 0.0
            elif t == "polygon":
                data, kind, w = [np.asarray(p["points"], dtype=np.float64)], "fill", 0.0
            elif t == "ring":
                (cx, cy), (rx, ry), th = p["center"], p["radii"], p["thickness"]
                a0, a1 = p["arc"]
                outer = _ellipse_pts(cx, cy, rx + th / 2, ry + th / 2, p["angle"], a0, a1)
                inner = _ellipse_pts(cx, cy, rx - th / 2, ry - th / 2, p["angle"], a0, a1,
                                     n=len(outer))
                if abs((a1 - a0) - 360.0) < 1e-9:
                    data = [outer, inner]
                else:
                    data = [np.concatenate([outer, inner[::-1]])]
                kind, w = "fill", 0.0
            elif t == "line":
                data, kind, w = np.asarray(p["points"], dtype=np.float64), "line", float(p["width"])
            else:  # pragma: no cover - the loader rejects unknown types
                raise ValueError(f"unknown shape type {t!r}")
            items.append((sh.z, order, pi, kind, data, w))
            order += 1
    items.sort(key=lambda it: (it[0], it[1]))
    geom = [(pi, kind, data, w) for _, _, pi, kind, data, w in items]
    _GEOM_CACHE[id(obj)] = (obj, geom)
    return geom


def _transform(pts: np.ndarray, L: float, c: float, s: float, flip: bool) -> np.ndarray:
    x = pts[:, 0] * L
    y = pts[:, 1] * (-L if flip else L)
    return np.stack([c * x - s * y, s * x + c * y], axis=1)


def raster_local(geom, L: float, angle_deg: float, flip: bool, cx: float, cy: float):
    """Rasterise at a pose into a tight crop.  Returns (x0, y0, plab) with
    plab (h, w) uint8: 0 = empty, p + 1 = part p.  Crop covers image pixels
    [x0, x0 + w) x [y0, y0 + h) (may extend outside the image)."""
    a = math.radians(angle_deg)
    c, s = math.cos(a), math.sin(a)
    drawn = []
    lo = np.array([np.inf, np.inf])
    hi = np.array([-np.inf, -np.inf])
    for pi, kind, data, w in geom:
        if kind == "fill":
            cs = [_transform(d, L, c, s, flip) for d in data]
            pad = 0.0
            allp = np.concatenate(cs)
        else:
            cs = _transform(data, L, c, s, flip)
            pad = w * L / 2 + 1
            allp = cs
        lo = np.minimum(lo, allp.min(0) - pad)
        hi = np.maximum(hi, allp.max(0) + pad)
        drawn.append((pi, kind, cs, w))
    x0 = int(math.floor(cx + lo[0])) - 1
    y0 = int(math.floor(cy + lo[1])) - 1
    x1 = int(math.ceil(cx + hi[0])) + 2
    y1 = int(math.ceil(cy + hi[1])) + 2
    plab = np.zeros((y1 - y0, x1 - x0), dtype=np.uint8)
    off = np.array([cx - x0, cy - y0])
    for pi, kind, cs, w in drawn:
        if kind == "fill":
            cv2.fillPoly(plab, [np.round((d + off) * _ONE).astype(np.int32) for d in cs],
                         pi + 1, lineType=cv2.LINE_8, shift=_SHIFT)
        else:
            th = max(1, int(round(w * L)))
            cv2.polylines(plab, [np.round((cs + off) * _ONE).astype(np.int32)], False, pi + 1,
                          thickness=th, lineType=cv2.LINE_8, shift=_SHIFT)
    return x0, y0, plab


def extents(geom, L: float, angle_deg: float, flip: bool):
    a = math.radians(angle_deg)
    c, s = math.cos(a), math.sin(a)
    lo = np.array([np.inf, np.inf])
    hi = -lo
    for _, kind, data, w in geom:
        if kind == "fill":
            for d in data:
                t = _transform(d, L, c, s, flip)
                lo, hi = np.minimum(lo, t.min(0)), np.maximum(hi, t.max(0))
        else:
            t = _transform(data, L, c, s, flip)
            pad = w * L / 2
            lo, hi = np.minimum(lo, t.min(0) - pad), np.maximum(hi, t.max(0) + pad)
    return lo, hi


def rasterize_object(obj: CatalogObject, pose: Mapping, width: int, height: int) -> np.ndarray:
    """Part-label image of one object at ``pose`` (``cx``, ``cy``, ``angle_deg``,
    ``length_px``, optional ``flip``): (height, width) uint8, 0 = background,
    p + 1 = pixels of part p (within-object z order applied)."""
    x0, y0, plab = raster_local(object_geometry(obj), float(pose["length_px"]),
                                float(pose.get("angle_deg", 0.0)), bool(pose.get("flip", False)),
                                float(pose["cx"]), float(pose["cy"]))
    out = np.zeros((height, width), dtype=np.uint8)
    sx0, sy0 = max(0, x0), max(0, y0)
    sx1, sy1 = min(width, x0 + plab.shape[1]), min(height, y0 + plab.shape[0])
    if sx1 > sx0 and sy1 > sy0:
        out[sy0:sy1, sx0:sx1] = plab[sy0 - y0:sy1 - y0, sx0 - x0:sx1 - x0]
    return out

