"""The pipeline's stages, one module or package each, in DAG order.

``get_stage(name)`` imports a stage lazily (importing this package imports no stage, so no heavy
dependency is pulled in just to list them).
"""

from __future__ import annotations

import importlib

ORDER = ("scenes", "dedup", "render", "ground", "grasp", "filter", "split", "shard", "evaluate", "report")
# params.yaml sections: one per stage, those of commands outside the DAG (train-grasp), and where chunks are
# computed (executor: pipeline/executors.py; no stage's output depends on it, so no stage lists it in dvc.yaml)
PARAM_SECTIONS = ORDER + ("train_grasp", "executor")


def get_stage(name: str):
    """The stage class registered as ``STAGE`` in ``stages.<name>``."""
    if name not in ORDER:
        raise KeyError(f"unknown stage '{name}' (stages: {', '.join(ORDER)})")
    return importlib.import_module(f"stages.{name}").STAGE
