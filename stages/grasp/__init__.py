"""Stage 5, grasp: candidate grasp rectangles on every part of every object.

A backend sees a whole scene at once (:class:`SceneInput`: the image, the depth when there is one, and
every object's and part's mask) and returns, per part, grasps with its own quality score
(:class:`GraspBackend`). Backends (``grasp.backend``):

- ``grconvnet`` (default) and ``ggcnn``: a generative grasp net from a safetensors file
  (``grasp.net.weights``; by default the project's own net, ``models/graspnet/``), run on a crop around
  each object with the part as the target (:mod:`graspnet.predict`); the ``per_part`` best points
  of its quality map inside the part, ``min_distance`` apart, become the candidates;
- ``antipodal``: the offline geometric proposer on each part mask (:mod:`stages.grasp.antipodal`), which
  is also the teacher the shipped net learned from (:mod:`stages.grasp.teacher`).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Protocol

import numpy as np

import schemas
from pipeline.config import require
from domain.images import ImageDecodeError, decode_image
from domain.masks import decode_mask
from pipeline.registry import Registry
from pipeline.chunk import ChunkContext, Reject
from pipeline.stage import Stage
from pipeline.store import file_record
from graspnet.build import ARCHS
from stages.grasp.antipodal import AntipodalParams
from stages.grasp.metric import grasp_success  # noqa: F401  (public: the success rule every evaluation uses)

BACKENDS = Registry("grasp")
REPO_ROOT = Path(__file__).resolve().parents[2]
DEFAULT_WEIGHTS = "models/graspnet/graspnet.safetensors"
BACKEND_OF_ARCH = {arch: a.backend for arch, a in ARCHS.items()}  # one backend per net architecture


@dataclass(frozen=True)
class NetParams:
    weights: str = DEFAULT_WEIGHTS  # safetensors with a NetSpec (convert others: python -m pipeline convert-weights)
    per_part: int = 6  # candidates per part: the best of the quality map inside the part, spaced out
    min_distance: int = 2  # between two grasps of a part (suppression window), net-input pixels
    sigma_q: float = 1.0  # Gaussian smoothing of the quality map, net-input pixels
    average_sigma: float = 2.0  # angle and width: quality-weighted average around the peak, net-input pixels
    jaw_ratio: float = 0.5  # jaw size h = clip(jaw_ratio * w, min_jaw, max_jaw), image pixels
    min_jaw: float = 4.0
    max_jaw: float = 40.0
    batch_size: int = 32

    def __post_init__(self) -> None:
        require(1 <= self.per_part <= 1000, "per_part", f"must be in [1, 1000], got {self.per_part}")
        require(self.min_distance >= 0, "min_distance", "must be >= 0")
        require(self.sigma_q >= 0, "sigma_q", "must be >= 0")
        require(self.average_sigma >= 0, "average_sigma", "must be >= 0")
        require(self.jaw_ratio > 0 and 0 < self.min_jaw <= self.max_jaw, "max_jaw",
                "need jaw_ratio > 0 and 0 < min_jaw <= max_jaw")
        require(self.batch_size >= 1, "batch_size", "must be >= 1")

    def predictor(self, net, spec):
        """The :class:`graspnet.predict.NetPredictor` of ``net`` (its :class:`~graspnet.netspec.NetSpec`
        ``spec``) with these decode and jaw settings: what the grasp stage runs, and what the evaluation
        scores (``per_part`` aside: the evaluation takes one grasp an object)."""
        from graspnet.predict import JawRule, NetPredictor

        return NetPredictor(net, spec, JawRule(self.jaw_ratio, self.min_jaw, self.max_jaw), sigma_q=self.sigma_q,
                            min_distance=self.min_distance, batch_size=self.batch_size,
                            average_sigma=self.average_sigma)


@dataclass(frozen=True)
class GraspConfig:
    backend: str = "grconvnet"
    antipodal: AntipodalParams = field(default_factory=AntipodalParams)
    net: NetParams = field(default_factory=NetParams)


@dataclass
class ObjectInput:
    object_index: int
    mask: np.ndarray  # (H, W) bool
    bbox: tuple[float, float, float, float]  # XYXY pixel edges
    parts: list[tuple[int, np.ndarray]]  # (part_index, (H, W) bool mask)


@dataclass
class SceneInput:
    id: str
    image: np.ndarray | None  # (H, W, 3) uint8 RGB
    depth_mm: np.ndarray | None  # (H, W) float32 millimetres, 0 = missing; None when the sample has none
    objects: list[ObjectInput]


PartGrasps = dict[tuple[int, int], tuple[np.ndarray, np.ndarray]]


class GraspBackend(Protocol):
    name: str
    model: str | None

    def propose_scene(self, scene: SceneInput, rng: Callable[[int, int], np.random.Generator]) -> PartGrasps:
        """For each part ``(object_index, part_index)``: (N, 5) grasps (cx, cy, w, h, theta_deg) in image
        pixels and (N,) scores, best first where the backend ranks them. ``rng(i, j)`` is the part's
        generator (run seed, sample, stage, object, part)."""


class AntipodalBackend:
    name = "antipodal"
    model = None

    def __init__(self, config: GraspConfig):
        self.params = config.antipodal

    def propose_scene(self, scene, rng):
        from stages.grasp.antipodal import propose

        return {(o.object_index, j): propose(m, self.params, rng(o.object_index, j))
                for o in scene.objects for j, m in o.parts}


def weights_path(path: str) -> Path:
    """A configured weights path: absolute, or relative to the working directory, else to the repository."""
    p = Path(path)
    return p if p.is_absolute() or p.exists() else REPO_ROOT / p


@lru_cache(maxsize=8)
def file_digest(path: Path) -> str:
    """The sha256 of the file's bytes (hex), as a chunk manifest records it (:func:`pipeline.store.file_record`)."""
    return file_record(path)["sha256"]


class NetBackend:
    """A GR-ConvNet or GG-CNN from safetensors (:func:`graspnet.weights.load_net`)."""

    def __init__(self, config: GraspConfig, arch: str):
        from graspnet.weights import load_net

        p = config.net
        path = weights_path(p.weights)
        net, spec = load_net(path)
        if spec.arch != arch:
            raise ValueError(f"grasp.net.weights {path} holds a {spec.arch} net; use grasp.backend: "
                             f"{BACKEND_OF_ARCH[spec.arch]}")
        self.name = BACKEND_OF_ARCH[arch]
        self.model = f"{path.name}@sha256:{file_digest(path)[:12]}"
        self.spec = spec
        self.per_part = p.per_part
        self.predictor = p.predictor(net, spec)

    def propose_scene(self, scene, rng):
        from graspnet.predict import Target

        keys, targets = [], []
        for o in scene.objects:
            for j, m in o.parts:
                keys.append((o.object_index, j))
                targets.append(Target(m, o.bbox, o.parts))
        preds = self.predictor.predict(scene.image, scene.depth_mm, targets, k=self.per_part)
        return dict(zip(keys, preds))


@BACKENDS.register("antipodal")
def _antipodal(config: GraspConfig):
    return AntipodalBackend(config)


def _net_factory(arch: str):
    def factory(config: GraspConfig):
        return NetBackend(config, arch)

    return factory


for _arch, _backend in BACKEND_OF_ARCH.items():  # grconvnet (grconvnet3), ggcnn: graspnet.build.ARCHS
    BACKENDS.register(_backend)(_net_factory(_arch))


def scene_input(row: dict, render: dict | None) -> SceneInput:
    """The backend's view of one ground record (and its render record, for the image and depth)."""
    objects = [ObjectInput(o["object_index"], decode_mask(o["mask"]), tuple(o["bbox"]),
                           [(p["part_index"], decode_mask(p["mask"])) for p in o["parts"]]) for o in row["objects"]]
    image = depth = None
    if render is not None:
        image = decode_image(render["image"]["bytes"])
        if render.get("depth") is not None:
            from domain.images import decode_depth_png

            depth = decode_depth_png(render["depth"]["bytes"])
    return SceneInput(row["id"], image, depth, objects)


class GraspStage(Stage):
    name = "grasp"
    model_backends = frozenset(BACKEND_OF_ARCH.values())  # Ray: actors that hold the net (grconvnet, ggcnn)
    globals_read = ("seed",)
    upstream = "ground"
    reads = ("render",)
    config_cls = GraspConfig
    schema = schemas.GRASP
    code = ("stages/__init__.py", "stages/grasp", "graspnet", "dataset", "stages/filter", "stages/render")
    backends = BACKENDS

    def identity(self) -> dict:
        ident = super().identity()
        if self.config.backend != "antipodal":
            path = weights_path(self.config.net.weights)
            ident["weights"] = file_digest(path) if path.exists() else f"missing: {path}"
        return ident

    def preload(self) -> None:
        super().preload()
        if self.uses_model:
            import graspnet.predict  # noqa: F401  (with the net: safetensors, scipy)
            import graspnet.weights  # noqa: F401
        else:
            import stages.grasp.antipodal  # noqa: F401

    def setup(self) -> None:
        self.backend = BACKENDS.create(self.config.backend, self.config)

    def process(self, rows: list[dict], ctx: ChunkContext) -> Iterable[dict | Reject]:
        needs_image = self.config.backend != "antipodal"
        for row in rows:
            try:
                scene = scene_input(row, ctx.lookup("render", row["id"]) if needs_image else None)
            except ImageDecodeError as exc:  # the ground stage checks both; a render record it never saw
                yield Reject(row["id"], "corrupt_image", f"render record: {exc}")
                continue
            found = self.backend.propose_scene(scene, lambda i, j: ctx.rng(row["id"], i, j))
            grasps = []
            for obj in row["objects"]:
                for part in obj["parts"]:
                    i, j = obj["object_index"], part["part_index"]
                    g, s = found.get((i, j), (np.zeros((0, 5)), np.zeros(0)))
                    if len(g) == 0:
                        yield Reject(row["id"], "no_candidates", f"{obj['name']} {part['name']}: no grasp fits",
                                     item=f"obj{i}/part{j}")
                        continue
                    for (cx, cy, w, h, th), sc in zip(np.asarray(g).tolist(), np.asarray(s).tolist()):
                        grasps.append({"object_index": i, "part_index": j, "cx": cx, "cy": cy, "w": w, "h": h,
                                       "theta": th, "proposal_score": sc})
            if not grasps:
                yield Reject(row["id"], "no_candidates", "no part of any object got a grasp candidate")
                continue
            yield {"id": row["id"], "grasps": grasps, "backend": self.backend.name, "model": self.backend.model}


STAGE = GraspStage
