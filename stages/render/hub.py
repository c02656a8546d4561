"""Where a render model's weights come from, what version they are, and where they run.

Shared by the ``diffusers`` render backend (:mod:`stages.render.diffusion`) and the depth estimator
(:mod:`stages.render.depth_model`). Rules:

- **Source.** A params value naming an existing folder is a local model folder; a value that looks like a
  path (:func:`pipeline.checks.looks_like_path`) but is no folder is an error; anything else is a hub model
  id, fetched by the backend's own ``from_pretrained`` / download call (with ``HF_HUB_OFFLINE=1``: from the
  local hub cache only).
- **Revision.** A folder inside the hub cache (``.../snapshots/<40-hex commit>``) is that commit. Any other
  folder is ``sha256:<64 hex>`` over its weight and config files (:data:`WEIGHT_SUFFIXES`, hidden folders
  skipped): one line ``<relative posix path>\\t<size in bytes>\\t<sha256 of the content>\\n`` per file, in
  sorted path order, hashed together. So renaming, resizing or editing any of those files changes it, and
  loading the same folder twice gives the same value.
- **Placement**: :mod:`pipeline.devices` (``dtype: auto`` is float16 on CUDA, float32 on the CPU).
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

from pipeline.checks import looks_like_path
from pipeline.devices import DEVICES, DTYPES, placement, valid_device

__all__ = ["WEIGHT_SUFFIXES", "DEVICES", "DTYPES", "valid_device", "local_folder", "folder_revision", "content_hash",
           "placement", "model_source"]

WEIGHT_SUFFIXES = frozenset({".json", ".safetensors", ".bin", ".txt", ".model", ".pt", ".pth", ".ckpt"})
_COMMIT = re.compile(r"^[0-9a-f]{40}$")


def local_folder(model: str, key: str) -> Path | None:
    """The local model folder ``model`` names (``~`` expanded), or None when it is a hub model id.

    Raises ValueError naming ``key`` when ``model`` looks like a path but is not an existing folder."""
    path = Path(model).expanduser()
    if path.is_dir():
        return path
    if looks_like_path(model) or path.exists():
        raise ValueError(f"{key}: {model} is not a folder (give a local model folder or a hub model id)")
    return None


def model_source(model: str | None, revision: str | None, key: str) -> Path | None:
    """The local folder the ``key`` section's ``model`` names, or None for a hub id; ValueError (naming
    the keys) when no model is given, or a ``revision`` is given for a local folder."""
    if not model:
        raise ValueError(f"{key}.model: give a local model folder or a hub model id")
    folder = local_folder(model, f"{key}.model")
    if folder is not None and revision:
        raise ValueError(f"{key}.revision: only for hub model ids; {model} is a local folder")
    return folder


def content_hash(folder: Path) -> str:
    """``sha256:<hex>`` over the weight and config files below ``folder`` (see the module doc)."""
    folder = Path(folder)
    files = sorted(p for p in folder.rglob("*") if p.is_file() and p.suffix in WEIGHT_SUFFIXES
                   and not any(part.startswith(".") for part in p.relative_to(folder).parts))
    if not files:
        raise ValueError(f"{folder}: no weight or config files ({', '.join(sorted(WEIGHT_SUFFIXES))})")
    top = hashlib.sha256()
    for p in files:
        h = hashlib.sha256()
        with p.open("rb") as f:
            for block in iter(lambda: f.read(1 << 20), b""):
                h.update(block)
        top.update(f"{p.relative_to(folder).as_posix()}\t{p.stat().st_size}\t{h.hexdigest()}\n".encode())
    return f"sha256:{top.hexdigest()}"


def folder_revision(folder: Path) -> str:
    """The hub commit of a hub-cache snapshot folder, else :func:`content_hash` of the folder."""
    folder = Path(folder).resolve()
    if folder.parent.name == "snapshots" and _COMMIT.match(folder.name):
        return folder.name
    return content_hash(folder)
