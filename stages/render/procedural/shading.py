"""Object appearance: a drawn object's shadow, edge softness, part seams and per-part colours
(:func:`paint_object`), and the material shading of one part's pixels.
"""
from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

import cv2
import numpy as np

from domain.catalog import Catalog, CatalogObject, Material
from stages.render.procedural.texture import Noise, jitter, random_hue

__all__ = ["paint_object"]


def _shade_part(mat: Material, base: np.ndarray, pu, pv, gx, gy, edge, light_uv, noise: Noise,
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


def _mat_of(catalog: Catalog, name: Any, fallback: Sequence[str], rng) -> Material:
    if isinstance(name, str) and name in catalog.materials:
        return catalog.materials[name]
    return catalog.materials[fallback[int(rng.integers(len(fallback)))]]


def paint_object(img, spec: Mapping, cobj: CatalogObject, catalog: Catalog, plab, x0, y0,
                 L, angle, flip, cx, cy, shadow, light_xy, noise: Noise, rng, H, W) -> None:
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
    obj_hue = random_hue(rng)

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
                rgb = random_hue(rng)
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
        base = jitter(rng, rgb, mat.jitter)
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
