"""Open-vocabulary box detectors: OWLv2 and Grounding DINO (transformers), one query phrase per object.

``detect(images, queries)`` takes images ((H, W, 3) uint8 RGB) and, per image, its query phrases, runs
the model on batches of ``batch_size`` images and returns one :class:`Detections` per image: candidate
boxes (XYXY pixels of that image, clipped to it) and their score for every phrase. Each phrase keeps at
most ``top_k`` candidates scoring at least ``min_score``, of distinct regions
(:func:`stages.ground.assign.top_regions`); a box that is a candidate of one phrase only has ``nan``
for the others.

Scores: OWLv2, the sigmoid of the box's class logit for the phrase; Grounding DINO (one text per image,
the phrases joined as ``"p1. p2."``), the highest sigmoid over the phrase's tokens. Weights load with
``from_pretrained`` (a local folder or a hub id) when the detector is built, not at import.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from pipeline.config import require
from stages.ground import hf
from stages.ground.assign import top_regions


@dataclass(frozen=True)
class DetectorParams:
    """``ground.owlv2`` / ``ground.grounding_dino``: the model, its thresholds and batch size."""

    model: str  # a local folder or a hub id
    box_threshold: float = 0.1  # an object takes a box scoring at least this for its phrase
    min_score: float = 0.01  # below this a box is no detection of the phrase (object_not_found vs low_score)
    top_k: int = 8  # candidate boxes kept per phrase
    batch_size: int = 8  # images per forward

    def __post_init__(self) -> None:
        require(bool(self.model), "model", "give a local folder or a hub id")
        require(0.0 <= self.min_score <= 1.0, "min_score", f"must be in [0, 1], got {self.min_score}")
        require(self.min_score <= self.box_threshold <= 1.0, "box_threshold",
                f"must be in [min_score={self.min_score}, 1], got {self.box_threshold}")
        require(1 <= self.top_k <= 1000, "top_k", f"must be in [1, 1000], got {self.top_k}")
        require(1 <= self.batch_size <= 1024, "batch_size", f"must be in [1, 1024], got {self.batch_size}")


@dataclass(frozen=True)
class Owlv2Params(DetectorParams):
    model: str = "google/owlv2-base-patch16-ensemble"
    box_threshold: float = 0.1  # the value in transformers' OWLv2 examples


@dataclass(frozen=True)
class GroundingDinoParams(DetectorParams):
    model: str = "IDEA-Research/grounding-dino-tiny"
    box_threshold: float = 0.35  # the Grounding DINO authors' default
    min_score: float = 0.05


@dataclass
class Detections:
    """Candidate boxes in one image and their score for each query phrase."""

    boxes: np.ndarray  # (N, 4) float32 XYXY pixels, clipped to the image
    scores: np.ndarray  # (Q, N) float32: score of box n for phrase q; nan = no detection of q

    @classmethod
    def empty(cls, n_queries: int) -> Detections:
        return cls(np.zeros((0, 4), np.float32), np.zeros((n_queries, 0), np.float32))


def select(boxes: np.ndarray, phrase_scores: np.ndarray, params: DetectorParams, same_region_iou: float) -> Detections:
    """:class:`Detections` from all the model's boxes ((N, 4)) and their scores ((Q, N)): each phrase's
    candidates (:func:`top_regions`), as the union of their boxes in the model's order."""
    keep = [top_regions(boxes, s, params.top_k, params.min_score, same_region_iou) for s in phrase_scores]
    cols = np.unique(np.concatenate(keep)) if keep else np.zeros(0, np.int64)
    scores = np.full((len(phrase_scores), len(cols)), np.nan, np.float32)
    for q, k in enumerate(keep):
        pos = np.searchsorted(cols, k)
        scores[q, pos] = phrase_scores[q, k]
    return Detections(boxes[cols].astype(np.float32), scores)


def clip_boxes(boxes: np.ndarray, height: int, width: int) -> np.ndarray:
    """XYXY boxes clipped to the image ``[0, width] x [0, height]``."""
    return np.clip(boxes, 0, [width, height, width, height])


class Detector:
    """Batching shared by the detectors; a subclass loads its model and implements ``_batch``."""

    params: DetectorParams

    def __init__(self, params: DetectorParams, same_region_iou: float, device: str, dtype: str):
        self.params = params
        self.same_region_iou = same_region_iou
        self.device, self.dtype = hf.resolve(device, dtype)
        self.model_id = hf.model_label(params.model)

    def detect(self, images: Sequence[np.ndarray], queries: Sequence[Sequence[str]]) -> list[Detections]:
        """One :class:`Detections` per image for its ``queries``; an image without queries gets none."""
        out = [Detections.empty(len(q)) for q in queries]
        todo = [i for i, q in enumerate(queries) if q]
        bs = self.params.batch_size
        for start in range(0, len(todo), bs):
            idx = todo[start:start + bs]
            for i, det in zip(idx, self._batch([images[i] for i in idx], [list(queries[i]) for i in idx])):
                out[i] = det
        return out

    def _batch(self, images: list[np.ndarray], queries: list[list[str]]) -> list[Detections]:
        raise NotImplementedError


class Owlv2Detector(Detector):
    """OWLv2 (``Owlv2ForObjectDetection`` + ``Owlv2Processor``): every image patch predicts one box and a
    logit per query; queries are padded to the batch's longest list (the padding columns are dropped)."""

    def __init__(self, params: DetectorParams, same_region_iou: float, device: str = "auto", dtype: str = "auto"):
        super().__init__(params, same_region_iou, device, dtype)
        import torch
        from transformers import Owlv2ForObjectDetection, Owlv2Processor

        self._torch = torch
        self.processor = Owlv2Processor.from_pretrained(params.model)
        self.model = Owlv2ForObjectDetection.from_pretrained(params.model, dtype=self.dtype).to(self.device).eval()
        self.max_length = self.model.config.text_config.max_position_embeddings

    def _batch(self, images, queries):
        torch = self._torch
        inputs = self.processor(text=queries, images=images, return_tensors="pt", padding="max_length",
                                truncation=True, max_length=self.max_length)
        inputs["pixel_values"] = inputs["pixel_values"].to(self.dtype)
        with torch.inference_mode():
            out = self.model(**inputs.to(self.device))
        out.logits, out.pred_boxes = out.logits.float(), out.pred_boxes.float()
        sizes = [im.shape[:2] for im in images]
        # the processor's own conversion: OWLv2 pads each image to a square before resizing
        boxes = self.processor.image_processor.post_process_object_detection(out, threshold=-float("inf"),
                                                                           target_sizes=sizes)
        probs = torch.sigmoid(out.logits).cpu().numpy()  # (B, patches, max queries)
        dets = []
        for b, (q, (h, w)) in enumerate(zip(queries, sizes)):
            xyxy = clip_boxes(boxes[b]["boxes"].cpu().numpy(), h, w)
            dets.append(select(xyxy, probs[b, :, :len(q)].T, self.params, self.same_region_iou))
        return dets


def phrase_text(phrases: Sequence[str]) -> tuple[str, list[tuple[int, int]]]:
    """Grounding DINO's text for a list of phrases, ``"p1. p2."``, and each phrase's character span."""
    text, spans = "", []
    for p in phrases:
        if text:
            text += " "
        spans.append((len(text), len(text) + len(p)))
        text += p + "."
    return text, spans


class GroundingDinoDetector(Detector):
    """Grounding DINO (``AutoModelForZeroShotObjectDetection`` + ``AutoProcessor``, so MM-Grounding-DINO
    folders work too): a fixed number of query boxes per image, each with a logit per text token. A
    phrase's tokens are found through the tokenizer's offsets; a phrase cut off by ``max_text_len``
    has no tokens and so no detections."""

    def __init__(self, params: DetectorParams, same_region_iou: float, device: str = "auto", dtype: str = "auto"):
        super().__init__(params, same_region_iou, device, dtype)
        import torch
        from transformers import AutoModelForZeroShotObjectDetection, AutoProcessor
        from transformers.image_transforms import center_to_corners_format

        self._torch = torch
        self._corners = center_to_corners_format
        self.processor = AutoProcessor.from_pretrained(params.model)
        self.model = AutoModelForZeroShotObjectDetection.from_pretrained(params.model, dtype=self.dtype)
        self.model = self.model.to(self.device).eval()
        self.max_length = self.model.config.max_text_len

    def _batch(self, images, queries):
        torch = self._torch
        texts, spans = zip(*(phrase_text(q) for q in queries))
        enc = self.processor.tokenizer(list(texts), padding="longest", truncation=True, max_length=self.max_length,
                                       return_offsets_mapping=True, return_tensors="pt")
        offsets = enc.pop("offset_mapping").numpy()  # (B, T, 2) character spans; (0, 0) for special tokens
        pix = self.processor.image_processor(images, return_tensors="pt")
        inputs = {**enc, "pixel_values": pix["pixel_values"].to(self.dtype), "pixel_mask": pix["pixel_mask"]}
        with torch.inference_mode():
            out = self.model(**{k: v.to(self.device) for k, v in inputs.items()})
        probs = torch.sigmoid(out.logits.float()).cpu().numpy()  # (B, boxes, max_text_len)
        boxes = self._corners(out.pred_boxes.float()).cpu().numpy()  # relative to each image
        dets = []
        for b, (im, phrase_spans) in enumerate(zip(images, spans)):
            h, w = im.shape[:2]
            xyxy = clip_boxes(boxes[b] * [w, h, w, h], h, w)
            start, end = offsets[b, :, 0], offsets[b, :, 1]
            scores = np.full((len(phrase_spans), len(xyxy)), np.nan, np.float32)
            for q, (cs, ce) in enumerate(phrase_spans):
                tokens = np.flatnonzero((end > start) & (start >= cs) & (end <= ce))
                tokens = tokens[tokens < probs.shape[2]]
                if len(tokens):
                    scores[q] = probs[b][:, tokens].max(axis=1)
            dets.append(select(xyxy, scores, self.params, self.same_region_iou))
        return dets
