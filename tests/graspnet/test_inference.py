"""The grasp net's inference form (folded batch norms, sub-pixel upsampling, one composed last layer on a
window of the output) and the decoding of a window: the same grasps as the whole maps of the net."""

from __future__ import annotations

import numpy as np
import pytest
import torch
import torch.nn.functional as F
from scipy import ndimage

from graspnet.decode import decode_maps, decode_margin, mask_window, weighted_averages
from graspnet.modeling.grconvnet import subpixel_weights, tail_kernel
from graspnet.netspec import NetSpec
from graspnet.predict import NetPredictor, Target, crop_input, frame_for

CL = torch.channels_last


def _net(spec: NetSpec, seed: int = 0):
    """A randomly initialised net with batch-norm statistics and affine terms far from the identity, so a
    wrong fold shows."""
    torch.manual_seed(seed)
    net = spec.build()
    g = torch.Generator().manual_seed(seed + 1)
    for m in net.modules():
        if isinstance(m, torch.nn.BatchNorm2d):
            n = m.num_features
            m.running_mean.copy_(torch.randn(n, generator=g) * 0.3)
            m.running_var.copy_(torch.rand(n, generator=g) * 2 + 0.2)
            m.weight.data.copy_(torch.rand(n, generator=g) + 0.5)
            m.bias.data.copy_(torch.randn(n, generator=g) * 0.2)
    return net.eval()


@pytest.mark.parametrize("spec", [NetSpec(inputs=("rgb", "mask", "parts"), input_size=64, channel_size=8),
                                  NetSpec(inputs=("depth", "rgb"), input_size=32, channel_size=16, dropout=True,
                                          prob=0.1)])
def test_inference_form_computes_the_nets_own_function(spec):
    net = _net(spec)
    x = torch.randn(3, spec.in_channels, spec.input_size, spec.input_size)
    with torch.inference_mode():
        ref = torch.cat(net.forward_layers(x), 1)
        form = net.inference()
        n = spec.input_size
        got = form.maps(form.features(x.contiguous(memory_format=CL)), (0, n), (0, n))
    assert got.shape == ref.shape
    # float32 rounding of a different order of the same sums, on maps of this size
    np.testing.assert_allclose(got.numpy(), ref.numpy(), atol=2e-5 * float(ref.abs().max()), rtol=0)


@pytest.mark.parametrize("padding, output_padding", [(1, 1), (2, 1), (1, 0), (0, 0)])
def test_a_stride_2_transposed_conv_is_a_2x2_conv_and_a_pixel_shuffle(padding, output_padding):
    torch.manual_seed(padding * 10 + output_padding)
    up = torch.nn.ConvTranspose2d(6, 5, 4, stride=2, padding=padding, output_padding=output_padding).double()
    x = torch.randn(2, 6, 7, 9, dtype=torch.float64)
    ref = up(x)
    w, b = subpixel_weights(up.weight.detach(), up.bias.detach())
    full = F.pixel_shuffle(F.conv2d(x, w, b, padding=1), 2)
    got = full[..., padding:padding + ref.shape[-2], padding:padding + ref.shape[-1]]
    assert got.shape == ref.shape
    np.testing.assert_allclose(got.detach().numpy(), ref.detach().numpy(), atol=1e-12)


def test_a_1x1_transposed_conv_and_a_2x2_head_compose_to_the_scaled_head():
    # By hand: conv6 multiplies by a and adds b6; the head sums h * (a x + b6) over its taps, plus hb.
    a, b6, hb = 3.0, 0.5, -1.0
    h = torch.tensor([[[[1.0, 2.0], [-1.0, 4.0]]]], dtype=torch.float64)
    kernel, bias, pad = tail_kernel(torch.tensor([[[[a]]]], dtype=torch.float64), torch.tensor([b6], dtype=torch.float64),
                                    0, h, torch.tensor([hb], dtype=torch.float64))
    assert torch.equal(kernel, a * h) and pad == 0
    assert float(bias[0]) == hb + b6 * (1.0 + 2.0 - 1.0 + 4.0)


@pytest.mark.parametrize("spec", [NetSpec(inputs=("rgb", "mask", "parts"), input_size=32, channel_size=8),
                                  NetSpec(inputs=("depth", "rgb"), input_size=24, channel_size=4, dropout=True,
                                          prob=0.3)])
def test_training_through_the_composed_heads_has_the_layers_function_and_gradients(spec):
    net = _net(spec, seed=5).double().train()  # batch norm on the batch's statistics, as in training
    x = torch.randn(3, spec.in_channels, spec.input_size, spec.input_size, dtype=torch.float64)
    weights = torch.randn(4, 3, 1, spec.input_size, spec.input_size, dtype=torch.float64)

    def run(forward):
        torch.manual_seed(11)  # the same dropout draws for both
        maps = forward(x)
        loss = sum((w * m).sum() for w, m in zip(weights, maps))
        return maps, torch.autograd.grad(loss, list(net.parameters()))

    (maps, grads), (ref_maps, ref_grads) = run(net.forward), run(net.forward_layers)
    for m, r in zip(maps, ref_maps):
        np.testing.assert_allclose(m.detach().numpy(), r.detach().numpy(), rtol=0, atol=1e-11 * float(r.abs().max()))
    scale = max(float(g.abs().max()) for g in ref_grads)
    for (name, _), g, r in zip(net.named_parameters(), grads, ref_grads):
        np.testing.assert_allclose(g.numpy(), r.numpy(), rtol=0, atol=1e-10 * scale, err_msg=name)
    if spec.dropout:  # with a dropout between conv6 and the heads, eval mode composes them
        net.eval()
        with torch.no_grad():
            for m, r in zip(net(x), net.forward_layers(x)):
                np.testing.assert_allclose(m.numpy(), r.numpy(), rtol=0, atol=1e-11 * float(r.abs().max()))


def test_a_window_of_the_maps_has_the_bits_of_the_whole_map():
    spec = NetSpec(inputs=("rgb", "mask", "parts"), input_size=96)
    net = _net(spec, seed=3)
    form = net.inference()
    rng = np.random.default_rng(0)
    x = torch.randn(2, spec.in_channels, 96, 96).contiguous(memory_format=CL)
    with torch.inference_mode():
        f = form.features(x)
        whole = form.maps(f, (0, 96), (0, 96))
        windows = [((0, 1), (0, 1)), ((95, 96), (95, 96)), ((0, 96), (1, 2)), ((3, 60), (7, 95))]
        for _ in range(60):
            h, w = (int(v) for v in rng.integers(1, 97, 2))
            r0, c0 = int(rng.integers(0, 97 - h)), int(rng.integers(0, 97 - w))
            windows.append(((r0, r0 + h), (c0, c0 + w)))
        for rows, cols in windows:
            got = form.maps(f[1:2], rows, cols)
            assert torch.equal(got, whole[1:2, :, rows[0]:rows[1], cols[0]:cols[1]]), (rows, cols)


def _random_maps(rng, n=64):
    q = ndimage.gaussian_filter(rng.random((n, n)), 1.5).astype(np.float32)
    c, s, w = (rng.standard_normal((3, n, n)) * 0.5).astype(np.float32)
    mask = np.zeros((n, n), bool)
    y, x = rng.integers(0, n, 2)
    h, v = rng.integers(1, 30, 2)
    mask[y:y + h, x:x + v] = rng.random(mask[y:y + h, x:x + v].shape) > 0.3
    return q, c, s, w, mask


def _decode_window(maps, mask, window, **settings):
    (r0, r1), (c0, c1) = window
    rects, scores = decode_maps(*(m[r0:r1, c0:c1] for m in maps), 40.0, mask=mask[r0:r1, c0:c1], **settings)
    rects[:, 0] += c0
    rects[:, 1] += r0
    return rects, scores


@pytest.mark.parametrize("sigma_q, min_distance, average_sigma", [(1.0, 2, 2.0), (0.0, 0, 0.0), (1.5, 3, 0.0),
                                                                    (0.5, 1, 3.0)])
def test_decoding_a_window_gives_the_grasps_of_the_whole_maps(sigma_q, min_distance, average_sigma):
    rng = np.random.default_rng(int(sigma_q * 10 + min_distance))
    settings = dict(sigma_q=sigma_q, min_distance=min_distance, average_sigma=average_sigma, k=5)
    margin = decode_margin(sigma_q, min_distance, average_sigma)
    short = 0
    for _ in range(60):
        q, c, s, w, mask = _random_maps(rng)
        ref = decode_maps(q, c, s, w, 40.0, mask=mask, **settings)
        for step in (1, 8):
            window = mask_window(mask, margin, step)
            if window is None:
                assert len(ref[0]) == 0
                continue
            (r0, r1), (c0, c1) = window
            assert 0 <= r0 < r1 <= 64 and 0 <= c0 < c1 <= 64
            if step == 8:
                assert (r1 - r0) % 8 == 0 or r1 - r0 == 64
            got = _decode_window((q, c, s, w), mask, window, **settings)
            np.testing.assert_array_equal(got[0], ref[0])
            np.testing.assert_array_equal(got[1], ref[1])
        if margin:
            window = mask_window(mask, margin - 1)
            got = _decode_window((q, c, s, w), mask, window, **settings) if window else ref
            short += not (np.array_equal(got[0], ref[0]) and np.array_equal(got[1], ref[1]))
    if average_sigma > 0:  # one pixel less and some averages change: the margin is the one they need
        assert short > 0


def test_point_averages_are_the_gaussian_filters_at_the_points():
    rng = np.random.default_rng(5)
    q = rng.random((40, 50)).astype(np.float32)
    m = rng.standard_normal((40, 50)).astype(np.float32)
    ys, xs = np.array([0, 3, 39, 20, 10]), np.array([0, 49, 25, 1, 48])  # corners and edges included
    ref = (ndimage.gaussian_filter(q.astype(np.float64) * m, 2.0, mode="nearest")
           / ndimage.gaussian_filter(q.astype(np.float64), 2.0, mode="nearest"))
    (got,) = weighted_averages(q, (m,), ys, xs, 2.0)
    np.testing.assert_allclose(got, ref[ys, xs], rtol=0, atol=1e-9)


def test_the_predictor_gives_the_grasps_of_the_nets_whole_maps():
    """The shipped net on a scene of one object with two parts: its inference form (shared crop, windows)
    against decoding the maps of its plain forward pass."""
    from graspnet.weights import load_net
    from stages.grasp import DEFAULT_WEIGHTS, weights_path

    net, spec = load_net(weights_path(DEFAULT_WEIGHTS))
    rng = np.random.default_rng(2)
    image = (rng.random((240, 320, 3)) * 255).astype(np.uint8)
    handle, head = np.zeros((240, 320), bool), np.zeros((240, 320), bool)
    handle[110:126, 60:180] = True
    head[95:140, 180:230] = True
    parts = [(0, handle), (1, head)]
    targets = [Target(handle, (60, 95, 230, 140), parts), Target(head, (60, 95, 230, 140), parts),
               Target(handle | head, (60, 95, 230, 140), parts)]
    fast = NetPredictor(net, spec)
    plain = NetPredictor(net, spec)
    plain.fast = None  # the whole-map path: forward, then decode
    frames, x, masks = fast.inputs(image, None, targets)
    for t, xi, mi in zip(targets, x, masks):  # the shared crop is what each target's own crop would be
        own, own_mask = crop_input(spec, frame_for(spec, t.bbox), image, None, t)
        np.testing.assert_array_equal(xi, own)
        np.testing.assert_array_equal(mi, own_mask)
    got = fast.predict(image, None, targets, k=6)
    ref = plain.predict(image, None, targets, k=6)
    for (gr, gs), (rr, rs) in zip(got, ref):
        assert len(gr) == len(rr) == 6
        np.testing.assert_array_equal(gr[:, :2], rr[:, :2])  # the same pixels, in the same order
        dtheta = np.abs((gr[:, 4] - rr[:, 4] + 90.0) % 180.0 - 90.0)
        assert dtheta.max() < 0.05 and np.abs(gr[:, 2] - rr[:, 2]).max() < 0.01
        np.testing.assert_allclose(gs, rs, atol=1e-5)
