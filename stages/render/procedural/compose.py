"""The scene: :func:`render_scene` places the catalog objects on a textured
table surface and draws them, with exact visible masks.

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

Poses: see :mod:`stages.render.procedural.geometry`.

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

import math
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np

from domain.catalog import Catalog, CatalogObject
from stages.render.procedural.geometry import extents, object_geometry, raster_local
from stages.render.procedural.shading import paint_object
from stages.render.procedural.texture import Noise, background

__all__ = ["Rendered", "render_scene", "REASON_NO_GEOMETRY", "REASON_PART_MISMATCH", "REASON_NO_ROOM"]

REASON_NO_GEOMETRY = "no_geometry"
REASON_PART_MISMATCH = "part_mismatch"
REASON_NO_ROOM = "no_room"


@dataclass(frozen=True)
class Rendered:
    image: np.ndarray                          # (H, W, 3) uint8 RGB
    object_masks: list[np.ndarray]             # per input object, (H, W) bool, visible pixels
    part_masks: list[list[np.ndarray]]         # per object, per part in its `parts` order, (H, W)
    #                                            bool; unrendered: one all-False mask per given part
    poses: list[dict | None]                   # per object pose (see geometry.py) or None
    unrendered: list[tuple[int, str, str]]     # (object_index, reason_code, detail)
    labels: np.ndarray | None = None           # (H, W) int32 label map (0 = background)
    label_ids: list[list[int]] | None = None   # per object, per part: its label in `labels`


# ==========================================================================
# the scene
# ==========================================================================
@dataclass
class _Placed:
    index: int
    cx: float
    cy: float
    L: float


@dataclass(frozen=True)
class _Rules:
    """The placement rules of :func:`render_scene` (see the module docstring)."""

    min_visible: float
    max_tries: int
    min_part_visible: float
    min_in_frame: float
    overlap_bias: float


@dataclass
class _Board:
    """What placement checks a new object against, updated as objects are drawn."""

    labels: np.ndarray                 # (H, W) int32 label map
    drawn_px: np.ndarray               # in-frame pixels each part drew
    visible_px: np.ndarray             # currently visible
    label_ids: list[list[int]]         # per object, per part (emptied for an object that found no room)
    placed: list[_Placed]              # the objects drawn so far, in draw order


@dataclass(frozen=True)
class _Accepted:
    """A pose that passed every placement rule, with its raster."""

    L: float
    angle: float
    flip: bool
    cx: float
    cy: float
    x0: int
    y0: int
    plab: np.ndarray                   # raster_local's crop
    inner: np.ndarray                  # its in-frame window
    inf: np.ndarray                    # in-frame pixels per part
    box: tuple[int, int, int, int]     # (sx0, sy0, sx1, sy1): the window in the image
    visible_px: np.ndarray             # the board's visible pixels once this object covers its part


def render_scene(objects: Sequence[Mapping], surface: str, catalog: Catalog, *,
                 width: int = 416, height: int = 416, rng: np.random.Generator,
                 min_visible: float = 0.6, max_tries: int = 50,
                 min_part_visible: float = 0.3, min_in_frame: float = 0.9,
                 overlap_bias: float = 0.4) -> Rendered:
    """Render ``objects`` on ``surface``; see the module docstring.

    Steps, in the order they draw from ``rng``: the scene's noise offsets and background, the light
    (:func:`_light`), then for each drawable object its placement (:func:`_place`) and paint, and last
    the global lighting and sensor noise (:func:`_finish`). :func:`_drawable` and :func:`_masks` draw
    nothing."""
    surf = catalog.get_surface(surface)
    if surf is None:
        raise ValueError(f"unknown surface {surface!r} (known: {list(catalog.surface_phrases)})")
    if width < 16 or height < 16:
        raise ValueError("image too small")
    H, W = int(height), int(width)
    scale = min(H, W) / 416.0
    n_obj = len(objects)
    rules = _Rules(min_visible=min_visible, max_tries=max_tries, min_part_visible=min_part_visible,
                   min_in_frame=min_in_frame, overlap_bias=overlap_bias)

    unrendered, cat_objs, label_ids, n_labels = _drawable(objects, catalog)

    # ---- scene-wide randomness -------------------------------------------
    noise = Noise(rng)
    img = background(surf, H, W, rng, noise)
    light_xy, shadow = _light(rng, scale)

    board = _Board(labels=np.zeros((H, W), dtype=np.int32), drawn_px=np.zeros(n_labels, dtype=np.int64),
                   visible_px=np.zeros(n_labels, dtype=np.int64), label_ids=label_ids, placed=[])
    poses: list[dict | None] = [None] * n_obj
    depth = 0

    for i, cobj in enumerate(cat_objs):
        if cobj is None:
            continue
        geom = object_geometry(cobj)
        lo_len, hi_len = cobj.length[0] * scale, cobj.length[1] * scale
        ids = np.asarray(label_ids[i], dtype=np.int64)
        at = _place(board, geom, lo_len, hi_len, ids, rng, rules, H, W)
        if at is None:
            unrendered.append((i, REASON_NO_ROOM,
                               f"could not place {cobj.key!r} in {max_tries} tries"))
            label_ids[i] = []
            continue
        _draw_labels(board, ids, at)
        paint_object(img, objects[i], cobj, catalog, at.plab, at.x0, at.y0, at.L, at.angle, at.flip, at.cx,
                     at.cy, shadow, light_xy, noise, rng, H, W)
        poses[i] = {"cx": float(at.cx), "cy": float(at.cy), "angle_deg": float(at.angle),
                    "length_px": float(at.L), "depth": depth, "flip": at.flip}
        depth += 1
        board.placed.append(_Placed(index=i, cx=at.cx, cy=at.cy, L=at.L))

    image = _finish(img, noise, rng, light_xy, H, W)
    object_masks, part_masks = _masks(objects, board.labels, label_ids, H, W)
    unrendered.sort(key=lambda r: r[0])
    return Rendered(image=image, object_masks=object_masks, part_masks=part_masks, poses=poses,
                    unrendered=unrendered, labels=board.labels, label_ids=[list(x) for x in label_ids])


def _drawable(objects: Sequence[Mapping], catalog: Catalog):
    """Which objects can be drawn, and their label ids: ``(unrendered, catalog objects (None: not
    drawable), label ids per object and part, number of labels with the background's 0)``."""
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
    return unrendered, cat_objs, label_ids, n_labels


def _light(rng, scale: float):
    """The light direction and the shadow it casts: ``((ldx, ldy), (sdx, sdy, blur, strength))``."""
    light = rng.uniform(0, 2 * math.pi)
    ldx, ldy = math.cos(light), math.sin(light)          # direction towards the light
    shadow_len = rng.uniform(2.5, 8.0) * scale
    shadow_blur = rng.uniform(2.0, 4.5) * scale
    shadow_strength = rng.uniform(0.28, 0.5)
    sdx, sdy = int(round(-ldx * shadow_len)), int(round(-ldy * shadow_len))
    return (ldx, ldy), (sdx, sdy, shadow_blur, shadow_strength)


def _place(board: _Board, geom, lo_len: float, hi_len: float, ids: np.ndarray, rng, rules: _Rules,
           H: int, W: int) -> _Accepted | None:
    """Rejection-sample a pose for one object (None: no room in ``rules.max_tries``)."""
    max_tries, overlap_bias = rules.max_tries, rules.overlap_bias
    min_in_frame, min_visible, min_part_visible = rules.min_in_frame, rules.min_visible, rules.min_part_visible
    labels, drawn_px, visible_px = board.labels, board.drawn_px, board.visible_px
    label_ids, placed = board.label_ids, board.placed
    n_labels = len(drawn_px)
    others = [p.index for p in placed]
    accepted = None
    for t in range(max_tries):
        L = rng.uniform(lo_len, hi_len)
        if t >= max_tries // 2:            # later tries: shrink towards the minimum
            L = lo_len + (L - lo_len) * (1.0 - t / max_tries)
        angle = rng.uniform(0.0, 360.0)
        flip = bool(rng.random() < 0.5)
        lo, hi = extents(geom, L, angle, flip)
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
        x0, y0, plab = raster_local(geom, L, angle, flip, cx, cy)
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
        accepted = _Accepted(L, angle, flip, cx, cy, x0, y0, plab, inner, inf, (sx0, sy0, sx1, sy1), visible_px)
        break
    return accepted


def _draw_labels(board: _Board, ids: np.ndarray, at: _Accepted) -> None:
    """Commit an accepted pose: its parts' pixel counts and its labels, on top of what is drawn."""
    sx0, sy0, sx1, sy1 = at.box
    board.visible_px = at.visible_px
    board.drawn_px[ids] = at.inf
    board.visible_px[ids] = at.inf
    sub = board.labels[sy0:sy1, sx0:sx1]
    m = at.inner > 0
    sub[m] = ids[at.inner[m].astype(np.int64) - 1]


def _finish(img: np.ndarray, noise: Noise, rng, light_xy, H: int, W: int) -> np.ndarray:
    """Global lighting (gradient towards the light, brightness, vignette), sensor noise and white
    balance on the float image; the uint8 RGB image."""
    ldx, ldy = light_xy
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
    return np.clip(img, 0, 255).astype(np.uint8)


def _masks(objects: Sequence[Mapping], labels: np.ndarray, label_ids: list[list[int]], H: int, W: int):
    """``(object masks, part masks)``, each exactly ``labels == id`` (empty for an unrendered object)."""
    object_masks: list[np.ndarray] = []
    part_masks: list[list[np.ndarray]] = []
    for i in range(len(objects)):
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
    return object_masks, part_masks


def _spec_parts(o: Any) -> list:
    if not isinstance(o, Mapping):
        return []
    parts = o.get("parts")
    try:
        return list(parts) if parts is not None else []
    except TypeError:
        return []
