"""Running a generative grasp net on targets of an image: crop, preprocess, forward, decode, map back.

A :class:`Target` is a region the net must grasp (an object or a part mask), the box its crop is cut
around (the object's box, for a part too, so the net sees the part in its object's context) and the
object's parts (for nets that read the part map). Every net — the
project's own, GR-ConvNet or GG-CNN releases — runs through :class:`NetPredictor`; only its
:class:`~graspnet.netspec.NetSpec` differs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from graspnet.decode import decode_maps, decode_margin, mask_window
from graspnet.geometry import CropFrame, target_frame
from graspnet.netspec import CHANNELS, NetSpec, net_input, part_map


@dataclass
class Target:
    mask: np.ndarray  # (H, W) bool: where the grasp must be
    bbox: tuple  # XYXY pixel edges of the context (the object's box)
    parts: list[tuple[int, np.ndarray]] | None = None  # the object's (part_index, mask) pairs


@dataclass(frozen=True)
class JawRule:
    """Jaw size from the opening, in image pixels: ``h = clip(ratio * w, min_jaw, max_jaw)`` (the
    antipodal teacher's rule, so predicted and teacher rectangles have the same shape)."""

    ratio: float = 0.5
    min_jaw: float = 4.0
    max_jaw: float = 40.0

    def apply(self, rects: np.ndarray) -> np.ndarray:
        out = np.array(rects, np.float64, copy=True).reshape(-1, 5)
        out[:, 3] = np.clip(self.ratio * out[:, 2], self.min_jaw, self.max_jaw)
        return out


def frame_for(spec: NetSpec, bbox_xyxy, **aug) -> CropFrame:
    """The net-input crop around a context box, as the spec was trained with."""
    return target_frame(bbox_xyxy, spec.input_size, spec.crop_margin, spec.crop_pad, spec.min_crop, **aug)


def crop_input(spec: NetSpec, frame: CropFrame, image: np.ndarray | None, depth_mm: np.ndarray | None,
               target: Target | None) -> tuple[np.ndarray, np.ndarray | None]:
    """(C, N, N) float32 net input and the (N, N) bool target mask in the crop (None without a target).

    A target too small to survive the nearest-neighbour warp keeps one pixel at its centroid."""
    rgb = frame.warp(image) if "rgb" in spec.inputs else None
    depth = None
    if "depth" in spec.inputs:
        if depth_mm is None:
            raise ValueError("this grasp net reads depth, but the sample has none (render with depth enabled)")
        depth = frame.warp(np.asarray(depth_mm, np.float32) / 1000.0, border="replicate")
    crop_mask = parts = None
    if target is not None:
        crop_mask = target_in_crop(spec, frame, target)
        if "parts" in spec.inputs:
            if target.parts is None:
                raise ValueError("this grasp net reads the object's part map, but the target has no parts")
            parts = frame.warp(part_map(target.parts, target.mask.shape), nearest=True)
    return net_input(spec, rgb, depth, crop_mask, parts), crop_mask


def target_in_crop(spec: NetSpec, frame: CropFrame, target: Target) -> np.ndarray:
    """The (N, N) bool target mask in the crop (one pixel at its centroid when the warp loses it)."""
    crop_mask = frame.warp(np.asarray(target.mask, bool), nearest=True)
    if not crop_mask.any():
        ys, xs = np.nonzero(target.mask)
        if len(xs):
            u, v = np.round(frame.points_to_crop([[xs.mean(), ys.mean()]])[0]).astype(int)
            if 0 <= u < spec.input_size and 0 <= v < spec.input_size:
                crop_mask[v, u] = True
    return crop_mask


def mask_channel(spec: NetSpec) -> int | None:
    """The index of the target-mask channel in the net input (None when the net reads no mask)."""
    if "mask" not in spec.inputs:
        return None
    return sum(CHANNELS[c] for c in spec.inputs[:spec.inputs.index("mask")])


class NetPredictor:
    """Grasps from a net for targets of one image.

    Args:
        net: a torch module returning ``(q, cos, sin, width)`` maps (eval mode); converted in place to
            channels-last memory, where oneDNN's CPU convolutions run about twice as fast (a 5-channel
            first layer about six times) as with NCHW.
        spec: its :class:`NetSpec`.
        jaw: the jaw-size rule applied in image pixels.
        sigma_q, min_distance, average_sigma: decoder settings (:func:`graspnet.decode.decode_maps`),
            in input pixels.

    A net with an ``inference()`` form (GR-ConvNet: :class:`graspnet.modeling.grconvnet.InferenceForm`)
    runs in that form and computes, for each target, its last layers only on the window the decoder
    reads (the target's box and :func:`graspnet.decode.decode_margin` around it), which gives the same
    grasps as decoding whole maps of that form. The parts of one object share their crop: its image,
    depth and part-map planes are cut once, and only the target plane changes.
    """

    def __init__(self, net, spec: NetSpec, jaw: JawRule = JawRule(), sigma_q: float = 1.0, min_distance: int = 2,
                 batch_size: int = 32, average_sigma: float = 2.0):
        import torch

        self.net, self.spec, self.jaw = net.to(memory_format=torch.channels_last), spec, jaw
        self.sigma_q, self.min_distance, self.batch_size = sigma_q, min_distance, batch_size
        self.average_sigma = average_sigma
        self.fast = net.inference() if hasattr(net, "inference") else None
        self.margin = decode_margin(sigma_q, min_distance, average_sigma)

    def _batches(self, x: np.ndarray):
        import torch

        for s in range(0, len(x), self.batch_size):
            batch = torch.from_numpy(np.ascontiguousarray(x[s:s + self.batch_size]))
            yield s, batch.contiguous(memory_format=torch.channels_last)

    def maps(self, x: np.ndarray) -> np.ndarray:
        """(B, C, N, N) inputs -> (B, 4, N, N) maps (q, cos, sin, width) as float32 numpy, from the net's
        ``forward``."""
        import torch

        outs = []
        with torch.inference_mode():
            for _, batch in self._batches(x):
                q, c, si, w = self.net(batch)
                if self.spec.q_logits:
                    q = torch.sigmoid(q)
                outs.append(torch.cat([q, c, si, w], dim=1).numpy())
        return np.concatenate(outs) if outs else np.zeros((0, 4, self.spec.input_size, self.spec.input_size), np.float32)

    def window_maps(self, x: np.ndarray, windows: list) -> list[np.ndarray | None]:
        """For each input and its window ``((r0, r1), (c0, c1))`` (None: nothing), the (4, r1 - r0, c1 - c0)
        maps of the inference form on it."""
        import torch

        out: list[np.ndarray | None] = [None] * len(x)
        with torch.inference_mode():
            for s, batch in self._batches(x):
                features = self.fast.features(batch)
                for i in range(len(batch)):
                    if windows[s + i] is None:
                        continue
                    m = self.fast.maps(features[i:i + 1], *windows[s + i])[0]
                    if self.spec.q_logits:
                        m = torch.cat([torch.sigmoid(m[:1]), m[1:]])
                    out[s + i] = m.numpy()
        return out

    def inputs(self, image: np.ndarray | None, depth_mm: np.ndarray | None, targets: list[Target]):
        """The crop frames, (T, C, N, N) net inputs and (N, N) crop masks of ``targets`` (targets with the
        same box and parts share their crop)."""
        frames, inputs, masks = [], [], []
        shared: dict = {}  # (box, parts) -> the frame and input of the object's first target
        ch = mask_channel(self.spec)
        for target in targets:
            key = (tuple(float(v) for v in target.bbox), id(target.parts))
            if ch is not None and key in shared:
                frame, first = shared[key]
                m = target_in_crop(self.spec, frame, target)
                x = first.copy()
                x[ch] = m
            else:
                frame = frame_for(self.spec, target.bbox)
                x, m = crop_input(self.spec, frame, image, depth_mm, target)
                shared[key] = frame, x
            frames.append(frame)
            inputs.append(x)
            masks.append(m)
        return frames, np.stack(inputs), masks

    def predict(self, image: np.ndarray, depth_mm: np.ndarray | None, targets: list[Target],
                k: int = 1) -> list[tuple[np.ndarray, np.ndarray]]:
        """For each target: the ``k`` best grasps on it as ((K, 5) rectangles in image pixels, (K,)
        qualities), best first."""
        if not targets:
            return []
        frames, x, masks = self.inputs(image, depth_mm, targets)
        settings = dict(angle_sign=self.spec.angle_sign, sigma_q=self.sigma_q, min_distance=self.min_distance,
                        average_sigma=self.average_sigma, k=k)
        out = []
        if self.fast is None:
            for frame, m, mp in zip(frames, masks, self.maps(x)):
                rects, scores = decode_maps(mp[0], mp[1], mp[2], mp[3], self.spec.width_scale, mask=m, **settings)
                out.append((self.jaw.apply(frame.to_image(rects)), scores))
            return out
        windows = [mask_window(m, self.margin, step=8) for m in masks]
        for frame, m, win, mp in zip(frames, masks, windows, self.window_maps(x, windows)):
            if win is None:
                out.append((np.zeros((0, 5)), np.zeros((0,), np.float32)))
                continue
            (r0, r1), (c0, c1) = win
            rects, scores = decode_maps(mp[0], mp[1], mp[2], mp[3], self.spec.width_scale, mask=m[r0:r1, c0:c1],
                                        **settings)
            rects[:, 0] += c0
            rects[:, 1] += r0
            out.append((self.jaw.apply(frame.to_image(rects)), scores))
        return out
