"""The ownership and mask rules of the segmenter ground backends, on hand-made boxes and masks whose
right answers are worked out in the comments."""

import math

import numpy as np
import pytest

from pipeline.config import ConfigError, build
from stages.ground import GroundConfig, Segment, ground_objects
from stages.ground.assign import (Claim, Miss, RulesParams, assign_boxes, border_share, box_iou, inside_share,
                                  resolve_mask_overlaps, top_regions)

NAN = math.nan
FAR = [20.0, 20.0, 30.0, 30.0]  # disjoint from every box near the origin


def test_box_iou():
    a = np.array([[0, 0, 10, 10]], float)
    b = np.array([[5, 0, 15, 10], [0, 0, 10, 11], [3, 3, 3, 8]], float)
    # 50 / 150; 100 / 110; a zero-width box overlaps nothing
    assert box_iou(a, b)[0] == pytest.approx([1 / 3, 100 / 110, 0.0])
    assert box_iou(b[2:], b[2:])[0, 0] == 0.0


def test_two_boxes_for_one_object_the_best_wins():
    boxes = np.array([[0, 0, 10, 10], FAR])
    out = assign_boxes(boxes, np.array([[0.6, 0.9], [NAN, NAN]]), box_threshold=0.1, same_region_iou=0.7)
    assert out[0] == Claim(box=1, score=0.9)  # box 0 stays unclaimed
    assert out[1] == Miss("object_not_found", "no detection for its phrase")


def test_one_box_two_objects_the_higher_score_gets_it():
    boxes = np.array([[0, 0, 10, 10], FAR])
    # obj1 scores box 0 higher (0.9 > 0.6): it takes it although obj0 comes first; obj0 has no other box
    out = assign_boxes(boxes, np.array([[0.6, NAN], [0.9, 0.5]]), 0.1, 0.7)
    assert out[1] == Claim(0, 0.9)
    assert out[0] == Miss("region_claimed", "its boxes went to obj1")
    # obj0 now scores it higher: obj1 falls back to its next box
    out = assign_boxes(boxes, np.array([[0.8, NAN], [0.6, 0.5]]), 0.1, 0.7)
    assert out == [Claim(0, 0.8), Claim(1, 0.5)]


def test_below_threshold_is_low_score_and_no_detection_is_not_found():
    boxes = np.array([[0, 0, 10, 10], FAR])
    out = assign_boxes(boxes, np.array([[0.05, 0.02], [NAN, NAN]]), 0.1, 0.7)
    assert out[0] == Miss("low_score", "best box score 0.050 < box_threshold 0.1")
    assert out[1].reason == "object_not_found"
    assert assign_boxes(np.zeros((0, 4)), np.zeros((2, 0)), 0.1, 0.7) == [out[1], out[1]]


def test_near_identical_boxes_are_one_region():
    boxes = np.array([[0, 0, 10, 10], [0, 0, 10, 11]])  # IoU 100 / 110 = 0.91
    scores = np.array([[0.9, NAN], [NAN, 0.8]])
    out = assign_boxes(boxes, scores, 0.1, same_region_iou=0.7)
    assert out == [Claim(0, 0.9), Miss("region_claimed", "its boxes went to obj0")]
    assert assign_boxes(boxes, scores, 0.1, same_region_iou=0.95) == [Claim(0, 0.9), Claim(1, 0.8)]


def test_a_claim_takes_the_boxes_overlapping_it_not_their_neighbours():
    # IoU(b0, b1) = 100/120 = 0.83, IoU(b1, b2) = 120/140 = 0.86, IoU(b0, b2) = 100/140 = 0.71
    boxes = np.array([[0, 0, 10, 10], [0, 0, 10, 12], [0, 0, 10, 14]])
    out = assign_boxes(boxes, np.array([[0.9, NAN, NAN], [NAN, 0.8, 0.7]]), 0.1, same_region_iou=0.8)
    assert out == [Claim(0, 0.9), Claim(2, 0.7)]  # obj0 took b0 and b1; b2 was free


def test_ties_go_to_the_lower_object_then_the_lower_box():
    boxes = np.array([[0, 0, 10, 10], FAR, [40, 40, 50, 50]])
    same_phrase = [0.5, 0.7, 0.7]  # two objects asked with one phrase: identical rows
    assert assign_boxes(boxes, np.array([same_phrase, same_phrase]), 0.1, 0.7) == [Claim(1, 0.7), Claim(2, 0.7)]


def test_threshold_zero_takes_any_detection():
    boxes = np.array([[0, 0, 10, 10]])
    assert assign_boxes(boxes, np.array([[0.0]]), 0.0, 0.7) == [Claim(0, 0.0)]


def test_top_regions_suppresses_duplicates_and_keeps_k():
    boxes = np.array([[0, 0, 10, 10], [0, 0, 10, 11], FAR, [40, 40, 50, 50], [60, 60, 70, 70]], float)
    scores = np.array([0.9, 0.95, 0.3, 0.3, 0.01])
    # 1 (best), 0 suppressed by 1 (IoU 0.91), then the 0.3 tie: lower index first; 4 under min_score
    assert top_regions(boxes, scores, k=5, min_score=0.05, same_region_iou=0.7).tolist() == [1, 2, 3]
    assert top_regions(boxes, scores, k=2, min_score=0.05, same_region_iou=0.7).tolist() == [1, 2]
    assert top_regions(boxes, np.full(5, NAN), k=5, min_score=0.0, same_region_iou=0.7).tolist() == []


def _box(h, w, rows, cols):
    m = np.zeros((h, w), bool)
    m[rows[0]:rows[1], cols[0]:cols[1]] = True
    return m


def test_overlapping_masks_the_higher_score_keeps_the_region():
    a = _box(20, 20, (0, 10), (0, 10))
    b = _box(20, 20, (0, 10), (1, 11))  # IoU 90 / 110 = 0.82
    c = _box(20, 20, (15, 20), (15, 20))
    assert resolve_mask_overlaps([a, b, c], [0.9, 0.95, 0.1], max_mask_iou=0.5) == [1, None, None]
    assert resolve_mask_overlaps([a, b, c], [0.9, 0.95, 0.1], max_mask_iou=0.9) == [None, None, None]


def test_border_share_of_the_boundary():
    # 5x5 corner square: 16 boundary pixels (25 - 3x3 interior), 9 on row 0 or column 0
    assert border_share(_box(20, 20, (0, 5), (0, 5))) == pytest.approx(9 / 16)
    assert border_share(_box(20, 20, (5, 10), (5, 10))) == 0.0
    # 3x10 strip on the top edge: interior row 1, columns 6..13 (8 px): 22 boundary, 10 on row 0
    assert border_share(_box(20, 20, (0, 3), (5, 15))) == pytest.approx(10 / 22)
    assert border_share(np.ones((20, 20), bool)) == 1.0
    assert border_share(np.zeros((20, 20), bool)) == 0.0


def test_inside_share():
    obj = _box(20, 20, (0, 10), (0, 10))
    assert inside_share(_box(20, 20, (5, 15), (0, 10)), obj) == 0.5
    assert inside_share(np.zeros((20, 20), bool), obj) == 1.0


def _scene(n):
    return {"objects": [{"name": f"thing{i}", "parts": ["a", "b"]} for i in range(n)]}


def test_ground_objects_applies_the_rules_in_order():
    h = w = 40
    obj0 = _box(h, w, (10, 20), (10, 20))  # 100 px
    outside = _box(h, w, (10, 20), (15, 35))  # 200 px, 50 inside obj0: share 0.25
    obj1 = _box(h, w, (11, 21), (10, 20))  # IoU with obj0 = 90 / 110
    # top strip 10x40: interior rows 1-8, cols 1-38 = 304 px, so 96 boundary px, 40 + 9 + 9 = 58 on the edge
    obj2 = _box(h, w, (0, 10), (0, 40))
    obj3 = _box(h, w, (25, 35), (25, 35))
    segs = [Segment(0, obj0, 0.9, [obj0, outside], [0.8, 0.7]), Segment(1, obj1, 0.8, [obj1, obj1], [0.5, 0.5]),
            Segment(2, obj2, 0.7, [obj2, obj2], [0.5, 0.5]), Segment(3, obj3, 0.6, [obj3, None], [0.5, 0.0]),
            Segment(4, np.zeros((h, w), bool), 0.99, [None, None], [0.0, 0.0])]
    config = GroundConfig(min_object_area=50, min_part_area=10)
    records, dropped = ground_objects(_scene(5), segs, config, RulesParams())
    assert [(r["object_index"], [p["part_index"] for p in r["parts"]]) for r in records] == [(0, [0]), (3, [0])]
    assert [(item, reason) for item, reason, _ in dropped] == [
        ("obj0/part1", "part_outside_object"), ("obj1", "region_claimed"), ("obj2", "mask_at_border"),
        ("obj3/part1", "part_not_found"), ("obj4", "object_too_small")]
    details = [d for _, _, d in dropped]
    assert "0.25 of its mask inside the object < 0.5" in details[0]
    assert "overlaps obj0's (IoU 0.82 > 0.5)" in details[1]
    assert "0.60 of its boundary on the image border > 0.5" in details[2]
    assert "0 px < 50" in details[4]
    # without rules (the renderer's exact masks) only the area rules and missing parts count
    records, dropped = ground_objects(_scene(5), segs, config)
    assert [r["object_index"] for r in records] == [0, 1, 2, 3]
    assert records[0]["parts"][1]["area"] == 50  # clipped to the object
    assert [reason for _, reason, _ in dropped] == ["part_not_found", "object_too_small"]


def test_rules_params_are_checked():
    assert build(GroundConfig, {"rules": {"max_border_share": 0.3}}, "ground").rules.max_border_share == 0.3
    with pytest.raises(ConfigError, match=r"ground\.rules\.max_mask_iou: must be in \[0, 1\]"):
        build(GroundConfig, {"rules": {"max_mask_iou": 1.5}}, "ground")
    with pytest.raises(ConfigError, match=r"ground\.owlv2\.box_threshold"):
        build(GroundConfig, {"owlv2": {"box_threshold": 0.001, "min_score": 0.01}}, "ground")
    with pytest.raises(ConfigError, match=r"ground\.clipseg\.prompt"):
        build(GroundConfig, {"clipseg": {"prompt": "the {color} of the {name}"}}, "ground")
    with pytest.raises(ConfigError, match=r"ground\.device"):
        build(GroundConfig, {"device": "gpu"}, "ground")
    with pytest.raises(ConfigError, match=r"ground\.clipseg\.part_mode"):
        build(GroundConfig, {"clipseg": {"part_mode": "sam"}}, "ground")
