"""Orchestration for the grasp-dataset pipeline: config, ids, chunk store, stage runner and CLI.

Public surface: :mod:`pipeline.ids` (stable ids and derived seeds), :mod:`pipeline.config`
(typed per-stage configs), :mod:`pipeline.store` (chunked Parquet intermediates),
:mod:`pipeline.runner` (the stage contract) and :mod:`pipeline.cli` (``python -m pipeline``).
"""
