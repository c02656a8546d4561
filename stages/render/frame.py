"""What a render backend returns for one scene (:class:`Frame`); the package re-exports it."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from pipeline.chunk import Reject

__all__ = ["Frame"]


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
