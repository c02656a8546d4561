"""Noise and textures: the constant noise tables, a scene's view of them, colour jitter and the
table-surface backgrounds.

The tables are built once from a fixed seed (they are not scene randomness); a scene varies them through
offsets drawn from its ``rng`` (:class:`Noise`). Every other draw comes from the ``rng`` passed in.
"""
from __future__ import annotations

import colorsys
import math
from typing import Sequence

import cv2
import numpy as np

from domain.catalog import Surface

__all__ = ["Noise", "jitter", "random_hue", "background"]

_TEX = 256                      # size of the smooth noise table
_FINE = 1024                    # size of the white noise table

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


class Noise:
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


def jitter(rng, color, j) -> np.ndarray:
    """Brightness variation of +-j plus a smaller per-channel (hue) variation."""
    c = np.asarray(color, dtype=np.float32)
    if j > 0:
        c = c + np.float32(rng.uniform(-j, j))
        c = c + rng.uniform(-j / 3.0, j / 3.0, size=3).astype(np.float32)
    return np.clip(c, 0, 255)


def random_hue(rng) -> np.ndarray:
    h = rng.random()
    s = 0.35 + 0.5 * rng.random()
    v = 0.45 + 0.45 * rng.random()
    return np.array(colorsys.hsv_to_rgb(h, s, v), dtype=np.float32) * 255


# ==========================================================================
# backgrounds
# ==========================================================================
def background(surf: Surface, h: int, w: int, rng, noise: Noise) -> np.ndarray:
    base = jitter(rng, surf.color, surf.jitter)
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
        tint = random_hue(rng) * 0.5 + base * 0.5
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
