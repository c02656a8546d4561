"""Automatic review rules on hand-made images and masks, and the CLIP rule on a tiny CLIP built here."""

from __future__ import annotations

import numpy as np
import pytest

from stages.ground.review import (ClipScorer, ReviewParams, blank_image, implausible_size, long_side,
                                  low_clip_score, objects_missing)
from tiny_models import build_tiny_clip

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


@pytest.fixture(scope="module")
def tiny_clip(tmp_path_factory):
    return build_tiny_clip(tmp_path_factory.mktemp("tiny-clip"))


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
