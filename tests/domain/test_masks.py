import numpy as np
import pytest
from pycocotools import mask as coco

from domain.masks import bbox_xyxy, decode_mask, encode_mask, mask_area


def test_rle_round_trip_and_area_by_hand():
    m = np.zeros((5, 7), bool)
    m[1:3, 2:6] = True  # 2 rows x 4 columns
    m[4, 0] = True
    rle = encode_mask(m)
    assert rle["size"] == [5, 7]
    assert isinstance(rle["counts"], str)
    assert (decode_mask(rle) == m).all()
    assert mask_area(rle) == 9
    # the stored form is what pycocotools itself decodes
    assert (coco.decode({"size": rle["size"], "counts": rle["counts"].encode()}) == m).all()


def test_rle_matches_hand_written_column_major_runs():
    # column-major pixels: col0 = 0,1,1  col1 = 0,0,0  col2 = 0,1,0 -> runs (zeros first): 1, 2, 4, 1, 1
    m = np.array([[0, 0, 0], [1, 0, 1], [1, 0, 0]], bool)
    hand = coco.frPyObjects({"size": [3, 3], "counts": [1, 2, 4, 1, 1]}, 3, 3)
    assert hand["counts"].decode() == encode_mask(m)["counts"]
    assert (decode_mask({"size": [3, 3], "counts": hand["counts"].decode()}) == m).all()


def test_bbox_pixel_edges():
    m = np.zeros((10, 10), bool)
    m[2:5, 3:8] = True
    assert bbox_xyxy(m) == [3.0, 2.0, 8.0, 5.0]
    assert bbox_xyxy(np.zeros((4, 4), bool)) == [0.0, 0.0, 0.0, 0.0]


def test_encode_rejects_non_2d():
    with pytest.raises(ValueError, match="2-D"):
        encode_mask(np.zeros((2, 2, 2), bool))
