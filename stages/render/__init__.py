"""Stage 3, render: an RGB image and a depth image per scene.

Backends (``render.backend``): ``procedural`` (offline; draws each catalog object from its parts and
knows the true object/part masks, see :mod:`stages.render.procedural`). A text-to-image backend returns
only the image; its ``objects`` list is empty and masks come from a segmenter in the ground stage.

Depth (``render.depth``): a backend with a ``depth(scene, rendered, rng)`` method returns an (H, W)
float32 depth map in millimetres (the procedural backend: :mod:`stages.render.depth`), stored as a
uint16-millimetre PNG in the ``depth`` column; a backend without one (text-to-image), or
``render.depth.enabled: false``, leaves ``depth`` null. Depth draws from its own generator
(``ctx.rng(id, "depth")``), so turning it on or off never changes the RGB bytes.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

import schemas
from pipeline.config import require
from pipeline.images import encode_png
from pipeline.masks import encode_mask
from pipeline.registry import Registry
from pipeline.runner import ChunkContext, Reject, Stage
from pipeline.images import encode_depth_png
from stages.render.depth import DepthParams, depth_map

BACKENDS = Registry("render")


@dataclass(frozen=True)
class ProceduralParams:
    min_visible: float = 0.6  # each object keeps at least this share of its drawn area visible
    max_tries: int = 50  # placement attempts per object

    def __post_init__(self) -> None:
        require(0.0 <= self.min_visible <= 1.0, "min_visible", f"must be in [0, 1], got {self.min_visible}")
        require(1 <= self.max_tries <= 10_000, "max_tries", f"must be in [1, 10000], got {self.max_tries}")


@dataclass(frozen=True)
class RenderConfig:
    backend: str = "procedural"
    width: int = 416
    height: int = 416
    png_level: int = 3
    procedural: ProceduralParams = field(default_factory=ProceduralParams)
    depth: DepthParams = field(default_factory=DepthParams)

    def __post_init__(self) -> None:
        require(32 <= self.width <= 4096, "width", f"must be in [32, 4096], got {self.width}")
        require(32 <= self.height <= 4096, "height", f"must be in [32, 4096], got {self.height}")
        require(0 <= self.png_level <= 9, "png_level", f"must be in [0, 9], got {self.png_level}")


class ProceduralBackend:
    name = "procedural"
    model = None

    def __init__(self, config: RenderConfig):
        from pipeline.catalog import load_catalog

        self.config = config
        self.catalog = load_catalog()

    def render(self, scene: dict, rng):
        from stages.render.procedural import render_scene

        return render_scene(scene["objects"], scene["surface"], self.catalog, width=self.config.width,
                            height=self.config.height, rng=rng, min_visible=self.config.procedural.min_visible,
                            max_tries=self.config.procedural.max_tries)

    def depth(self, scene: dict, rendered, rng):
        """(H, W) float32 depth in mm of a scene this backend rendered (``rendered``: its ``Rendered``)."""
        return depth_map(scene["objects"], rendered.poses, self.catalog, width=self.config.width,
                         height=self.config.height, params=self.config.depth, rng=rng)


@BACKENDS.register("procedural")
def _procedural(config: RenderConfig):
    return ProceduralBackend(config)


class RenderStage(Stage):
    name = "render"
    globals_read = ("seed",)
    upstream = "dedup"
    config_cls = RenderConfig
    schema = schemas.RENDER
    media_columns = ("image", "depth")
    code = ("stages/__init__.py", "stages/render", "prompts/catalog.yaml", "prompts/materials.yaml",
            "prompts/lvis_v1_categories.tsv")
    backends = BACKENDS

    def setup(self) -> None:
        self.backend = BACKENDS.create(self.config.backend, self.config)

    def process(self, rows: list[dict], ctx: ChunkContext) -> Iterable[dict | Reject]:
        for row in rows:
            out = self.backend.render(row, ctx.rng(row["id"]))
            for i, reason, detail in out.unrendered:
                yield Reject(row["id"], reason, detail, item=f"obj{i}")
            objects = []
            for i, pose in enumerate(out.poses):
                if pose is None:
                    continue
                parts = [{"part_index": j, "name": name, "mask": encode_mask(m)}
                         for j, (name, m) in enumerate(zip(row["objects"][i]["parts"], out.part_masks[i]))]
                objects.append({"object_index": i, "mask": encode_mask(out.object_masks[i]), "parts": parts,
                                "pose": {**pose, "depth": int(pose["depth"])}})
            if out.poses and not objects:
                yield Reject(row["id"], "nothing_rendered", f"none of the {len(out.poses)} objects could be drawn")
                continue
            yield {
                "id": row["id"],
                "image": {"bytes": encode_png(out.image, self.config.png_level), "path": f"{row['id']}.png"},
                "depth": self._depth(row, out, ctx),
                "width": int(out.image.shape[1]),
                "height": int(out.image.shape[0]),
                "objects": objects,
                "backend": self.backend.name,
                "model": self.backend.model,
            }

    def _depth(self, row: dict, out, ctx: ChunkContext) -> dict | None:
        """The ``depth`` column of a rendered scene: ``{bytes: uint16-mm PNG, path: <id>_depth.png}`` or None."""
        backend_depth = getattr(self.backend, "depth", None)
        if not self.config.depth.enabled or backend_depth is None:
            return None
        depth_mm = backend_depth(row, out, ctx.rng(row["id"], "depth"))
        if depth_mm is None:
            return None
        return {"bytes": encode_depth_png(depth_mm, self.config.png_level), "path": f"{row['id']}_depth.png"}


STAGE = RenderStage
