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

Files: the params (:class:`RenderConfig` and its sections) are in stages/render/config.py, the
:class:`Frame` a backend returns in stages/render/frame.py, the backends in procedural/ and diffusion.py,
depth in depth.py and depth_model.py; this package re-exports the params and the frame.
"""

from __future__ import annotations

import json
from collections.abc import Iterable

import numpy as np

import schemas
from domain.images import encode_depth_png, encode_png
from domain.masks import encode_mask
from pipeline.registry import Registry
from pipeline.chunk import ChunkContext, Reject
from pipeline.stage import Stage
from stages.render.config import DepthModelParams, DiffusersParams, ProceduralParams, RenderConfig
from stages.render.depth import depth_map
from stages.render.frame import Frame

__all__ = ["BACKENDS", "DepthModelParams", "DiffusersParams", "Frame", "ProceduralBackend", "ProceduralParams",
           "RenderConfig", "RenderStage", "params_json"]

BACKENDS = Registry("render")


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
    # backends whose images come without object masks (text-to-image): the ground stage's check reads this
    maskless_backends = frozenset({"diffusers"})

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
