"""Stage 6, filter: score every candidate with the torque surrogate T~ and flag positives (T~ > 0).

T~ = (cos a1 + cos a2) / R on the convex hull of the part mask the grasp was proposed on, exactly as the
anchor dataset computes it (:func:`stages.filter.torque.torque_surrogate`; DESIGN.md section 3).
Negatives are kept and flagged unless ``filter.keep_negatives`` is false; a scene with fewer than
``filter.min_positive`` positive grasps is rejected (it teaches a grasp detector nothing).
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Literal

import numpy as np

import schemas
from pipeline.config import require
from pipeline.masks import decode_mask
from pipeline.runner import ChunkContext, Reject, Stage
from stages.filter.torque import grasp_corners, torque_surrogate, torque_surrogate_reference

__all__ = ["torque_surrogate", "torque_surrogate_reference", "grasp_corners", "FilterConfig", "FilterStage"]


@dataclass(frozen=True)
class FilterConfig:
    boundary: Literal["hull", "contour"] = "hull"  # "contour": normals of the real mask boundary (not the anchor's)
    keep_negatives: bool = True
    min_positive: int = 1

    def __post_init__(self) -> None:
        require(self.min_positive >= 0, "min_positive", f"must be >= 0, got {self.min_positive}")


def score_grasps(grasps: list[dict], part_masks: dict[tuple[int, int], np.ndarray], boundary: str = "hull"):
    """Scored grasp rows and (object_index, part_index, detail) for parts whose mask cannot be scored."""
    groups: dict[tuple[int, int], list[int]] = defaultdict(list)
    for n, g in enumerate(grasps):
        groups[(g["object_index"], g["part_index"])].append(n)
    torque = np.full(len(grasps), np.nan)
    failed = []
    for key, rows in groups.items():
        arr = np.array([[grasps[n][c] for c in ("cx", "cy", "w", "h", "theta")] for n in rows], dtype=np.float64)
        try:
            torque[rows] = torque_surrogate(part_masks[key], arr, boundary=boundary)
        except ValueError as exc:
            failed.append((*key, str(exc)))
    scored = []
    for n, g in enumerate(grasps):
        if np.isnan(torque[n]):
            continue
        row = {k: g[k] for k in ("object_index", "part_index", "cx", "cy", "w", "h", "theta")}
        row["torque"] = float(torque[n])
        row["positive"] = bool(torque[n] > 0)
        scored.append(row)
    return scored, failed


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
            masks = {(o["object_index"], p["part_index"]): decode_mask(p["mask"])
                     for o in ground["objects"] for p in o["parts"]}
            scored, failed = score_grasps(row["grasps"], masks, self.config.boundary)
            for i, j, detail in failed:
                yield Reject(row["id"], "unscorable_mask", detail, item=f"obj{i}/part{j}")
            n_pos = sum(g["positive"] for g in scored)
            if not self.config.keep_negatives:
                scored = [g for g in scored if g["positive"]]
            if not scored:
                yield Reject(row["id"], "no_grasps", "no candidate could be scored")
                continue
            if n_pos < self.config.min_positive:
                yield Reject(row["id"], "no_positive_grasp",
                             f"{n_pos} positive of {len(scored)} grasps (< filter.min_positive={self.config.min_positive})")
                continue
            yield {"id": row["id"], "grasps": scored, "n_grasps": len(scored), "n_positive": n_pos}


STAGE = FilterStage
