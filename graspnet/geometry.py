"""Crops around a target and the one mapping of grasp rectangles between image and net input.

A grasp net sees a square ``size`` x ``size`` input cut from the stored image: a square of side ``side``
image pixels centred at ``(cx, cy)``, turned by ``angle_deg`` (the crop's +x axis is the image direction
``angle_deg``, +x toward +y) and scaled by ``size / side``. Parts of the square outside the image are
padded (zeros, or the edge value for depth).

:meth:`CropFrame.to_crop` and :meth:`CropFrame.to_image` are the only places rectangles change frame:
the centre goes through the affine map, ``w`` and ``h`` scale by ``size / side``, and ``theta`` turns by
``-angle_deg``. Everything else (labels, decoding, evaluation) works in one frame or the other.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np


@dataclass(frozen=True)
class CropFrame:
    cx: float  # crop centre in image pixels (x = column)
    cy: float  # (y = row)
    side: float  # crop side in image pixels
    size: int  # net input side in pixels
    angle_deg: float = 0.0  # direction of the crop's +x axis in the image

    @property
    def scale(self) -> float:
        """Net-input pixels per image pixel."""
        return self.size / self.side

    @property
    def matrix(self) -> np.ndarray:
        """(2, 3) affine map from image (x, y) to crop (u, v): pixel centres at integer coordinates, the
        crop centre ``(cx, cy)`` lands on ``((size - 1) / 2, (size - 1) / 2)``."""
        a = math.radians(self.angle_deg)
        c, s = math.cos(a) * self.scale, math.sin(a) * self.scale
        half = (self.size - 1) / 2.0
        return np.array([[c, s, half - c * self.cx - s * self.cy],
                         [-s, c, half + s * self.cx - c * self.cy]], dtype=np.float64)

    def points_to_crop(self, xy: np.ndarray) -> np.ndarray:
        xy = np.asarray(xy, np.float64).reshape(-1, 2)
        m = self.matrix
        return xy @ m[:, :2].T + m[:, 2]

    def points_to_image(self, uv: np.ndarray) -> np.ndarray:
        uv = np.asarray(uv, np.float64).reshape(-1, 2)
        m = self.matrix
        lin = m[:, :2]
        return (uv - m[:, 2]) @ np.linalg.inv(lin).T

    def to_crop(self, rects: np.ndarray) -> np.ndarray:
        """(N, 5) rectangles (cx, cy, w, h, theta_deg) in image pixels -> the same in crop pixels."""
        return self._map(rects, self.points_to_crop, self.scale, -self.angle_deg)

    def to_image(self, rects: np.ndarray) -> np.ndarray:
        """(N, 5) rectangles in crop pixels -> image pixels (the inverse of :meth:`to_crop`)."""
        return self._map(rects, self.points_to_image, 1.0 / self.scale, self.angle_deg)

    @staticmethod
    def _map(rects, points, scale, turn) -> np.ndarray:
        r = np.asarray(rects, np.float64).reshape(-1, 5)
        out = np.empty_like(r)
        out[:, :2] = points(r[:, :2])
        out[:, 2:4] = r[:, 2:4] * scale
        out[:, 4] = (r[:, 4] + turn + 90.0) % 180.0 - 90.0
        return out

    def warp(self, image: np.ndarray, nearest: bool = False, border: str = "constant") -> np.ndarray:
        """Cut the crop out of ``image`` ((H, W) or (H, W, C), any dtype cv2 warps): ``(size, size[, C])``.
        ``nearest`` for masks and labels; ``border="replicate"`` repeats the edge (depth)."""
        flags = cv2.INTER_NEAREST if nearest else cv2.INTER_LINEAR
        mode = cv2.BORDER_REPLICATE if border == "replicate" else cv2.BORDER_CONSTANT
        src = image.astype(np.uint8) if image.dtype == bool else image
        out = cv2.warpAffine(src, self.matrix, (self.size, self.size), flags=flags, borderMode=mode, borderValue=0)
        return out.astype(bool) if image.dtype == bool else out


def target_frame(bbox_xyxy, size: int, margin: float, pad: float, min_side: float, angle_deg: float = 0.0,
                 jitter_xy: tuple[float, float] = (0.0, 0.0), zoom: float = 1.0) -> CropFrame:
    """The crop around a target box: centred on the box, side ``max(min_side, margin * longest side + pad)``.

    ``jitter_xy`` (image pixels) and ``zoom`` (side multiplier) are for training-time augmentation."""
    x0, y0, x1, y1 = (float(v) for v in bbox_xyxy)
    side = max(min_side, margin * max(x1 - x0, y1 - y0) + pad) * zoom
    return CropFrame(cx=(x0 + x1) / 2.0 - 0.5 + jitter_xy[0], cy=(y0 + y1) / 2.0 - 0.5 + jitter_xy[1],
                     side=side, size=size, angle_deg=angle_deg)
