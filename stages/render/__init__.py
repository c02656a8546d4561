"""Stage 3, render: an RGB image and a depth image per scene.

Backends (``render.backend``), each turning a batch of scenes into one :class:`Frame` per scene:

- ``procedural`` (offline; draws each catalog object from its parts and knows the true object/part masks,
  see :mod:`stages.render.procedural`);
- ``diffusers`` (any Stable Diffusion-family text-to-image pipeline from a local folder or a hub id,
  prompted with the scene description, see :mod:`stages.render.diffusion`). A text-to-image backend returns
  only the image: its ``objects`` list is empty, so masks must come from a segmenter backend in the
  ground stage (the ``renderer`` ground backend only hands on the procedural renderer's masks).

Depth (``render.depth``, ``render.depth_model``), stored as a uint16-millimetre PNG in the ``depth`` column:

- ``render.depth_model.model`` set: a transformers depth-estimation model runs on every rendered image and
  its relative depth is mapped to millimetres (:mod:`stages.render.depth_model`), whatever the backend;
- else the backend's own ``depth(scene, frame, rng)`` method when it has one (the procedural geometry,
  :mod:`stages.render.depth`), drawing from its own generator (``ctx.rng(id, "depth")``) so turning depth
  on or off never changes the RGB bytes;
- else, or with ``render.depth.enabled: false``, ``depth`` is null.

Per-sample provenance that the ``backend``/``model`` columns cannot hold (the text-to-image settings and
seed, the depth model's mapping) goes to the ``params`` column as compact JSON; null for procedural rows
with procedural depth, whose bytes are a function of the run seed and the params alone.

Rows are processed in groups of ``max(backend batch size, depth batch size)``: the group is rendered, then
its images get their depth, then its records are written in input order.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

import schemas
from pipeline.config import require
from domain.images import encode_depth_png, encode_png
from domain.masks import encode_mask
from pipeline.registry import Registry
from pipeline.chunk import ChunkContext, Reject
from pipeline.stage import Stage
from stages.render.depth import DepthParams, depth_map
from stages.render.hub import DEVICES, DTYPES, valid_device

BACKENDS = Registry("render")


@dataclass(frozen=True)
class ProceduralParams:
    min_visible: float = 0.6  # each object keeps at least this share of its drawn area visible
    max_tries: int = 50  # placement attempts per object

    def __post_init__(self) -> None:
        require(0.0 <= self.min_visible <= 1.0, "min_visible", f"must be in [0, 1], got {self.min_visible}")
        require(1 <= self.max_tries <= 10_000, "max_tries", f"must be in [1, 10000], got {self.max_tries}")


def _check_placement(device: str, dtype: str) -> None:
    require(valid_device(device), "device", f"must be {DEVICES}, got {device!r}")
    require(dtype in DTYPES, "dtype", f"must be one of {', '.join(DTYPES)}, got {dtype!r}")


@dataclass(frozen=True)
class DiffusersParams:
    """``render.diffusers``: the text-to-image pipeline and how it samples (:mod:`stages.render.diffusion`)."""

    model: str | None = None  # local pipeline folder (with model_index.json) or hub model id; required
    revision: str | None = None  # hub branch / tag / commit (model ids only)
    variant: str | None = None  # weight file variant, e.g. "fp16" (diffusion_pytorch_model.fp16.safetensors)
    device: str = "auto"  # auto | cpu | cuda | cuda:N
    dtype: str = "auto"  # auto (float16 on CUDA, float32 on the CPU) | float32 | float16 | bfloat16
    batch_size: int = 4  # prompts per pipeline call; every call is padded to this size (see the module)
    steps: int = 25  # num_inference_steps
    guidance_scale: float = 7.5  # classifier-free guidance; <= 1 turns it off (turbo models: 0)
    negative_prompt: str | None = None
    scheduler: str | None = None  # a diffusers scheduler class name, built from the model's scheduler config
    native_width: int | None = None  # generation size; null: the model's default (sample_size * vae scale)
    native_height: int | None = None

    def __post_init__(self) -> None:
        _check_placement(self.device, self.dtype)
        require(1 <= self.batch_size <= 256, "batch_size", f"must be in [1, 256], got {self.batch_size}")
        require(1 <= self.steps <= 1000, "steps", f"must be in [1, 1000], got {self.steps}")
        require(0.0 <= self.guidance_scale <= 50.0, "guidance_scale", f"must be in [0, 50], got {self.guidance_scale}")
        for name in ("native_width", "native_height"):
            v = getattr(self, name)
            require(v is None or (64 <= v <= 4096 and v % 8 == 0), name,
                    f"must be null or a multiple of 8 in [64, 4096], got {v}")


@dataclass(frozen=True)
class DepthModelParams:
    """``render.depth_model``: depth estimated from the image by a transformers model
    (:mod:`stages.render.depth_model`, which states the mapping to millimetres)."""

    model: str | None = None  # null: the render backend's own depth; else a local folder or hub model id
    revision: str | None = None  # hub branch / tag / commit (model ids only)
    device: str = "auto"
    dtype: str = "auto"
    batch_size: int = 8  # images per forward pass; every pass is padded to this size
    output: str = "disparity"  # the head's output: disparity (larger = nearer) | depth (larger = farther)
    low_percentile: float = 2.0  # robust range of the relative map: these percentiles map to 0 and 1
    high_percentile: float = 98.0
    near_mm: float = 600.0  # the nearest relative value (normalised 1 of disparity) maps here
    far_mm: float = 700.0  # the farthest maps here: the support surface of the procedural camera

    def __post_init__(self) -> None:
        _check_placement(self.device, self.dtype)
        require(1 <= self.batch_size <= 256, "batch_size", f"must be in [1, 256], got {self.batch_size}")
        require(self.output in ("disparity", "depth"), "output", f"must be disparity or depth, got {self.output!r}")
        require(0.0 <= self.low_percentile < self.high_percentile <= 100.0, "high_percentile",
                f"need 0 <= low_percentile < high_percentile <= 100, got {self.low_percentile}, {self.high_percentile}")
        require(1.0 <= self.near_mm < self.far_mm <= 65535.0, "far_mm",
                f"need 1 <= near_mm < far_mm <= 65535, got {self.near_mm}, {self.far_mm}")


@dataclass(frozen=True)
class RenderConfig:
    backend: str = "procedural"
    width: int = 416
    height: int = 416
    png_level: int = 3
    procedural: ProceduralParams = field(default_factory=ProceduralParams)
    diffusers: DiffusersParams = field(default_factory=DiffusersParams)
    depth: DepthParams = field(default_factory=DepthParams)
    depth_model: DepthModelParams = field(default_factory=DepthModelParams)

    def __post_init__(self) -> None:
        require(32 <= self.width <= 4096, "width", f"must be in [32, 4096], got {self.width}")
        require(32 <= self.height <= 4096, "height", f"must be in [32, 4096], got {self.height}")
        require(0 <= self.png_level <= 9, "png_level", f"must be in [0, 9], got {self.png_level}")
        require(self.backend != "diffusers" or bool(self.diffusers.model), "diffusers.model",
                "give a local pipeline folder or a hub model id for render.backend: diffusers")


@dataclass(frozen=True)
class Frame:
    """One scene as a render backend returns it.

    ``image``: (H, W, 3) uint8 RGB at ``render.width`` x ``render.height``, or None when the sample is
    rejected (then ``rejects`` holds its sample reject). ``objects``: the RENDER ``objects`` records (masks
    encoded; empty for text-to-image). ``rejects``: item rejects (``obj<i>``) and the sample reject, if any.
    ``params``: JSON-ready per-sample provenance, or None. ``truth``: the backend's own result, handed back
    to its ``depth`` method (procedural: the :class:`stages.render.procedural.Rendered`)."""

    image: np.ndarray | None
    objects: list[dict]
    rejects: list[Reject]
    params: dict | None = None
    truth: Any = None


class ProceduralBackend:
    name = "procedural"
    model = None
    batch_size = 1

    def __init__(self, config: RenderConfig):
        from domain.catalog import load_catalog

        self.config = config
        self.catalog = load_catalog()

    def render(self, scene: dict, rng):
        from stages.render.procedural import render_scene

        return render_scene(scene["objects"], scene["surface"], self.catalog, width=self.config.width,
                            height=self.config.height, rng=rng, min_visible=self.config.procedural.min_visible,
                            max_tries=self.config.procedural.max_tries)

    def render_scenes(self, scenes: list[dict], rngs: list) -> list[Frame]:
        """One frame per scene: the drawn objects with their encoded masks and poses; an object that could
        not be drawn is an item reject with the renderer's reason, a scene with none drawn a sample reject, as is
        a scene on a surface the catalog cannot draw (``unknown_surface``)."""
        frames = []
        for scene, rng in zip(scenes, rngs):
            if self.catalog.get_surface(scene["surface"]) is None:  # e.g. an LLM's own surface phrase
                known = self.catalog.surface_phrases
                frames.append(Frame(None, [], [Reject(scene["id"], "unknown_surface",
                                                      f"the catalog has no surface {scene['surface']!r} to draw "
                                                      f"({len(known)} known: {', '.join(known[:4])}, ...)")]))
                continue
            out = self.render(scene, rng)
            rejects = [Reject(scene["id"], reason, detail, item=f"obj{i}") for i, reason, detail in out.unrendered]
            objects = []
            for i, pose in enumerate(out.poses):
                if pose is None:
                    continue
                parts = [{"part_index": j, "name": name, "mask": encode_mask(m)}
                         for j, (name, m) in enumerate(zip(scene["objects"][i]["parts"], out.part_masks[i]))]
                objects.append({"object_index": i, "mask": encode_mask(out.object_masks[i]), "parts": parts,
                                "pose": {**pose, "depth": int(pose["depth"])}})
            image = out.image
            if out.poses and not objects:
                rejects.append(Reject(scene["id"], "nothing_rendered",
                                      f"none of the {len(out.poses)} objects could be drawn"))
                image = None
            frames.append(Frame(image, objects, rejects, truth=out))
        return frames

    def depth(self, scene: dict, frame: Frame, rng):
        """(H, W) float32 depth in mm of a scene this backend rendered."""
        return depth_map(scene["objects"], frame.truth.poses, self.catalog, width=self.config.width,
                         height=self.config.height, params=self.config.depth, rng=rng)


@BACKENDS.register("procedural")
def _procedural(config: RenderConfig):
    return ProceduralBackend(config)


@BACKENDS.register("diffusers")
def _diffusers(config: RenderConfig):
    from stages.render.diffusion import DiffusersRenderer

    return DiffusersRenderer(config.diffusers, config.width, config.height)


def params_json(params: dict | None) -> str | None:
    """The ``params`` column: compact JSON (sorted keys, no spaces), or None."""
    return None if params is None else json.dumps(params, sort_keys=True, separators=(",", ":"))


class RenderStage(Stage):
    name = "render"
    model_backends = frozenset({"diffusers"})  # Ray: actors that hold the model (and depth_model, below)
    globals_read = ("seed",)
    upstream = "dedup"
    config_cls = RenderConfig
    schema = schemas.RENDER
    media_columns = ("image", "depth")
    code = ("stages/__init__.py", "stages/render", "prompts/catalog.yaml", "prompts/materials.yaml",
            "prompts/lvis_v1_categories.tsv")
    backends = BACKENDS

    @property
    def uses_model(self) -> bool:
        return self.config.backend in self.model_backends or bool(self.config.depth.enabled and self.config.depth_model.model)

    def setup(self) -> None:
        self.backend = BACKENDS.create(self.config.backend, self.config)
        self.estimator = None
        if self.config.depth.enabled and self.config.depth_model.model:
            from stages.render.depth_model import DepthEstimator

            self.estimator = DepthEstimator(self.config.depth_model)

    def process(self, rows: list[dict], ctx: ChunkContext) -> Iterable[dict | Reject]:
        group = max(self.backend.batch_size, self.estimator.batch_size if self.estimator else 1)
        for start in range(0, len(rows), group):
            batch = rows[start:start + group]
            frames = self.backend.render_scenes(batch, [ctx.rng(row["id"]) for row in batch])
            depths = self._depths(batch, frames, ctx)
            for row, frame, depth in zip(batch, frames, depths):
                yield from frame.rejects
                if frame.image is None:
                    continue
                params = frame.params
                if self.estimator is not None:
                    params = {**(params or {}), "depth": self.estimator.provenance}
                yield {
                    "id": row["id"],
                    "image": {"bytes": encode_png(frame.image, self.config.png_level), "path": f"{row['id']}.png"},
                    "depth": depth,
                    "width": int(frame.image.shape[1]),
                    "height": int(frame.image.shape[0]),
                    "objects": frame.objects,
                    "backend": self.backend.name,
                    "model": self.backend.model,
                    "params": params_json(params),
                }

    def _depths(self, rows: list[dict], frames: list[Frame], ctx: ChunkContext) -> list[dict | None]:
        """The ``depth`` column of each frame: ``{bytes: uint16-mm PNG, path: <id>_depth.png}`` or None."""
        depths: list[np.ndarray | None] = [None] * len(frames)
        kept = [i for i, f in enumerate(frames) if f.image is not None]
        backend_depth = getattr(self.backend, "depth", None)
        if self.config.depth.enabled and kept:
            if self.estimator is not None:
                for i, d in zip(kept, self.estimator.depth_mm([frames[i].image for i in kept])):
                    depths[i] = d
            elif backend_depth is not None:
                for i in kept:
                    depths[i] = backend_depth(rows[i], frames[i], ctx.rng(rows[i]["id"], "depth"))
        return [None if d is None else {"bytes": encode_depth_png(d, self.config.png_level),
                                        "path": f"{row['id']}_depth.png"} for row, d in zip(rows, depths)]


STAGE = RenderStage
