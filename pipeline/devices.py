"""Where a model runs: the ``device`` / ``dtype`` params every model backend takes, resolved one way.

``device: auto`` is ``cuda`` when torch sees a CUDA device, else ``cpu``; ``cuda`` asked for without one
is an error naming the key. ``dtype: auto`` is the backend's CUDA dtype on CUDA (float16 for diffusion
and depth models, bfloat16 for the segmenters, whose box and mask heads are touchier in float16) and
float32 on the CPU (half-precision matmuls are slow or missing there). torch is imported on call.
"""

from __future__ import annotations

import re

DTYPES = ("auto", "float32", "float16", "bfloat16")
DEVICES = "auto, cpu, cuda or cuda:N"


def valid_device(device: str) -> bool:
    """Whether ``device`` is ``auto``, ``cpu``, ``cuda`` or ``cuda:N``."""
    return device in ("auto", "cpu", "cuda") or re.fullmatch(r"cuda:\d+", device) is not None


def placement(device: str, dtype: str, key: str, cuda_dtype: str = "float16"):
    """``(device, torch dtype)`` for the params ``device`` / ``dtype`` of section ``key`` (module doc)."""
    import torch

    if device == "auto":
        device = "cuda" if torch.cuda.is_available() else "cpu"
    elif device.startswith("cuda") and not torch.cuda.is_available():
        raise ValueError(f"{key}.device: {device!r} asked for, and torch sees no CUDA device here "
                         "(use device: auto or cpu)")
    if dtype == "auto":
        dtype = cuda_dtype if device.startswith("cuda") else "float32"
    return device, getattr(torch, dtype)
