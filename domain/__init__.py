"""What the stages compute with, independent of the orchestration: the object catalog and LVIS
categories (:mod:`domain.catalog`), the image, depth and mask codecs (:mod:`domain.images`,
:mod:`domain.masks`), the sentence embeddings that map free text to categories
(:mod:`domain.text_embed`) and the grasp-rectangle geometry (closing segments, corners:
:mod:`domain.grasp_rect`). Nothing here imports :mod:`pipeline` or :mod:`stages`. Its import fixes
what the numerical libraries may choose at run time (:mod:`domain.numerics`) before any of them loads.
"""

from domain import numerics

numerics.pin()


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
