"""Orchestration for the grasp-dataset pipeline: the stage contract, the runner and its executors, the
chunk store, config, ids and the CLI.

Public surface: :mod:`pipeline.ids` (stable ids and derived seeds), :mod:`pipeline.config`
(typed per-stage configs), :mod:`pipeline.store` (chunked Parquet intermediates),
:mod:`pipeline.stage` (the stage kinds), :mod:`pipeline.runner` (the stage contract) and
:mod:`pipeline.cli` (``python -m pipeline``). What the stages compute with lives beside it in
:mod:`domain` (catalog, codecs, text embeddings) and :mod:`dataset` (the shards and their readers).
"""

import domain  # noqa: F401  (OpenCV on one thread, in every process that imports the pipeline)
