"""Where the ground stage's transformers models run, and how their names enter provenance.

Placement follows :mod:`pipeline.devices`, with ``dtype: auto`` bfloat16 on CUDA (float32 on the CPU).
torch is imported on call, never at import.
"""

from __future__ import annotations

from pathlib import Path

from pipeline.devices import placement


def resolve(device: str, dtype: str, key: str = "ground"):
    """``(device, torch dtype)``: :func:`pipeline.devices.placement` with bfloat16 on CUDA."""
    return placement(device, dtype, key, cuda_dtype="bfloat16")


def model_label(model: str) -> str:
    """How a model appears in the records' ``model`` field: a local folder by its name (a temp or home
    path would make the bytes depend on where the weights lie), a hub id as given."""
    path = Path(model).expanduser()
    return path.name if path.is_dir() else model
