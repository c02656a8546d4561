"""Image encoding. Arrays are HWC uint8 **RGB** everywhere in the project; OpenCV's BGR order is
confined to these two functions."""

from __future__ import annotations

import cv2
import numpy as np


class ImageDecodeError(ValueError):
    pass


def encode_png(rgb: np.ndarray, level: int = 3) -> bytes:
    """(H, W, 3) uint8 RGB -> PNG bytes (deterministic for identical arrays)."""
    if rgb.dtype != np.uint8 or rgb.ndim != 3 or rgb.shape[2] != 3:
        raise ValueError(f"expected (H, W, 3) uint8 RGB, got {rgb.dtype} {rgb.shape}")
    ok, buf = cv2.imencode(".png", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_PNG_COMPRESSION, level])
    if not ok:
        raise RuntimeError("PNG encoding failed")
    return buf.tobytes()


def encode_jpeg(rgb: np.ndarray, quality: int = 95) -> bytes:
    ok, buf = cv2.imencode(".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, quality])
    if not ok:
        raise RuntimeError("JPEG encoding failed")
    return buf.tobytes()


def decode_image(data: bytes) -> np.ndarray:
    """Encoded bytes (PNG/JPEG/...) -> (H, W, 3) uint8 RGB; ImageDecodeError if corrupt."""
    arr = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_COLOR) if data else None
    if arr is None:
        raise ImageDecodeError("image bytes could not be decoded")
    return cv2.cvtColor(arr, cv2.COLOR_BGR2RGB)
