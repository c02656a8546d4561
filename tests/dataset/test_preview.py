"""The preview contact sheet on a hand-made shard: the grid has the size worked out for n, the jaws and the
opening of a hand-placed grasp are drawn where its rectangle's short sides are, masks are tinted and
outlined, the choice of samples is seeded, the PNG is the same bytes on a rerun, and bad input is a clear
error."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

import schemas
from domain.images import decode_image, encode_png
from domain.masks import encode_mask
from dataset.preview import (JAW, OUTLINE, PALETTE, TINT, choose_ids, contact_sheet, draw_sample, layout,
                              read_samples, wrap, write_preview, load_font)

W, H = 64, 48  # stored image size
GREY = 100


def _mask(x0, y0, x1, y1):
    m = np.zeros((H, W), bool)
    m[y0:y1, x0:x1] = True
    return encode_mask(m)


def _grasp(cx, cy, w, h, theta, positive):
    return {"object_index": 0, "part_index": 0, "cx": cx, "cy": cy, "w": w, "h": h, "theta": theta,
            "torque": 1.0 if positive else -1.0, "positive": positive,
            "negative_reason": None if positive else "torque"}


def row(sid, split="base", grasps=None, instructions=("Give me the mug.", "Grasp the mug at its handle.")):
    """A shard row (schemas.SHARD): a grey W x H image, one object (cols 20..43, rows 8..39) whose part
    0 covers cols 20..31, one positive grasp centred at (32, 24) opening 20 px along x with 10-px jaws,
    and a negative one that must not be drawn."""
    image = np.full((H, W, 3), GREY, np.uint8)
    obj = {"object_index": 0, "name": "mug", "phrase": "mug", "attributes": [], "material": None, "color": None,
           "category_id": 1, "category": "mug", "category_split": split, "mask": _mask(20, 8, 44, 40),
           "bbox": [20.0, 8.0, 44.0, 40.0], "area": 24 * 32,
           "parts": [{"part_index": 0, "name": "handle", "mask": _mask(20, 8, 32, 40), "bbox": [20.0, 8.0, 32.0, 40.0],
                      "area": 12 * 32}]}
    return {
        "id": sid, "image": {"bytes": encode_png(image), "path": f"{sid}.png"}, "depth": None,
        "width": W, "height": H, "description": "A mug.", "surface": "a table", "split": split,
        "objects": [obj],
        "grasps": grasps if grasps is not None else [_grasp(32, 24, 20, 10, 0.0, True),
                                                     _grasp(10, 40, 8, 6, 0.0, False)],
        "instructions": [{"text": t, "level": "object", "object_index": 0, "part_index": 0, "part": "handle"}
                         for t in instructions],
        "provenance": None,
    }


def write_shards(d: Path, rows_by_split: dict[str, list[dict]]) -> Path:
    (d / "data").mkdir(parents=True, exist_ok=True)
    for split, rows in rows_by_split.items():
        pq.write_table(pa.Table.from_pylist(rows, schema=schemas.SHARD), d / "data" / f"{split}-00000-of-00001.parquet")
    return d


@pytest.fixture
def shards(tmp_path):
    base = [row(f"{i:07d}-aaaaaaaaaaaa") for i in (3, 0, 4, 1)]
    new = [row(f"{i:07d}-bbbbbbbbbbbb", split="new") for i in (2, 5)]
    return write_shards(tmp_path / "shards", {"base": base, "new": new})


def test_jaws_and_opening_are_drawn_on_the_short_sides():
    cell = draw_sample(row("x"), tile=128)  # scale 128 / 64 = 2
    assert cell.shape == (96, 128, 3)
    jaw = np.array(JAW)
    # theta 0: closing along +x from p1 = (22, 24) to p2 = (42, 24); jaws vertical, 10 px long -> x2
    for x in (44, 84):
        for y in (40, 48, 56):  # y 38..58 at scale 2
            assert (cell[y, x] == jaw).all(), (x, y)
        assert not (cell[32, x] == jaw).all()  # beyond the jaw's end
    assert (cell[48, 64] == jaw).all() and (cell[48, 70] == jaw).all()  # the opening, 1 px on y = 48
    assert not (cell[46, 64] == jaw).all() and not (cell[50, 64] == jaw).all()  # ... and thin
    # the negative grasp at (10, 40) is not drawn
    assert not (cell[80, 14] == jaw).all() and not (cell[80, 20] == jaw).all()
    # the object is tinted (inside it, off the part outline and the grasp): 0.55 * 100 + 0.45 * palette[0]
    tint = np.rint((1 - TINT) * GREY + TINT * np.array(PALETTE[0])).astype(np.uint8)
    assert (cell[30, 76] == tint).all()
    assert (cell[4, 4] == GREY).all()  # the background is not
    # the part (cols 20..31, rows 8..39 -> 40..63, 16..79 at scale 2) is outlined in white
    assert (cell[30, 40] == OUTLINE).all() and (cell[30, 63] == OUTLINE).all() and (cell[16, 50] == OUTLINE).all()
    assert not (cell[30, 50] == OUTLINE).all()  # inside the part: tint only


def test_a_rotated_grasp_has_its_jaws_at_the_rectangle_s_short_sides():
    from stages.filter import grasp_corners

    g = _grasp(32, 24, 24, 12, 30.0, True)
    cell = draw_sample(row("x", grasps=[g]), tile=128)
    corners = grasp_corners(np.array([[32, 24, 24, 12, 30.0]]))[0] * 2  # scale 2
    for a, b in ((0, 3), (1, 2)):  # the short sides: the jaws at p1 and p2
        for t in (0.25, 0.5, 0.75):
            x, y = corners[a] + t * (corners[b] - corners[a])
            assert (cell[round(y), round(x)] == np.array(JAW)).all(), (a, b, t)
    x, y = (corners[0] + corners[1]) / 2  # the middle of a long side: no jaw there
    assert not (cell[round(y), round(x)] == np.array(JAW)).all()


def test_layout_size_for_n():
    lay = layout(5, tile=64, text_lines=4, font_size=12)
    # 5 samples: ceil(sqrt 5) = 3 columns, 2 rows; caption 6 + (1 + 4) * round(12 * 1.3) = 86
    assert (lay.cols, lay.rows, lay.caption) == (3, 2, 86)
    assert lay.size == (12 + 64 + 12 + 64 + 12 + 64 + 12, 12 + (64 + 86) + 12 + (64 + 86) + 12)
    assert lay.origin(4) == (12 + 64 + 12, 12 + 64 + 86 + 12)
    assert layout(16).cols == 4 and layout(16).rows == 4 and layout(1).size == (344, 320 + 86 + 24)


def test_contact_sheet_puts_each_cell_at_its_origin(shards):
    rows = read_samples(shards, 5, seed=1)
    sheet = contact_sheet(rows, tile=64, text_lines=4)
    lay = layout(5, tile=64)
    assert sheet.shape == (lay.size[1], lay.size[0], 3)
    for i in range(5):
        x, y = lay.origin(i)
        # scale 1: the jaw at p1 = (22, 24), the opening at (32, 24)
        assert (sheet[y + 24, x + 22] == np.array(JAW)).all() and (sheet[y + 24, x + 32] == np.array(JAW)).all()
        caption = sheet[y + 64:y + 64 + lay.caption, x:x + 64]
        assert (caption < 128).any()  # text under the image
    assert (sheet[:12] == 255).all()  # the margin stays white


def test_choice_is_seeded_and_independent_of_order():
    ids = [f"{i:07d}-x" for i in range(20)]
    a = choose_ids(ids, 5, seed=7)
    assert a == choose_ids(list(reversed(ids)), 5, seed=7) == sorted(a) and len(set(a)) == 5
    assert choose_ids(ids, 5, seed=8) != a
    assert choose_ids(ids[:3], 10, seed=0) == ids[:3]  # fewer samples than asked: all of them


def test_split_and_rerun(shards, tmp_path):
    new = read_samples(shards, 16, split="new")
    assert [r["id"] for r in new] == ["0000002-bbbbbbbbbbbb", "0000005-bbbbbbbbbbbb"]
    a = write_preview(shards, tmp_path / "a.png", n=4, seed=3, tile=64)
    b = write_preview(shards, tmp_path / "b.png", n=4, seed=3, tile=64)
    assert a == b and len(a) == 4 and a == sorted(a)
    assert (tmp_path / "a.png").read_bytes() == (tmp_path / "b.png").read_bytes()
    img = decode_image((tmp_path / "a.png").read_bytes())
    lay = layout(4, tile=64)
    assert (img.shape[1], img.shape[0]) == lay.size and (lay.cols, lay.rows) == (2, 2)


def test_instructions_are_wrapped_and_cut_with_an_ellipsis():
    font = load_font(12)
    lines = wrap(["Grasp the mug at its handle and then " * 6, "Give me the knife."], font, 120, 3)
    assert len(lines) == 3 and lines[-1].endswith(" \u2026")
    assert all(font.getlength(line) <= 120 for line in lines)
    assert wrap(["Give me the mug."], font, 120, 3) == ["Give me the mug."]
    long_word = wrap(["x" * 200], font, 60, 2)
    assert long_word[0].endswith("\u2026") and font.getlength(long_word[0]) <= 60


def test_missing_shards_and_bad_n_are_clear_errors(tmp_path, shards, capsys):
    from pipeline.cli import main

    with pytest.raises(FileNotFoundError, match="no shard directory"):
        write_preview(tmp_path / "nowhere", tmp_path / "p.png")
    (tmp_path / "empty").mkdir()
    with pytest.raises(FileNotFoundError, match="no shard files"):
        write_preview(tmp_path / "empty", tmp_path / "p.png")
    with pytest.raises(ValueError, match="n must be >= 1"):
        write_preview(shards, tmp_path / "p.png", n=0)
    params = tmp_path / "params.yaml"
    params.write_text("seed: 1\n")
    out = tmp_path / "cli.png"
    assert main(["--params", str(params), "preview", "--n", "0", "--out", str(out)]) == 2
    assert "--n must be >= 1" in capsys.readouterr().err
    assert main(["--params", str(params), "preview", "--out", str(out), "--shards", str(tmp_path / "nowhere")]) == 1
    assert "no shard directory" in capsys.readouterr().err and not out.exists()
    assert main(["--params", str(params), "preview", "--n", "3", "--out", str(out), "--shards", str(shards),
                 "--split", "base", "--seed", "2"]) == 0
    assert "preview: 3 samples" in capsys.readouterr().out
    img = decode_image(out.read_bytes())
    assert (img.shape[1], img.shape[0]) == layout(3).size
    assert math.ceil(math.sqrt(3)) == layout(3).cols == 2
