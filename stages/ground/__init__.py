"""Stage 4, ground: object and part masks for every scene object.

Backends (``ground.backend``), all giving records of one schema (``schemas.GROUND``: object mask + box +
area + score, and the same per part):

- ``renderer``: the procedural renderer's ground truth (exact masks, score 1);
- ``owlv2-sam``, ``grounding-dino-sam``: open-vocabulary boxes per object phrase (OWLv2 or Grounding
  DINO), object masks from SAM prompted with the box, part masks from CLIPSeg (optionally through SAM
  point prompts): :mod:`stages.ground.segmenters`. Their models, device, dtype, thresholds and batch
  sizes are in ``ground.owlv2`` / ``ground.grounding_dino`` / ``ground.sam`` / ``ground.clipseg``.

Rejects, per item (the object or part is dropped with a reason) unless marked per sample:

- ``object_not_found``, ``low_score``, ``region_claimed``: no box for the object (segmenters,
  :func:`stages.ground.assign.assign_boxes`);
- ``object_too_small`` / ``part_too_small``: a mask under ``min_object_area`` / ``min_part_area`` pixels
  (an empty mask included);
- ``part_not_found``: the segmenter found no pixel of the part; ``no_parts``: no part of the object is
  usable;
- segmenter backends only (``ground.rules``; the renderer's masks are exact): ``mask_at_border``, an
  object mask whose boundary runs along the image border; ``part_outside_object``, a part mask mostly
  outside its object's, before clipping; ``region_claimed``, two object masks overlapping above
  ``max_mask_iou`` (the lower score goes);
- ``renderer`` only: ``corrupt_mask``, a render mask that does not decode to an image-sized mask (another
  size, RLE counts that do not describe it) or a part list of another length than the scene's;
- per sample: ``corrupt_image`` (the image or its depth does not decode, or not at the record's size);
  ``nothing_grounded`` when no object is usable.

What a backend returns (:class:`Segment`, :data:`Found`, the :class:`GroundBackend` interface) is in
stages/ground/segment.py, which the segmenter backends import; this package re-exports it.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

import schemas
from pipeline.config import require
from domain.images import ImageDecodeError, decode_depth_png, decode_image
from domain.masks import bbox_xyxy, decode_mask, encode_mask
from pipeline.registry import Registry
from pipeline.checks import Problem
from pipeline.chunk import ChunkContext, Reject
from pipeline.stage import Stage
from pipeline import devices
from stages import get_stage
from stages.ground.assign import RulesParams, border_share, inside_share, mask_iou, resolve_mask_overlaps
from stages.ground.review import ReviewParams
from stages.ground.clipseg import ClipSegParams
from stages.ground.detectors import GroundingDinoParams, Owlv2Params
from stages.ground.sam import SamParams
from stages.ground.segment import Found, GroundBackend, Segment

__all__ = ["BACKENDS", "Found", "GroundBackend", "GroundConfig", "GroundStage", "RendererBackend", "Segment",
           "ground_objects"]

BACKENDS = Registry("ground")


@dataclass(frozen=True)
class GroundConfig:
    backend: str = "renderer"
    min_object_area: int = 64
    min_part_area: int = 24
    device: str = "auto"  # segmenter backends: auto | cpu | cuda[:N]
    dtype: str = "auto"  # segmenter backends: auto | float32 | bfloat16 | float16
    query: Literal["phrase", "name"] = "phrase"  # what the detector is asked for, per object
    rules: RulesParams = field(default_factory=RulesParams)  # segmenter backends only
    owlv2: Owlv2Params = field(default_factory=Owlv2Params)
    grounding_dino: GroundingDinoParams = field(default_factory=GroundingDinoParams)
    sam: SamParams = field(default_factory=SamParams)
    clipseg: ClipSegParams = field(default_factory=ClipSegParams)
    review: ReviewParams = field(default_factory=ReviewParams)  # automatic review, every backend (review.py)

    def __post_init__(self) -> None:
        require(self.min_object_area >= 1, "min_object_area", f"must be >= 1, got {self.min_object_area}")
        require(self.min_part_area >= 1, "min_part_area", f"must be >= 1, got {self.min_part_area}")
        require(devices.valid_device(self.device), "device", f"must be {devices.DEVICES}, got {self.device!r}")
        require(self.dtype in devices.DTYPES, "dtype", f"must be one of {', '.join(devices.DTYPES)}, got {self.dtype!r}")


class RendererBackend:
    """Ground truth from the procedural renderer's masks (exact, score 1)."""

    name = "renderer"
    model = None
    rules = None

    def segment(self, scenes, rendered, images) -> list[Found]:
        return [self._one(scene, r) for scene, r in zip(scenes, rendered)]

    @staticmethod
    def _one(scene: dict, rendered: dict) -> Found:
        found, bad = [], []
        shape = (rendered["height"], rendered["width"])
        drawn = {o["object_index"]: o for o in rendered["objects"]}
        for i in sorted(set(drawn) - set(range(len(scene["objects"])))):
            bad.append((i, "corrupt_mask", f"the render record has obj{i}, the scene {len(scene['objects'])} objects"))
        for i, obj in enumerate(scene["objects"]):
            r = drawn.get(i)
            if r is None:
                continue  # not drawn: the render stage already rejected this object with its reason
            try:
                if len(r["parts"]) != len(obj["parts"]):
                    raise ValueError(f"{len(r['parts'])} part masks for the scene's {len(obj['parts'])} parts")
                mask = _checked_mask(r["mask"], shape, "mask")
                parts = [_checked_mask(p["mask"], shape, f"part{j} mask") for j, p in enumerate(r["parts"])]
            except ValueError as exc:
                bad.append((i, "corrupt_mask", f"{obj['name']}: {exc}"))
                continue
            found.append(Segment(i, mask, 1.0, parts, [1.0] * len(parts)))
        return found, bad


def _checked_mask(rle: dict, shape: tuple[int, int], what: str) -> np.ndarray:
    """The (H, W) bool mask of an RLE that must describe a ``shape`` mask; ValueError saying why it does not.
    pycocotools decodes some malformed counts without an error (short ones into uninitialised memory), so
    the counts must also be what encoding the decoded mask gives back."""
    h, w = shape
    if tuple(rle["size"]) != (h, w):
        raise ValueError(f"{what} is {rle['size'][1]}x{rle['size'][0]}, the image {w}x{h}")
    try:
        mask = decode_mask(rle)
    except (ValueError, TypeError, UnicodeError) as exc:
        raise ValueError(f"{what} does not decode ({exc})") from None
    if encode_mask(mask)["counts"] != rle["counts"]:
        raise ValueError(f"{what}: its RLE counts do not describe a {w}x{h} mask")
    return mask


@BACKENDS.register("renderer")
def _renderer(config: GroundConfig):
    return RendererBackend()


@BACKENDS.register("owlv2-sam")
def _owlv2_sam(config: GroundConfig):
    from stages.ground.segmenters import build

    return build("owlv2-sam", config)


@BACKENDS.register("grounding-dino-sam")
def _grounding_dino_sam(config: GroundConfig):
    from stages.ground.segmenters import build

    return build("grounding-dino-sam", config)


def ground_objects(scene: dict, segments: list[Segment], config: GroundConfig,
                   rules: RulesParams | None = None) -> tuple[list[dict], list[tuple[str, str, str]]]:
    """Mask records for the usable segments, and (item, reason, detail) for everything dropped. Pure.

    Checks, in this order: per object, its area (``object_too_small``) and, with ``rules``, its border
    share (``mask_at_border``); with ``rules``, among the objects left, masks overlapping above
    ``max_mask_iou`` (``region_claimed`` for the lower score,
    :func:`stages.ground.assign.resolve_mask_overlaps`); then per part of each object left:
    ``part_not_found``, with ``rules`` its share inside the object before clipping
    (``part_outside_object``), the clip to the object, its area (``part_too_small``); an object without a
    usable part is ``no_parts``. Records and drops follow the order of ``segments``.
    """
    drops: list[list[tuple[str, str, str]]] = [[] for _ in segments]
    alive = []
    for k, seg in enumerate(segments):
        name, item = scene["objects"][seg.object_index]["name"], f"obj{seg.object_index}"
        area = int(seg.mask.sum())
        if area < config.min_object_area:
            drops[k].append((item, "object_too_small", f"{name}: {area} px < {config.min_object_area}"))
            continue
        if rules is not None and (share := border_share(seg.mask)) > rules.max_border_share:
            drops[k].append((item, "mask_at_border", f"{name}: {share:.2f} of its boundary on the image border "
                                                     f"> {rules.max_border_share}"))
            continue
        alive.append(k)
    if rules is not None:
        winners = resolve_mask_overlaps([segments[k].mask for k in alive], [segments[k].score for k in alive],
                                        rules.max_mask_iou)
        for k, w in zip(alive, winners):
            if w is not None:
                seg, other = segments[k], segments[alive[w]]
                drops[k].append((f"obj{seg.object_index}", "region_claimed",
                                 f"{scene['objects'][seg.object_index]['name']}: its mask overlaps "
                                 f"obj{other.object_index}'s (IoU {mask_iou(seg.mask, other.mask):.2f} > "
                                 f"{rules.max_mask_iou}), which scored higher"))
        alive = [k for k, w in zip(alive, winners) if w is None]
    records = []
    for k in alive:
        record = _record(scene, segments[k], config, rules, drops[k])
        if record is not None:
            records.append(record)
    return records, [d for per_object in drops for d in per_object]


def _record(scene: dict, seg: Segment, config: GroundConfig, rules: RulesParams | None,
            dropped: list[tuple[str, str, str]]) -> dict | None:
    """The record of one object that passed the object checks, its parts checked (drops appended)."""
    obj = scene["objects"][seg.object_index]
    item = f"obj{seg.object_index}"
    parts = []
    for j, (pmask, pscore) in enumerate(zip(seg.parts, seg.part_scores)):
        pname = obj["parts"][j]
        if pmask is None:
            dropped.append((f"{item}/part{j}", "part_not_found", f"{obj['name']} {pname}"))
            continue
        if rules is not None and (share := inside_share(pmask, seg.mask)) < rules.min_part_inside:
            dropped.append((f"{item}/part{j}", "part_outside_object",
                            f"{obj['name']} {pname}: {share:.2f} of its mask inside the object < {rules.min_part_inside}"))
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
        return None
    return {"object_index": seg.object_index, "name": obj["name"], "mask": encode_mask(seg.mask),
            "bbox": bbox_xyxy(seg.mask), "area": int(seg.mask.sum()), "score": float(seg.score), "parts": parts}


class GroundStage(Stage):
    name = "ground"
    model_backends = frozenset({"owlv2-sam", "grounding-dino-sam"})  # Ray: actors that hold the models
    upstream = "render"
    reads = ("dedup",)
    config_cls = GroundConfig
    schema = schemas.GROUND
    code = ("stages/__init__.py", "stages/ground", "prompts/catalog.yaml", "prompts/materials.yaml",
            "prompts/lvis_v1_categories.tsv")
    backends = BACKENDS
    needs_render_masks = frozenset({"renderer"})  # backends that only hand on the render stage's masks

    @classmethod
    def check(cls, config: GroundConfig, configs: Mapping[str, Any], environ: Mapping[str, str]) -> list[Problem]:
        """A backend of :attr:`needs_render_masks` after a render backend that draws no masks (the render
        stage's ``maskless_backends``) has nothing to hand on."""
        render = configs.get("render")
        if render is None or config.backend not in cls.needs_render_masks:
            return []
        if render.backend not in get_stage("render").maskless_backends:
            return []
        return [Problem(("render.backend", "ground.backend"),
                        f"render.backend {render.backend!r} draws no object masks, and ground.backend "
                        f"{config.backend!r} can only hand on the renderer's; choose a segmenter ground "
                        "backend (python -m pipeline stages lists them)")]

    @property
    def uses_model(self) -> bool:
        review = self.config.review
        return self.config.backend in self.model_backends or bool(review.enabled and review.clip_model)

    def setup(self) -> None:
        from domain.catalog import load_catalog
        from stages.ground.review import ClipScorer

        self.backend = BACKENDS.create(self.config.backend, self.config)
        self.catalog = load_catalog()  # the length ranges of the size rule
        review = self.config.review
        self.clip = ClipScorer(review.clip_model, review.device) if review.enabled and review.clip_model else None

    def process(self, rows: list[dict], ctx: ChunkContext) -> Iterable[dict | Reject]:
        """Decode the chunk's images, segment the usable ones in one backend call (the backend batches
        its models), then ground each sample; rejects keep the order of the rows."""
        scenes = [ctx.lookup("dedup", row["id"]) for row in rows]
        decoded = self._review_images(rows, scenes, [self._decode(row) for row in rows])
        todo = [k for k, d in enumerate(decoded) if not isinstance(d, Reject)]
        found = self.backend.segment([scenes[k] for k in todo], [rows[k] for k in todo], [decoded[k] for k in todo])
        by_row = dict(zip(todo, found))
        for k, row in enumerate(rows):
            if k in by_row:
                yield from self._ground(row["id"], scenes[k], *by_row[k])
            else:
                yield decoded[k]

    @staticmethod
    def _decode(row: dict) -> np.ndarray | Reject:
        """The row's image ((H, W, 3) uint8 RGB), or a ``corrupt_image`` reject."""
        try:
            image = decode_image(row["image"]["bytes"])
        except ImageDecodeError as exc:
            return Reject(row["id"], "corrupt_image", f"{row['image']['path']}: {exc}")
        if image.shape[:2] != (row["height"], row["width"]):
            return Reject(row["id"], "corrupt_image",
                          f"image is {image.shape[1]}x{image.shape[0]}, record says {row['width']}x{row['height']}")
        if row.get("depth") is not None:  # the grasp nets read it; a shard must not carry a broken one
            try:
                depth = decode_depth_png(row["depth"]["bytes"])
            except ImageDecodeError as exc:
                return Reject(row["id"], "corrupt_image", f"{row['depth']['path']}: {exc}")
            if depth.shape != image.shape[:2]:
                return Reject(row["id"], "corrupt_image",
                              f"depth is {depth.shape[1]}x{depth.shape[0]}, image {image.shape[1]}x{image.shape[0]}")
        return image

    def _review_images(self, rows: list[dict], scenes: list[dict], decoded: list) -> list:
        """Image rules of the review (stages/ground/review.py): a sample they reject never reaches the models."""
        from stages.ground import review

        p = self.config.review
        if not p.enabled:
            return decoded
        out = list(decoded)
        for k, image in enumerate(decoded):
            if not isinstance(image, Reject) and (why := review.blank_image(image, p)):
                out[k] = Reject(rows[k]["id"], "blank_image", why)
        if self.clip is not None:
            todo = [k for k, d in enumerate(out) if not isinstance(d, Reject)]
            for start in range(0, len(todo), 16):
                batch = todo[start:start + 16]
                scores = self.clip.scores([out[k] for k in batch], [scenes[k]["description"] for k in batch])
                for k, score in zip(batch, scores):
                    if why := review.low_clip_score(score, p):
                        out[k] = Reject(rows[k]["id"], "low_clip_score", why)
        return out

    def _review_objects(self, scene: dict, segments: list[Segment], records: list[dict]):
        """Object rules of the review: (records kept, (item, reason, detail) dropped, sample reason or None)."""
        from stages.ground import review

        p = self.config.review
        if not p.enabled:
            return records, [], None
        masks = {seg.object_index: seg.mask for seg in segments}
        lengths = review.catalog_lengths(scene, self.catalog)
        kept, dropped = [], []
        for rec in records:
            i = rec["object_index"]
            if why := review.implausible_size(masks[i], lengths[i], p):
                dropped.append((f"obj{i}", "implausible_size", f"{scene['objects'][i]['name']}: {why}"))
            else:
                kept.append(rec)
        return kept, dropped, review.objects_missing(len(scene["objects"]), len(kept), p)

    def _ground(self, sample_id: str, scene: dict, segments: list[Segment],
                missing: list[tuple[int, str, str]]) -> Iterable[dict | Reject]:
        for i, reason, detail in missing:
            yield Reject(sample_id, reason, detail, item=f"obj{i}")
        records, dropped = ground_objects(scene, segments, self.config, self.backend.rules)
        records, reviewed, absent = self._review_objects(scene, segments, records)
        for item, reason, detail in dropped + reviewed:
            yield Reject(sample_id, reason, detail, item=item)
        if records and absent:
            yield Reject(sample_id, "objects_missing", absent)
            return
        if not records:
            yield Reject(sample_id, "nothing_grounded", "no object has a usable mask")
            return
        yield {"id": sample_id, "objects": records, "backend": self.backend.name, "model": self.backend.model}


STAGE = GroundStage
