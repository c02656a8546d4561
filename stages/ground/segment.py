"""What a ground backend returns: per sample, the :class:`Segment` s of the objects it found and the
objects it did not find (:data:`Found`); :class:`GroundBackend` is the backends' interface. The package
re-exports all three.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from stages.ground.assign import RulesParams

__all__ = ["Found", "GroundBackend", "Segment"]


@dataclass
class Segment:
    """One object found in an image: its visible mask and its parts' masks (in the scene's part order;
    ``None`` for a part the segmenter did not find)."""

    object_index: int
    mask: np.ndarray
    score: float
    parts: list[np.ndarray | None]
    part_scores: list[float]


Found = tuple[list[Segment], list[tuple[int, str, str]]]


class GroundBackend(Protocol):
    name: str
    model: str | None
    rules: RulesParams | None  # the mask rules its segments are checked against; None: exact masks

    def segment(self, scenes: Sequence[dict], rendered: Sequence[dict], images: Sequence[np.ndarray]) -> list[Found]:
        """For each sample of a batch (its scene, render row and (H, W, 3) uint8 RGB image): the segments
        of the objects found, and (object_index, reason, detail) for the objects not found."""
