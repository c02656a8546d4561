"""One-off: write into weights trained before ``train-grasp`` recorded them the LVIS categories their net
trained on, without changing a tensor.

The categories are recomputed from the training run's shards exactly as ``train-grasp`` collects them
(:func:`stages.grasp.train.load_dataset` with ``keep=False``: the base split, less the held-out images and
the images without a teacher grasp). The shards must be those the net trained on: the run's counts
(images, held-out images, objects, teacher grasps, the shard files' names) must equal the training
record's (``<weights>.json``), or nothing is written. Then only the header changes (:func:`graspnet.header.rewrite_metadata`),
and every tensor is compared, dtype, shape and bytes, with the file as it was.

    python -m tools.stamp_train_categories --params models/graspnet/train-data.yaml --shards DIR \\
        --weights models/graspnet/graspnet.safetensors

(the shards of ``make train-data``, regenerated from the same params: same params, same bytes).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

COUNTS = ("files", "images", "train_images", "val_images", "objects", "teacher_grasps")


def training_categories(params_path: str, shards: Path) -> tuple[list[str], dict]:
    """(the sorted categories, the run's counts) of the training data in ``shards`` under those params."""
    from pipeline.config import build, load_params, section
    from pipeline.runner import make_stage
    from stages import get_stage
    from stages.grasp.train import TrainConfig, load_dataset

    params = load_params(params_path)
    grasp = make_stage(get_stage("grasp"), params, source=params_path)
    filt = make_stage(get_stage("filter"), params, source=params_path).config
    config = build(TrainConfig, {**section(params, "train_grasp", params_path), "shards": str(shards)},
                   "train_grasp", params_path)
    data = load_dataset(shards, config, grasp.run.seed, grasp.config.antipodal, filt, keep=False)
    return sorted(data.categories), {k: getattr(data, k) for k in COUNTS}


def same_tensors(before: bytes, after: bytes) -> int:
    """How many tensors the two safetensors files hold, after checking each is the same in both (name,
    dtype, shape, bytes); AssertionError otherwise."""
    from safetensors.numpy import load

    a, b = load(before), load(after)
    assert a.keys() == b.keys(), "the tensor names differ"
    for k in a:
        assert a[k].dtype == b[k].dtype and a[k].shape == b[k].shape and a[k].tobytes() == b[k].tobytes(), k
    return len(a)


def main(argv: list[str] | None = None) -> int:
    from graspnet.header import categories_metadata, rewrite_metadata

    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--params", required=True, help="the training data's params (models/graspnet/train-data.yaml)")
    p.add_argument("--shards", required=True, help="that run's shards")
    p.add_argument("--weights", required=True, help="the weights to stamp (their record: the same path, .json)")
    args = p.parse_args(argv)
    weights = Path(args.weights)
    record = json.loads(weights.with_suffix(".json").read_text())["data"]
    categories, counts = training_categories(args.params, Path(args.shards))
    counts["files"] = [Path(f).name for f in counts["files"]]  # the shard layout moved them under data/ since
    differ = {k: (counts[k], record.get(k)) for k in COUNTS
              if counts[k] != (record.get(k) if k != "files" else [Path(f).name for f in record.get(k, [])])}
    if differ:
        print(f"error: these shards are not the ones the net trained on (this run, the record): {differ}", file=sys.stderr)
        return 1
    before = weights.read_bytes()
    rewrite_metadata(weights, categories_metadata(categories))
    n = same_tensors(before, weights.read_bytes())
    shown = ", ".join(f"{k} {len(v) if isinstance(v, list) else v}" for k, v in counts.items())
    print(f"{weights}: {len(categories)} training categories written; {n} tensors unchanged; the run's counts "
          f"equal the record's ({shown})")
    print(json.dumps(categories))
    return 0


if __name__ == "__main__":
    sys.exit(main())
