"""Orchestration for the grasp-dataset pipeline: config, ids, chunk store, stage runner and CLI.

Public surface: :mod:`pipeline.ids` (stable ids and derived seeds), :mod:`pipeline.config`
(typed per-stage configs), :mod:`pipeline.store` (chunked Parquet intermediates),
:mod:`pipeline.runner` (the stage contract) and :mod:`pipeline.cli` (``python -m pipeline``).
"""


def _opencv_one_thread() -> None:
    """OpenCV on one thread, in every process that imports the pipeline. Its thread count defaults to the
    machine's cores, and some of its functions give results that depend on it (cv2.distanceTransform with
    DIST_MASK_PRECISE differed in 68 of 100 test masks between 1, 2 and 8 threads): the same params must
    give the same bytes on any machine and in any worker. (The project's one parallelism is processes.)"""
    try:
        import cv2
    except ImportError:  # pragma: no cover - a dependency; only tools that never touch images lack it
        return
    cv2.setNumThreads(1)


_opencv_one_thread()
