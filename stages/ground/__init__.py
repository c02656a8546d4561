"""Stage 4, ground: object and part masks for every scene object.

Backends (``ground.backend``): ``renderer`` turns the procedural renderer's ground truth into the same
records a real segmenter produces (object mask + box + area + score, and the same per part), so
segmenters (OWLv2/Grounding-DINO boxes + SAM masks, CLIPSeg parts) drop in behind :class:`GroundBackend`.

Masks smaller than ``min_object_area`` / ``min_part_area`` pixels are rejected per item (the object or
part is dropped with a reason); a scene with no usable object left is rejected.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Protocol

import numpy as np

import schemas
from pipeline.config import require
from pipeline.images import ImageDecodeError, decode_image
from pipeline.masks import bbox_xyxy, decode_mask, encode_mask
from pipeline.registry import Registry
from pipeline.runner import ChunkContext, Reject, Stage

BACKENDS = Registry("ground")


@dataclass(frozen=True)
class GroundConfig:
    backend: str = "renderer"
    min_object_area: int = 64
    min_part_area: int = 24

    def __post_init__(self) -> None:
        require(self.min_object_area >= 1, "min_object_area", f"must be >= 1, got {self.min_object_area}")
        require(self.min_part_area >= 1, "min_part_area", f"must be >= 1, got {self.min_part_area}")


@dataclass
class Segment:
    """One object found in an image: its visible mask and its parts' masks (in the scene's part order;
    ``None`` for a part the segmenter did not find)."""

    object_index: int
    mask: np.ndarray
    score: float
    parts: list[np.ndarray | None]
    part_scores: list[float]


class GroundBackend(Protocol):
    name: str
    model: str | None

    def segment(self, scene: dict, rendered: dict, image: np.ndarray) -> tuple[list[Segment], list[tuple[int, str, str]]]:
        """Segments for the scene's objects in ``image`` ((H, W, 3) uint8 RGB), and
        (object_index, reason, detail) for objects not found."""


class RendererBackend:
    """Ground truth from the procedural renderer's masks (exact, score 1)."""

    name = "renderer"
    model = None

    def segment(self, scene: dict, rendered: dict, image: np.ndarray):
        found, missing = [], []
        drawn = {o["object_index"]: o for o in rendered["objects"]}
        for i, obj in enumerate(scene["objects"]):
            r = drawn.get(i)
            if r is None:
                continue  # not drawn: the render stage already rejected this object with its reason
            parts = [decode_mask(p["mask"]) for p in r["parts"]]
            found.append(Segment(i, decode_mask(r["mask"]), 1.0, parts, [1.0] * len(parts)))
        return found, missing


@BACKENDS.register("renderer")
def _renderer(config: GroundConfig):
    return RendererBackend()


def ground_objects(scene: dict, segments: list[Segment], config: GroundConfig) -> tuple[list[dict], list[tuple[str, str, str]]]:
    """Mask records for the usable segments, and (item, reason, detail) for everything dropped. Pure."""
    records, dropped = [], []
    for seg in segments:
        obj = scene["objects"][seg.object_index]
        item = f"obj{seg.object_index}"
        area = int(seg.mask.sum())
        if area < config.min_object_area:
            dropped.append((item, "object_too_small", f"{obj['name']}: {area} px < {config.min_object_area}"))
            continue
        parts = []
        for j, (pmask, pscore) in enumerate(zip(seg.parts, seg.part_scores)):
            pname = obj["parts"][j]
            if pmask is None:
                dropped.append((f"{item}/part{j}", "part_not_found", f"{obj['name']} {pname}"))
                continue
            pmask = pmask & seg.mask  # a part lies within its object
            parea = int(pmask.sum())
            if parea < config.min_part_area:
                dropped.append((f"{item}/part{j}", "part_too_small", f"{obj['name']} {pname}: {parea} px < {config.min_part_area}"))
                continue
            parts.append({"part_index": j, "name": pname, "mask": encode_mask(pmask), "bbox": bbox_xyxy(pmask),
                          "area": parea, "score": float(pscore)})
        if not parts:
            dropped.append((item, "no_parts", f"{obj['name']}: no part mask is usable"))
            continue
        records.append({"object_index": seg.object_index, "name": obj["name"], "mask": encode_mask(seg.mask),
                        "bbox": bbox_xyxy(seg.mask), "area": area, "score": float(seg.score), "parts": parts})
    return records, dropped


class GroundStage(Stage):
    name = "ground"
    upstream = "render"
    reads = ("dedup",)
    config_cls = GroundConfig
    schema = schemas.GROUND
    code = ("stages/__init__.py", "stages/ground")
    backends = BACKENDS

    def setup(self) -> None:
        self.backend = BACKENDS.create(self.config.backend, self.config)

    def process(self, rows: list[dict], ctx: ChunkContext) -> Iterable[dict | Reject]:
        for row in rows:
            scene = ctx.lookup("dedup", row["id"])
            try:
                image = decode_image(row["image"]["bytes"])
            except ImageDecodeError as exc:
                yield Reject(row["id"], "corrupt_image", f"{row['image']['path']}: {exc}")
                continue
            if image.shape[:2] != (row["height"], row["width"]):
                yield Reject(row["id"], "corrupt_image",
                             f"image is {image.shape[1]}x{image.shape[0]}, record says {row['width']}x{row['height']}")
                continue
            segments, missing = self.backend.segment(scene, row, image)
            for i, reason, detail in missing:
                yield Reject(row["id"], reason, detail, item=f"obj{i}")
            records, dropped = ground_objects(scene, segments, self.config)
            for item, reason, detail in dropped:
                yield Reject(row["id"], reason, detail, item=item)
            if not records:
                yield Reject(row["id"], "nothing_grounded", "no object has a usable mask")
                continue
            yield {"id": row["id"], "objects": records, "backend": self.backend.name, "model": self.backend.model}


STAGE = GroundStage
