"""Stage 6, filter: score every candidate with the torque surrogate T~, then clean the T~-positive ones.

T~ = (cos a1 + cos a2) / R on the convex hull of the part mask the grasp was proposed on, exactly as the
anchor dataset computes it (:func:`stages.filter.torque.torque_surrogate`; DESIGN.md section 3). With
``filter.clean`` (the default) a grasp with T~ > 0 must also pass two mask checks
(:mod:`stages.filter.cleaning`): it must be owned by its part (the closing segment crosses the part and
the centre is not on another object) and its jaws must not land on any object (the grasp's own object
included). Every scored grasp carries ``negative_reason``: null for a positive, else the first check it
failed, in the order ``"torque"`` (T~ <= 0), ``"not_owned"``, ``"jaw_collision"``; ``positive`` is
``negative_reason is None``. With ``filter.clean: false`` only T~ decides (the anchor's filter).

Negatives are kept and flagged unless ``filter.keep_negatives`` is false; a scene with fewer than
``filter.min_positive`` positive grasps is rejected (it teaches a grasp detector nothing).

Rejects, per part (its candidates are left out): ``unscorable_mask`` (no T~ on the part's mask: empty or
zero-area hull), ``bad_grasp`` (candidates that are no rectangle: a NaN or infinite field, a negative w or h),
``unknown_part`` (candidates on a part the ground record has no mask for). Per sample: ``corrupt_mask`` (a
ground mask that does not decode, or masks of different sizes), ``no_grasps``, ``no_positive_grasp``.
"""

from __future__ import annotations

import math
from collections import Counter, defaultdict
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Literal

import numpy as np

import schemas
from pipeline.config import require
from domain.masks import decode_mask
from domain.grasp_rect import grasp_corners
from pipeline.chunk import ChunkContext, Reject
from pipeline.stage import Stage
from stages.filter.cleaning import jaw_collision, owned
from stages.filter.torque import torque_surrogate, torque_surrogate_reference

__all__ = ["torque_surrogate", "torque_surrogate_reference", "grasp_corners", "FilterConfig", "FilterStage",
           "NEGATIVE_REASONS", "score_grasps"]

NEGATIVE_REASONS = ("torque", "not_owned", "jaw_collision")  # in the order the checks apply
_COLS = ("cx", "cy", "w", "h", "theta")


@dataclass(frozen=True)
class FilterConfig:
    """``filter:`` section of params.yaml.

    boundary: ``"hull"`` (the anchor's T~) or ``"contour"`` (normals of the real mask boundary, opt-in).
    keep_negatives: keep negative grasps, flagged (false: store positives only).
    min_positive: a scene with fewer positive grasps is rejected (``no_positive_grasp``).
    clean: apply the ownership and jaw-collision checks after T~ (false: T~ alone decides, as the anchor).
    jaw_thickness: depth of each jaw footprint along the closing direction [px of the stored image].
    max_jaw_overlap: tolerated share of a jaw footprint's area on an object mask, in [0, 1).
    """

    boundary: Literal["hull", "contour"] = "hull"  # "contour": normals of the real mask boundary (not the anchor's)
    keep_negatives: bool = True
    min_positive: int = 1
    clean: bool = True
    jaw_thickness: float = 4.0
    max_jaw_overlap: float = 0.05

    def __post_init__(self) -> None:
        require(self.min_positive >= 0, "min_positive", f"must be >= 0, got {self.min_positive}")
        require(0 < self.jaw_thickness <= 100, "jaw_thickness", f"must be in (0, 100] px, got {self.jaw_thickness}")
        require(0 <= self.max_jaw_overlap < 1, "max_jaw_overlap", f"must be in [0, 1), got {self.max_jaw_overlap}")


class SceneMasks:
    """Decoded masks of one ground record, all (H, W) bool of the stored image's size.

    parts: ``(object_index, part_index) -> part mask``; objects: ``object_index -> object mask``.
    """

    def __init__(self, parts: dict[tuple[int, int], np.ndarray], objects: dict[int, np.ndarray]):
        self.parts = parts
        self.objects = objects
        self._covers: np.ndarray | None = None

    @classmethod
    def from_ground(cls, ground: dict) -> "SceneMasks":
        """The masks of a ground record; ValueError when one cannot be decoded or they differ in size."""
        masks = cls(parts={(o["object_index"], p["part_index"]): decode_mask(p["mask"])
                           for o in ground["objects"] for p in o["parts"]},
                    objects={o["object_index"]: decode_mask(o["mask"]) for o in ground["objects"]})
        shapes = {m.shape for m in (*masks.parts.values(), *masks.objects.values())}
        if len(shapes) > 1:
            raise ValueError(f"the record's masks differ in size: {sorted(shapes)}")
        return masks

    def _count(self, shape: tuple[int, int]) -> np.ndarray:
        """(H, W) uint16: how many object masks cover each pixel (computed once)."""
        if self._covers is None or self._covers.shape != tuple(shape):
            self._covers = np.zeros(shape, dtype=np.uint16)
            for m in self.objects.values():
                self._covers += m
        return self._covers

    def obstacles(self, shape: tuple[int, int]) -> np.ndarray:
        """Union of every object mask (where no jaw may land), (H, W) bool."""
        return self._count(shape) > 0

    def others(self, object_index: int, shape: tuple[int, int]) -> np.ndarray:
        """Union of the masks of every object except ``object_index``, (H, W) bool."""
        own = self.objects.get(object_index)
        return self._count(shape) > (own if own is not None else 0)


def score_grasps(grasps: list[dict], masks: SceneMasks | dict[tuple[int, int], np.ndarray],
                 boundary: str = "hull", config: FilterConfig | None = None):
    """Score and flag the candidates of one scene.

    Parameters
    ----------
    grasps : candidate rows ``{object_index, part_index, cx, cy, w, h, theta, ...}`` (schemas.CANDIDATE).
    masks : the scene's masks; a bare ``{(object_index, part_index): part mask}`` dict scores T~ only.
    boundary : T~ boundary, ``"hull"`` or ``"contour"``.
    config : cleaning settings (``clean``, ``jaw_thickness``, ``max_jaw_overlap``); None = T~ only.

    Returns
    -------
    (scored rows (schemas.SCORED, in candidate order; the grasps of the failures below left out),
     [(object_index, part_index, reason, detail)] for the parts whose grasps were left out: ``unscorable_mask``
     (the part's mask has no T~), ``bad_grasp`` (candidates that are no rectangle: a NaN or infinite field, a
     negative w or h), ``unknown_part`` (candidates on a part the masks do not have)).
    """
    if not isinstance(masks, SceneMasks):
        masks = SceneMasks(parts=dict(masks), objects={})
        config = None
    clean = config is not None and config.clean
    groups: dict[tuple[int, int], list[int]] = defaultdict(list)
    invalid: dict[tuple[int, int, str], list[str]] = defaultdict(list)  # (object, part, reason) -> which grasps
    for n, g in enumerate(grasps):
        key = (g["object_index"], g["part_index"])
        if (why := _not_a_rectangle(g)) is not None:
            invalid[(*key, "bad_grasp")].append(f"grasp {n} {why}")
        elif key not in masks.parts:
            invalid[(*key, "unknown_part")].append(f"grasp {n}")
        else:
            groups[key].append(n)
    torque = np.full(len(grasps), np.nan)
    reason: list[str | None] = [None] * len(grasps)
    failed = [(i, j, why, _invalid_detail(why, i, j, which)) for (i, j, why), which in invalid.items()]
    others: dict[int, np.ndarray] = {}
    to_check: list[int] = []  # owned T~-positive candidates, for one jaw-collision call per scene
    for key, rows in groups.items():
        arr = np.array([[grasps[n][c] for c in _COLS] for n in rows], dtype=np.float64)
        part = masks.parts[key]
        try:
            t = torque_surrogate(part, arr, boundary=boundary)
        except ValueError as exc:
            failed.append((*key, "unscorable_mask", str(exc)))
            continue
        torque[rows] = t
        for n, tn in zip(rows, t):
            reason[n] = None if tn > 0 else "torque"
        live = np.flatnonzero(t > 0)
        if not clean or len(live) == 0:
            continue
        if key[0] not in others:
            others[key[0]] = masks.others(key[0], part.shape)
        for i, o in zip(live, owned(arr[live], part, others[key[0]])):
            if o:
                to_check.append(rows[i])
            else:
                reason[rows[i]] = "not_owned"
    if to_check:
        arr = np.array([[grasps[n][c] for c in _COLS] for n in to_check], dtype=np.float64)
        shape = masks.parts[(grasps[to_check[0]]["object_index"], grasps[to_check[0]]["part_index"])].shape
        hit = jaw_collision(arr, masks.obstacles(shape), config.jaw_thickness, config.max_jaw_overlap)
        for n, c in zip(to_check, hit):
            if c:
                reason[n] = "jaw_collision"
    scored = []
    for n, g in enumerate(grasps):
        if np.isnan(torque[n]):
            continue
        row = {k: g[k] for k in ("object_index", "part_index", *_COLS)}
        row["torque"] = float(torque[n])
        row["positive"] = reason[n] is None
        row["negative_reason"] = reason[n]
        scored.append(row)
    return scored, failed


def _not_a_rectangle(g: dict) -> str | None:
    """Why a candidate is no grasp rectangle (a field null, NaN or infinite; w or h negative), or None."""
    for c in _COLS:
        if g[c] is None or not math.isfinite(g[c]):
            return f"{c}={g[c]}"
    for c in ("w", "h"):
        if g[c] < 0:
            return f"{c}={g[c]} < 0"
    return None


def _invalid_detail(reason: str, i: int, j: int, which: list[str]) -> str:
    shown = ", ".join(which[:5]) + (", ..." if len(which) > 5 else "")
    if reason == "bad_grasp":
        return f"{len(which)} candidate(s) are not finite rectangles with w, h >= 0: {shown}"
    return f"{len(which)} candidate(s) on obj{i}/part{j}, which has no mask in the ground record: {shown}"


class FilterStage(Stage):
    name = "filter"
    upstream = "grasp"
    reads = ("ground",)
    config_cls = FilterConfig
    schema = schemas.FILTER
    code = ("stages/__init__.py", "stages/filter")

    def process(self, rows: list[dict], ctx: ChunkContext) -> Iterable[dict | Reject]:
        for row in rows:
            ground = ctx.lookup("ground", row["id"])
            try:
                masks = SceneMasks.from_ground(ground)
            except ValueError as exc:  # an RLE that does not decode, masks of different sizes
                yield Reject(row["id"], "corrupt_mask", f"ground record: {exc}")
                continue
            scored, failed = score_grasps(row["grasps"], masks, self.config.boundary, self.config)
            for i, j, why, detail in failed:
                yield Reject(row["id"], why, detail, item=f"obj{i}/part{j}")
            n_pos = sum(g["positive"] for g in scored)
            why = Counter(g["negative_reason"] for g in scored if not g["positive"])
            n_scored = len(scored)
            if not self.config.keep_negatives:
                scored = [g for g in scored if g["positive"]]
            if not scored:
                yield Reject(row["id"], "no_grasps", "no candidate could be scored")
                continue
            if n_pos < self.config.min_positive:
                yield Reject(row["id"], "no_positive_grasp",
                             f"{n_pos} positive of {n_scored} grasps (< filter.min_positive={self.config.min_positive}; "
                             f"negatives: {', '.join(f'{r} {why[r]}' for r in NEGATIVE_REASONS if why[r]) or 'none'})")
                continue
            yield {"id": row["id"], "grasps": scored, "n_grasps": len(scored), "n_positive": n_pos}


STAGE = FilterStage
