"""The safetensors header of a weights file: what the project keeps in its ``__metadata__``, written the
same way every time.

A safetensors file is an 8-byte little-endian header length ``N``, a JSON header of ``N`` bytes (padded
with spaces to a multiple of 8), then the tensors' bytes. The header maps each tensor's name to its
dtype, shape and ``data_offsets`` (into the bytes after the header) and may hold ``__metadata__``, a
str -> str map. The project's keys:

- ``graspgen.netspec``: the :class:`~graspnet.netspec.NetSpec` (which net to build; every file has it);
- ``graspgen.train_categories``: the LVIS category names of every object in the images the net was
  trained on, as a sorted JSON list (written by ``train-grasp``; absent from converted third-party
  checkpoints, whose training data is unknown). The evaluation reads it to score new categories only
  over categories the net never saw (:func:`train_categories`).

The safetensors library writes the metadata keys in a random order (a hash map), so two saves of the
same weights with two keys differ in their bytes. :func:`canonical` re-emits the header with the
metadata keys sorted and the tensors in the library's order, so the same tensors and metadata give the
same bytes; with one key it is what the library writes. :func:`rewrite_metadata` changes the metadata
of a file without touching the bytes of any tensor (the data section is copied as it is).
"""

from __future__ import annotations

import json
import os
import struct
from collections.abc import Iterable, Mapping
from pathlib import Path

NETSPEC_KEY = "graspgen.netspec"
TRAIN_CATEGORIES_KEY = "graspgen.train_categories"
_ALIGN = 8  # the library pads the header to this many bytes (tensor data stays aligned)


def split_file(data: bytes) -> tuple[dict, bytes]:
    """(header as a dict, in the file's key order; the data section's bytes) of a safetensors file's bytes.

    Raises ValueError when the bytes are not a safetensors file."""
    if len(data) < 8:
        raise ValueError("too short for a safetensors file")
    (n,) = struct.unpack("<Q", data[:8])
    if not 2 <= n <= len(data) - 8:
        raise ValueError(f"header length {n} does not fit a file of {len(data)} bytes")
    try:
        header = json.loads(data[8:8 + n].decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"the header is not JSON: {exc}") from None
    if not isinstance(header, dict):
        raise ValueError("the header is not a JSON object")
    return header, data[8 + n:]


def join_file(header: Mapping, body: bytes) -> bytes:
    """The bytes of a safetensors file from its header and data section: ``__metadata__`` first with
    its keys sorted, then the tensors in the order given, compact JSON padded with spaces to 8 bytes."""
    out = {}
    meta = header.get("__metadata__")
    if meta is not None:
        out["__metadata__"] = {k: meta[k] for k in sorted(meta)}
    out.update((k, v) for k, v in header.items() if k != "__metadata__")
    text = json.dumps(out, separators=(",", ":"), ensure_ascii=False).encode("utf-8")
    text += b" " * (-len(text) % _ALIGN)
    return struct.pack("<Q", len(text)) + text + body


def canonical(tensors: Mapping, metadata: Mapping[str, str] | None) -> bytes:
    """The safetensors bytes of ``tensors`` (name -> torch tensor) with ``metadata``, metadata keys sorted."""
    from safetensors.torch import save

    header, body = split_file(save(dict(tensors), metadata=dict(metadata) if metadata else None))
    return join_file(header, body)


def write_atomic(data: bytes, path: str | os.PathLike) -> Path:
    """Write ``data`` to ``path`` through a temporary name in the same folder, then rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        tmp.write_bytes(data)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path


def read_metadata(path: str | os.PathLike) -> dict[str, str] | None:
    """The ``__metadata__`` of a safetensors file, reading its header only (None when it has none)."""
    with open(path, "rb") as f:
        head = f.read(8)
        if len(head) < 8:
            raise ValueError(f"{path}: too short for a safetensors file")
        (n,) = struct.unpack("<Q", head)
        header, _ = split_file(head + f.read(n))
    meta = header.get("__metadata__")
    return dict(meta) if meta is not None else None


def categories_metadata(categories: Iterable[str]) -> dict[str, str]:
    """The ``graspgen.train_categories`` entry: the distinct names, sorted, as a JSON list."""
    names = sorted(set(categories))
    if not all(isinstance(c, str) and c for c in names):
        raise ValueError(f"training categories must be non-empty strings; got {names[:5]}")
    return {TRAIN_CATEGORIES_KEY: json.dumps(names, ensure_ascii=False)}


def categories_from(metadata: Mapping[str, str] | None) -> frozenset[str] | None:
    """The training categories in a metadata map; None when it has no ``graspgen.train_categories``.
    ValueError when the entry is not a JSON list of strings."""
    if not metadata or TRAIN_CATEGORIES_KEY not in metadata:
        return None
    try:
        names = json.loads(metadata[TRAIN_CATEGORIES_KEY])
    except json.JSONDecodeError as exc:
        raise ValueError(f"{TRAIN_CATEGORIES_KEY} is not valid JSON ({exc})") from None
    if not isinstance(names, list) or not all(isinstance(c, str) for c in names):
        raise ValueError(f"{TRAIN_CATEGORIES_KEY} must be a JSON list of strings")
    return frozenset(names)


def train_categories(path: str | os.PathLike) -> frozenset[str] | None:
    """The LVIS categories a weights file says its net trained on (None: the file does not say)."""
    return categories_from(read_metadata(path))


def rewrite_metadata(path: str | os.PathLike, updates: Mapping[str, str], out: str | os.PathLike | None = None) -> Path:
    """Set metadata keys of a safetensors file (in place, or into ``out``), copying the data section
    byte for byte: only the header changes. Returns the path written."""
    data = Path(path).read_bytes()
    header, body = split_file(data)
    meta = dict(header.get("__metadata__") or {})
    meta.update(updates)
    if not all(isinstance(k, str) and isinstance(v, str) for k, v in meta.items()):
        raise ValueError("safetensors metadata maps strings to strings")
    header = dict(header)
    header["__metadata__"] = meta
    return write_atomic(join_file(header, body), out if out is not None else path)
