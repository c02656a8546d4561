"""Depth estimated from the rendered image by a transformers depth-estimation model (DPT, Depth Anything,
...), mapped to the project's depth encoding (uint16 millimetres, 0 = no depth).

Params: ``render.depth_model`` (:class:`stages.render.config.DepthModelParams`). The model is a local folder or a hub
id (``AutoImageProcessor`` + ``AutoModelForDepthEstimation``; revision and placement as in
:mod:`stages.render.hub`). Every forward pass gets exactly ``batch_size`` images (a short batch padded with
copies of its last image, dropped after), so an image's depth does not depend on its batch.

**The mapping** (:func:`relative_to_mm`). The head's output, bicubically resized to the image by the image
processor's ``post_process_depth_estimation``, is a *relative* map ``r``: ``output: disparity`` when larger
means nearer (Depth Anything, DPT / MiDaS: inverse relative depth), ``output: depth`` when larger means
farther. Per image, over its finite values:

1. ``lo, hi`` = the ``low_percentile`` and ``high_percentile`` of ``r`` (numpy's linear interpolation);
2. ``t = clip((r - lo) / (hi - lo), 0, 1)``, and the nearness ``n = t`` (disparity) or ``1 - t`` (depth);
3. ``mm = near_mm + (1 - n) * (far_mm - near_mm)``: the nearest values at ``near_mm``, the farthest at
   ``far_mm`` (defaults 600 and 700 mm: the procedural camera's support surface is 700 mm away);
4. a non-finite ``r`` is 0 (no depth); a map with ``hi <= lo`` holds no relative depth and maps wholly to
   ``far_mm``.

This is an affine stretch of a relative map, not a metric reconstruction: the scale of a generated scene
is unknown, so every image spans ``[near_mm, far_mm]`` over its robust range, linear in the model's output.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from stages.render.config import DepthModelParams
from stages.render.hub import folder_revision, model_source, placement

__all__ = ["KEY", "DepthEstimator", "relative_to_mm"]

KEY = "render.depth_model"


def relative_to_mm(rel: np.ndarray, *, output: str, low_percentile: float, high_percentile: float,
                   near_mm: float, far_mm: float) -> np.ndarray:
    """(H, W) relative map -> (H, W) float64 millimetres by the module's mapping (0 where ``rel`` is not finite)."""
    r = np.asarray(rel, np.float64)
    valid = np.isfinite(r)
    mm = np.zeros(r.shape, np.float64)
    if not valid.any():
        return mm
    lo, hi = np.percentile(r[valid], [low_percentile, high_percentile])
    if hi > lo:
        t = np.clip((r[valid] - lo) / (hi - lo), 0.0, 1.0)
        nearness = t if output == "disparity" else 1.0 - t
    else:
        nearness = np.zeros(int(valid.sum()))
    mm[valid] = near_mm + (1.0 - nearness) * (far_mm - near_mm)
    return mm


class DepthEstimator:
    """A loaded depth-estimation model. ``estimate`` is the bare model call (relative maps); ``depth_mm``
    adds the mapping and is what the render stage calls."""

    def __init__(self, params: DepthModelParams):
        import torch
        import transformers
        from huggingface_hub import hf_hub_download

        folder = model_source(params.model, params.revision, KEY)
        self.device, self.dtype = placement(params.device, params.dtype, KEY)
        if folder is None:
            try:  # the snapshot's commit first, so the weights loaded below are that commit's
                snapshot = Path(hf_hub_download(params.model, "config.json", revision=params.revision)).parent
            except Exception as exc:  # noqa: BLE001 - hub errors come in many types; all mean "not found"
                raise ValueError(f"{KEY}.model: {params.model!r} is not a local folder, and fetching it as a hub "
                                 f"model id failed: {type(exc).__name__}: {exc}") from exc
            commit = folder_revision(snapshot)  # a hub-cache snapshot folder: its commit
            source, revision, self.model = params.model, commit, params.model
        else:
            source, revision, self.model = folder, None, folder.name
        try:
            self.processor = transformers.AutoImageProcessor.from_pretrained(source, revision=revision)
            self.net = transformers.AutoModelForDepthEstimation.from_pretrained(source, revision=revision,
                                                                                dtype=self.dtype)
        except (OSError, ValueError, KeyError) as exc:
            raise ValueError(f"{KEY}.model: {params.model} does not load as a depth-estimation model: {exc}") from exc
        self.revision = revision or folder_revision(folder)
        self.net = self.net.to(self.device).eval()
        self.params = params
        self.batch_size = params.batch_size
        self._torch = torch
        self.provenance = {
            "model": self.model, "revision": self.revision, "architecture": type(self.net).__name__,
            "output": params.output, "low_percentile": params.low_percentile,
            "high_percentile": params.high_percentile, "near_mm": params.near_mm, "far_mm": params.far_mm,
            "batch_size": params.batch_size, "dtype": str(self.dtype).removeprefix("torch."),
            "device": self.device.split(":")[0], "transformers": transformers.__version__,
        }

    def estimate(self, images: Sequence[np.ndarray]) -> list[np.ndarray]:
        """Relative maps of (H, W, 3) uint8 RGB images, all of one size: (H, W) float32 each, the head's
        output resized to the image (larger = nearer for ``output: disparity``)."""
        if len({im.shape for im in images}) > 1:
            raise ValueError(f"images of one size expected, got {sorted({im.shape for im in images})}")
        maps: list[np.ndarray] = []
        for start in range(0, len(images), self.batch_size):
            maps += self._batch(list(images[start:start + self.batch_size]))
        return maps

    def _batch(self, images: list[np.ndarray]) -> list[np.ndarray]:
        n = len(images)
        padded = images + [images[-1]] * (self.batch_size - n)
        inputs = self.processor(images=padded, return_tensors="pt")
        with self._torch.inference_mode():
            out = self.net(pixel_values=inputs["pixel_values"].to(self.device, self.dtype))
        out["predicted_depth"] = out.predicted_depth.float()
        h, w = images[0].shape[:2]
        maps = self.processor.post_process_depth_estimation(out, target_sizes=[(h, w)] * len(padded))
        return [m["predicted_depth"].cpu().numpy().astype(np.float32) for m in maps[:n]]

    def depth_mm(self, images: Sequence[np.ndarray]) -> list[np.ndarray]:
        """(H, W) float64 millimetres per image (:func:`relative_to_mm` of :meth:`estimate`)."""
        p = self.params
        return [relative_to_mm(r, output=p.output, low_percentile=p.low_percentile,
                               high_percentile=p.high_percentile, near_mm=p.near_mm, far_mm=p.far_mm)
                for r in self.estimate(images)]
