"""Depth images for the procedural renderer: a top-down pinhole camera over the support surface.

Pure functions, no file I/O::

    depth_mm = depth_map(scene["objects"], rendered.poses, catalog, width=416, height=416,
                         params=DepthParams(), rng=np.random.default_rng(0))
    png = encode_depth_png(depth_mm)          # uint16 millimetres, 16-bit single-channel PNG
    back = decode_depth_png(png)              # (H, W) float32 millimetres, 0 = no depth

Model (all lengths in millimetres unless a name says ``_px``):

* **Camera.** A pinhole camera looks straight down (optical axis = -surface normal when there is no
  tilt). Depth is the z coordinate along the optical axis, as depth sensors report it. The principal
  point is the image centre ``((W - 1) / 2, (H - 1) / 2)`` (pixel centres at integers, as in
  ``schemas/README.md``). ``params.mm_per_px`` is the pixel size on the surface for a 416 px image; it is
  scaled by ``416 / min(H, W)`` so the scene keeps its physical size at other resolutions, and the
  focal length is ``f = camera_distance_mm / mm_per_px`` pixels.
* **Surface.** A plane through the point at ``camera_distance_mm`` on the optical axis, tilted by a
  random angle ``t`` in ``[0, tilt_deg]`` towards a random direction ``phi``: pixel ``(u, v)`` sees it at
  ``z = D / (1 + tan(t) * (cos(phi) * x + sin(phi) * y))`` with ``x = (u - cu) / f``, ``y = (v - cv) / f``
  (:func:`surface_depth`).
* **Objects.** Each object lies on the surface with the footprint the renderer drew
  (:func:`stages.render.procedural.raster_local` at its pose). Every part gets a height profile from
  its catalog shapes (:func:`height_map`): a part whose shapes are all ``ellipse`` / ``ring`` is a dome
  ``T * sqrt(1 - (1 - d / dmax)^2)``, with ``d`` the distance transform (px) of the part's own full
  footprint (other parts and objects ignored) and ``dmax`` its maximum; any other part is flat at ``T``.
  A part named like a handle (:data:`HANDLE_WORDS`) is raised by ``handle_lift_mm`` on top of that.
  The thickness is ``T = clip(thickness_ratio * width, min_thickness_mm, max_thickness_mm)`` with
  ``width = 2 * dmax * mm_per_px`` (mm), the part's width across its thickest point.
* **Stacking.** Objects are placed in draw order (the pose's ``depth`` field, higher = later = on top,
  as the renderer draws them). An object's base is the highest height already in the scene under its
  full in-frame footprint; where it is drawn it replaces what is below, exactly like the renderer's
  label map, so the visible owner of every pixel is the object the label map names.
* **Depth** = surface depth - height (heights are measured along the optical axis; with tilts of a few
  degrees the difference to the surface normal is below 0.2 %), plus Gaussian sensor noise with
  standard deviation ``noise_mm`` on every pixel.

Randomness: the tilt angle, tilt direction and noise are drawn, in that order, from ``rng`` only; the
same inputs and the same seeded generator give identical arrays.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np
from scipy import ndimage

from domain.catalog import Catalog, CatalogObject
from pipeline.config import require
from stages.render.procedural import object_geometry, raster_local

__all__ = ["DepthParams", "HANDLE_WORDS", "REF_SIZE", "pixel_mm", "part_kind", "surface_depth",
           "height_map", "depth_map"]  # the PNG codec lives in domain/images.py

REF_SIZE = 416  # image side (px) at which ``DepthParams.mm_per_px`` holds
ROUND_SHAPES = frozenset({"ellipse", "ring"})
# A part whose name (or one of its words) is one of these is raised by ``handle_lift_mm``.
HANDLE_WORDS = frozenset({"handle", "handles", "grip", "grips", "strap", "straps", "loop", "loops",
                          "knob", "knobs", "shackle", "bail"})


@dataclass(frozen=True)
class DepthParams:
    """``render.depth`` in params.yaml: the camera and the object height model (see the module doc)."""

    enabled: bool = True
    camera_distance_mm: float = 700.0  # camera centre to the surface along the optical axis at the image centre
    mm_per_px: float = 1.2  # pixel size on the surface at 416 px (scaled by 416 / min(H, W))
    tilt_deg: float = 3.0  # the surface is tilted by a random angle in [0, tilt_deg], random direction
    noise_mm: float = 0.5  # std of the Gaussian noise added to every pixel
    thickness_ratio: float = 0.5  # part thickness T = ratio * part width, clipped to [min, max]
    min_thickness_mm: float = 2.0
    max_thickness_mm: float = 60.0
    handle_lift_mm: float = 8.0  # extra height of handle-like parts (HANDLE_WORDS)

    def __post_init__(self) -> None:
        require(50.0 <= self.camera_distance_mm <= 10_000.0, "camera_distance_mm",
                f"must be in [50, 10000], got {self.camera_distance_mm}")
        require(0.01 <= self.mm_per_px <= 100.0, "mm_per_px", f"must be in [0.01, 100], got {self.mm_per_px}")
        require(0.0 <= self.tilt_deg <= 30.0, "tilt_deg", f"must be in [0, 30], got {self.tilt_deg}")
        require(0.0 <= self.noise_mm <= 50.0, "noise_mm", f"must be in [0, 50], got {self.noise_mm}")
        require(0.0 < self.thickness_ratio <= 10.0, "thickness_ratio",
                f"must be in (0, 10], got {self.thickness_ratio}")
        require(0.0 < self.min_thickness_mm <= 1_000.0, "min_thickness_mm",
                f"must be in (0, 1000], got {self.min_thickness_mm}")
        require(self.min_thickness_mm <= self.max_thickness_mm <= 1_000.0, "max_thickness_mm",
                f"must be in [min_thickness_mm, 1000], got {self.max_thickness_mm}")
        require(0.0 <= self.handle_lift_mm <= 200.0, "handle_lift_mm",
                f"must be in [0, 200], got {self.handle_lift_mm}")
        require(self.max_thickness_mm + self.handle_lift_mm < self.camera_distance_mm / 2, "camera_distance_mm",
                f"must exceed twice max_thickness_mm + handle_lift_mm "
                f"({self.max_thickness_mm + self.handle_lift_mm}), got {self.camera_distance_mm}")


def pixel_mm(width: int, height: int, params: DepthParams) -> float:
    """Pixel size on the surface (mm) for a ``width`` x ``height`` image."""
    return params.mm_per_px * REF_SIZE / min(int(width), int(height))


def part_kind(obj: CatalogObject, part_index: int) -> tuple[bool, bool]:
    """``(round, handle)`` of a catalog part: round iff all its shapes are ellipses or rings; handle iff
    its name, or one of its words (split on non-letters), is in :data:`HANDLE_WORDS`."""
    part = obj.parts[part_index]
    round_ = all(s.type in ROUND_SHAPES for s in part.shapes)
    words = {part.name.lower(), *re.split(r"[^a-z]+", part.name.lower())}
    return round_, bool(words & HANDLE_WORDS)


def surface_depth(width: int, height: int, params: DepthParams, tilt_deg: float = 0.0,
                  tilt_dir_deg: float = 0.0) -> np.ndarray:
    """(H, W) float64: depth (mm, along the optical axis) of the support plane at every pixel, for a plane
    tilted by ``tilt_deg`` towards image direction ``tilt_dir_deg`` (degrees from +x toward +y)."""
    H, W = int(height), int(width)
    f = params.camera_distance_mm / pixel_mm(W, H, params)
    x = (np.arange(W, dtype=np.float64) - (W - 1) / 2) / f
    y = (np.arange(H, dtype=np.float64) - (H - 1) / 2) / f
    k = math.tan(math.radians(tilt_deg))
    a = math.radians(tilt_dir_deg)
    slope = k * (math.cos(a) * x[None, :] + math.sin(a) * y[:, None])
    return params.camera_distance_mm / (1.0 + slope)


def _part_height(mask: np.ndarray, round_: bool, handle: bool, mm_px: float, params: DepthParams) -> np.ndarray:
    """Height (mm, float64, same shape as ``mask``) of one part over its own full footprint ``mask``
    (bool); 0 outside it."""
    # the exact Euclidean distance to the nearest pixel outside the part. scipy's, not OpenCV's: the bytes
    # of cv2.distanceTransform(DIST_MASK_PRECISE) changed with OpenCV's thread count and with whether torch
    # was imported in the process, so the same params gave other depth bytes in another process
    padded = np.pad(mask, 1)
    d = ndimage.distance_transform_edt(padded)[1:-1, 1:-1]
    dmax = float(d.max())
    if dmax <= 0.0:
        return np.zeros(mask.shape, np.float64)
    thickness = min(max(params.thickness_ratio * 2.0 * dmax * mm_px, params.min_thickness_mm),
                    params.max_thickness_mm)
    if round_:
        h = thickness * np.sqrt(np.clip(1.0 - (1.0 - d / dmax) ** 2, 0.0, 1.0))
    else:
        h = np.full(mask.shape, thickness)
    if handle:
        h += params.handle_lift_mm
    return np.where(mask, h, 0.0)


def _overlap(dst_shape, dst_x0: int, dst_y0: int, src_shape, src_x0: int, src_y0: int):
    """Slices ``(dst, src)`` of the common window of two arrays placed at the given pixel origins,
    or None when they do not overlap."""
    x0, y0 = max(dst_x0, src_x0), max(dst_y0, src_y0)
    x1 = min(dst_x0 + dst_shape[1], src_x0 + src_shape[1])
    y1 = min(dst_y0 + dst_shape[0], src_y0 + src_shape[0])
    if x1 <= x0 or y1 <= y0:
        return None
    return ((slice(y0 - dst_y0, y1 - dst_y0), slice(x0 - dst_x0, x1 - dst_x0)),
            (slice(y0 - src_y0, y1 - src_y0), slice(x0 - src_x0, x1 - src_x0)))


def height_map(objects: Sequence[Mapping], poses: Sequence[Mapping | None], catalog: Catalog, width: int,
               height: int, params: DepthParams) -> tuple[np.ndarray, np.ndarray]:
    """Heights above the surface and their owners, deterministic (no randomness).

    ``objects[i]`` is the scene's object record (its ``key`` names the catalog object) and ``poses[i]`` the
    renderer's pose for it (``cx``, ``cy``, ``angle_deg``, ``length_px``, ``flip``, ``depth`` = draw order)
    or None when it was not drawn. Returns ``(heights, owner)``: (H, W) float32 millimetres (0 on the bare
    surface) and (H, W) int32, the index into ``objects`` of the object seen at each pixel (-1: surface).
    ``owner`` equals the renderer's label map (``Rendered.labels`` mapped through ``label_ids``).
    """
    H, W = int(height), int(width)
    mm_px = pixel_mm(W, H, params)
    heights = np.zeros((H, W), np.float64)
    owner = np.full((H, W), -1, np.int32)
    drawn = sorted((int(p["depth"]), i) for i, p in enumerate(poses) if p is not None)
    for _, i in drawn:
        key = objects[i].get("key")
        cobj = catalog.get(key) if isinstance(key, str) else None
        if cobj is None:
            raise ValueError(f"object {i} has a pose but no catalog geometry ({key!r})")
        pose = poses[i]
        at = (float(pose["length_px"]), float(pose.get("angle_deg", 0.0)), bool(pose.get("flip", False)),
              float(pose["cx"]), float(pose["cy"]))
        geom = object_geometry(cobj)
        x0, y0, plab = raster_local(geom, *at)
        win = _overlap((H, W), 0, 0, plab.shape, x0, y0)
        if win is None:
            continue
        img_win, crop_win = win
        foot = plab[crop_win] > 0
        if not foot.any():
            continue
        base = float(heights[img_win][foot].max())
        local = np.zeros(plab.shape, np.float64)  # the object's own height profile, in its crop
        for p in range(len(cobj.parts)):
            visible = plab == p + 1
            if not visible.any():
                continue
            px0, py0, solo = raster_local([g for g in geom if g[0] == p], *at)
            prof = _part_height(solo > 0, *part_kind(cobj, p), mm_px, params)
            pw = _overlap(plab.shape, x0, y0, solo.shape, px0, py0)
            if pw is None:
                continue
            full = np.zeros(plab.shape, np.float64)
            full[pw[0]] = prof[pw[1]]
            local[visible] = full[visible]
        heights[img_win][foot] = base + local[crop_win][foot]
        owner[img_win][foot] = i
    return heights.astype(np.float32), owner


def depth_map(objects: Sequence[Mapping], poses: Sequence[Mapping | None], catalog: Catalog, *, width: int,
              height: int, params: DepthParams, rng: np.random.Generator) -> np.ndarray:
    """(H, W) float32 depth in millimetres along the optical axis: the tilted surface minus the object
    heights of :func:`height_map`, plus noise (see the module doc). Draws, in order: the tilt angle, the
    tilt direction, then (when ``noise_mm > 0``) one standard normal per pixel."""
    tilt = float(rng.uniform(0.0, params.tilt_deg))
    direction = float(rng.uniform(0.0, 360.0))
    depth = surface_depth(width, height, params, tilt, direction)
    heights, _ = height_map(objects, poses, catalog, width, height, params)
    depth -= heights
    if params.noise_mm > 0:
        depth += params.noise_mm * rng.standard_normal(depth.shape)
    return depth.astype(np.float32)


