"""Who owns which region: detections to scene objects, and the mask rules of the segmenter backends.

Pure functions on arrays (no models), so every rule can be checked on hand-made boxes and masks.

Conventions: boxes are XYXY in pixels of the image, ``float``, pixel-edge coordinates (``x1 = last
column + 1``, as :func:`domain.masks.bbox_xyxy`); masks are (H, W) bool arrays. A *score matrix* has
one row per query (object phrase) and one column per box; ``nan`` marks a box that is no detection of
that row's phrase.

Rules, with the reason code each one gives:

- :func:`assign_boxes`: each object gets its best box, no region is claimed twice (greedy by score, see
  there); an object left over is ``object_not_found``, ``low_score`` or ``region_claimed``;
- :func:`resolve_mask_overlaps`: of two object masks with IoU above ``max_mask_iou`` the higher score
  keeps its mask, the other is ``region_claimed``;
- :func:`border_share`: the share of a mask's boundary on the image border (``mask_at_border`` above
  ``max_border_share``);
- :func:`inside_share`: the share of a part mask inside its object mask, before clipping
  (``part_outside_object`` below ``min_part_inside``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipeline.config import require


@dataclass(frozen=True)
class RulesParams:
    """``ground.rules``: thresholds of the segmenter backends' ownership and mask rules. The renderer
    backend's masks are exact by construction, so it is never checked against them."""

    same_region_iou: float = 0.7  # two boxes with IoU above this are one region
    max_mask_iou: float = 0.5  # two object masks with IoU above this claim one region: the lower score goes
    max_border_share: float = 0.5  # share of a mask's boundary pixels on the image's outermost rows/columns
    min_part_inside: float = 0.5  # share of a part mask's pixels inside its object mask, before clipping

    def __post_init__(self) -> None:
        for name in ("same_region_iou", "max_mask_iou", "max_border_share", "min_part_inside"):
            value = getattr(self, name)
            require(0.0 <= value <= 1.0, name, f"must be in [0, 1], got {value}")


@dataclass(frozen=True)
class Claim:
    """The box an object got: its column in the score matrix and its score."""

    box: int
    score: float


@dataclass(frozen=True)
class Miss:
    """Why an object got no box: ``object_not_found``, ``low_score`` or ``region_claimed``."""

    reason: str
    detail: str


def box_iou(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """IoU of every box in ``a`` ((N, 4) XYXY) with every box in ``b`` ((M, 4)): (N, M) float64.
    Degenerate boxes (zero width or height) have IoU 0 with everything, themselves included."""
    a = np.asarray(a, np.float64).reshape(-1, 4)
    b = np.asarray(b, np.float64).reshape(-1, 4)
    area_a = np.clip(a[:, 2] - a[:, 0], 0, None) * np.clip(a[:, 3] - a[:, 1], 0, None)
    area_b = np.clip(b[:, 2] - b[:, 0], 0, None) * np.clip(b[:, 3] - b[:, 1], 0, None)
    w = np.clip(np.minimum(a[:, None, 2], b[None, :, 2]) - np.maximum(a[:, None, 0], b[None, :, 0]), 0, None)
    h = np.clip(np.minimum(a[:, None, 3], b[None, :, 3]) - np.maximum(a[:, None, 1], b[None, :, 1]), 0, None)
    inter = w * h
    union = area_a[:, None] + area_b[None, :] - inter
    return np.divide(inter, union, out=np.zeros_like(inter), where=union > 0)


def top_regions(boxes: np.ndarray, scores: np.ndarray, k: int, min_score: float, same_region_iou: float) -> np.ndarray:
    """The candidate boxes of one phrase: indices of at most ``k`` boxes scoring at least ``min_score``,
    best first, none with IoU above ``same_region_iou`` to a better one kept (greedy non-maximum
    suppression). Ties in score go to the lower index. ``boxes`` (N, 4) XYXY, ``scores`` (N,)."""
    scores = np.asarray(scores, np.float64)
    order = np.lexsort((np.arange(len(scores)), -scores))
    rest = order[scores[order] >= min_score]  # nan never passes
    kept: list[int] = []
    while len(rest) and len(kept) < k:  # take the best left, drop what overlaps it: one pass per kept box
        best, rest = int(rest[0]), rest[1:]
        kept.append(best)
        rest = rest[box_iou(boxes[best], boxes[rest])[0] <= same_region_iou]
    return np.asarray(kept, np.int64)


def assign_boxes(boxes: np.ndarray, scores: np.ndarray, box_threshold: float,
                 same_region_iou: float) -> list[Claim | Miss]:
    """One box per object, no region claimed twice; for each row of ``scores`` a :class:`Claim` or a
    :class:`Miss`.

    ``boxes`` (N, 4) XYXY; ``scores`` (n_objects, N), ``scores[i, b]`` the score of box ``b`` for object
    ``i``'s phrase, ``nan`` where box ``b`` is no detection of it.

    The rule, exactly: list every pair (object ``i``, box ``b``) with ``scores[i, b] >= box_threshold``;
    sort the pairs by score, highest first, ties by lower object index, then by lower box index; walk
    the list and give box ``b`` to object ``i`` when ``i`` has no box yet and ``b`` is free. Giving ``b``
    away takes ``b`` and every box whose IoU with ``b`` is above ``same_region_iou``: a box, or two boxes
    of one region, serve one object at most. Each object left without a box gets, in this order of checks:

    - ``object_not_found``: no box is a detection of its phrase (its row is all ``nan``);
    - ``low_score``: its best score is below ``box_threshold``;
    - ``region_claimed``: each of its boxes at or above the threshold was taken by another object.
    """
    boxes = np.asarray(boxes, np.float64).reshape(-1, 4)
    scores = np.asarray(scores, np.float64)
    n_obj, n_box = scores.shape
    if n_box != len(boxes):
        raise ValueError(f"scores has {n_box} columns for {len(boxes)} boxes")
    same = box_iou(boxes, boxes) > same_region_iou
    valid = ~np.isnan(scores)
    obj_idx, box_idx = np.nonzero(valid & (np.where(valid, scores, -np.inf) >= box_threshold))
    pair_scores = scores[obj_idx, box_idx]
    order = np.lexsort((box_idx, obj_idx, -pair_scores))
    result: list[Claim | Miss | None] = [None] * n_obj
    taken_by = np.full(n_box, -1, np.int64)  # the object whose claim took each box
    for p in order:
        i, b = int(obj_idx[p]), int(box_idx[p])
        if result[i] is not None or taken_by[b] >= 0:
            continue
        result[i] = Claim(b, float(pair_scores[p]))
        taken_by[same[b] & (taken_by < 0)] = i
        taken_by[b] = i
    for i in range(n_obj):
        if result[i] is not None:
            continue
        if not valid[i].any():
            result[i] = Miss("object_not_found", "no detection for its phrase")
            continue
        best = float(np.nanmax(scores[i]))
        if best < box_threshold:
            result[i] = Miss("low_score", f"best box score {best:.3f} < box_threshold {box_threshold}")
            continue
        others = sorted({int(taken_by[b]) for b in np.flatnonzero(valid[i] & (scores[i] >= box_threshold))})
        result[i] = Miss("region_claimed", "its boxes went to " + ", ".join(f"obj{j}" for j in others))
    return result  # type: ignore[return-value]


def mask_iou(a: np.ndarray, b: np.ndarray) -> float:
    """IoU of two (H, W) bool masks (0 when both are empty)."""
    union = int(np.logical_or(a, b).sum())
    return int(np.logical_and(a, b).sum()) / union if union else 0.0


def resolve_mask_overlaps(masks: list[np.ndarray], scores: list[float], max_mask_iou: float) -> list[int | None]:
    """For each mask, ``None`` when it keeps its region, else the position of the mask that took it.

    Masks are visited by score, highest first, ties by lower position; a mask is kept when its IoU with
    every kept mask is at most ``max_mask_iou``, else it loses to the kept mask it overlaps most (ties:
    the earlier kept one)."""
    order = sorted(range(len(masks)), key=lambda i: (-scores[i], i))
    kept: list[int] = []
    out: list[int | None] = [None] * len(masks)
    for i in order:
        ious = [mask_iou(masks[i], masks[j]) for j in kept]
        if ious and max(ious) > max_mask_iou:
            out[i] = kept[int(np.argmax(ious))]
        else:
            kept.append(i)
    return out


def border_share(mask: np.ndarray) -> float:
    """The share of the mask's boundary pixels that lie on the image's outermost rows or columns.

    A boundary pixel is a mask pixel with a 4-neighbour outside the mask, outside the image counting as
    outside, so every mask pixel on the image border is one. An object cut off by the border keeps most
    of its outline inside the image (a small share); a mask that leaked into the background or the
    surface runs along the border (a large share). 0 for an empty mask."""
    m = np.asarray(mask, bool)
    if not m.any():
        return 0.0
    p = np.pad(m, 1, constant_values=False)
    interior = p[1:-1, 1:-1] & p[:-2, 1:-1] & p[2:, 1:-1] & p[1:-1, :-2] & p[1:-1, 2:]
    boundary = m & ~interior
    edge = np.zeros_like(m)
    edge[[0, -1], :] = True
    edge[:, [0, -1]] = True
    return float((boundary & edge).sum() / boundary.sum())


def inside_share(part: np.ndarray, obj: np.ndarray) -> float:
    """The share of the part mask's pixels inside the object mask (1.0 for an empty part: nothing of it
    lies outside; the area rules judge an empty part)."""
    area = int(np.count_nonzero(part))
    return int(np.count_nonzero(part & obj)) / area if area else 1.0
