"""Chunked Parquet intermediates, written atomically, with fingerprints for resume.

Layout of one stage's directory (``data/<stage>/``)::

    chunk-00000.parquet          outputs of chunk 0 (one row per sample that left the stage)
    chunk-00000.rejects.parquet  the rejects ledger of chunk 0 (schemas.REJECTS)
    chunk-00000.json             manifest: fingerprint and counts; written last

A chunk is complete iff its manifest exists; the manifest is renamed into place only after both Parquet
files are, so a kill at any point leaves either a complete chunk or one that is recomputed. A chunk whose
manifest fingerprint differs from the expected one (other inputs, params or code) is stale and recomputed.

This is the one module that writes Parquet: :func:`write_parquet` (no compression on media columns,
zstd elsewhere, deterministic bytes for identical tables).
"""

from __future__ import annotations

import hashlib
import json
import os
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

CHUNK_RE = re.compile(r"^chunk-(\d{5})\.json$")
ROOT = Path(__file__).resolve().parent.parent


def fingerprint(obj: Any) -> str:
    """sha256 of the canonical JSON of ``obj`` (sorted keys, no whitespace)."""
    blob = json.dumps(obj, sort_keys=True, separators=(",", ":"), default=str).encode()
    return hashlib.sha256(blob).hexdigest()


_CODE_SUFFIXES = {".py", ".yaml", ".yml", ".tsv", ".json", ".txt"}


def code_version(paths: Iterable[str], root: Path = ROOT) -> str:
    """Hash of the contents of the given files/directories (relative to the repo root).

    Directories contribute every ``.py/.yaml/.tsv/.json/.txt`` file below them (sorted, caches skipped).
    A missing path is an error: the stage declared a dependency that does not exist.
    """
    h = hashlib.sha256()
    for rel in sorted(set(paths)):
        p = root / rel
        if p.is_dir():
            files = sorted(
                f for f in p.rglob("*") if f.is_file() and f.suffix in _CODE_SUFFIXES and "__pycache__" not in f.parts
            )
        elif p.is_file():
            files = [p]
        else:
            raise FileNotFoundError(f"declared code dependency '{rel}' does not exist under {root}")
        for f in files:
            h.update(str(f.relative_to(root)).encode() + b"\0")
            h.update(f.read_bytes())
            h.update(b"\0")
    return h.hexdigest()


def write_parquet(table: pa.Table, path: Path, media_columns: Sequence[str] = (), row_group_size: int | None = None) -> None:
    """Write ``table`` to ``path`` atomically (temp name + rename).

    Media columns (already-encoded images) are stored uncompressed; everything else uses zstd.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    compression = {name: ("none" if name in media_columns else "zstd") for name in table.column_names}
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    pq.write_table(
        table,
        tmp,
        compression=compression,
        row_group_size=row_group_size,
        use_dictionary=[n for n in table.column_names if n not in media_columns],
        write_statistics=True,
    )
    os.replace(tmp, path)


def write_json(obj: Any, path: Path) -> None:
    """Write JSON atomically, with sorted keys so identical content gives identical bytes."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    tmp.write_text(json.dumps(obj, sort_keys=True, indent=2) + "\n")
    os.replace(tmp, path)


@dataclass(frozen=True)
class ChunkStore:
    """One stage's chunk directory."""

    root: Path

    def out_path(self, k: int) -> Path:
        return self.root / f"chunk-{k:05d}.parquet"

    def rejects_path(self, k: int) -> Path:
        return self.root / f"chunk-{k:05d}.rejects.parquet"

    def manifest_path(self, k: int) -> Path:
        return self.root / f"chunk-{k:05d}.json"

    def chunks(self) -> list[int]:
        """Indices of complete chunks (those with a manifest), sorted."""
        if not self.root.is_dir():
            return []
        return sorted(int(m.group(1)) for p in self.root.iterdir() if (m := CHUNK_RE.match(p.name)))

    def manifest(self, k: int) -> dict[str, Any] | None:
        p = self.manifest_path(k)
        if not p.exists():
            return None
        try:
            return json.loads(p.read_text())
        except json.JSONDecodeError:
            return None  # a torn manifest cannot happen with rename, but treat it as incomplete

    def is_done(self, k: int, fp: str) -> bool:
        m = self.manifest(k)
        return (
            m is not None
            and m.get("fingerprint") == fp
            and self.out_path(k).exists()
            and self.rejects_path(k).exists()
        )

    def read(self, k: int, columns: Sequence[str] | None = None) -> pa.Table:
        return pq.read_table(self.out_path(k), columns=list(columns) if columns else None)

    def read_rejects(self, k: int) -> pa.Table:
        return pq.read_table(self.rejects_path(k))

    def write(self, k: int, out: pa.Table, rejects: pa.Table, manifest: dict[str, Any], media_columns: Sequence[str] = ()) -> None:
        """Write a chunk: outputs, rejects, then the manifest (the commit point)."""
        self.root.mkdir(parents=True, exist_ok=True)
        stale = self.manifest_path(k)
        if stale.exists():
            stale.unlink()  # un-commit first: a kill below must not leave an old manifest over new data
        write_parquet(out, self.out_path(k), media_columns=media_columns)
        write_parquet(rejects, self.rejects_path(k))
        write_json(manifest, self.manifest_path(k))

    def prune(self, keep: Iterable[int]) -> list[Path]:
        """Delete chunk files (and temp leftovers) whose index is not in ``keep``; returns what was removed."""
        keep = set(keep)
        removed = []
        if not self.root.is_dir():
            return removed
        for p in sorted(self.root.iterdir()):
            m = re.match(r"^chunk-(\d{5})\.", p.name)
            if (m and int(m.group(1)) not in keep) or p.name.startswith(".chunk-"):
                p.unlink()
                removed.append(p)
        return removed
