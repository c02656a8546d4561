"""What the bad-input corpus (``tests/pipeline/test_bad_input_corpus_*.py``, one ``pytest.param`` per kind of bad
input, issue 9, part 2) shares: the :class:`Env` a case gets, the hand-written upstream chunks and the reads
of a stage's outputs and rejects ledger, :func:`run_balanced` (a stage run whose accounting must balance),
the hand-made scene, render, ground and grasp rows, and the corpus's LLM replies (:func:`reply_text`).

Every kind must end in a clear error (an exception, or an exit code, whose message names the problem) or in a
reasoned reject (a row of the stage's rejects ledger with its reason code), and every stage that ran must
balance (in = out + rejected); where the whole small DAG runs, ``metrics.json``'s accounting
(:func:`stages.report.build_metrics`) must be complete. Each case asserts the specific reason code or message.

Data: ``tests/corpus/replies/`` holds LLM replies, fed through the scenes stage's ``openai`` backend and the
local chat-completions server (``tests/chat_server.py``): each is answered to the first request and to the
repair turn, so the sample is rejected with the reason and both raw replies. Images, masks, grasps,
checkpoints and params files are made at test time in ``tmp_path``; upstream chunks are written by hand with
``ChunkStore(...).write`` as in ``tests/pipeline/test_bad_data.py``.

    pytest --collect-only -q tests/pipeline/test_bad_input_corpus_*.py     # the kinds and their count
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pyarrow as pa
import pytest

import schemas
from domain.images import encode_png
from domain.masks import encode_mask
from pipeline.config import RunParams
from pipeline.runner import run_stage
from pipeline.store import ChunkStore

ROOT = Path(__file__).resolve().parents[1]
REPLIES = Path(__file__).resolve().parent / "corpus" / "replies"
RUN = RunParams(seed=0, chunk_size=8)
SIZE = 64  # every hand-made image is SIZE x SIZE


@dataclass
class Env:
    """What a case gets: its own temp dir, and the test's fixtures on demand."""

    tmp: Path
    request: pytest.FixtureRequest

    def fixture(self, name: str):
        return self.request.getfixturevalue(name)


Case = Callable[[Env], None]


# --- helpers: hand-written upstream chunks, ledgers, balanced runs ----------------------------------------------
def write_chunk(data: Path, stage: str, rows: list[dict], schema: pa.Schema) -> None:
    ChunkStore(data / stage).write(0, pa.Table.from_pylist(rows, schema=schema), schemas.REJECTS.empty_table(),
                                   {"fingerprint": f"hand-{stage}", "n_in": len(rows), "n_out": len(rows), "n_rejected": 0})


def read_ledger(data: Path, stage: str) -> list[tuple[str, str | None, str]]:
    """(id, item, reason) of every row of the stage's rejects ledger, sorted."""
    store = ChunkStore(data / stage)
    rows = [r for k in store.chunks() for r in store.read_rejects(k).to_pylist()]
    return sorted(((r["id"], r["item"], r["reason"]) for r in rows), key=lambda t: (t[0], t[1] or "", t[2]))


def read_details(data: Path, stage: str) -> dict[tuple[str, str | None, str], str]:
    store = ChunkStore(data / stage)
    return {(r["id"], r["item"], r["reason"]): r["detail"] for k in store.chunks() for r in store.read_rejects(k).to_pylist()}


def read_outputs(data: Path, stage: str) -> list[dict]:
    store = ChunkStore(data / stage)
    return [r for k in store.chunks() for r in store.read(k).to_pylist()]


def run_balanced(stage, data: Path, counts: tuple[int, int, int]):
    """Run a stage; check (in, out, rejected) and that in = out + rejected, also in its ledger."""
    s = run_stage(stage, data, progress=False)
    assert (s.n_in, s.n_out, s.n_rejected) == counts
    assert s.n_in == s.n_out + s.n_rejected
    assert s.n_rejected == sum(1 for _, item, _ in read_ledger(data, stage.name) if item is None)
    assert len(read_outputs(data, stage.name)) == s.n_out
    return s


def scene_object(key, name, parts) -> dict:
    return {"key": key, "name": name, "phrase": name, "attributes": [], "material": None, "color": None, "parts": parts}


def scene_row(sid: str, objects: list[dict], surface: str | None = "a wooden table") -> dict:
    return {"id": sid, "index": 0, "description": "d", "surface": surface, "objects": objects, "instructions": [],
            "backend": "hand", "model": None, "prompt": None, "nearest_id": None, "nearest_score": None}


KNIFE = ["handle", "blade"]  # the catalog knife's parts (tests/pipeline/test_bad_data.py reads them from the catalog too)


def knife_masks() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A 30 x 10 px knife at rows 20-29, columns 10-39: handle (columns 10-24) and blade (25-39)."""
    obj = np.zeros((SIZE, SIZE), bool)
    obj[20:30, 10:40] = True
    handle = obj.copy()
    handle[:, 25:] = False
    return obj, handle, obj & ~handle


def random_png(seed: int = 0) -> bytes:
    return encode_png(np.random.default_rng(seed).integers(0, 256, (SIZE, SIZE, 3), dtype=np.uint8))  # not blank


def render_object(i: int, mask, parts) -> dict:
    enc = lambda m: m if isinstance(m, dict) else encode_mask(m)  # noqa: E731 - a hand-made RLE passes as is
    return {"object_index": i, "mask": enc(mask),
            "parts": [{"part_index": j, "name": f"p{j}", "mask": enc(p)} for j, p in enumerate(parts)],
            "pose": {"cx": 0.0, "cy": 0.0, "angle_deg": 0.0, "length_px": 1.0, "flip": False, "depth": 0}}


def render_row(sid: str, objects: list[dict], image: bytes | None = None, width: int = SIZE, height: int = SIZE,
               depth: bytes | None = None) -> dict:
    return {"id": sid, "image": {"bytes": random_png() if image is None else image, "path": f"{sid}.png"},
            "depth": None if depth is None else {"bytes": depth, "path": f"{sid}_depth.png"},
            "width": width, "height": height, "objects": objects, "backend": "hand", "model": None, "params": None}


def good_knife_render(sid: str = "s0", **kw) -> dict:
    obj, handle, blade = knife_masks()
    return render_row(sid, [render_object(0, obj, [handle, blade])], **kw)


def ground_part(j: int, m: np.ndarray) -> dict:
    return {"part_index": j, "name": f"p{j}", "mask": encode_mask(m), "bbox": [0.0] * 4, "area": int(m.sum()), "score": 1.0}


def ground_row(sid: str, obj_mask: np.ndarray, part_masks: list[np.ndarray]) -> dict:
    return {"id": sid, "objects": [{"object_index": 0, "name": "x", "mask": encode_mask(obj_mask), "bbox": [0.0] * 4,
                                    "area": int(obj_mask.sum()), "score": 1.0,
                                    "parts": [ground_part(j, m) for j, m in enumerate(part_masks)]}],
            "backend": "hand", "model": None}


def box_mask() -> np.ndarray:
    """The 40 x 40 mask of tests/pipeline/test_bad_data.py: rows 10-19, columns 5-29 (hull centroid (17, 14.5))."""
    box = np.zeros((40, 40), bool)
    box[10:20, 5:30] = True
    return box


def grasp(cx, cy, w, h, theta, part: int = 0) -> dict:
    return {"object_index": 0, "part_index": part, "cx": cx, "cy": cy, "w": w, "h": h, "theta": theta,
            "proposal_score": 1.0}


# The one good candidate of the filter cases: it closes vertically through the box's hull centroid, so both
# contacts meet the horizontal edges at right angles (q = 2) and R = 0 + 1e-5: T~ = 2 / 1e-5, positive.
GOOD_GRASP = grasp(17.0, 14.5, 16.0, 6.0, 90.0)
GOOD_T = 2 / 1e-5


def reply_text(name: str) -> str:
    if name == "name_10000_chars":  # the placeholder reply with a 10,000-character object name
        return (REPLIES / "name_placeholder.json").read_text().replace("NAME", "knife " * 1666 + "knif")
    return (REPLIES / name).read_text()


def kind(case: Case, id: str, marks=()):
    """One kind of bad input: its case, under the test id ``id``."""
    return pytest.param(case, id=id, marks=marks)
