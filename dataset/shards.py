"""Finding and reading the dataset's shards: ``<root>/data/<split>-SSSSS-of-NNNNN.parquet``, the layout
the Hugging Face hub expects (``load_dataset(root)`` reads the splits from ``<root>/README.md``'s
``configs``; ``load_dataset("parquet", data_dir=root)`` from the file names).

Every reader of shards (export, evaluate, train-grasp, preview) goes through :func:`shard_files`, which
checks each file's schema version (``schemas.check_version``). :func:`split_info` reads what made a
shard's base/new split from its metadata.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterable, Iterator
from pathlib import Path

import pyarrow.parquet as pq

import schemas

DATA_DIR = "data"  # the shard files' folder inside the shard root
SPLITS = ("base", "new")
SHARD_RE = re.compile(r"^(?P<split>[a-z]+)-(?P<i>\d{5})-of-(?P<n>\d{5})\.parquet$")


def file_version(path: Path) -> int:
    """The schema version of a shard file (checked: a version this code cannot read raises)."""
    meta = pq.read_schema(path).metadata or {}
    raw = meta.get(schemas.VERSION_KEY)
    return schemas.check_version(int(raw) if raw is not None else None, f"shard {path}")


def split_info(path: Path) -> dict | None:
    """What made the base/new split of a shard file (``schemas.SPLIT_KEY``): ``rule``, ``reference``,
    ``base_fraction``, ``cut``, ``image_rule``, ``sides`` (``base``/``new``: category names), ...; None for a
    file written before the shards carried it."""
    raw = (pq.read_schema(path).metadata or {}).get(schemas.SPLIT_KEY)
    return None if raw is None else json.loads(raw)


def shard_files(root: Path, splits: Iterable[str] = SPLITS) -> list[Path]:
    """The shard files of ``splits`` under ``root``, split by split, in shard order; each file's schema
    version is checked. A root that holds shards only in the old flat layout is refused with a message."""
    root = Path(root)
    files = [f for split in splits for f in sorted((root / DATA_DIR).glob(f"{split}-*-of-*.parquet"))
             if SHARD_RE.match(f.name)]
    if not files and any(SHARD_RE.match(p.name) for p in root.glob("*.parquet")):
        raise schemas.SchemaVersionError(
            f"{root} holds shards in the layout of schema version 1 (files directly in {root}/), which this code "
            f"no longer reads (it reads {root}/{DATA_DIR}/): rerun the shard stage (dvc repro, or "
            f"python -m pipeline run shard)")
    for f in files:
        file_version(f)
    return files


def shard_rows(root: Path, splits: Iterable[str] = SPLITS) -> Iterator[dict]:
    """Rows of every shard file of the given splits, in file order, read a row group at a time (a shard
    holds up to ``shard.max_bytes`` of images; a reader that stops early reads no more of it)."""
    for f in shard_files(root, splits):
        pf = pq.ParquetFile(f)
        for i in range(pf.num_row_groups):
            yield from pf.read_row_group(i).to_pylist()
