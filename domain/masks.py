"""Mask encoding: COCO RLE via pycocotools, and boxes from masks.

An encoded mask is ``{"size": [h, w], "counts": str}`` (pycocotools' compressed RLE, column-major),
exactly what ``pycocotools.mask.decode`` takes once ``counts`` is turned back into bytes.
"""

from __future__ import annotations

import numpy as np
from pycocotools import mask as mask_utils


def encode_mask(mask: np.ndarray) -> dict:
    """(H, W) bool/uint8 array -> ``{"size": [h, w], "counts": str}``."""
    mask = np.asarray(mask)
    if mask.ndim != 2:
        raise ValueError(f"mask must be 2-D (H, W), got shape {mask.shape}")
    rle = mask_utils.encode(np.asfortranarray(mask.astype(np.uint8)))
    return {"size": [int(rle["size"][0]), int(rle["size"][1])], "counts": rle["counts"].decode("ascii")}


def decode_mask(rle: dict) -> np.ndarray:
    """``{"size": [h, w], "counts": str}`` -> (H, W) bool array."""
    coco = {"size": list(rle["size"]), "counts": rle["counts"].encode("ascii")}
    return mask_utils.decode(coco).astype(bool)


def mask_area(rle: dict) -> int:
    coco = {"size": list(rle["size"]), "counts": rle["counts"].encode("ascii")}
    return int(mask_utils.area(coco))


def bbox_xyxy(mask: np.ndarray) -> list[float]:
    """Tight XYXY box in pixel-edge coordinates (``x1 = last column + 1``); ``[0, 0, 0, 0]`` if empty."""
    ys = np.flatnonzero(mask.any(axis=1))
    xs = np.flatnonzero(mask.any(axis=0))
    if len(xs) == 0:
        return [0.0, 0.0, 0.0, 0.0]
    return [float(xs[0]), float(ys[0]), float(xs[-1] + 1), float(ys[-1] + 1)]
