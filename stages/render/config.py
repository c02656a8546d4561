"""The render stage's params (``render:`` in params.yaml): :class:`RenderConfig` and its sections.

The package re-exports them (``from stages.render import RenderConfig``); the backends' modules import
them from here.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from pipeline.config import require
from stages.render.depth import DepthParams
from stages.render.hub import DEVICES, DTYPES, valid_device

__all__ = ["ProceduralParams", "DiffusersParams", "DepthModelParams", "RenderConfig"]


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
