"""Where the ground stage's transformers models run, and how their names enter provenance.

``device: auto`` takes CUDA when torch sees it, else the CPU; ``dtype: auto`` is bfloat16 on CUDA and
float32 on the CPU (half-precision matmuls are slow or missing there). torch is imported on call, never
at import.
"""

from __future__ import annotations

from pathlib import Path

DEVICES_HELP = "auto, cpu or cuda[:N]"
DTYPES = ("auto", "float32", "bfloat16", "float16")


def valid_device(device: str) -> bool:
    return device in ("auto", "cpu") or device == "cuda" or (device.startswith("cuda:") and device[5:].isdigit())


def resolve(device: str, dtype: str):
    """``(device, torch dtype)`` for the config values (see the module docstring)."""
    import torch

    dev = ("cuda" if torch.cuda.is_available() else "cpu") if device == "auto" else device
    if dtype == "auto":
        dtype = "bfloat16" if dev.startswith("cuda") else "float32"
    return dev, getattr(torch, dtype)


def model_label(model: str) -> str:
    """How a model appears in the records' ``model`` field: a local folder by its name (a temp or home
    path would make the bytes depend on where the weights lie), a hub id as given."""
    path = Path(model).expanduser()
    return path.name if path.is_dir() else model
