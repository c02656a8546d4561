"""Grasp nets: crop frames, the map encoder/decoder, the models and their registry, and the predictor
(the grasp stage's net backend is tested in tests/stages/grasp/test_grasp_net.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from graspnet.decode import decode_maps, draw_grasp_maps
from graspnet.geometry import CropFrame, target_frame
from graspnet.netspec import CORNELL_RGBD_CH16, NetSpec, net_input
from graspnet.predict import JawRule, NetPredictor, Target, crop_input, frame_for


@pytest.mark.parametrize("frame", [
    CropFrame(cx=310.2, cy=95.7, side=150.0, size=96, angle_deg=37.0),
    CropFrame(cx=20.0, cy=200.0, side=60.0, size=224, angle_deg=-120.0),
    CropFrame(cx=0.0, cy=0.0, side=500.0, size=32),
])
def test_rectangles_round_trip_through_a_crop(frame):
    rects = np.array([[300.0, 100.0, 30.0, 15.0, 20.0], [10.0, 250.0, 12.0, 6.0, -80.0], [0, 0, 1, 1, 89.9]])
    crop = frame.to_crop(rects)
    # w and h scale by size / side; theta turns by -angle
    np.testing.assert_allclose(crop[:, 2:4], rects[:, 2:4] * frame.size / frame.side)
    np.testing.assert_allclose(frame.to_image(crop), rects, atol=1e-9)
    d = (crop[:, 4] - rects[:, 4] + frame.angle_deg) % 180.0
    assert np.all(np.minimum(d, 180 - d) < 1e-9)


def test_the_crop_centre_and_a_marked_pixel_land_where_the_frame_says():
    # a non-square, non-416 image: 300 rows x 500 columns
    image = np.zeros((300, 500), np.uint8)
    image[120, 340] = 255
    frame = CropFrame(cx=330.0, cy=110.0, side=80.0, size=64, angle_deg=30.0)
    u, v = frame.points_to_crop([[330.0, 110.0]])[0]
    assert (u, v) == pytest.approx((31.5, 31.5))  # (size - 1) / 2
    crop = frame.warp(image)
    peak = np.unravel_index(int(np.argmax(crop)), crop.shape)
    expect = frame.points_to_crop([[340.0, 120.0]])[0]
    assert abs(peak[1] - expect[0]) <= 1 and abs(peak[0] - expect[1]) <= 1
    # +x of the crop is the image direction 30 deg: a point 10 px along it lands 10 * scale px right of centre
    p = np.array([330 + 10 * math.cos(math.radians(30)), 110 + 10 * math.sin(math.radians(30))])
    assert frame.points_to_crop([p])[0] == pytest.approx((31.5 + 10 * 64 / 80, 31.5))


def test_target_frame_is_centred_on_the_box_and_sized_by_its_longest_side():
    f = target_frame([100, 50, 180, 70], size=96, margin=1.25, pad=16, min_side=48)
    assert (f.cx, f.cy, f.side) == (139.5, 59.5, 1.25 * 80 + 16)
    assert target_frame([10, 10, 12, 12], 96, 1.25, 16, 48).side == 48


@pytest.mark.parametrize("angle_sign", [1, -1])
def test_rectangles_drawn_into_maps_decode_back_within_a_pixel_and_a_degree(angle_sign):
    size, scale = 96, 48.0
    truth = np.array([[30.0, 40.0, 24.0, 12.0, 25.0], [70.0, 60.0, 16.0, 8.0, -70.0]])
    q, c, s, w = draw_grasp_maps(truth, size, scale)
    assert q.max() == 1.0 and w.max() == pytest.approx(24.0 / scale)
    if angle_sign == -1:  # weights whose angles take y up store sin(-2t)
        s = -s
    rects, scores = decode_maps(q, c, s, w, scale, angle_sign=angle_sign, k=2, jaw_ratio=0.5, min_distance=12)
    assert len(rects) == 2 and (scores > 0.5).all()
    got = rects[np.argsort(rects[:, 0])]
    np.testing.assert_allclose(got[:, :2], truth[:, :2], atol=1.0)
    np.testing.assert_allclose(got[:, 2], truth[:, 2], atol=1e-5)
    np.testing.assert_allclose(got[:, 3], 0.5 * truth[:, 2], atol=1e-5)
    d = np.abs((got[:, 4] - truth[:, 4] + 90) % 180 - 90)
    assert (d < 1.0).all()


def test_decoder_suppresses_neighbours_so_a_long_band_gives_spaced_grasps():
    q = np.zeros((20, 40), np.float32)
    q[10, 5:35] = np.linspace(0.5, 1.0, 30)  # rising along x: best at x = 34
    zeros = np.zeros_like(q)
    rects, scores = decode_maps(q, zeros + 1, zeros, zeros + 0.2, 10.0, k=4, min_distance=5, sigma_q=0)
    assert rects[:, 0].tolist() == [34, 28, 22, 16] and (rects[:, 1] == 10).all()
    assert np.all(np.diff(scores) < 0)


def test_decoder_keeps_to_the_mask_and_always_answers_on_a_non_empty_one():
    q = np.zeros((32, 32), np.float32)
    q[5, 5] = 1.0
    zeros = np.zeros_like(q)
    mask = np.zeros((32, 32), bool)
    mask[20:24, 20:24] = True
    rects, _ = decode_maps(q, zeros + 1, zeros, zeros + 0.5, 10.0, mask=mask, sigma_q=0)
    assert len(rects) == 1 and 20 <= rects[0, 0] < 24 and 20 <= rects[0, 1] < 24
    assert rects[0, 2] == pytest.approx(5.0) and rects[0, 4] == pytest.approx(0.0)
    assert decode_maps(q, zeros, zeros, zeros, 1.0, mask=np.zeros_like(mask))[0].shape == (0, 5)


@pytest.mark.parametrize("spec, side", [(NetSpec(), 96), (CORNELL_RGBD_CH16, 224),
                                        (NetSpec(arch="ggcnn", inputs=("depth",), input_size=300), 300)])
def test_models_give_four_maps_of_the_input_size(spec, side):
    torch.manual_seed(0)
    net = spec.build().eval()
    with torch.no_grad():
        out = net(torch.randn(2, spec.in_channels, side, side))
    assert len(out) == 4 and all(o.shape == (2, 1, side, side) for o in out)


def test_net_input_preprocessing_is_as_documented():
    spec = NetSpec(inputs=("depth", "rgb", "mask"), input_size=8)
    rgb = np.full((8, 8, 3), 51, np.uint8)
    rgb[0, 0] = 255
    depth = np.full((8, 8), 0.7, np.float32)
    depth[1, 1] = 0.0  # missing: replaced by the median
    depth[2, 2] = 3.0  # far: clipped after the mean is taken off
    mask = np.zeros((8, 8), bool)
    mask[3, 3] = True
    x = net_input(spec, rgb, depth, mask)
    assert x.shape == (5, 8, 8) and x.dtype == np.float32
    d = np.where(depth == 0, 0.7, depth)
    np.testing.assert_allclose(x[0], np.clip(d - d.mean(), -1, 1), atol=1e-6)
    r = rgb / 255.0
    np.testing.assert_allclose(x[1:4], (r - r.mean()).transpose(2, 0, 1), atol=1e-6)
    assert x[4].sum() == 1 and x[4, 3, 3] == 1
    with pytest.raises(ValueError, match="depth"):
        net_input(spec, rgb, None, mask)


class _OracleNet(torch.nn.Module):
    """Returns maps that encode one known grasp (in input pixels), whatever the input."""

    def __init__(self, rect, size, scale):
        super().__init__()
        self.maps = torch.from_numpy(np.stack(draw_grasp_maps(np.array([rect]), size, scale)))[:, None, None]

    def forward(self, x):
        m = self.maps.expand(-1, x.shape[0], -1, -1, -1)
        return m[0], m[1], m[2], m[3]


def test_predictor_maps_the_nets_grasp_back_to_the_image_exactly_once():
    spec = NetSpec(input_size=64, width_scale=32.0)
    image = np.zeros((240, 320, 3), np.uint8)  # non-square, non-416
    target = np.zeros((240, 320), bool)
    target[100:140, 150:230] = True
    bbox = (150, 100, 230, 140)
    frame = frame_for(spec, bbox)
    truth_img = np.array([190.0, 120.0, 30.0, 15.0, 60.0])
    truth_crop = frame.to_crop(truth_img[None])[0]
    net = _OracleNet(truth_crop, spec.input_size, spec.width_scale)
    pred = NetPredictor(net, spec, JawRule(0.5, 4.0, 40.0))
    [(rects, scores)] = pred.predict(image, None, [Target(target, bbox)], k=1)
    assert rects.shape == (1, 5)
    px = frame.side / spec.input_size  # one input pixel in image pixels
    assert np.hypot(*(rects[0, :2] - truth_img[:2])) <= 1.5 * px
    assert rects[0, 2] == pytest.approx(30.0, rel=1e-5) and rects[0, 3] == pytest.approx(15.0, rel=1e-5)
    assert abs((rects[0, 4] - 60.0 + 90) % 180 - 90) < 1e-3


def test_a_tiny_target_keeps_a_pixel_in_the_crop():
    spec = NetSpec(input_size=32)
    target = np.zeros((416, 416), bool)
    target[200, 200] = True
    frame = CropFrame(200.0, 200.0, 400.0, 32, 10.0)
    _, m = crop_input(spec, frame, np.zeros((416, 416, 3), np.uint8), None, Target(target, (199, 199, 201, 201)))
    assert m.sum() >= 1


def test_part_map_marks_each_part_by_its_graspability_rank():
    from graspnet.netspec import part_map

    a = np.zeros((4, 6), bool)
    a[:, :2] = True
    b = np.zeros((4, 6), bool)
    b[:, 2:5] = True
    m = part_map([(1, b), (0, a)], (4, 6))
    assert (m[:, :2] == 1.0).all() and (m[:, 2:5] == 0.5).all() and (m[:, 5] == 0.0).all()
    spec = NetSpec(inputs=("rgb", "mask", "parts"), input_size=8)
    with pytest.raises(ValueError, match="part map"):
        crop_input(spec, CropFrame(3, 2, 8, 8), np.zeros((4, 6, 3), np.uint8), None, Target(a, (0, 0, 6, 4)))
    x, _ = crop_input(spec, CropFrame(3, 2, 8, 8), np.zeros((4, 6, 3), np.uint8), None,
                      Target(a, (0, 0, 6, 4), [(0, a), (1, b)]))
    assert x.shape == (5, 8, 8) and set(np.unique(x[4])) <= {0.0, 0.5, 1.0} and (x[4] == 0.5).any()


def test_every_registered_architecture_builds_from_its_own_file():
    from graspnet.build import ARCHS

    assert list(ARCHS) == ["grconvnet3", "ggcnn"]
    for arch, entry in ARCHS.items():
        assert entry.module.startswith("graspnet.modeling.")
        net = NetSpec(arch=arch, inputs=("depth",), input_size=96).build()
        assert type(net).__module__ == entry.module
    with pytest.raises(ValueError, match=r"unknown grasp-net architecture 'resnet' \(grconvnet3, ggcnn\)"):
        NetSpec(arch="resnet")
