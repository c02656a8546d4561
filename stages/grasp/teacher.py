"""The teacher: cleaned T~-positive antipodal grasps on the true part masks of a shard row.

Training (``train-grasp``) learns from these grasps and evaluation (``eval-grasps``) scores against them,
whatever backend labelled the shards, so a net is never scored against its own labels. For every part
of every object, the antipodal proposer (``grasp.antipodal`` params) runs on the part mask with its own
generator (run seed, sample id, ``"teacher"``, object, part), T~ scores the candidates on the part's hull,
and the filter's checks (ownership, jaw collision; ``filter`` params) keep the clean positives.

The same computation under another stream name is another labeller of the same family: under
``"grasp"`` (the grasp stage's stream) with the ``grasp.antipodal`` settings it is the pipeline's own
antipodal labeller, the grasp and filter stages run on the true masks; under any other name it is an
independent draw of the teacher (the evaluation's ceiling, :mod:`stages.grasp.eval_methods`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
import numpy as np

from pipeline.ids import rng_for
from domain.images import decode_image
from stages.grasp.antipodal import AntipodalParams, propose

TEACHER_STREAM = "teacher"


@dataclass
class TargetPart:
    part_index: int
    mask: np.ndarray  # (H, W) bool
    teacher: np.ndarray  # (M, 5) clean positive grasps (cx, cy, w, h, theta_deg), image pixels
    torque: np.ndarray = field(default_factory=lambda: np.zeros(0))  # (M,) their T~, in candidate order


@dataclass
class TargetObject:
    object_index: int
    name: str
    category: str | None
    category_split: str | None  # "base" | "new" (the LVIS category's side)
    mask: np.ndarray  # (H, W) bool
    bbox: tuple[float, float, float, float]  # XYXY pixel edges
    parts: list[TargetPart] = field(default_factory=list)

    def target(self, part: TargetPart | None = None):
        """The net's target: this object, or one of its parts, in the object's context."""
        from graspnet.predict import Target

        return Target(self.mask if part is None else part.mask, self.bbox,
                      [(p.part_index, p.mask) for p in self.parts])

    @property
    def teacher(self) -> np.ndarray:
        """Every clean positive grasp of the object, all parts together: (M, 5)."""
        rows = [p.teacher for p in self.parts if len(p.teacher)]
        return np.concatenate(rows) if rows else np.zeros((0, 5))


@dataclass
class SceneTargets:
    id: str
    split: str
    image: np.ndarray | None  # (H, W, 3) uint8 RGB
    depth_mm: np.ndarray | None  # (H, W) float32 millimetres (0 = missing), when the shard has depth
    objects: list[TargetObject]
    masks: object = None  # the row's stages.filter.SceneMasks: every object and part, for the filter's checks


def scene_targets(row: dict, seed: int, antipodal: AntipodalParams, filter_config, with_image: bool = True,
                  stream: str = TEACHER_STREAM) -> SceneTargets:
    """Teacher grasps for every object and part of one shard row (``schemas.SHARD``), in candidate order
    (each part's proposer order), with their T~. ``stream``: the name in the parts' generators
    (module doc)."""
    from stages.filter import SceneMasks, score_grasps

    masks = SceneMasks.from_ground(row)  # shard objects carry the ground records' fields
    candidates = []
    for (i, j), pm in masks.parts.items():
        g, _ = propose(pm, antipodal, rng_for(seed, row["id"], stream, i, j))
        candidates += [{"object_index": i, "part_index": j, "cx": cx, "cy": cy, "w": w, "h": h, "theta": th}
                       for cx, cy, w, h, th in g.tolist()]
    scored, _ = score_grasps(candidates, masks, filter_config.boundary, filter_config)
    positives: dict[tuple[int, int], list] = {}
    for g in scored:
        if g["positive"]:
            positives.setdefault((g["object_index"], g["part_index"]), []).append(
                [g[c] for c in ("cx", "cy", "w", "h", "theta", "torque")])
    objects = []
    for o in row["objects"]:
        i = o["object_index"]
        target = TargetObject(i, o["name"], o["category"], o["category_split"], masks.objects[i], tuple(o["bbox"]))
        for p in o["parts"]:
            j = p["part_index"]
            found = np.asarray(positives.get((i, j), []), np.float64).reshape(-1, 6)
            target.parts.append(TargetPart(j, masks.parts[(i, j)], found[:, :5], found[:, 5]))
        objects.append(target)
    image = decode_image(row["image"]["bytes"]) if with_image else None
    depth = None
    if with_image and row.get("depth") is not None:
        from domain.images import decode_depth_png

        depth = decode_depth_png(row["depth"]["bytes"])
    return SceneTargets(row["id"], row["split"], image, depth, objects, masks)
