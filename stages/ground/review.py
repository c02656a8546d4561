"""Automatic review of grounded images, in place of the anchor's manual one, wherever a rule can decide.

Rules (each a reject reason with its threshold in ``ground.review``; the report counts them):

- ``blank_image`` (the sample): the image's grey-level standard deviation is below ``min_image_std``, or
  a share above ``max_uniform_share`` of its pixels lies within ``uniform_tolerance`` grey levels of the
  (lower) median: a near-blank or near-uniform generation;
- ``objects_missing`` (the sample): grounding found fewer than ``min_found_share`` of the objects the
  description names (0 turns the rule off);
- ``implausible_size`` (one object): a catalog object whose mask's long side (of its minimum-area
  rectangle) is below ``min_length_ratio`` times the catalog's shortest length, or above
  ``max_length_ratio`` times its longest, both scaled by ``min(H, W) / 416`` as the renderer scales them;
  objects outside the catalog have no range and pass;
- ``low_clip_score`` (the sample): with ``clip_model`` set, the cosine between the CLIP image and text
  embeddings of the image and its description is below ``min_clip_score``.

Defaults are loose enough that the procedural renderer's images pass every rule: they catch failures of
generated images and segmenters, not the offline path.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import cv2
import numpy as np

from pipeline.config import require

REFERENCE_SIZE = 416.0  # the catalog's lengths are in pixels of a 416 px image


@dataclass(frozen=True)
class ReviewParams:
    enabled: bool = True
    min_image_std: float = 4.0  # grey levels (0-255)
    max_uniform_share: float = 0.97
    uniform_tolerance: int = 6  # grey levels
    min_found_share: float = 0.0  # share of the named objects grounding must find; 0 = off
    size_check: bool = True
    min_length_ratio: float = 0.2
    max_length_ratio: float = 1.6
    clip_model: str | None = None  # a local CLIP folder; null = no image-text rule
    min_clip_score: float = 0.2
    device: str = "auto"

    def __post_init__(self) -> None:
        require(self.min_image_std >= 0, "min_image_std", f"must be >= 0, got {self.min_image_std}")
        require(0 < self.max_uniform_share <= 1, "max_uniform_share", f"must be in (0, 1], got {self.max_uniform_share}")
        require(0 <= self.uniform_tolerance <= 255, "uniform_tolerance", f"must be in [0, 255], got {self.uniform_tolerance}")
        require(0 <= self.min_found_share <= 1, "min_found_share", f"must be in [0, 1], got {self.min_found_share}")
        require(0 < self.min_length_ratio <= 1 <= self.max_length_ratio, "min_length_ratio",
                "need 0 < min_length_ratio <= 1 <= max_length_ratio")
        require(-1 <= self.min_clip_score <= 1, "min_clip_score", f"must be in [-1, 1], got {self.min_clip_score}")
        require(self.device in ("auto", "cpu") or self.device.startswith("cuda"), "device",
                f"must be auto, cpu or cuda[:N], got {self.device!r}")


def grey(image: np.ndarray) -> np.ndarray:
    return cv2.cvtColor(np.ascontiguousarray(image), cv2.COLOR_RGB2GRAY)


def blank_image(image: np.ndarray, p: ReviewParams) -> str | None:
    """Why the image is near-blank or near-uniform, or None."""
    g = grey(image)
    std = float(cv2.meanStdDev(g)[1][0, 0])
    if std < p.min_image_std:
        return f"grey-level std {std:.2f} < {p.min_image_std}"
    hist = cv2.calcHist([g], [0], None, [256], [0, 256]).ravel()
    median = int(np.searchsorted(np.cumsum(hist), g.size / 2))  # the lower median grey level
    lo, hi = max(0, median - p.uniform_tolerance), min(255, median + p.uniform_tolerance)
    share = float(hist[lo:hi + 1].sum() / g.size)
    if share > p.max_uniform_share:
        return f"{share:.3f} of the pixels within {p.uniform_tolerance} grey levels of the median > {p.max_uniform_share}"
    return None


def objects_missing(named: int, found: int, p: ReviewParams) -> str | None:
    if named and p.min_found_share > 0 and found / named < p.min_found_share:
        return f"grounding found {found} of the {named} objects the description names (< {p.min_found_share:.0%})"
    return None


def long_side(mask: np.ndarray) -> float:
    """The long side of the mask's minimum-area rectangle (pixels; 0 for an empty mask)."""
    pts = cv2.findNonZero(mask.astype(np.uint8))
    if pts is None:
        return 0.0
    (_, _), (w, h), _ = cv2.minAreaRect(pts)
    return float(max(w, h)) + 1.0  # pixel centres -> pixel edges


def implausible_size(mask: np.ndarray, length_range: Sequence[float] | None, p: ReviewParams) -> str | None:
    """Why an object's mask is too short or too long for its catalog length range, or None."""
    if not p.size_check or length_range is None:
        return None
    scale = min(mask.shape) / REFERENCE_SIZE
    lo, hi = p.min_length_ratio * length_range[0] * scale, p.max_length_ratio * length_range[1] * scale
    side = long_side(mask)
    if side < lo:
        return f"mask long side {side:.0f} px < {lo:.0f} ({p.min_length_ratio} x the catalog's shortest)"
    if side > hi:
        return f"mask long side {side:.0f} px > {hi:.0f} ({p.max_length_ratio} x the catalog's longest)"
    return None


class ClipScorer:
    """Cosine between CLIP's image and text embeddings (a local CLIP folder, ``from_pretrained``)."""

    def __init__(self, path: str, device: str = "auto"):
        import torch
        from transformers import CLIPModel, CLIPProcessor

        self.device = ("cuda" if torch.cuda.is_available() else "cpu") if device == "auto" else device
        self.processor = CLIPProcessor.from_pretrained(path, local_files_only=True)
        self.model = CLIPModel.from_pretrained(path, local_files_only=True).to(self.device).eval()
        self.model_id = path
        self._torch = torch

    def scores(self, images: Sequence[np.ndarray], texts: Sequence[str]) -> list[float]:
        torch = self._torch
        inputs = self.processor(text=list(texts), images=list(images), return_tensors="pt", padding=True,
                                truncation=True).to(self.device)
        with torch.inference_mode():
            out = self.model(**inputs)
        img = torch.nn.functional.normalize(out.image_embeds.float(), dim=-1)
        txt = torch.nn.functional.normalize(out.text_embeds.float(), dim=-1)
        return (img * txt).sum(-1).tolist()


def low_clip_score(score: float, p: ReviewParams) -> str | None:
    if score < p.min_clip_score:
        return f"CLIP image-text cosine {score:.3f} < {p.min_clip_score}"
    return None


def catalog_lengths(scene: Mapping, catalog) -> list[tuple[float, float] | None]:
    """The catalog length range of each scene object (None outside the catalog)."""
    out = []
    for o in scene["objects"]:
        c = catalog.get(o.get("key"))
        out.append(tuple(c.length) if c is not None else None)
    return out
