"""The net side of training a grasp net: one augmented example, the loss, the weights written out.

The training run (``python -m pipeline train-grasp``: teacher labels on the shards' base split, the
held-out validation, checkpoints and resume, :class:`~stages.grasp.train.TrainConfig`) lives in
``stages/grasp/train.py``: its labels come from the grasp stage's teacher (:mod:`stages.grasp.teacher`,
which runs the filter stage's cleaning) and its validation from the stage's metric. What is here needs
neither: :func:`make_example` takes a scene of targets with their teacher grasps (duck-typed: a
``stages.grasp.teacher.SceneTargets``), :func:`grasp_loss` the net's maps and the example's targets, and
:func:`save_weights` a net, its :class:`~graspnet.netspec.NetSpec` and the categories it trained on.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from graspnet.decode import draw_grasp_maps
from graspnet.netspec import NetSpec
from graspnet.predict import crop_input, frame_for


def make_example(scene, rng: np.random.Generator, spec: NetSpec, config):
    """One augmented training example: (C, N, N) input and (5, N, N) targets: q, cos, sin, width and the
    target mask in the crop.

    ``scene``: a :class:`stages.grasp.teacher.SceneTargets` (its image, depth and objects, each with its
    box, parts, ``target()`` and teacher grasps); ``config``: the augmentation settings of a
    :class:`stages.grasp.train.TrainConfig` (``part_targets``, ``rotate``, ``jitter``, ``zoom``)."""
    obj = scene.objects[int(rng.integers(len(scene.objects)))]
    parts = [p for p in obj.parts if len(p.teacher)]
    if parts and rng.random() < config.part_targets:
        part = parts[int(rng.integers(len(parts)))]
        target, teacher = obj.target(part), part.teacher
    else:
        target, teacher = obj.target(), obj.teacher
    x0, y0, x1, y1 = obj.bbox
    side = max(x1 - x0, y1 - y0)
    angle = float(rng.uniform(0.0, 360.0)) if config.rotate else 0.0
    jitter = tuple(float(v) for v in rng.uniform(-config.jitter, config.jitter, size=2) * side)
    zoom = float(np.exp(rng.uniform(-config.zoom, config.zoom)))
    frame = frame_for(spec, obj.bbox, angle_deg=angle, jitter_xy=jitter, zoom=zoom)
    x, crop_mask = crop_input(spec, frame, scene.image, scene.depth_mm, target)
    maps = np.stack(draw_grasp_maps(frame.to_crop(teacher), spec.input_size, spec.width_scale)
                    + (crop_mask.astype(np.float32),))
    return x, maps


def grasp_loss(pred, target):
    """Balanced BCE on the quality logits inside the target mask, smooth L1 on cos, sin and width where
    the target has a grasp. ``target``: (B, 5, N, N) from :func:`make_example`. Returns (total, q part)."""
    import torch.nn.functional as F

    q, c, s, w = pred
    pos = target[:, 0:1]
    inside = target[:, 4:5]
    neg = inside * (1.0 - pos)
    bce = F.binary_cross_entropy_with_logits(q, pos, reduction="none")
    lq = 0.5 * (bce * pos).sum() / pos.sum().clamp(min=1.0) + 0.5 * (bce * neg).sum() / neg.sum().clamp(min=1.0)
    n = pos.sum().clamp(min=1.0)
    rest = sum((F.smooth_l1_loss(p, target[:, k:k + 1], reduction="none") * pos).sum() / n
               for k, p in ((1, c), (2, s), (3, w)))
    return lq + rest, lq


def save_weights(net, spec: NetSpec, path: Path, train_categories=None) -> None:
    """The state dict as safetensors with the spec as its metadata and, when given, the LVIS categories
    the net trained on (``graspgen.train_categories``), written atomically; the same weights and
    metadata give the same bytes (:func:`graspnet.header.canonical`: the metadata keys sorted)."""
    from graspnet.header import canonical, categories_metadata, write_atomic

    metadata = spec.to_metadata()
    if train_categories is not None:
        metadata.update(categories_metadata(train_categories))
    tensors = {k: v.detach().contiguous().clone() for k, v in net.state_dict().items()}
    write_atomic(canonical(tensors, metadata), path)
