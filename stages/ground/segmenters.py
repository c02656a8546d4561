"""The segmenter ground backends: detector boxes -> SAM object masks -> CLIPSeg part masks.

``owlv2-sam`` and ``grounding-dino-sam`` differ in the detector only (:mod:`stages.ground.detectors`).
For a chunk of images, :meth:`SegmenterBackend.segment`:

1. asks the detector, per image, for the phrase of each object to find (``ground.query``: the object's
   phrase, e.g. "steel spoon", or its name), all images in batches;
2. gives each object at most one box (:func:`stages.ground.assign.assign_boxes`; the objects left over
   are returned with ``object_not_found`` / ``low_score`` / ``region_claimed``);
3. per group of ``sam.batch_size`` images, embeds the images once, turns every claimed box into an
   object mask (SAM, box prompt), and finds each part of each object with a non-empty mask:
   ``clipseg.part_mode: clipseg`` thresholds the CLIPSeg map of the prompt (``clipseg.prompt``) at
   ``clipseg.threshold``; ``clipseg+sam`` prompts SAM with the map's peak inside the object mask (no
   part when that peak is below the threshold). A part with no pixel at the threshold is not found.

Scores: an object's is its box's detector score for its phrase; a part's is the mean CLIPSeg
probability over its pixels inside the object (0 when none). The part masks go out unclipped:
:func:`stages.ground.ground_objects` applies ``ground.rules`` (``part_outside_object`` before clipping,
``mask_at_border``, ``region_claimed`` for overlapping masks) and the area rules.

Which objects are looked for: all of the scene's, except that where the render stage drew masks (the
procedural renderer) only the objects it drew; the others were rejected there with their reason.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from stages.ground.assign import Claim, Miss, assign_boxes
from stages.ground.clipseg import ClipSegParts
from stages.ground.detectors import Detector, GroundingDinoDetector, Owlv2Detector
from stages.ground.sam import SamImage, SamSegmenter
from stages.ground.segment import Segment


class SegmenterBackend:
    """A :class:`stages.ground.segment.GroundBackend` on a detector, SAM and CLIPSeg (module docstring)."""

    def __init__(self, name: str, config, detector: Detector, sam: SamSegmenter, parts: ClipSegParts):
        self.name = name
        self.config = config
        self.detector, self.sam, self.parts = detector, sam, parts
        self.model = f"{detector.model_id} + {sam.model_id} + {parts.model_id}"
        self.rules = config.rules

    def targets(self, scene: dict, rendered: dict) -> list[int]:
        """The indices of the scene objects to look for (module docstring)."""
        if rendered["objects"]:
            return sorted(o["object_index"] for o in rendered["objects"])
        return list(range(len(scene["objects"])))

    def query(self, obj: dict) -> str:
        return (obj.get("phrase") or obj["name"]) if self.config.query == "phrase" else obj["name"]

    def segment(self, scenes: Sequence[dict], rendered: Sequence[dict], images: Sequence[np.ndarray]):
        targets = [self.targets(s, r) for s, r in zip(scenes, rendered)]
        queries = [[self.query(s["objects"][i]) for i in t] for s, t in zip(scenes, targets)]
        detections = self.detector.detect(images, queries)
        claims, results = [], []
        for t, det in zip(targets, detections):
            assigned = assign_boxes(det.boxes, det.scores, self.detector.params.box_threshold,
                                    self.config.rules.same_region_iou)
            claims.append([(i, a) for i, a in zip(t, assigned) if isinstance(a, Claim)])
            results.append(([], [(i, a.reason, a.detail) for i, a in zip(t, assigned) if isinstance(a, Miss)]))
        todo = [k for k, c in enumerate(claims) if c]
        bs = self.sam.params.batch_size
        for start in range(0, len(todo), bs):
            group = todo[start:start + bs]
            embedded = self.sam.embed([images[k] for k in group])
            masks = [self.sam.masks_from_boxes(emb, np.stack([detections[k].boxes[a.box] for _, a in claims[k]]))[0]
                     for k, emb in zip(group, embedded)]
            parts = self._parts([scenes[k] for k in group], [images[k] for k in group], embedded,
                                [claims[k] for k in group], masks)
            for k, object_masks, object_parts in zip(group, masks, parts):
                results[k][0].extend(Segment(i, object_masks[n], a.score, *object_parts[n])
                                     for n, (i, a) in enumerate(claims[k]))
        return results

    def _parts(self, scenes, images, embedded: list[SamImage], claims, masks):
        """Per image of the group, per claimed object: (part masks or None, part scores), in the scene's
        part order. Objects with an empty mask get no part maps."""
        out, pairs, texts = [], [], []  # pairs: (image in group, object in image, part index)
        for g, (scene, claimed, m) in enumerate(zip(scenes, claims, masks)):
            per_object = []
            for n, (i, _) in enumerate(claimed):
                obj = scene["objects"][i]
                per_object.append(([None] * len(obj["parts"]), [0.0] * len(obj["parts"])))
                if m[n].any():
                    pairs += [(g, n, j) for j in range(len(obj["parts"]))]
                    texts += [self.parts.params.text(part, obj) for part in obj["parts"]]
            out.append(per_object)
        maps = self.parts.part_maps([images[g] for g, _, _ in pairs], texts)
        threshold = self.parts.params.threshold
        if self.parts.params.part_mode == "clipseg":
            raw = [pmap >= threshold for pmap in maps]
        else:
            raw = self._sam_parts(pairs, maps, embedded, masks, threshold)
        for (g, n, j), pmap, pmask in zip(pairs, maps, raw):
            if pmask is None or not pmask.any():
                continue
            inside = pmask & masks[g][n]
            out[g][n][0][j] = pmask
            out[g][n][1][j] = float(pmap[inside].mean()) if inside.any() else 0.0
        return out

    def _sam_parts(self, pairs, maps, embedded: list[SamImage], masks, threshold: float) -> list[np.ndarray | None]:
        """``clipseg+sam``: per pair, SAM's mask from the map's peak inside the object (row-major first
        peak on ties), or None when that peak is below ``threshold``; one decoder call per image."""
        raw: list[np.ndarray | None] = [None] * len(pairs)
        points: dict[int, list[tuple[int, tuple[int, int]]]] = {}
        for q, ((g, n, _), pmap) in enumerate(zip(pairs, maps)):
            inside = np.where(masks[g][n], pmap, -1.0)
            flat = int(np.argmax(inside))
            if inside.flat[flat] >= threshold:
                row, col = divmod(flat, inside.shape[1])
                points.setdefault(g, []).append((q, (col, row)))
        for g, pts in points.items():
            found, _ = self.sam.masks_from_points(embedded[g], np.array([xy for _, xy in pts], np.float64))
            for (q, _), m in zip(pts, found):
                raw[q] = m
        return raw


def build(name: str, config) -> SegmenterBackend:
    """The backend ``name`` (``owlv2-sam`` or ``grounding-dino-sam``) with its models loaded."""
    args = (config.rules.same_region_iou, config.device, config.dtype)
    if name == "owlv2-sam":
        detector: Detector = Owlv2Detector(config.owlv2, *args)
    elif name == "grounding-dino-sam":
        detector = GroundingDinoDetector(config.grounding_dino, *args)
    else:
        raise ValueError(f"ground: no segmenter backend named {name!r}")
    return SegmenterBackend(name, config, detector, SamSegmenter(config.sam, config.device, config.dtype),
                            ClipSegParts(config.clipseg, config.device, config.dtype))
