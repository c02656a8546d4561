"""Offline procedural renderer: objects from the catalog drawn as 2-D part
silhouettes on a textured table surface, with exact visible masks.

Pure function, no file I/O::

    out = render_scene(objects, "a wooden table", catalog, rng=np.random.default_rng(0))

``objects[i]`` is a mapping with keys

* ``key``      catalog key (None / unknown -> unrendered, reason ``no_geometry``)
* ``name``     noun used in the text (not needed for drawing)
* ``material`` a materials.yaml key; colours the parts without own materials
               (missing / unknown -> one of the catalog object's materials)
* ``color``    a colour word or None; tints the parts that use the object's
               material (unknown words are ignored)
* ``parts``    list of part names; must equal the catalog part names
               (else unrendered, reason ``part_mismatch``)

Geometry: a pose ``{"cx", "cy", "angle_deg", "length_px", "flip"}`` maps an
object-frame point (x, y) (units of the object's length, y down) to image
pixels ``(cx, cy) + length_px * R(angle) @ (x, s*y)`` with ``s = -1`` when
``flip`` else 1 and ``R`` the rotation taking +x to ``(cos a, sin a)`` in image
coordinates (y down, so positive angles turn clockwise on screen).

Exactness: an integer label map holds one label per (object, part); every
returned mask is exactly ``labels == id``.  Object masks are disjoint, part
masks are disjoint, and an object's mask is the union of its part masks.
Shadows, highlights and glass transparency change colours only, never masks.

Occlusion: objects are drawn in input order (later on top).  Each object is
placed by rejection sampling so that, once every object is drawn, each keeps
at least ``min_visible`` of its drawn (in-frame) area and each of its parts
at least ``min_part_visible`` of the part's drawn area; at most
``1 - min_in_frame`` of an object may fall outside the frame.  Objects that
cannot be placed in ``max_tries`` are reported as ``no_room``.

All randomness comes from ``rng``: the same inputs and the same seeded
generator give identical bytes.
"""
from __future__ import annotations

import colorsys
import math
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import cv2
import numpy as np

from domain.catalog import Catalog, CatalogObject, Material, Surface

__all__ = ["Rendered", "render_scene", "rasterize_object", "object_geometry",
           "REASON_NO_GEOMETRY", "REASON_PART_MISMATCH", "REASON_NO_ROOM"]

REASON_NO_GEOMETRY = "no_geometry"
REASON_PART_MISMATCH = "part_mismatch"
REASON_NO_ROOM = "no_room"

_SHIFT = 4                      # fixed-point bits for cv2 polygon coordinates
_ONE = 1 << _SHIFT
_REF_LEN = 320.0                # length (px) that curve sampling is tuned for
_TEX = 256                      # size of the smooth noise table
_FINE = 1024                    # size of the white noise table


@dataclass(frozen=True)
class Rendered:
    image: np.ndarray                          # (H, W, 3) uint8 RGB
    object_masks: list[np.ndarray]             # per input object, (H, W) bool, visible pixels
    part_masks: list[list[np.ndarray]]         # per object, per part in its `parts` order, (H, W)
    #                                            bool; unrendered: one all-False mask per given part
    poses: list[dict | None]                   # per object pose (see module doc) or None
    unrendered: list[tuple[int, str, str]]     # (object_index, reason_code, detail)
    labels: np.ndarray | None = None           # (H, W) int32 label map (0 = background)
    label_ids: list[list[int]] | None = None   # per object, per part: its label in `labels`


# ==========================================================================
# geometry: catalog shapes -> polygons in the object frame (cached)
# ==========================================================================
_GEOM_CACHE: dict[int, tuple[CatalogObject, list]] = {}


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


def _raster_local(geom, L: float, angle_deg: float, flip: bool, cx: float, cy: float):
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


def _extents(geom, L: float, angle_deg: float, flip: bool):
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
    x0, y0, plab = _raster_local(object_geometry(obj), float(pose["length_px"]),
                                 float(pose.get("angle_deg", 0.0)), bool(pose.get("flip", False)),
                                 float(pose["cx"]), float(pose["cy"]))
    out = np.zeros((height, width), dtype=np.uint8)
    sx0, sy0 = max(0, x0), max(0, y0)
    sx1, sy1 = min(width, x0 + plab.shape[1]), min(height, y0 + plab.shape[0])
    if sx1 > sx0 and sy1 > sy0:
        out[sy0:sy1, sx0:sx1] = plab[sy0 - y0:sy1 - y0, sx0 - x0:sx1 - x0]
    return out


# ==========================================================================
# noise helpers (all from rng)
# ==========================================================================
_TABLES: dict[str, np.ndarray] = {}


def _tables() -> dict[str, np.ndarray]:
    """Constant noise tables (built once from a fixed seed; not scene
    randomness).  Scenes vary them through offsets drawn from their rng."""
    if not _TABLES:
        g = np.random.default_rng(0x5EED5)
        _TABLES["smooth"] = _periodic_noise(g, _TEX, (4, 8, 32), (0.55, 0.3, 0.15))   # [-1, 1]
        _TABLES["fine"] = (g.random((_FINE, _FINE), dtype=np.float32) - 0.5) * 2.0    # [-1, 1]
        _TABLES["streak"] = _smooth1d(g, 1024)                                      # [-1, 1]
    return _TABLES


class _Noise:
    """Per-scene view of the constant noise tables (random offsets from rng)."""

    def __init__(self, rng: np.random.Generator):
        t = _tables()
        self.smooth, self.fine_t, self.streak = t["smooth"], t["fine"], t["streak"]
        o = rng.integers(0, 1 << 16, size=6)
        self.sx, self.sy = int(o[0]) % _TEX, int(o[1]) % _TEX
        self.fx, self.fy = int(o[2]) % _FINE, int(o[3]) % _FINE
        self.st_off = int(o[4]) % 1024
        self.img_fx, self.img_fy = int(o[5]) % _FINE, int(o[4] >> 3) % _FINE

    # per-pixel lookups (1-D index arrays)
    def s(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return self.smooth[((b.astype(np.int32) + self.sy) & (_TEX - 1)),
                           ((a.astype(np.int32) + self.sx) & (_TEX - 1))]

    def f(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return self.fine_t[((y + self.fy) & (_FINE - 1)), ((x + self.fx) & (_FINE - 1))]

    def st(self, a: np.ndarray) -> np.ndarray:
        return self.streak[(a.astype(np.int32) + self.st_off) & 1023]

    # whole-image fields
    def fine_image(self, h: int, w: int, salt: int = 0) -> np.ndarray:
        """(h, w) white noise in [-1, 1] (a window of the constant table)."""
        y0 = (self.img_fy + 97 * salt) % _FINE
        x0 = (self.img_fx + 61 * salt) % _FINE
        t = self.fine_t
        if y0 + h <= _FINE and x0 + w <= _FINE:
            return t[y0:y0 + h, x0:x0 + w]
        ry = np.arange(y0, y0 + h) & (_FINE - 1)
        rx = np.arange(x0, x0 + w) & (_FINE - 1)
        return t[np.ix_(ry, rx)]

    def smooth_affine(self, h: int, w: int, m: Sequence[Sequence[float]]) -> np.ndarray:
        """(h, w) smooth noise sampled at table coords ``m @ (x, y, 1)``."""
        M = np.array(m, dtype=np.float32)
        M[0, 2] += self.sx
        M[1, 2] += self.sy
        return cv2.warpAffine(self.smooth, M, (w, h), flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP,
                              borderMode=cv2.BORDER_WRAP)


def _periodic_noise(rng, size, grids, weights) -> np.ndarray:
    out = np.zeros((size, size), dtype=np.float32)
    for g, wgt in zip(grids, weights):
        base = rng.random((g, g), dtype=np.float32)
        tiled = np.tile(base, (3, 3))
        big = cv2.resize(tiled, (3 * size, 3 * size), interpolation=cv2.INTER_CUBIC)
        out += wgt * big[size:2 * size, size:2 * size]
    out -= out.mean()
    m = np.abs(out).max()
    return out / (m + 1e-6)


def _smooth1d(rng, n) -> np.ndarray:
    a = rng.random(n).astype(np.float32)
    a = np.concatenate([a, a, a])
    k = np.ones(5, np.float32) / 5
    a = np.convolve(a, k, mode="same")[n:2 * n]
    a -= a.mean()
    return a / (np.abs(a).max() + 1e-6)


def _smooth_field(rng, h, w, cells) -> np.ndarray:
    """Smooth random field in [-1, 1] of size (h, w) with `cells` features across."""
    gh = max(2, int(round(cells * h / max(h, w)))) + 1
    gw = max(2, int(round(cells * w / max(h, w)))) + 1
    g = rng.random((gh, gw), dtype=np.float32) * 2 - 1
    return cv2.resize(g, (w, h), interpolation=cv2.INTER_CUBIC)


def _jitter(rng, color, j) -> np.ndarray:
    """Brightness variation of +-j plus a smaller per-channel (hue) variation."""
    c = np.asarray(color, dtype=np.float32)
    if j > 0:
        c = c + np.float32(rng.uniform(-j, j))
        c = c + rng.uniform(-j / 3.0, j / 3.0, size=3).astype(np.float32)
    return np.clip(c, 0, 255)


def _random_hue(rng) -> np.ndarray:
    h = rng.random()
    s = 0.35 + 0.5 * rng.random()
    v = 0.45 + 0.45 * rng.random()
    return np.array(colorsys.hsv_to_rgb(h, s, v), dtype=np.float32) * 255


# ==========================================================================
# backgrounds
# ==========================================================================
def _background(surf: Surface, h: int, w: int, rng, noise: _Noise) -> np.ndarray:
    base = _jitter(rng, surf.color, surf.jitter)
    tex = surf.texture
    xs = np.arange(w, dtype=np.float32)[None, :]
    ys = np.arange(h, dtype=np.float32)[:, None]
    ang = rng.uniform(0, math.pi)
    ca, sa = math.cos(ang), math.sin(ang)
    u = xs * ca + ys * sa            # along the pattern direction   (h, w)
    v = ys * ca - xs * sa            # across
    low = _smooth_field(rng, h, w, 3)
    fine = noise.fine_image(h, w)

    if tex == "grain":
        plank = rng.uniform(50, 110)
        pidx = np.floor(v / plank)
        poff = np.sin(pidx * 12.9898 + rng.uniform(0, 6.28)) * 0.08       # per-plank shade
        warp = noise.smooth_affine(h, w, [[0.08 * ca, 0.08 * sa, 0], [-0.6 * sa, 0.6 * ca, 0]]) * 2.5
        period = rng.uniform(5, 10)
        ph = (v / period + warp) * (2 * math.pi)
        g = np.sin(ph)
        g2 = np.sin(ph * 2.7 + 1.0)
        shade = 0.88 + 0.07 * g + 0.03 * g2 + poff + 0.04 * low + 0.02 * fine
        seam = np.abs((v / plank) - np.round(v / plank)) * plank
        shade = np.where(seam < 1.0, shade * 0.62, shade)
        img = shade[..., None] * base
    elif tex == "marble":
        # veins are smooth: compute at half resolution, then upsample
        h2, w2 = (h + 1) // 2, (w + 1) // 2
        x2 = np.arange(w2, dtype=np.float32)[None, :] * 2
        y2 = np.arange(h2, dtype=np.float32)[:, None] * 2
        u2 = x2 * ca + y2 * sa
        v2 = y2 * ca - x2 * sa
        turb = _smooth_field(rng, h2, w2, 4) * 0.55 + _smooth_field(rng, h2, w2, 10) * 0.22 \
            + noise.smooth_affine(h2, w2, [[3.0, 0, 0], [0, 3.0, 0]]) * 0.05
        vein = np.abs(np.sin((u2 * 0.0045 + turb) * math.pi))
        vein2 = np.abs(np.sin((u2 * 0.0021 + v2 * 0.003 + turb * 1.3 + 0.7) * math.pi))
        width = 0.012 + 0.05 * np.clip(_smooth_field(rng, h2, w2, 4), 0, 1) ** 2
        dark = np.exp(-vein / width) * 0.32 + np.exp(-vein2 / (width * 0.5)) * 0.12
        dark = cv2.resize(cv2.GaussianBlur(dark, (0, 0), 0.7), (w, h), interpolation=cv2.INTER_LINEAR)
        shade = 1.0 - dark + 0.03 * low + 0.012 * fine
        tint = np.array([0.96, 0.97, 1.0], np.float32)
        img = shade[..., None] * base * np.where(dark[..., None] > 0.1, tint, 1.0)
    elif tex == "speckle":
        big = noise.smooth_affine(h, w, [[0.6, 0, 0], [0, 0.6, 0]])
        gs = rng.uniform(1.2, 3.0)              # grain size in px (small = fine concrete)
        gh, gw = max(2, int(h / gs)), max(2, int(w / gs))
        dots = cv2.resize(rng.random((gh, gw), dtype=np.float32) * 2 - 1, (w, h),
                          interpolation=cv2.INTER_LINEAR)
        dots2 = cv2.resize(rng.random((gh, gw), dtype=np.float32) * 2 - 1, (w, h),
                           interpolation=cv2.INTER_LINEAR)
        shade = 0.93 + 0.06 * big + 0.05 * low + 0.06 * fine
        dens = rng.uniform(0.55, 0.75)
        shade = np.where(dots > dens, shade * 0.55, shade)
        shade = np.where(dots < -dens, shade * 1.3, shade)
        img = shade[..., None] * base
        tint = _random_hue(rng) * 0.5 + base * 0.5
        img = np.where((dots2 > 0.8)[..., None], tint, img)
    elif tex == "fabric":
        k = rng.uniform(0.9, 1.6)
        var = noise.smooth_affine(h, w, [[2.0, 0, 0], [0, 2.0, 0]])
        weave = 0.5 * (np.sin(u * k) + np.sin(v * k)) * (0.6 + 0.4 * var)
        shade = 0.92 + 0.06 * weave + 0.05 * low + 0.07 * fine
        img = shade[..., None] * base
    elif tex == "tiles":
        size = rng.uniform(55, 100)
        tu, tv = np.floor(u / size), np.floor(v / size)
        toff = np.sin(tu * 12.99 + tv * 78.23 + rng.uniform(0, 6.28)) * 0.05
        gu = np.abs(u / size - np.round(u / size)) * size
        gv = np.abs(v / size - np.round(v / size)) * size
        grout = (np.minimum(gu, gv) < 1.6)
        shade = 0.95 + toff + 0.04 * low + 0.02 * fine
        img = shade[..., None] * base
        img = np.where(grout[..., None], base * 0.6, img)
    elif tex == "checker":
        size = rng.uniform(30, 60)
        odd = ((np.floor(u / size) + np.floor(v / size)) % 2) == 1
        other = np.array([240, 236, 226], np.float32)
        weave = 0.5 * (np.sin(u * 1.3) * np.sin(v * 1.3))
        shade = 0.93 + 0.04 * weave + 0.04 * low + 0.05 * fine
        img = shade[..., None] * np.where(odd[..., None], other, base)
    elif tex == "metal":
        M = np.array([[-2.0 * sa, 2.0 * ca, float(noise.st_off)], [0, 0, 0]], np.float32)
        streak = cv2.warpAffine(noise.streak[None, :], M, (w, h),
                                flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP,
                                borderMode=cv2.BORDER_WRAP)
        shade = 0.9 + 0.05 * streak + 0.1 * (u / max(h, w)) + 0.04 * low + 0.02 * fine
        img = shade[..., None] * base
    elif tex == "glass":
        band = np.exp(-(((u + v * 0.3) / max(h, w) * 3.0) % 1.0 - 0.5) ** 2 / 0.01)
        shade = 0.85 + 0.08 * low + 0.015 * fine
        img = shade[..., None] * base + band[..., None] * 40.0
    elif tex == "plastic":
        step = rng.uniform(22, 34)
        gu = np.abs(xs / step - np.round(xs / step)) * step
        gv = np.abs(ys / step - np.round(ys / step)) * step
        grid = (np.minimum(gu, gv) < 0.7)
        shade = 0.96 + 0.03 * low + 0.015 * fine
        img = shade[..., None] * base
        img = np.where(grid[..., None], img * 0.78 + 40, img)
    elif tex == "rubber":
        shade = 0.95 + 0.04 * low + 0.08 * fine
        img = shade[..., None] * base
    else:  # flat, paper, ceramic
        shade = 0.97 + 0.03 * low + 0.015 * fine
        img = shade[..., None] * base
    return np.ascontiguousarray(img, dtype=np.float32)


# ==========================================================================
# object appearance
# ==========================================================================
def _shade_part(mat: Material, base: np.ndarray, pu, pv, gx, gy, edge, light_uv, noise: _Noise,
                rng) -> np.ndarray:
    """Colours (n, 3) float32 for the pixels of one part.  pu/pv: pixel
    coordinates along / across the object's axis; gx/gy: image pixel coords;
    edge: blurred object mask in [0, 1] (1 well inside)."""
    tex = mat.texture
    n = pu.shape[0]
    if n == 0:
        return np.zeros((0, 3), np.float32)
    fine = noise.f(gx, gy)
    umin, umax = float(pu.min()), float(pu.max())
    vmin, vmax = float(pv.min()), float(pv.max())
    ur, vr = max(umax - umin, 1.0), max(vmax - vmin, 1.0)
    t = (pv - vmin) / vr                      # across-part 0..1
    lu, lv = light_uv
    hu = (umin + umax) / 2 + lu * 0.22 * ur   # highlight centre
    hv = (vmin + vmax) / 2 + lv * 0.22 * vr
    white = np.float32(255.0)
    shade = np.ones(n, np.float32)
    spec = np.zeros(n, np.float32)
    if tex == "metal":
        t0 = 0.3 + 0.4 * rng.random()
        shade = 0.62 + 0.45 * np.maximum(np.sin(np.clip(t, 0, 1) * math.pi), 0.0) ** 0.7
        shade = shade + 0.07 * noise.st(pv * 3.0 + 500)
        spec = 0.75 * np.exp(-((t - t0) / 0.09) ** 2) + 0.15 * np.exp(-((t - t0 - 0.35) / 0.05) ** 2)
        shade = shade * (0.9 + 0.1 * edge)
    elif tex == "grain":
        period = 3.0 + 3.0 * rng.random()
        warp = noise.s(pu * 0.05 + 40, pv * 0.35 + 90) * 1.8
        g = np.sin((pv / period + warp) * 2 * math.pi)
        shade = (0.86 + 0.09 * g + 0.03 * fine) * (0.75 + 0.25 * edge)
        spec = 0.08 * np.exp(-((t - 0.4) / 0.25) ** 2)
    elif tex == "speckle":
        big = noise.s(gx * 0.7 + 13, gy * 0.7 + 31)
        shade = (0.9 + 0.08 * big + 0.08 * fine) * (0.65 + 0.35 * edge)
        dots = noise.f(gx * 5 + 3, gy * 7 + 1)
        shade = np.where(dots > 0.9, shade * 0.8, shade)
        spec = 0.12 * np.exp(-((pu - hu) ** 2 + (pv - hv) ** 2) / (2 * (0.35 * max(ur, vr)) ** 2))
    elif tex == "fabric":
        k = 1.4
        weave = np.sin(pu * k) * np.sin(pv * k)
        shade = (0.9 + 0.07 * weave + 0.06 * fine) * (0.6 + 0.4 * edge)
    elif tex == "glass":
        shade = 0.95 + 0.05 * edge
        rim = np.clip(1.0 - edge, 0, 1) * 1.6
        streak = np.exp(-((t - 0.28) / 0.07) ** 2)
        spec = np.clip(0.55 * rim + 0.6 * streak, 0, 1)
    elif tex in ("plastic", "ceramic"):
        sig = (0.28 if tex == "plastic" else 0.18) * max(min(ur, vr), 0.5 * max(ur, vr))
        d2 = (pu - hu) ** 2 + (pv - hv) ** 2
        amp = 0.32 if tex == "plastic" else 0.55
        spec = amp * np.exp(-d2 / (2 * sig * sig))
        shade = (0.8 + 0.2 * edge) * (0.97 + 0.03 * fine) * (0.93 + 0.1 * np.sin(t * math.pi))
    elif tex == "rubber":
        shade = (0.9 + 0.08 * fine) * (0.7 + 0.3 * edge)
        spec = 0.05 * np.exp(-((t - 0.35) / 0.2) ** 2)
    elif tex == "paper":
        shade = (0.95 + 0.03 * fine + 0.02 * noise.s(gx + 3.0, gy + 5.0)) * (0.9 + 0.1 * edge)
    elif tex == "marble":
        turb = noise.s(gx * 0.6 + 70, gy * 0.6 + 20) * 2.0
        vein = np.abs(np.sin((pu * 0.03 + turb) * math.pi))
        shade = (1.0 - 0.3 * np.exp(-vein / 0.06)) * (0.8 + 0.2 * edge)
        spec = 0.2 * np.exp(-((pu - hu) ** 2 + (pv - hv) ** 2) / (2 * (0.3 * max(ur, vr)) ** 2))
    else:  # flat
        shade = (0.96 + 0.03 * fine) * (0.8 + 0.2 * edge)
    col = base[None, :] * shade[:, None]
    col = col + (white - col) * spec[:, None]
    return col


# ==========================================================================
# the scene
# ==========================================================================
@dataclass
class _Placed:
    index: int
    cx: float
    cy: float
    L: float


def _mat_of(catalog: Catalog, name: Any, fallback: Sequence[str], rng) -> Material:
    if isinstance(name, str) and name in catalog.materials:
        return catalog.materials[name]
    return catalog.materials[fallback[int(rng.integers(len(fallback)))]]


def render_scene(objects: Sequence[Mapping], surface: str, catalog: Catalog, *,
                 width: int = 416, height: int = 416, rng: np.random.Generator,
                 min_visible: float = 0.6, max_tries: int = 50,
                 min_part_visible: float = 0.3, min_in_frame: float = 0.9,
                 overlap_bias: float = 0.4) -> Rendered:
    """Render ``objects`` on ``surface``; see the module docstring."""
    surf = catalog.get_surface(surface)
    if surf is None:
        raise ValueError(f"unknown surface {surface!r} (known: {list(catalog.surface_phrases)})")
    if width < 16 or height < 16:
        raise ValueError("image too small")
    H, W = int(height), int(width)
    scale = min(H, W) / 416.0
    n_obj = len(objects)

    # ---- which objects can be drawn; label ids --------------------------
    unrendered: list[tuple[int, str, str]] = []
    cat_objs: list[CatalogObject | None] = []
    label_ids: list[list[int]] = []
    next_label = 1
    for i, o in enumerate(objects):
        key = o.get("key") if isinstance(o, Mapping) else None
        cobj = catalog.get(key) if isinstance(key, str) else None
        if cobj is None:
            unrendered.append((i, REASON_NO_GEOMETRY, f"catalog has no object {key!r}"))
            cat_objs.append(None)
            label_ids.append([])
            continue
        parts = _spec_parts(o)
        if parts != list(cobj.part_names):
            unrendered.append((i, REASON_PART_MISMATCH,
                               f"parts {parts} != catalog parts {list(cobj.part_names)} of {key!r}"))
            cat_objs.append(None)
            label_ids.append([])
            continue
        cat_objs.append(cobj)
        label_ids.append(list(range(next_label, next_label + len(cobj.parts))))
        next_label += len(cobj.parts)
    n_labels = next_label

    # ---- scene-wide randomness -------------------------------------------
    noise = _Noise(rng)
    img = _background(surf, H, W, rng, noise)
    light = rng.uniform(0, 2 * math.pi)
    ldx, ldy = math.cos(light), math.sin(light)          # direction towards the light
    shadow_len = rng.uniform(2.5, 8.0) * scale
    shadow_blur = rng.uniform(2.0, 4.5) * scale
    shadow_strength = rng.uniform(0.28, 0.5)
    sdx, sdy = int(round(-ldx * shadow_len)), int(round(-ldy * shadow_len))

    labels = np.zeros((H, W), dtype=np.int32)
    drawn_px = np.zeros(n_labels, dtype=np.int64)      # in-frame pixels each part drew
    visible_px = np.zeros(n_labels, dtype=np.int64)    # currently visible
    poses: list[dict | None] = [None] * n_obj
    placed: list[_Placed] = []
    depth = 0

    for i, cobj in enumerate(cat_objs):
        if cobj is None:
            continue
        geom = object_geometry(cobj)
        lo_len, hi_len = cobj.length[0] * scale, cobj.length[1] * scale
        ids = np.asarray(label_ids[i], dtype=np.int64)
        others = [p.index for p in placed]
        accepted = None
        for t in range(max_tries):
            L = rng.uniform(lo_len, hi_len)
            if t >= max_tries // 2:            # later tries: shrink towards the minimum
                L = lo_len + (L - lo_len) * (1.0 - t / max_tries)
            angle = rng.uniform(0.0, 360.0)
            flip = bool(rng.random() < 0.5)
            lo, hi = _extents(geom, L, angle, flip)
            ext = hi - lo
            slack = 0.04 * ext
            if placed and rng.random() < overlap_bias:
                q = placed[int(rng.integers(len(placed)))]
                r = rng.uniform(0.25, 0.6) * (q.L + L) / 2
                th = rng.uniform(0, 2 * math.pi)
                cx, cy = q.cx + r * math.cos(th), q.cy + r * math.sin(th)
            else:
                ax0, ax1 = -lo[0] - slack[0], W - hi[0] + slack[0]
                ay0, ay1 = -lo[1] - slack[1], H - hi[1] + slack[1]
                cx = rng.uniform(ax0, ax1) if ax1 > ax0 else (ax0 + ax1) / 2
                cy = rng.uniform(ay0, ay1) if ay1 > ay0 else (ay0 + ay1) / 2
            # cheap frame test on the extents
            bx0, bx1 = max(cx + lo[0], 0.0), min(cx + hi[0], float(W))
            by0, by1 = max(cy + lo[1], 0.0), min(cy + hi[1], float(H))
            if bx1 <= bx0 or by1 <= by0:
                continue
            if (bx1 - bx0) * (by1 - by0) < 0.75 * ext[0] * ext[1]:
                continue
            x0, y0, plab = _raster_local(geom, L, angle, flip, cx, cy)
            full = np.bincount(plab.ravel(), minlength=len(ids) + 1)[1:]
            sx0, sy0 = max(0, x0), max(0, y0)
            sx1, sy1 = min(W, x0 + plab.shape[1]), min(H, y0 + plab.shape[0])
            if sx1 <= sx0 or sy1 <= sy0:
                continue
            inner = plab[sy0 - y0:sy1 - y0, sx0 - x0:sx1 - x0]
            inf = np.bincount(inner.ravel(), minlength=len(ids) + 1)[1:]
            if (full == 0).any() or inf.sum() < min_in_frame * full.sum():
                continue
            if (inf < 0.5 * full).any():
                continue
            under = labels[sy0:sy1, sx0:sx1][inner > 0]
            if others:
                loss = np.bincount(under, minlength=n_labels)
                loss[0] = 0
                new_vis = visible_px - loss
                ok = True
                for j in others:
                    jid = label_ids[j]
                    if new_vis[jid].sum() < min_visible * drawn_px[jid].sum():
                        ok = False
                        break
                    if (new_vis[jid] < min_part_visible * drawn_px[jid]).any():
                        ok = False
                        break
                if not ok:
                    continue
                visible_px = new_vis
            accepted = (L, angle, flip, cx, cy, x0, y0, plab, inner, inf, (sx0, sy0, sx1, sy1))
            break
        if accepted is None:
            unrendered.append((i, REASON_NO_ROOM,
                               f"could not place {cobj.key!r} in {max_tries} tries"))
            label_ids[i] = []
            continue
        L, angle, flip, cx, cy, x0, y0, plab, inner, inf, (sx0, sy0, sx1, sy1) = accepted
        drawn_px[ids] = inf
        visible_px[ids] = inf
        sub = labels[sy0:sy1, sx0:sx1]
        m = inner > 0
        sub[m] = ids[inner[m].astype(np.int64) - 1]

        _paint_object(img, objects[i], cobj, catalog, plab, x0, y0, L, angle, flip, cx, cy,
                      (sdx, sdy, shadow_blur, shadow_strength), (ldx, ldy), noise, rng, H, W)
        poses[i] = {"cx": float(cx), "cy": float(cy), "angle_deg": float(angle),
                    "length_px": float(L), "depth": depth, "flip": flip}
        depth += 1
        placed.append(_Placed(index=i, cx=cx, cy=cy, L=L))

    # ---- global lighting, noise ------------------------------------------
    ys = np.linspace(-0.5, 0.5, H, dtype=np.float32)[:, None]
    xs = np.linspace(-0.5, 0.5, W, dtype=np.float32)[None, :]
    gain = rng.uniform(0.12, 0.32)
    bright = rng.uniform(0.86, 1.08)
    vign = rng.uniform(0.0, 0.35)
    light_map = bright * (1.0 + gain * (xs * ldx + ys * ldy)) * (1.0 - vign * (xs * xs + ys * ys))
    img *= light_map[..., None]
    sigma = rng.uniform(1.0, 3.5) * 1.7            # uniform [-1, 1] noise has std 0.58
    img += (noise.fine_image(H, W, salt=1) * np.float32(sigma))[..., None]
    warm = rng.uniform(-6, 6)
    img[..., 0] += warm
    img[..., 2] -= warm
    image = np.clip(img, 0, 255).astype(np.uint8)

    # ---- masks -------------------------------------------------------------
    object_masks: list[np.ndarray] = []
    part_masks: list[list[np.ndarray]] = []
    for i in range(n_obj):
        ids = label_ids[i]
        if ids:
            pm = [labels == lid for lid in ids]
        else:                                       # unrendered: one empty mask per given part
            pm = [np.zeros((H, W), dtype=bool) for _ in _spec_parts(objects[i])]
        if ids:
            om = (labels >= ids[0]) & (labels <= ids[-1])
        else:
            om = np.zeros((H, W), dtype=bool)
        object_masks.append(om)
        part_masks.append(pm)
    unrendered.sort(key=lambda r: r[0])
    return Rendered(image=image, object_masks=object_masks, part_masks=part_masks, poses=poses,
                    unrendered=unrendered, labels=labels, label_ids=[list(x) for x in label_ids])


def _spec_parts(o: Any) -> list:
    if not isinstance(o, Mapping):
        return []
    parts = o.get("parts")
    try:
        return list(parts) if parts is not None else []
    except TypeError:
        return []


def _paint_object(img, spec: Mapping, cobj: CatalogObject, catalog: Catalog, plab, x0, y0,
                  L, angle, flip, cx, cy, shadow, light_xy, noise: _Noise, rng, H, W) -> None:
    sdx, sdy, sblur, sstr = shadow
    ph, pw = plab.shape
    # --- shadow: blurred, offset silhouette darkening what is underneath
    pad = int(math.ceil(3 * sblur)) + max(abs(sdx), abs(sdy)) + 1
    gx0, gy0 = x0 - pad, y0 - pad
    big = np.zeros((ph + 2 * pad, pw + 2 * pad), dtype=np.float32)
    big[pad + sdy:pad + sdy + ph, pad + sdx:pad + sdx + pw] = (plab > 0)
    big = cv2.GaussianBlur(big, (0, 0), sblur)
    sx0, sy0 = max(0, gx0), max(0, gy0)
    sx1, sy1 = min(W, gx0 + big.shape[1]), min(H, gy0 + big.shape[0])
    if sx1 > sx0 and sy1 > sy0:
        sh = big[sy0 - gy0:sy1 - gy0, sx0 - gx0:sx1 - gx0]
        img[sy0:sy1, sx0:sx1] *= (1.0 - sstr * sh)[..., None]

    # --- edge softness field (1 inside, ~0.5 on the outline)
    mask = (plab > 0).astype(np.float32)
    eb = max(1.2, 0.018 * L)
    edge = cv2.GaussianBlur(mask, (0, 0), eb)
    edge = np.clip((edge - 0.5) * 2.0, 0.0, 1.0) * 0.6 + 0.4 * mask

    # part boundaries inside the object get a thin dark seam
    seam = np.zeros_like(plab, dtype=bool)
    dh = (plab[:, 1:] != plab[:, :-1]) & (plab[:, 1:] > 0) & (plab[:, :-1] > 0)
    dv = (plab[1:, :] != plab[:-1, :]) & (plab[1:, :] > 0) & (plab[:-1, :] > 0)
    seam[:, 1:] |= dh
    seam[1:, :] |= dv

    a = math.radians(angle)
    c, s = math.cos(a), math.sin(a)
    fs = -1.0 if flip else 1.0
    ldx, ldy = light_xy
    light_uv = (ldx * c + ldy * s, fs * (-ldx * s + ldy * c))

    # --- colours per part
    obj_mat = _mat_of(catalog, spec.get("material"), cobj.materials, rng)
    cword = spec.get("color")
    word_rgb = catalog.colors.get(cword) if isinstance(cword, str) else None
    obj_hue = _random_hue(rng)

    sx0, sy0 = max(0, x0), max(0, y0)
    sx1, sy1 = min(W, x0 + pw), min(H, y0 + ph)
    if sx1 <= sx0 or sy1 <= sy0:
        return
    inner = plab[sy0 - y0:sy1 - y0, sx0 - x0:sx1 - x0]
    inner_edge = edge[sy0 - y0:sy1 - y0, sx0 - x0:sx1 - x0]
    inner_seam = seam[sy0 - y0:sy1 - y0, sx0 - x0:sx1 - x0]
    for pi, part in enumerate(cobj.parts):
        if part.materials:
            mat = catalog.materials[part.materials[int(rng.integers(len(part.materials)))]]
            if part.color is not None:
                rgb = part.color
            elif mat.color is not None:
                rgb = mat.color
            else:
                rgb = _random_hue(rng)
        else:
            mat = obj_mat
            if word_rgb is not None:
                rgb = word_rgb
            elif part.color is not None:
                rgb = part.color
            elif mat.color is not None:
                rgb = mat.color
            else:
                rgb = obj_hue
        base = _jitter(rng, rgb, mat.jitter)
        yy, xx = np.nonzero(inner == pi + 1)
        if yy.size == 0:
            continue
        gx = xx + sx0
        gy = yy + sy0
        dx = gx.astype(np.float32) - np.float32(cx)
        dy = gy.astype(np.float32) - np.float32(cy)
        pu = dx * c + dy * s
        pv = fs * (-dx * s + dy * c)
        e = inner_edge[yy, xx]
        col = _shade_part(mat, base, pu, pv, gx, gy, e, light_uv, noise, rng)
        sm = inner_seam[yy, xx]
        if sm.any():
            col[sm] *= 0.72
        if mat.alpha < 1.0:
            a_ = np.float32(mat.alpha)
            img[gy, gx] = img[gy, gx] * (1 - a_) + col * a_
        else:
            img[gy, gx] = col
