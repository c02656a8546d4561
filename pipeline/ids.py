"""Stable sample ids and derived seeds.

A sample id depends only on the run seed and the sample's index, never on ``random()`` or listing order;
every random draw in a stage comes from a generator seeded by (run seed, sample id, stage name). The same
params therefore give the same bytes, whichever chunks are recomputed and in whatever order.
"""

from __future__ import annotations

import hashlib

import numpy as np

ID_HEX_DIGITS = 12


def _digest(*parts: object, size: int) -> bytes:
    text = "\x1f".join(str(p) for p in parts)
    return hashlib.blake2b(text.encode("utf-8"), digest_size=size).digest()


def sample_id(seed: int, index: int) -> str:
    """Id of the ``index``-th sample of a run with ``seed``: ``"<index:07d>-<12 hex digits>"``.

    The index prefix keeps ids sortable and readable; the hash suffix keeps ids from runs with
    different seeds apart. Ids contain no ``_`` so exported names like ``<id>_<i>.pt`` parse back.
    """
    if index < 0:
        raise ValueError(f"sample index must be >= 0, got {index}")
    return f"{index:07d}-{_digest('sample', seed, index, size=ID_HEX_DIGITS // 2).hex()}"


def derive_seed(seed: int, sample: str, stage: str, *extra: object) -> int:
    """A 63-bit seed derived from (run seed, sample id, stage[, extra...])."""
    return int.from_bytes(_digest("seed", seed, sample, stage, *extra, size=8), "little") >> 1


def rng_for(seed: int, sample: str, stage: str, *extra: object) -> np.random.Generator:
    """A numpy Generator (PCG64) seeded by :func:`derive_seed`."""
    return np.random.default_rng(derive_seed(seed, sample, stage, *extra))
