"""The ``diffusers`` render backend: a Stable Diffusion-family text-to-image pipeline prompted with the
scene description.

Rules (params under ``render.diffusers``, :class:`stages.render.config.DiffusersParams`):

- **Model.** ``model`` is a local pipeline folder (``model_index.json`` inside) or a hub model id
  (``stabilityai/stable-diffusion-2-1`` is the anchor; ``stabilityai/sd-turbo`` / ``sdxl-turbo`` for speed),
  fetched with ``DiffusionPipeline.download`` (``revision``, ``variant``) and loaded with
  ``AutoPipelineForText2Image.from_pretrained``. Its revision is the hub commit or a hash of the folder's
  files (:mod:`stages.render.hub`), computed once at start.
- **Device and dtype.** ``auto``: CUDA when present with float16, else the CPU with float32.
- **Scheduler.** ``scheduler`` names a diffusers scheduler class; it is built with ``from_config`` from the
  model's own scheduler config (null keeps the model's scheduler).
- **Prompt.** The scene description, cut to the longest prefix of whole words that fits every tokenizer of
  the pipeline (``model_max_length`` tokens with the special tokens: 77 for CLIP); the number of words kept
  and whether it was cut are in each sample's provenance. ``negative_prompt``, ``steps`` and
  ``guidance_scale`` come from the params.
- **Seed.** Each sample's seed is ``rng.integers(2**63)`` of the per-sample generator the runner gives
  (``ctx.rng(id)``: a function of run seed, id and stage), and it seeds that sample's own CPU
  ``torch.Generator``, so its initial noise does not depend on its batch or on the device.
- **Batches.** Float kernels are not batch-size invariant (measured here on the CPU: a batch of 3 and a
  batch of 1 differ by ~1e-6 after the first convolution; GPU libraries also choose kernels by shape), but
  for a fixed batch shape a sample's result does not depend on the other samples or its position
  (tests/stages/render/test_render_diffusers.py). So every pipeline call gets exactly ``batch_size`` prompts, a short batch
  padded with copies of its last sample (their images are dropped): the same id gives the same bytes in
  any batch composition (a resumed chunk, ``--ids``, ``--limit``); ``batch_size`` itself is part of the
  params that decide the bytes. A CUDA out-of-memory error is not retried (a smaller batch would change
  the bytes): it fails naming ``render.diffusers.batch_size``.
- **Size.** Images are generated at the native size (``native_width`` x ``native_height``, default the
  model's ``sample_size * vae_scale_factor``, e.g. 768 for SD 2.1, 512 for SD-Turbo), centre-cropped to the
  aspect ratio of ``render.width`` x ``render.height``, then resized to it (``cv2.INTER_AREA`` when
  shrinking, ``cv2.INTER_LANCZOS4`` when enlarging). Pixels are ``round(255 * x)`` of the pipeline's
  [0, 1] output, as diffusers' own PIL conversion.
- **Safety.** An image the pipeline's safety checker flags (SD 1.x ships one) is a sample reject
  ``safety_filtered``, never a stored black image.
- **Objects.** None: a text-to-image model gives no masks, so the frame's ``objects`` list is empty and
  grounding must come from a segmenter ground backend.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import cv2
import numpy as np

from pipeline.chunk import Reject
from stages.render.config import DiffusersParams
from stages.render.frame import Frame
from stages.render.hub import folder_revision, model_source, placement

__all__ = ["KEY", "DiffusersRenderer", "fit_prompt", "fit_to_size", "sample_seed", "scheduler_class", "to_uint8"]

KEY = "render.diffusers"


def sample_seed(rng: np.random.Generator) -> int:
    """A sample's torch seed in [0, 2**63): the first draw of its per-sample generator."""
    return int(rng.integers(2**63))


def fit_prompt(text: str, tokenizers: Sequence) -> tuple[str, int, bool]:
    """``(prompt, words kept, cut)``: ``text`` when it fits every tokenizer (its ``model_max_length`` tokens,
    special tokens included), else the longest prefix of its whole words that does, joined by single spaces."""

    def fits(t: str) -> bool:
        return all(len(tok(t, verbose=False)["input_ids"]) <= tok.model_max_length for tok in tokenizers)

    words = text.split()
    if fits(text):
        return text, len(words), False
    lo, hi = 0, len(words)  # fits(words[:lo]) holds, fits(words[:hi]) does not
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if fits(" ".join(words[:mid])):
            lo = mid
        else:
            hi = mid
    return " ".join(words[:lo]), lo, True


def to_uint8(image: np.ndarray) -> np.ndarray:
    """A pipeline image, float in [0, 1], as uint8: ``round(255 * x)``, clipped."""
    return np.clip(np.rint(np.asarray(image, np.float64) * 255.0), 0, 255).astype(np.uint8)


def fit_to_size(image: np.ndarray, width: int, height: int) -> np.ndarray:
    """(h, w, 3) uint8 -> (height, width, 3): centre-crop to the target aspect ratio, then resize
    (INTER_AREA when shrinking, INTER_LANCZOS4 when enlarging); unchanged when the sizes agree."""
    h, w = image.shape[:2]
    if w * height > width * h:  # wider than the target: crop columns
        cw = round(h * width / height)
        image = image[:, (w - cw) // 2:(w - cw) // 2 + cw]
    elif w * height < width * h:  # taller: crop rows
        ch = round(w * height / width)
        image = image[(h - ch) // 2:(h - ch) // 2 + ch]
    h, w = image.shape[:2]
    if (w, h) == (width, height):
        return np.ascontiguousarray(image)
    interp = cv2.INTER_AREA if width < w else cv2.INTER_LANCZOS4
    return cv2.resize(image, (width, height), interpolation=interp)


def scheduler_class(name: str):
    """The diffusers scheduler class called ``name``; ValueError naming the key when there is none."""
    import diffusers

    cls = getattr(diffusers, name, None)
    if not (isinstance(cls, type) and issubclass(cls, diffusers.SchedulerMixin)):
        raise ValueError(f"{KEY}.scheduler: {name!r} is not a diffusers scheduler class "
                         "(e.g. EulerDiscreteScheduler, DPMSolverMultistepScheduler, DDIMScheduler)")
    return cls


def _native_size(pipe, params: DiffusersParams) -> tuple[int, int]:
    """(width, height) to generate at: the params, else the model's default sample size in pixels."""
    side = getattr(pipe, "default_sample_size", None)
    if side is None:
        side = pipe.unet.config.sample_size
    h, w = (side, side) if isinstance(side, int) else side
    scale = pipe.vae_scale_factor
    return params.native_width or int(w) * scale, params.native_height or int(h) * scale


class DiffusersRenderer:
    """A loaded text-to-image pipeline (module doc). ``render_batch`` is the bare generation call;
    ``render_scenes`` is what the render stage calls."""

    name = "diffusers"

    def __init__(self, params: DiffusersParams, width: int, height: int):
        import diffusers
        import torch

        folder = model_source(params.model, params.revision, KEY)
        self.device, self.dtype = placement(params.device, params.dtype, KEY)
        if folder is None:
            try:
                folder = Path(diffusers.DiffusionPipeline.download(params.model, revision=params.revision,
                                                                   variant=params.variant))
            except Exception as exc:  # noqa: BLE001 - hub errors come in many types; all mean "not found"
                raise ValueError(f"{KEY}.model: {params.model!r} is not a local folder, and fetching it as a hub "
                                 f"model id failed: {type(exc).__name__}: {exc}") from exc
            self.model = params.model
        else:
            self.model = folder.name
        if not (folder / "model_index.json").is_file():
            raise ValueError(f"{KEY}.model: {folder} has no model_index.json (not a diffusers pipeline folder)")
        try:
            pipe = diffusers.AutoPipelineForText2Image.from_pretrained(folder, dtype=self.dtype, variant=params.variant)
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise ValueError(f"{KEY}.model: {folder} does not load as a text-to-image pipeline: {exc}") from exc
        if params.scheduler:
            pipe.scheduler = scheduler_class(params.scheduler).from_config(pipe.scheduler.config)
        pipe.set_progress_bar_config(disable=True)
        self.pipe = pipe.to(self.device)
        self.params = params
        self.width, self.height = int(width), int(height)
        self.batch_size = params.batch_size
        self.native_width, self.native_height = _native_size(pipe, params)
        self.tokenizers = [t for t in (getattr(pipe, "tokenizer", None), getattr(pipe, "tokenizer_2", None)) if t]
        self.revision = folder_revision(folder)
        self._torch = torch
        self.provenance = {
            "model": self.model, "revision": self.revision, "pipeline": type(pipe).__name__,
            "scheduler": type(pipe.scheduler).__name__, "steps": params.steps,
            "guidance_scale": params.guidance_scale, "negative_prompt": params.negative_prompt,
            "native_size": [self.native_width, self.native_height], "batch_size": params.batch_size,
            "dtype": str(self.dtype).removeprefix("torch."), "device": self.device.split(":")[0],
            "diffusers": diffusers.__version__, "torch": torch.__version__,
        }

    def pipeline_kwargs(self, prompts: Sequence[str], seeds: Sequence[int]) -> dict:
        """The keyword arguments of one pipeline call for 1..batch_size samples, padded to ``batch_size``
        with copies of the last sample (module doc)."""
        n = len(prompts)
        if not 1 <= n <= self.batch_size or len(seeds) != n:
            raise ValueError(f"need 1..{self.batch_size} prompts and as many seeds, got {n} and {len(seeds)}")
        pad = self.batch_size - n
        prompts = list(prompts) + [prompts[-1]] * pad
        seeds = list(seeds) + [seeds[-1]] * pad
        kw = {
            "prompt": prompts,
            "num_inference_steps": self.params.steps,
            "guidance_scale": self.params.guidance_scale,
            "generator": [self._torch.Generator("cpu").manual_seed(int(s)) for s in seeds],
            "width": self.native_width,
            "height": self.native_height,
            "output_type": "np",
        }
        if self.params.negative_prompt is not None:
            kw["negative_prompt"] = [self.params.negative_prompt] * len(prompts)
        return kw

    def render_batch(self, prompts: Sequence[str], seeds: Sequence[int]) -> tuple[list[np.ndarray], list[bool]]:
        """Generate 1..batch_size images: ``(images, flagged)`` with images (render.height, render.width, 3)
        uint8 RGB and flagged[i] true when the safety checker flagged image i."""
        try:
            out = self.pipe(**self.pipeline_kwargs(prompts, seeds))
        except self._torch.cuda.OutOfMemoryError as exc:
            raise RuntimeError(f"{KEY}.batch_size: a batch of {self.batch_size} at {self.native_width}x"
                               f"{self.native_height} runs out of GPU memory; lower it") from exc
        n = len(prompts)
        images = [fit_to_size(to_uint8(im), self.width, self.height) for im in out.images[:n]]
        flagged = getattr(out, "nsfw_content_detected", None) or [False] * n
        return images, [bool(f) for f in flagged[:n]]

    def render_scenes(self, scenes: list[dict], rngs: list) -> list[Frame]:
        """One frame per scene (no objects; module doc), in batches of ``batch_size``."""
        seeds = [sample_seed(rng) for rng in rngs]
        fitted = [fit_prompt(s["description"], self.tokenizers) for s in scenes]
        frames = []
        for start in range(0, len(scenes), self.batch_size):
            stop = start + self.batch_size
            images, flagged = self.render_batch([p for p, _, _ in fitted[start:stop]], seeds[start:stop])
            for scene, seed, (_, words, cut), image, bad in zip(scenes[start:stop], seeds[start:stop],
                                                                 fitted[start:stop], images, flagged):
                params = {**self.provenance, "seed": seed, "prompt_words": words, "prompt_truncated": cut}
                if bad:
                    frames.append(Frame(None, [], [Reject(scene["id"], "safety_filtered",
                                                          "the pipeline's safety checker flagged the image")], params))
                else:
                    frames.append(Frame(image, [], [], params))
        return frames
