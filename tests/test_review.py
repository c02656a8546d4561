"""Automatic review rules on hand-made images and masks, and the CLIP rule on a tiny CLIP built here."""

from __future__ import annotations

import json

import numpy as np
import pytest

from stages.ground.review import (ClipScorer, ReviewParams, blank_image, implausible_size, long_side,
                                  low_clip_score, objects_missing)

P = ReviewParams()


def test_blank_and_uniform_images():
    assert "std 0.00" in blank_image(np.full((64, 64, 3), 128, np.uint8), P)
    rng = np.random.default_rng(0)
    noisy = rng.integers(0, 256, (64, 64, 3), dtype=np.uint8)
    assert blank_image(noisy, P) is None
    # 98% flat grey, 2% black: std = 128 * sqrt(0.02 * 0.98) = 17.9 passes the std rule, not the uniform one
    img = np.full((100, 100, 3), 128, np.uint8)
    img[:2] = 0
    assert "0.980 of the pixels" in blank_image(img, P)
    img[:4] = 0  # 96% within tolerance: passes
    assert blank_image(img, P) is None


def test_objects_missing_share():
    strict = ReviewParams(min_found_share=1.0)
    assert objects_missing(3, 2, strict) == "grounding found 2 of the 3 objects the description names (< 100%)"
    assert objects_missing(3, 3, strict) is None
    assert objects_missing(3, 0, P) is None  # off by default


def test_mask_long_side_and_size_rule():
    mask = np.zeros((416, 416), bool)
    mask[100:120, 50:150] = True  # 100 x 20 px
    assert long_side(mask) == pytest.approx(100.0)
    assert implausible_size(mask, (110, 190), P) is None  # 22 <= 100 <= 304
    small = np.zeros((416, 416), bool)
    small[10:13, 10:20] = True  # long side 10 < 0.2 * 110 = 22
    assert "10 px < 22" in implausible_size(small, (110, 190), P)
    assert "> 48" in implausible_size(mask, (10, 30), P)  # 100 > 1.6 * 30
    assert implausible_size(small, None, P) is None  # not a catalog object
    # at 208 px the catalog's lengths halve: 0.2 * 110 / 2 = 11 > 10
    half = np.zeros((208, 208), bool)
    half[10:13, 10:20] = True
    assert "10 px < 11" in implausible_size(half, (110, 190), P)


def byte_level_alphabet() -> list[str]:
    """The 256 characters a byte-level BPE writes bytes as: printable Latin-1 stands for itself, every other
    byte for a code point from 256 up, in byte order."""
    keep = [*range(ord("!"), ord("~") + 1), *range(0xA1, 0xAC + 1), *range(0xAE, 0xFF + 1)]
    out, extra = [], 0
    for b in range(256):
        if b in keep:
            out.append(chr(b))
        else:
            out.append(chr(256 + extra))
            extra += 1
    return out


@pytest.fixture(scope="module")
def tiny_clip(tmp_path_factory):
    from transformers import CLIPConfig, CLIPImageProcessor, CLIPModel, CLIPProcessor, CLIPTokenizer

    folder = tmp_path_factory.mktemp("tiny-clip")
    chars = byte_level_alphabet()
    tokens = chars + [c + "</w>" for c in chars] + ["<|startoftext|>", "<|endoftext|>"]  # bos/eos last
    (folder / "vocab.json").write_text(json.dumps({t: i for i, t in enumerate(tokens)}))
    (folder / "merges.txt").write_text("#version: 0.2\n")
    tok = CLIPTokenizer(str(folder / "vocab.json"), str(folder / "merges.txt"))
    proc = CLIPProcessor(image_processor=CLIPImageProcessor(size={"shortest_edge": 32}, crop_size=32), tokenizer=tok)
    import torch

    torch.manual_seed(0)
    cfg = CLIPConfig(text_config={"vocab_size": len(tokens), "hidden_size": 32, "intermediate_size": 64,
                                  "num_hidden_layers": 2, "num_attention_heads": 2, "max_position_embeddings": 77,
                                  "bos_token_id": len(tokens) - 2, "eos_token_id": len(tokens) - 1},
                     vision_config={"hidden_size": 32, "intermediate_size": 64, "num_hidden_layers": 2,
                                    "num_attention_heads": 2, "image_size": 32, "patch_size": 8},
                     projection_dim=16)
    CLIPModel(cfg).save_pretrained(folder)
    proc.save_pretrained(folder)
    return folder


def test_clip_scores_through_from_pretrained(tiny_clip):
    scorer = ClipScorer(str(tiny_clip), device="cpu")
    rng = np.random.default_rng(1)
    images = [rng.integers(0, 256, (48, 40, 3), dtype=np.uint8) for _ in range(3)]
    texts = ["a red mug on a table", "a knife", "two forks and a plate"]
    s = scorer.scores(images, texts)
    assert len(s) == 3 and all(-1 <= v <= 1 for v in s)
    assert scorer.scores(images[:1], texts[:1])[0] == pytest.approx(s[0], abs=1e-5)  # batch-independent
    floor = ReviewParams(clip_model=str(tiny_clip), min_clip_score=max(s) + 1e-3)
    assert all(low_clip_score(v, floor) for v in s)
    assert low_clip_score(max(s), ReviewParams(min_clip_score=max(s) - 1e-3)) is None
