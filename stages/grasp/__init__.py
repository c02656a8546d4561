"""Stage 5, grasp: candidate grasp rectangles on every part mask.

Backends (``grasp.backend``): ``antipodal`` (offline proposer, :mod:`stages.grasp.antipodal`). A learned
grasp network (GR-ConvNet, GG-CNN) implements :class:`GraspBackend` on the same inputs.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

import schemas
from pipeline.masks import decode_mask
from pipeline.registry import Registry
from pipeline.runner import ChunkContext, Reject, Stage
from stages.grasp.antipodal import AntipodalParams

BACKENDS = Registry("grasp")


@dataclass(frozen=True)
class GraspConfig:
    backend: str = "antipodal"
    antipodal: AntipodalParams = field(default_factory=AntipodalParams)


class GraspBackend(Protocol):
    name: str
    model: str | None

    def propose(self, part_mask: np.ndarray, image: np.ndarray | None, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        """(N, 5) grasps (cx, cy, w, h, theta_deg) and (N,) scores for one part."""


class AntipodalBackend:
    name = "antipodal"
    model = None

    def __init__(self, config: GraspConfig):
        self.params = config.antipodal

    def propose(self, part_mask, image, rng):
        from stages.grasp.antipodal import propose

        return propose(part_mask, self.params, rng)


@BACKENDS.register("antipodal")
def _antipodal(config: GraspConfig):
    return AntipodalBackend(config)


class GraspStage(Stage):
    name = "grasp"
    globals_read = ("seed",)
    upstream = "ground"
    config_cls = GraspConfig
    schema = schemas.GRASP
    code = ("stages/__init__.py", "stages/grasp")
    backends = BACKENDS

    def setup(self) -> None:
        self.backend = BACKENDS.create(self.config.backend, self.config)

    def process(self, rows: list[dict], ctx: ChunkContext) -> Iterable[dict | Reject]:
        for row in rows:
            grasps = []
            for obj in row["objects"]:
                for part in obj["parts"]:
                    i, j = obj["object_index"], part["part_index"]
                    g, s = self.backend.propose(decode_mask(part["mask"]), None, ctx.rng(row["id"], i, j))
                    if len(g) == 0:
                        yield Reject(row["id"], "no_candidates", f"{obj['name']} {part['name']}: no grasp fits",
                                     item=f"obj{i}/part{j}")
                        continue
                    for (cx, cy, w, h, th), sc in zip(g.tolist(), s.tolist()):
                        grasps.append({"object_index": i, "part_index": j, "cx": cx, "cy": cy, "w": w, "h": h,
                                       "theta": th, "proposal_score": sc})
            if not grasps:
                yield Reject(row["id"], "no_candidates", "no part of any object got a grasp candidate")
                continue
            yield {"id": row["id"], "grasps": grasps, "backend": self.backend.name, "model": self.backend.model}


STAGE = GraspStage
