"""Masks from prompts with SAM (transformers ``SamModel`` + ``SamProcessor``).

The image encoder, the costly part, runs once per image on batches of ``batch_size`` images
(:meth:`SamSegmenter.embed`); the prompt decoder then runs once per image for all its prompts: boxes
(:meth:`masks_from_boxes`, one mask each) or single foreground points (:meth:`masks_from_points`, the
best by predicted IoU of SAM's three masks, as SAM's authors advise for an ambiguous single point).
Prompts are in pixels of the original image (XYXY boxes, (x, y) points) and are scaled as the processor
resized the image; masks come back at the original size, (n, H, W) bool.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from pipeline.config import require
from stages.ground import hf


@dataclass(frozen=True)
class SamParams:
    """``ground.sam``: the model and its batch size."""

    model: str = "facebook/sam-vit-base"  # a local folder or a hub id
    batch_size: int = 4  # images per image-encoder forward
    mask_threshold: float = 0.0  # on SAM's mask logits

    def __post_init__(self) -> None:
        require(bool(self.model), "model", "give a local folder or a hub id")
        require(1 <= self.batch_size <= 1024, "batch_size", f"must be in [1, 1024], got {self.batch_size}")


@dataclass
class SamImage:
    """One image as SAM's decoder needs it: its embedding and its sizes before and after resizing."""

    embedding: Any  # torch tensor (1, C, h, w) on the model's device
    original_size: tuple[int, int]  # (H, W)
    reshaped_size: tuple[int, int]  # (h, w) the image was resized to before padding


class SamSegmenter:
    def __init__(self, params: SamParams, device: str = "auto", dtype: str = "auto"):
        import torch
        from transformers import SamModel, SamProcessor

        self._torch = torch
        self.params = params
        self.device, self.dtype = hf.resolve(device, dtype)
        self.processor = SamProcessor.from_pretrained(params.model)
        self.model = SamModel.from_pretrained(params.model, dtype=self.dtype).to(self.device).eval()
        self.model_id = hf.model_label(params.model)

    def embed(self, images: Sequence[np.ndarray]) -> list[SamImage]:
        """Image embeddings of ((H, W, 3) uint8 RGB) images, ``batch_size`` per forward."""
        torch, out = self._torch, []
        bs = self.params.batch_size
        for start in range(0, len(images), bs):
            enc = self.processor(images=list(images[start:start + bs]), return_tensors="pt")
            with torch.inference_mode():
                emb = self.model.get_image_embeddings(enc["pixel_values"].to(self.device, self.dtype))
            for k in range(len(emb)):
                out.append(SamImage(emb[k:k + 1], tuple(enc["original_sizes"][k].tolist()),
                                    tuple(enc["reshaped_input_sizes"][k].tolist())))
        return out

    def _scale(self, image: SamImage, coords: np.ndarray):
        """Pixel coordinates (..., 2k) of the original image -> the resized image's, as a tensor."""
        (h, w), (rh, rw) = image.original_size, image.reshaped_size
        scaled = np.asarray(coords, np.float64) * np.tile([rw / w, rh / h], coords.shape[-1] // 2)
        return self._torch.as_tensor(scaled, dtype=self.dtype, device=self.device)

    def _masks(self, image: SamImage, pred_masks) -> np.ndarray:
        masks = self.processor.post_process_masks([pred_masks.float().cpu()], [image.original_size],
                                                  [image.reshaped_size], mask_threshold=self.params.mask_threshold)
        return masks[0][:, 0].numpy().astype(bool)

    def masks_from_boxes(self, image: SamImage, boxes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """One mask per XYXY box ((n, 4) pixels): masks (n, H, W) bool, predicted IoUs (n,) float32."""
        if len(boxes) == 0:
            return np.zeros((0, *image.original_size), bool), np.zeros(0, np.float32)
        with self._torch.inference_mode():
            out = self.model(image_embeddings=image.embedding, input_boxes=self._scale(image, boxes)[None],
                             multimask_output=False)
        return self._masks(image, out.pred_masks[0]), out.iou_scores[0, :, 0].float().cpu().numpy()

    def masks_from_points(self, image: SamImage, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """One mask per foreground point ((n, 2) pixels, (x, y)): the best of SAM's three by predicted
        IoU; masks (n, H, W) bool, predicted IoUs (n,) float32."""
        if len(points) == 0:
            return np.zeros((0, *image.original_size), bool), np.zeros(0, np.float32)
        torch = self._torch
        pts = self._scale(image, np.asarray(points, np.float64).reshape(-1, 1, 2))[None]  # (1, n, 1, 2)
        labels = torch.ones(pts.shape[:3], dtype=torch.long, device=self.device)
        with torch.inference_mode():
            out = self.model(image_embeddings=image.embedding, input_points=pts, input_labels=labels,
                             multimask_output=True)
        iou = out.iou_scores[0].float()  # (n, 3)
        best = iou.argmax(dim=1)
        chosen = out.pred_masks[0][torch.arange(len(best)), best][:, None]  # (n, 1, h, w)
        return self._masks(image, chosen), iou.max(dim=1).values.cpu().numpy()
