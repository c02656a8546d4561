"""Chunked Parquet intermediates, written atomically, with fingerprints for resume.

Layout of one stage's directory (``data/<stage>/``)::

    chunk-00000.parquet          outputs of chunk 0 (one row per sample that left the stage)
    chunk-00000.rejects.parquet  the rejects ledger of chunk 0 (schemas.REJECTS)
    chunk-00000.json             manifest: fingerprint and counts; written last

A chunk is complete iff its manifest exists; the manifest is renamed into place only after both Parquet
files are, so a kill at any point leaves either a complete chunk or one that is recomputed. A chunk whose
manifest fingerprint differs from the expected one (other inputs, params or code) is stale and recomputed.

The manifest also records the size and sha256 of both Parquet files (``data_files``). A rerun checks the
sizes (a stat, no read), so a file that was truncated, emptied, replaced or deleted after its chunk was
committed makes the chunk unfinished and it is recomputed; :meth:`ChunkStore.verify` with ``deep=True``
also compares the hashes. Reading a chunk file that cannot be read raises :class:`ChunkReadError` naming
the file (``FileNotFoundError`` when it is missing). A failed write (a full disk: ``ENOSPC``) removes its
temporary file and raises :class:`StoreWriteError` naming the stage directory, the chunk and the file;
the chunks committed before it stay, and a rerun resumes from them.

This is the one module that writes Parquet: :func:`write_parquet` (no compression on media columns,
zstd elsewhere, deterministic bytes for identical tables).
"""

from __future__ import annotations

import errno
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
DATA_FILES = "data_files"  # manifest key: {file name: {"bytes": size, "sha256": hex}} of the chunk's Parquet files


class StoreWriteError(OSError):
    """A write that failed (``errno`` as the cause's, e.g. ``ENOSPC``); its message names the file (and, from
    :meth:`ChunkStore.write`, the stage directory and chunk). Nothing half-written is left under a final name."""


class ChunkReadError(RuntimeError):
    """A chunk file that its manifest commits cannot be read (truncated, corrupt); names the file. (A missing
    one raises FileNotFoundError, also naming the file and the chunk.)"""


def _reason(exc: OSError) -> str:
    if exc.errno == errno.ENOSPC:
        return "no space left on device (the disk is full)"
    if exc.errno:
        return os.strerror(exc.errno)
    return str(exc)


def _write_error(exc: OSError, path: Path) -> StoreWriteError:
    return StoreWriteError(exc.errno, f"cannot write {path}: {_reason(exc)}")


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
    try:
        pq.write_table(
            table,
            tmp,
            compression=compression,
            row_group_size=row_group_size,
            use_dictionary=[n for n in table.column_names if n not in media_columns],
            write_statistics=True,
        )
        os.replace(tmp, path)
    except BaseException as exc:
        tmp.unlink(missing_ok=True)  # a partial temp file would hold disk space (on a full disk, too)
        if isinstance(exc, OSError) and not isinstance(exc, StoreWriteError):
            raise _write_error(exc, path) from exc
        raise


def write_json(obj: Any, path: Path) -> None:
    """Write JSON atomically, with sorted keys so identical content gives identical bytes."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        tmp.write_text(json.dumps(obj, sort_keys=True, indent=2) + "\n")
        os.replace(tmp, path)
    except BaseException as exc:
        tmp.unlink(missing_ok=True)
        if isinstance(exc, OSError) and not isinstance(exc, StoreWriteError):
            raise _write_error(exc, path) from exc
        raise


def file_record(path: Path) -> dict[str, Any]:
    """Size and sha256 of a file, as a manifest's ``data_files`` records them."""
    h = hashlib.sha256()
    size = 0
    with open(path, "rb") as f:
        while block := f.read(1 << 20):
            h.update(block)
            size += len(block)
    return {"bytes": size, "sha256": h.hexdigest()}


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

    def verify(self, k: int, deep: bool = False, manifest: dict[str, Any] | None = None) -> str | None:
        """Why chunk ``k``'s files do not match its manifest, or None when they do.

        Checks that both Parquet files exist with the sizes the manifest recorded (``deep``: and the
        sha256). A manifest written before sizes were recorded is checked for existence only."""
        m = manifest if manifest is not None else self.manifest(k)
        if m is None:
            return f"{self.manifest_path(k)}: no readable manifest"
        recorded = m.get(DATA_FILES) or {}
        for path in (self.out_path(k), self.rejects_path(k)):
            try:
                size = path.stat().st_size
            except FileNotFoundError:
                return f"{path} is missing"
            want = recorded.get(path.name)
            if want is None:
                continue
            if size != want["bytes"]:
                return f"{path} has {size} bytes, its manifest recorded {want['bytes']} (truncated or replaced)"
            if deep and file_record(path)["sha256"] != want["sha256"]:
                return f"{path} does not match the sha256 its manifest recorded (corrupt)"
        return None

    def is_done(self, k: int, fp: str) -> bool:
        """Chunk ``k`` is committed with fingerprint ``fp`` and its files have the recorded sizes."""
        m = self.manifest(k)
        return m is not None and m.get("fingerprint") == fp and self.verify(k, manifest=m) is None

    def _read(self, k: int, path: Path, columns: Sequence[str] | None) -> pa.Table:
        try:
            # one file, read as one: ParquetFile skips the dataset discovery of pq.read_table (about 1 ms a
            # read); the same table
            with pq.ParquetFile(path) as f:
                return f.read(columns=list(columns) if columns else None)
        except FileNotFoundError as exc:  # stays a FileNotFoundError (the command line reports those plainly)
            raise FileNotFoundError(errno.ENOENT, f"{self.root.name} chunk {k}: {path} is missing; rerun the "
                                    f"'{self.root.name}' stage to recompute it") from exc
        except (pa.ArrowException, OSError) as exc:
            problem = self.verify(k)
            why = problem if problem is not None else f"cannot read {path} ({type(exc).__name__}: {exc})"
            raise ChunkReadError(f"{self.root.name} chunk {k}: {why}; rerun the '{self.root.name}' stage to "
                                 "recompute it") from exc

    def read(self, k: int, columns: Sequence[str] | None = None) -> pa.Table:
        return self._read(k, self.out_path(k), columns)

    def read_rejects(self, k: int) -> pa.Table:
        return self._read(k, self.rejects_path(k), None)

    def write(self, k: int, out: pa.Table, rejects: pa.Table, manifest: dict[str, Any], media_columns: Sequence[str] = ()) -> None:
        """Write a chunk: outputs, rejects, then the manifest (the commit point), which records both files'
        sizes and hashes. A failed write raises :class:`StoreWriteError` naming the chunk; no temp file stays."""
        try:
            self.root.mkdir(parents=True, exist_ok=True)
            stale = self.manifest_path(k)
            if stale.exists():
                stale.unlink()  # un-commit first: a kill below must not leave an old manifest over new data
            write_parquet(out, self.out_path(k), media_columns=media_columns)
            write_parquet(rejects, self.rejects_path(k))
            files = {p.name: file_record(p) for p in (self.out_path(k), self.rejects_path(k))}
            write_json({**manifest, DATA_FILES: files}, self.manifest_path(k))
        except OSError as exc:
            raise StoreWriteError(exc.errno, f"{self.root.name}: chunk {k} not written ({exc.strerror or exc}); "
                                  f"chunks finished before it are kept in {self.root}: free space / fix the "
                                  "cause and rerun the stage to resume") from exc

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
