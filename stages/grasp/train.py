"""Training the project's grasp net: ``python -m pipeline train-grasp`` (``make train-grasp``; not a DVC stage).

The run lives here, beside the grasp stage, because its labels and validation are the stage's (the
teacher, :mod:`stages.grasp.teacher`, and the metric); the net side of it (one augmented example, the
loss, writing the weights) is :mod:`graspnet.train`.

Data: the base split of a set of shards. Every object and part gets its teacher grasps
(:mod:`stages.grasp.teacher`: cleaned T~-positive antipodal grasps on the true masks); objects without
one are skipped. A share ``val_fraction`` of the base images (chosen by a hash of the sample id, so the
choice does not depend on the order or number of shards) is held out for validation. The LVIS categories
of every object in the training images (targets and the objects around them, whose pixels the crops
show; not the held-out images) are written into the weights (``graspgen.train_categories``,
:mod:`graspnet.header`) and the training record, so an evaluation can tell which categories are new to
the net.

A training example is one target: with probability ``part_targets`` a part (its mask is the target
channel, its teacher grasps the labels), else a whole object (its mask, all its parts' teacher grasps).
The crop is cut around the object's box (:func:`graspnet.predict.frame_for`), turned by a random
angle, shifted by up to ``jitter`` of its side and zoomed by up to ``exp(+-zoom)``; the labels go through
the same frame (:meth:`graspnet.geometry.CropFrame.to_crop`) and become maps
(:func:`graspnet.decode.draw_grasp_maps`).

Labels are denser than the pipeline's own: the teacher runs the antipodal proposer with
``teacher_per_part`` candidates per part (the ``grasp.antipodal`` settings otherwise), so the labelled
centres cover each part's graspable stretch instead of a few samples of it; the held-out images are
scored against a teacher of ``val_teacher_per_part`` candidates (16: the evaluation's headline density).

Loss: the quality map holds logits (``NetSpec.q_logits``); inside the target mask — the only place a
grasp is ever decoded — a class-balanced binary cross-entropy (half the weight on the labelled pixels,
half on the rest of the mask), plus smooth L1 of cos(2t), sin(2t) and width over the labelled pixels only
(elsewhere they mean nothing). Adam, learning rate on a cosine from ``lr`` to
``lr / 20``. Every ``epoch_steps`` steps: validation (success of the top grasp on each held-out object,
:func:`stages.grasp.metric.grasp_success`) and a checkpoint (model, optimiser, sampler state, and the
best-validating weights so far) written atomically; a killed run resumes from its last checkpoint and
ends with the same weights as an uninterrupted one. ``keep``: the weights written are the last step's
(``last``) or those of the validation with the highest success (``best``; the earliest on a tie). The result is a safetensors file carrying its :class:`NetSpec`, and a model card.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import resource
import sys
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from pipeline.config import FieldError, require
from pipeline.store import fingerprint, write_json
from graspnet.netspec import NetSpec
from graspnet.predict import JawRule, NetPredictor
from graspnet.train import grasp_loss, make_example, save_weights
from stages.grasp.teacher import SceneTargets, scene_targets


@dataclass(frozen=True)
class TrainConfig:
    shards: str = "shards"  # shard directory to train on (its base split)
    out: str = "models/graspnet/graspnet.safetensors"
    work_dir: str = "data/train_grasp"  # checkpoints
    steps: int = 1800
    epoch_steps: int = 200  # validation and checkpoint every this many steps
    batch_size: int = 32
    lr: float = 1e-3
    seed: int = 0
    threads: int = 2
    val_fraction: float = 0.1
    max_val_objects: int = 400
    part_targets: float = 0.5
    keep: str = "last"  # the weights written: "last" step's, or "best" validation's
    teacher_per_part: int = 16  # antipodal candidates per part for the training labels
    val_teacher_per_part: int = 16  # and for the held-out images' (the evaluation's headline density)
    rotate: bool = True
    jitter: float = 0.1
    zoom: float = 0.15
    channel_size: int = 16
    input_size: int = 96
    inputs: tuple[str, ...] = ("rgb", "mask", "parts")

    def __post_init__(self) -> None:
        require(self.steps >= 1, "steps", f"must be >= 1, got {self.steps}")
        require(self.epoch_steps >= 1, "epoch_steps", f"must be >= 1, got {self.epoch_steps}")
        require(self.batch_size >= 2, "batch_size", "must be >= 2 (batch norm)")
        require(self.lr > 0, "lr", "must be > 0")
        require(self.threads >= 1, "threads", "must be >= 1")
        require(0.0 <= self.val_fraction < 1.0, "val_fraction", "must be in [0, 1)")
        require(0.0 <= self.part_targets <= 1.0, "part_targets", "must be in [0, 1]")
        require(self.keep in ("last", "best"), "keep", f"must be 'last' or 'best', got {self.keep!r}")
        require(1 <= self.teacher_per_part <= 1000, "teacher_per_part", "must be in [1, 1000]")
        require(1 <= self.val_teacher_per_part <= 1000, "val_teacher_per_part", "must be in [1, 1000]")
        require(0.0 <= self.jitter < 0.5 and 0.0 <= self.zoom < 1.0, "jitter", "jitter in [0, 0.5), zoom in [0, 1)")
        require(self.input_size % 4 == 0, "input_size", "must be divisible by 4 (grconvnet3)")
        try:
            self.spec()
        except ValueError as exc:
            raise FieldError("inputs", str(exc)) from None

    def spec(self) -> NetSpec:
        return NetSpec(arch="grconvnet3", inputs=tuple(self.inputs), channel_size=self.channel_size,
                       input_size=self.input_size, width_scale=self.input_size / 2.0, angle_sign=1, q_logits=True)


def is_validation(sample_id: str, fraction: float) -> bool:
    """Held-out images: a hash of the id, so the choice is stable whatever the shard layout."""
    h = int.from_bytes(hashlib.blake2b(sample_id.encode(), digest_size=8).digest(), "little")
    return (h % 10_000) < fraction * 10_000


@dataclass
class Dataset:
    train: list[SceneTargets] = field(default_factory=list)
    val: list[SceneTargets] = field(default_factory=list)
    images: int = 0
    objects: int = 0
    teacher_grasps: int = 0
    train_images: int = 0
    val_images: int = 0
    files: list[str] = field(default_factory=list)
    categories: set[str] = field(default_factory=set)  # LVIS names of every object in the training images


def load_dataset(shards: Path, config: TrainConfig, seed: int, antipodal, filter_config, progress=None,
                 keep: bool = True) -> Dataset:
    """Teacher targets for the base split of ``shards``. ``keep=False``: the counts and categories only (no
    image decoded, no scene kept), what a training run on these shards would see without its memory."""
    from dataset.shards import shard_files, shard_rows

    shards = Path(shards)
    files = [str(p.relative_to(shards)) for p in shard_files(shards, ("base",))]
    if not files:
        raise FileNotFoundError(f"train-grasp: no base shards in {shards} (run the pipeline first: make repro)")
    ds = Dataset(files=files)
    dense = dataclasses.replace(antipodal, per_part=config.teacher_per_part)
    held_out = dataclasses.replace(antipodal, per_part=config.val_teacher_per_part)
    for row in shard_rows(shards, ("base",)):
        val = is_validation(row["id"], config.val_fraction)
        t = scene_targets(row, seed, held_out if val else dense, filter_config, with_image=keep)
        t.objects = [o for o in t.objects if len(o.teacher)]
        if not t.objects:
            continue
        ds.images += 1
        ds.objects += len(t.objects)
        ds.teacher_grasps += sum(len(o.teacher) for o in t.objects)
        if keep:
            (ds.val if val else ds.train).append(t)
        ds.val_images += val
        ds.train_images += not val
        if not val:
            ds.categories.update(o["category"] for o in row["objects"] if o["category"])
        if progress:
            progress(1)
    if not ds.train_images:
        raise ValueError(f"train-grasp: no base object in {shards} has a teacher grasp")
    return ds


def validate(net, spec: NetSpec, scenes: list[SceneTargets], max_objects: int, jaw: JawRule) -> dict:
    """Success of the net's top grasp on each held-out object (object mask as the target)."""
    from stages.grasp.metric import grasp_success

    net.eval()
    predictor = NetPredictor(net, spec, jaw)
    hits = n = 0
    for scene in scenes:
        if n >= max_objects:
            break
        objs = scene.objects[: max_objects - n]
        preds = predictor.predict(scene.image, scene.depth_mm, [o.target() for o in objs], k=1)
        for o, (rects, _) in zip(objs, preds):
            hits += bool(len(rects)) and grasp_success(rects[0], o.teacher)
            n += 1
    net.train()
    return {"objects": n, "success": hits / n if n else None}


def _save_checkpoint(path: Path, state: dict) -> None:
    import torch

    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    torch.save(state, tmp)
    os.replace(tmp, path)


def train(config: TrainConfig, seed: int, antipodal, filter_config, jaw: JawRule, progress: bool = True,
          log=lambda m: print(m, file=sys.stderr)) -> dict:
    """Train (or resume from ``work_dir``) and write the weights; returns the training record (also
    ``<out>.json``)."""
    import torch

    from pipeline.runner import progress_bar

    torch.set_num_threads(config.threads)
    t0 = time.perf_counter()
    spec = config.spec()
    bar = progress_bar(None, "teacher", enabled=progress)
    data = load_dataset(Path(config.shards), config, seed, antipodal, filter_config, progress=bar.update)
    bar.close()
    log(f"train-grasp: {data.images} base images ({len(data.train)} train, {len(data.val)} held out), "
        f"{data.objects} objects, {data.teacher_grasps} teacher grasps")
    identity = fingerprint({"config": asdict(config), "seed": seed, "antipodal": asdict(antipodal),
                            "filter": asdict(filter_config), "files": data.files, "images": data.images,
                            "teacher_grasps": data.teacher_grasps})
    torch.manual_seed(config.seed)
    net = spec.build().to(memory_format=torch.channels_last)  # NHWC: oneDNN trains it about 1.4x faster on CPU
    opt = torch.optim.Adam(net.parameters(), lr=config.lr)
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, T_max=config.steps, eta_min=config.lr / 20)
    rng = np.random.default_rng(config.seed)
    step, history, seconds_before = 0, [], 0.0
    best: dict = {"success": -1.0, "step": 0, "model": None}
    ckpt = Path(config.work_dir) / "last.pt"
    if ckpt.exists():
        state = torch.load(ckpt, weights_only=True)
        if state.get("identity") == identity:
            net.load_state_dict(state["model"])
            opt.load_state_dict(state["optimizer"])
            sched.load_state_dict(state["scheduler"])
            rng.bit_generator.state = json.loads(state["sampler"])
            step, history = int(state["step"]), json.loads(state["history"])
            seconds_before = float(state["seconds"])
            best = {"success": float(state["best_success"]), "step": int(state["best_step"]),
                    "model": state["best_model"]}
            log(f"train-grasp: resuming at step {step} from {ckpt}")
        else:
            log(f"train-grasp: {ckpt} is from another configuration or data; starting afresh")
    net.train()
    bar = progress_bar(config.steps, "train-grasp", enabled=progress)
    bar.update(step)
    t_loop = time.perf_counter()
    steps_this_run = 0
    while step < config.steps:
        xs, ys = zip(*(make_example(data.train[int(rng.integers(len(data.train)))], rng, spec, config)
                       for _ in range(config.batch_size)))
        x, y = torch.from_numpy(np.stack(xs)).contiguous(memory_format=torch.channels_last), torch.from_numpy(np.stack(ys))
        loss, lq = grasp_loss(net(x), y)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
        sched.step()
        step += 1
        steps_this_run += 1
        bar.update(1)
        if step % config.epoch_steps == 0 or step == config.steps:
            val = validate(net, spec, data.val, config.max_val_objects, jaw)
            seconds = seconds_before + time.perf_counter() - t0
            lv, lqv = float(loss.detach()), float(lq.detach())
            history.append({"step": step, "loss": round(lv, 5), "loss_q": round(lqv, 5),
                            "val_success": val["success"], "val_objects": val["objects"],
                            "seconds": round(seconds, 1)})
            log(f"train-grasp: step {step}/{config.steps} loss {lv:.4f} (q {lqv:.4f}) "
                f"val success {val['success']:.3f} on {val['objects']} objects, {seconds:.0f} s")
            if (val["success"] or 0.0) > best["success"]:
                best = {"success": val["success"] or 0.0, "step": step,
                        "model": {k: v.detach().clone() for k, v in net.state_dict().items()}}
            _save_checkpoint(ckpt, {
                "identity": identity, "model": net.state_dict(), "optimizer": opt.state_dict(),
                "scheduler": sched.state_dict(), "sampler": json.dumps(rng.bit_generator.state),
                "step": step, "history": json.dumps(history), "seconds": seconds,
                "best_success": best["success"], "best_step": best["step"], "best_model": best["model"]})
    bar.close()
    record = {
        "spec": asdict(spec), "config": asdict(config), "run_seed": seed, "data": {
            "shards": str(config.shards), "files": data.files, "images": data.images, "train_images": data.train_images,
            "val_images": data.val_images, "objects": data.objects, "teacher_grasps": data.teacher_grasps,
            "categories": sorted(data.categories)},
        "steps": step, "history": history, "kept": {"rule": config.keep, "step": best["step"] if config.keep == "best" else step,
                                                   "val_success": best["success"] if config.keep == "best" else None},
        "seconds_per_step": round((time.perf_counter() - t_loop) / steps_this_run, 3) if steps_this_run else None,
        "wall_seconds": round(seconds_before + time.perf_counter() - t0, 1),
        "peak_rss_mb": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1),
        "threads": config.threads,
    }
    out = Path(config.out)
    if config.keep == "best" and best["model"] is not None:
        net.load_state_dict(best["model"])
    save_weights(net, spec, out, train_categories=data.categories)
    write_json(record, out.with_suffix(".json"))
    log(f"train-grasp: wrote {out} ({out.stat().st_size / 1e6:.2f} MB)")
    return record
