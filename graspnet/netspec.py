"""What a set of grasp-net weights needs besides its tensors: architecture, inputs, scales, conventions.

A :class:`NetSpec` travels with the weights (as the safetensors header's ``__metadata__``), so a file is
self-describing: which net to build, which channels it reads and how each is preprocessed, the input side
it was trained at, the width scale of its width map and the sign of its angles.

Input channels, always in this order when present (``inputs``):

- ``depth``: depth in metres along the camera axis, minus the crop's mean, clipped to [-1, 1] (the
  GR-ConvNet and GG-CNN releases' normalisation; missing depth (0) is replaced by the crop's median first);
- ``rgb``: RGB / 255 minus the mean over the crop's pixels and channels (three channels, R, G, B);
- ``mask``: the target (object or part) mask as 0 / 1;
- ``parts``: the part map of the target's object: ``1 / (1 + part_index)`` on each part's pixels (1 on the
  most graspable part, 1/2 on the next, ...), 0 off the object. It tells the net where the parts meet and
  which is meant to be grasped first; the grasp stage has every part mask, so this costs no extra input.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass

import numpy as np

from graspnet.build import ARCHS, build_net

CHANNELS = {"depth": 1, "rgb": 3, "mask": 1, "parts": 1}
INPUT_ORDER = ("depth", "rgb", "mask", "parts")


@dataclass(frozen=True)
class NetSpec:
    arch: str = "grconvnet3"  # a name in graspnet.build.ARCHS
    inputs: tuple[str, ...] = ("rgb", "mask")
    channel_size: int = 16  # grconvnet3 only
    dropout: bool = False  # grconvnet3 only
    prob: float = 0.0  # dropout probability, grconvnet3 only
    input_size: int = 96  # side of the square input, pixels
    width_scale: float = 48.0  # width map value = opening width in input pixels / width_scale
    angle_sign: int = 1  # +1: angles turn +x toward +y (this project); -1: y up (the upstream releases)
    q_logits: bool = False  # the quality map holds logits (sigmoid gives the quality); False: regressed 0..1
    crop_margin: float = 1.25  # crop side = crop_margin * longest side of the object's box + crop_pad
    crop_pad: float = 16.0  # pixels of the stored image
    min_crop: float = 48.0  # pixels of the stored image

    def __post_init__(self) -> None:
        if self.arch not in ARCHS:
            raise ValueError(f"unknown grasp-net architecture {self.arch!r} ({', '.join(ARCHS)})")
        if not self.inputs or any(c not in CHANNELS for c in self.inputs):
            raise ValueError(f"inputs must be a non-empty subset of {INPUT_ORDER}, got {self.inputs}")
        if tuple(sorted(self.inputs, key=INPUT_ORDER.index)) != tuple(self.inputs) or len(set(self.inputs)) != len(self.inputs):
            raise ValueError(f"inputs must be in the order {INPUT_ORDER} without repeats, got {self.inputs}")
        if self.angle_sign not in (1, -1):
            raise ValueError(f"angle_sign must be 1 or -1, got {self.angle_sign}")
        if self.input_size < 8 or self.width_scale <= 0:
            raise ValueError("input_size must be >= 8 and width_scale > 0")

    @property
    def in_channels(self) -> int:
        return sum(CHANNELS[c] for c in self.inputs)

    def build(self):
        """A freshly initialised torch module of this spec (its architecture's ``from_spec``,
        :data:`graspnet.build.ARCHS`)."""
        return build_net(self)

    def to_metadata(self) -> dict[str, str]:
        """The safetensors ``__metadata__`` entry (str -> str)."""
        return {"graspgen.netspec": json.dumps(dataclasses.asdict(self), sort_keys=True)}

    @classmethod
    def from_metadata(cls, metadata: dict[str, str] | None) -> "NetSpec":
        if not metadata or "graspgen.netspec" not in metadata:
            raise ValueError("the weights carry no graspgen.netspec metadata (convert them with "
                             "python -m pipeline convert-weights)")
        d = json.loads(metadata["graspgen.netspec"])
        d["inputs"] = tuple(d["inputs"])
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = set(d) - known
        if unknown:
            raise ValueError(f"netspec metadata has unknown keys {sorted(unknown)}")
        return cls(**d)


# The released GR-ConvNet Cornell RGB-D checkpoint: 224 px input, depth then RGB; its loader encodes the
# width as w / (224 / 2) and its rectangles take angles with y up.
CORNELL_RGBD_CH16 = NetSpec(arch="grconvnet3", inputs=("depth", "rgb"), channel_size=16, dropout=True, prob=0.1,
                            input_size=224, width_scale=112.0, angle_sign=-1)


def part_map(parts, shape: tuple[int, int]) -> np.ndarray:
    """The ``parts`` channel at image size: (H, W) float32, ``1 / (1 + j)`` on part ``j``'s pixels.

    ``parts``: ``(part_index, (H, W) bool mask)`` pairs of one object."""
    out = np.zeros(shape, np.float32)
    for j, m in sorted(parts, key=lambda p: -p[0]):  # lower indices last, so they win where masks overlap
        out[np.asarray(m, bool)] = 1.0 / (1.0 + j)
    return out


def net_input(spec: NetSpec, rgb: np.ndarray | None = None, depth_m: np.ndarray | None = None,
              mask: np.ndarray | None = None, parts: np.ndarray | None = None) -> np.ndarray:
    """(C, N, N) float32 network input from crops already warped to the net's input size.

    Args:
        rgb: (N, N, 3) uint8 RGB, if ``"rgb"`` in ``spec.inputs``.
        depth_m: (N, N) float depth in metres (0 = missing), if ``"depth"`` in ``spec.inputs``.
        mask: (N, N) bool target mask, if ``"mask"`` in ``spec.inputs``.
        parts: (N, N) float part map (:func:`part_map`), if ``"parts"`` in ``spec.inputs``.
    """
    planes = []
    for name in spec.inputs:
        if name == "depth":
            if depth_m is None:
                raise ValueError("this grasp net reads depth, but the sample has none")
            d = np.asarray(depth_m, np.float32).copy()
            valid = d > 0
            d[~valid] = np.median(d[valid]) if valid.any() else 0.0
            planes.append(np.clip(d - d.mean(), -1.0, 1.0)[None])
        elif name == "rgb":
            if rgb is None:
                raise ValueError("this grasp net reads RGB, but none was given")
            x = np.asarray(rgb, np.float32) / 255.0
            planes.append((x - x.mean()).transpose(2, 0, 1))
        elif name == "mask":
            if mask is None:
                raise ValueError("this grasp net reads a target mask, but none was given")
            planes.append(np.asarray(mask, np.float32)[None])
        else:
            if parts is None:
                raise ValueError("this grasp net reads the object's part map, but none was given")
            planes.append(np.asarray(parts, np.float32)[None])
    out = np.concatenate(planes, axis=0).astype(np.float32)
    if out.shape[1:] != (spec.input_size, spec.input_size):
        raise ValueError(f"net input must be {spec.input_size}x{spec.input_size}, got {out.shape[1:]}")
    return out
