"""Text-prompted part maps with CLIPSeg (transformers ``CLIPSegForImageSegmentation`` +
``CLIPSegProcessor``).

:meth:`ClipSegParts.part_maps` takes (image, prompt) pairs, ``batch_size`` pairs per forward, and returns
one probability map per pair: the sigmoid of CLIPSeg's logits, resized (bilinear) from the model's
square output to the image, (H, W) float32 in [0, 1]. The ground backends threshold the map and keep
what lies in the object's mask (``part_mode: clipseg``), or prompt SAM with the map's peak inside the
object (``clipseg+sam``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from pipeline.config import require
from stages.ground import hf

PROMPT_FIELDS = {"part": "handle", "name": "mug", "phrase": "red ceramic mug"}


@dataclass(frozen=True)
class ClipSegParams:
    """``ground.clipseg``: the part model, its prompt, threshold and batch size."""

    model: str = "CIDAS/clipseg-rd64-refined"  # a local folder or a hub id
    prompt: str = "the {part} of the {name}"  # fields: {part}, {name}, {phrase} (the object's)
    threshold: float = 0.4  # on the sigmoid map: a part pixel scores at least this
    part_mode: Literal["clipseg", "clipseg+sam"] = "clipseg"  # clipseg+sam: SAM mask from the map's peak point
    batch_size: int = 16  # (image, prompt) pairs per forward

    def __post_init__(self) -> None:
        require(bool(self.model), "model", "give a local folder or a hub id")
        try:
            self.prompt.format(**PROMPT_FIELDS)
            problem = None
        except (KeyError, IndexError, ValueError) as exc:
            problem = exc
        require(problem is None, "prompt", f"takes the fields {{part}}, {{name}}, {{phrase}} only ({problem!r})")
        require("{part}" in self.prompt, "prompt", f"must name the part ({{part}}), got {self.prompt!r}")
        require(0.0 < self.threshold < 1.0, "threshold", f"must be in (0, 1), got {self.threshold}")
        require(1 <= self.batch_size <= 4096, "batch_size", f"must be in [1, 4096], got {self.batch_size}")

    def text(self, part: str, obj: dict) -> str:
        """The prompt for one part of one scene object."""
        return self.prompt.format(part=part, name=obj["name"], phrase=obj.get("phrase") or obj["name"])


class ClipSegParts:
    def __init__(self, params: ClipSegParams, device: str = "auto", dtype: str = "auto"):
        import torch
        from transformers import CLIPSegForImageSegmentation, CLIPSegProcessor

        self._torch = torch
        self.params = params
        self.device, self.dtype = hf.resolve(device, dtype)
        self.processor = CLIPSegProcessor.from_pretrained(params.model)
        self.model = CLIPSegForImageSegmentation.from_pretrained(params.model, dtype=self.dtype).to(self.device).eval()
        self.model_id = hf.model_label(params.model)

    def part_maps(self, images: Sequence[np.ndarray], texts: Sequence[str]) -> list[np.ndarray]:
        """One (H, W) float32 probability map per pair (``images[k]`` (H, W, 3) uint8 RGB, ``texts[k]``)."""
        torch, out = self._torch, []
        F = torch.nn.functional
        bs = self.params.batch_size
        for start in range(0, len(texts), bs):
            ims, txt = list(images[start:start + bs]), list(texts[start:start + bs])
            inputs = self.processor(text=txt, images=ims, padding=True, truncation=True, return_tensors="pt")
            inputs["pixel_values"] = inputs["pixel_values"].to(self.dtype)
            with torch.inference_mode():
                logits = self.model(**inputs.to(self.device)).logits.float()
                logits = logits.reshape(len(txt), 1, *logits.shape[-2:])  # (pairs, 1, side, side)
                for k, im in enumerate(ims):
                    up = F.interpolate(logits[k:k + 1], size=im.shape[:2], mode="bilinear", align_corners=False)
                    out.append(torch.sigmoid(up)[0, 0].cpu().numpy())
        return out
