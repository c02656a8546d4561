"""Image and depth encoding. Arrays are HWC uint8 **RGB** everywhere in the project; OpenCV's BGR order is
confined to the RGB functions here. Depth is (H, W) float millimetres in memory and a 16-bit PNG of uint16
millimetres when stored (0 = no depth)."""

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


DEPTH_MAX_MM = 65535


def encode_depth_png(depth_mm: np.ndarray, level: int = 3) -> bytes:
    """(H, W) depth in millimetres -> 16-bit single-channel PNG of uint16 millimetres (rounded).

    0 means no depth: non-finite and non-positive values become 0; every other value is clipped to
    [1, 65535] mm. Deterministic for identical arrays."""
    d = np.asarray(depth_mm, dtype=np.float64)
    if d.ndim != 2:
        raise ValueError(f"expected an (H, W) depth map, got shape {d.shape}")
    valid = np.isfinite(d) & (d > 0)
    mm = np.where(valid, np.clip(np.rint(np.where(valid, d, 0.0)), 1, DEPTH_MAX_MM), 0).astype(np.uint16)
    ok, buf = cv2.imencode(".png", mm, [cv2.IMWRITE_PNG_COMPRESSION, level])
    if not ok:
        raise RuntimeError("depth PNG encoding failed")
    return buf.tobytes()


def decode_depth_png(data: bytes) -> np.ndarray:
    """16-bit single-channel PNG bytes -> (H, W) float32 millimetres (0 = no depth); ImageDecodeError if the
    bytes are corrupt or not a 16-bit single-channel image."""
    arr = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_UNCHANGED) if data else None
    if arr is None:
        raise ImageDecodeError("depth bytes could not be decoded")
    if arr.dtype != np.uint16 or arr.ndim != 2:
        raise ImageDecodeError(f"expected a 16-bit single-channel depth PNG, got {arr.dtype} {arr.shape}")
    return arr.astype(np.float32)
