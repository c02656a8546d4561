"""GR-ConvNet (Kumra et al., the ``grconvnet3`` topology) in torch.

A generative grasp network: an image in, four maps of the same size out, one value per pixel:

- ``q``: grasp quality in [0, 1] (a sigmoid is not applied; the net is trained to regress 0/1);
- ``cos`` and ``sin``: cos(2t) and sin(2t) of the grasp angle t at that pixel (the doubled angle makes
  t and t + 180 degrees the same grasp);
- ``width``: the opening width w at that pixel divided by the model's width scale.

:func:`graspnet.decode.decode_maps` turns the maps into rectangles; the width scale and the angle
convention of a set of weights travel with them (:class:`graspnet.netspec.NetSpec`).

Topology (``channel_size`` = c): conv 9x9 (in -> c), conv 4x4/2 (c -> 2c), conv 4x4/2 (2c -> 4c), five
residual blocks of two 3x3 convs at 4c, transposed conv 4x4/2 (4c -> 2c), transposed conv 4x4/2 (2c -> c),
transposed conv 9x9 (c -> c), then one 2x2 conv per output map, each behind an optional dropout. Every
conv but the last is followed by batch norm and ReLU. For an input side N divisible by 4 the outputs are
N x N. Module and attribute names are those of the public release, so its state dicts load unchanged.

``forward`` runs conv6 and the four heads as one composed convolution (:func:`tail_kernel`: nothing
non-linear lies between them), in training too, where backpropagation goes through the composition: the
same function and gradients as the layers (``forward_layers``) in exact arithmetic, at about a third of
their multiply-adds, which makes a training step of the project's net about 1.2x faster on CPU
(``bench/bench_grasp_nets.py --forms-only``). A net with dropout runs the layers while training.

Input channels, in this order (``inputs`` of :class:`graspnet.netspec.NetSpec`): depth (1), RGB (3),
target mask (1), each present or not. The preprocessing of each is :func:`graspnet.netspec.net_input`.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import nn


class ResidualBlock(nn.Module):
    """Two 3x3 convs with batch norm; the input is added to the output (no ReLU after the sum)."""

    def __init__(self, in_channels: int, out_channels: int, kernel_size: int = 3):
        super().__init__()
        self.conv1 = nn.Conv2d(in_channels, out_channels, kernel_size, padding=1)
        self.bn1 = nn.BatchNorm2d(in_channels)
        self.conv2 = nn.Conv2d(out_channels, out_channels, kernel_size, padding=1)
        self.bn2 = nn.BatchNorm2d(in_channels)

    def forward(self, x_in: torch.Tensor) -> torch.Tensor:
        x = F.relu(self.bn1(self.conv1(x_in)))
        x = self.bn2(self.conv2(x))
        return x + x_in


class GenerativeResnet(nn.Module):
    """GR-ConvNet. ``forward(x)`` takes (B, input_channels, N, N) float32 and returns the tuple of maps
    ``(q, cos, sin, width)``, each (B, 1, N, N)."""

    def __init__(self, input_channels: int = 4, output_channels: int = 1, channel_size: int = 32,
                 dropout: bool = False, prob: float = 0.0):
        super().__init__()
        c = channel_size
        self.conv1 = nn.Conv2d(input_channels, c, kernel_size=9, stride=1, padding=4)
        self.bn1 = nn.BatchNorm2d(c)
        self.conv2 = nn.Conv2d(c, c * 2, kernel_size=4, stride=2, padding=1)
        self.bn2 = nn.BatchNorm2d(c * 2)
        self.conv3 = nn.Conv2d(c * 2, c * 4, kernel_size=4, stride=2, padding=1)
        self.bn3 = nn.BatchNorm2d(c * 4)
        self.res1 = ResidualBlock(c * 4, c * 4)
        self.res2 = ResidualBlock(c * 4, c * 4)
        self.res3 = ResidualBlock(c * 4, c * 4)
        self.res4 = ResidualBlock(c * 4, c * 4)
        self.res5 = ResidualBlock(c * 4, c * 4)
        self.conv4 = nn.ConvTranspose2d(c * 4, c * 2, kernel_size=4, stride=2, padding=1, output_padding=1)
        self.bn4 = nn.BatchNorm2d(c * 2)
        self.conv5 = nn.ConvTranspose2d(c * 2, c, kernel_size=4, stride=2, padding=2, output_padding=1)
        self.bn5 = nn.BatchNorm2d(c)
        self.conv6 = nn.ConvTranspose2d(c, c, kernel_size=9, stride=1, padding=4)
        self.pos_output = nn.Conv2d(c, output_channels, kernel_size=2)
        self.cos_output = nn.Conv2d(c, output_channels, kernel_size=2)
        self.sin_output = nn.Conv2d(c, output_channels, kernel_size=2)
        self.width_output = nn.Conv2d(c, output_channels, kernel_size=2)
        self.dropout = dropout
        self.dropout_pos = nn.Dropout(p=prob)
        self.dropout_cos = nn.Dropout(p=prob)
        self.dropout_sin = nn.Dropout(p=prob)
        self.dropout_wid = nn.Dropout(p=prob)
        for m in self.modules():
            if isinstance(m, (nn.Conv2d, nn.ConvTranspose2d)):
                nn.init.xavier_uniform_(m.weight, gain=1)

    def forward(self, x_in: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
        x = self.trunk(x_in)
        if self.dropout and self.training:  # a dropout sits between conv6 and the heads
            return self._heads(self.conv6(x))
        # conv6 and the heads are linear: one composed convolution, about a third of their multiply-adds
        # and the same function and gradients (tail_kernel); the layers' own path is forward_layers.
        heads = self._head_convs()
        _tail_check(self.conv6)
        kernel, bias, pad = tail_kernel(self.conv6.weight, self.conv6.bias, self.conv6.padding[0],
                                        torch.cat([h.weight for h in heads]), torch.cat([h.bias for h in heads]))
        y = F.conv2d(x, kernel, bias, padding=pad)
        return y[:, 0:1], y[:, 1:2], y[:, 2:3], y[:, 3:4]

    def forward_layers(self, x_in: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
        """The topology layer by layer, as the release runs it (the reference :meth:`forward` equals)."""
        return self._heads(self.conv6(self.trunk(x_in)))

    def trunk(self, x_in: torch.Tensor) -> torch.Tensor:
        """Everything before ``conv6``: (B, C, N, N) -> (B, c, N + 1, N + 1)."""
        x = F.relu(self.bn1(self.conv1(x_in)))
        x = F.relu(self.bn2(self.conv2(x)))
        x = F.relu(self.bn3(self.conv3(x)))
        x = self.res5(self.res4(self.res3(self.res2(self.res1(x)))))
        x = F.relu(self.bn4(self.conv4(x)))
        return F.relu(self.bn5(self.conv5(x)))

    def _head_convs(self) -> tuple[nn.Conv2d, nn.Conv2d, nn.Conv2d, nn.Conv2d]:
        return self.pos_output, self.cos_output, self.sin_output, self.width_output

    def inference(self) -> InferenceForm:
        """This net's :class:`InferenceForm` (faster on CPU; its last layers on a window of the output)."""
        return InferenceForm(self)

    def _heads(self, x: torch.Tensor):
        if self.dropout:
            return (self.pos_output(self.dropout_pos(x)), self.cos_output(self.dropout_cos(x)),
                    self.sin_output(self.dropout_sin(x)), self.width_output(self.dropout_wid(x)))
        return self.pos_output(x), self.cos_output(x), self.sin_output(x), self.width_output(x)


def tail_kernel(w6: torch.Tensor, b6: torch.Tensor, padding: int, hw: torch.Tensor,
                hb: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, int]:
    """A stride-1 transposed conv (weight ``w6`` (c, c, k, k), bias ``b6``, ``padding``) followed by 2x2
    heads (weights stacked as ``hw`` (maps, c, hk, hk), biases ``hb``) as one convolution: (kernel (maps,
    c, k + hk - 1, k + hk - 1), bias, zero padding). Differentiable (training backpropagates through it)
    and in the tensors' dtype (the inference form composes in float64).

    A stride-1 transposed conv is the convolution with the kernel flipped and in and out swapped, padded by
    ``k - 1 - padding``; a head's tap (dy, dx) reads that output shifted by (dy, dx), so the composed
    kernel is the sum over taps of the head's channel mix of the flipped kernel, shifted. Every output of
    the transposed conv that a head reads exists, so its bias enters once per tap."""
    k, hk = w6.shape[-1], hw.shape[-1]
    w = w6.transpose(0, 1).flip(2, 3)  # (c out, c in, k, k) as a convolution
    kernel = sum(F.pad(torch.einsum("oc,cikl->oikl", hw[:, :, dy, dx], w), (dx, hk - 1 - dx, dy, hk - 1 - dy))
                 for dy in range(hk) for dx in range(hk))
    return kernel, hb + hw.sum((2, 3)) @ b6, k - 1 - padding


def _tail_check(conv6: nn.ConvTranspose2d) -> None:
    if conv6.stride != (1, 1) or conv6.output_padding != (0, 0) or len(set(conv6.kernel_size)) != 1 \
            or len(set(conv6.padding)) != 1:
        raise ValueError("the composed heads need a square stride-1 conv6 without output padding")


def _fold(weight: torch.Tensor, bias: torch.Tensor | None, bn: nn.BatchNorm2d, out_dim: int = 0):
    """A conv's float64 weight and bias with the eval-mode batch norm after it folded in (``out_dim``: the
    weight's output-channel axis, 1 for a transposed conv)."""
    scale = bn.weight.double() / torch.sqrt(bn.running_var.double() + bn.eps)
    shape = [1] * weight.dim()
    shape[out_dim] = -1
    b = bias.double() if bias is not None else torch.zeros_like(scale)
    return weight.double() * scale.view(shape), (b - bn.running_mean.double()) * scale + bn.bias.double()


def subpixel_weights(weight: torch.Tensor, bias: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """A 4x4 stride-2 transposed conv (weight (in, out, 4, 4)) as a 2x2 convolution to 4 x out channels
    followed by a pixel shuffle. Output pixel ``o`` with ``o + padding = 2a + r`` takes input ``a`` with
    tap ``r`` and input ``a - 1`` with tap ``r + 2``; phase ``(ry, rx)`` is channel ``4 co + 2 ry + rx``."""
    cin, cout = weight.shape[:2]
    k = torch.empty(cout, 2, 2, cin, 2, 2, dtype=weight.dtype)
    for ry in range(2):
        for rx in range(2):
            for ey in range(2):
                for ex in range(2):
                    k[:, ry, rx, :, ey, ex] = weight[:, :, ry + 2 * (1 - ey), rx + 2 * (1 - ex)].T
    return k.reshape(4 * cout, cin, 2, 2), bias.repeat_interleave(4)


class InferenceForm:
    """GR-ConvNet for inference (eval mode), rewritten for speed on CPU, and able to compute its output
    on a window of pixels only. The same function as :meth:`GenerativeResnet.forward` in exact
    arithmetic; in float32 the maps differ by rounding (measured: about 1e-5 on maps of magnitude 4).

    - Every batch norm is folded into the conv before it (in float64, cast once).
    - The two 4x4 stride-2 transposed convs are 2x2 convolutions to four phases and a pixel shuffle
      (oneDNN runs them at about a quarter of the speed of a convolution of the same work).
    - After ``conv5`` the net is linear: ``conv6`` (a stride-1 9x9 transposed conv, i.e. the convolution
      with the flipped kernel) and the four 2x2 heads compose into one 10x10 convolution from ``c``
      channels to the four maps, about a third of the multiply-adds of the two (16 x 4 x 100 against
      16 x 16 x 81 + 16 x 4 x 4 a pixel at c = 16). :meth:`maps` computes it on a window of output pixels
      from the features 10 pixels around it (zeros beyond the map, as the padding gives), so a target
      that covers a third of its crop pays a third of this step. The bits of a pixel do not depend on
      the window (``tests/graspnet/test_inference.py`` checks windows against the whole map).

    The weights are read once, channels-last; build it again after they change (training).
    """

    def __init__(self, net: GenerativeResnet):
        with torch.no_grad():
            def cast(w, b):
                return w.float().contiguous(memory_format=torch.channels_last), b.float()

            self.stem = [cast(*_fold(m.weight, m.bias, bn)) for m, bn in
                         ((net.conv1, net.bn1), (net.conv2, net.bn2), (net.conv3, net.bn3))]
            self.stem_args = [(net.conv1.stride, net.conv1.padding), (net.conv2.stride, net.conv2.padding),
                              (net.conv3.stride, net.conv3.padding)]
            self.res = [tuple(cast(*_fold(conv.weight, conv.bias, bn)) for conv, bn in ((r.conv1, r.bn1), (r.conv2, r.bn2)))
                        for r in (net.res1, net.res2, net.res3, net.res4, net.res5)]
            self.up = []
            for m, bn in ((net.conv4, net.bn4), (net.conv5, net.bn5)):
                if m.kernel_size != (4, 4) or m.stride != (2, 2) or m.output_padding[0] > m.padding[0]:
                    raise ValueError("InferenceForm needs 4x4 stride-2 transposed convs for conv4 and conv5")
                w, b = _fold(m.weight, m.bias, bn, out_dim=1)
                self.up.append((*cast(*subpixel_weights(w, b)), m.padding[0], m.output_padding[0]))
            conv6, heads = net.conv6, net._head_convs()
            _tail_check(conv6)
            kernel, bias, self.pad = tail_kernel(
                conv6.weight.double(), conv6.bias.double(), conv6.padding[0],
                torch.cat([h.weight.double() for h in heads]), torch.cat([h.bias.double() for h in heads]))
            # Two neighbouring columns as one: output channel 2 m + d is map m at column 2 j + d, a conv
            # with stride 2 along x (oneDNN computes output channels in blocks of 8: 4 maps would waste half).
            o, c, kh, kw = kernel.shape
            pair = torch.zeros(2 * o, c, kh, kw + 1, dtype=torch.float64)
            for d in range(2):
                pair[d::2, :, :, d:d + kw] = kernel
            self.kernel, self.bias = cast(pair, bias.repeat_interleave(2))
        self.reach = kernel.shape[-1]  # features needed from an output pixel's row and column on

    def features(self, x: torch.Tensor) -> torch.Tensor:
        """(B, C, N, N) input -> (B, c, N + 1, N + 1): everything before ``conv6``."""
        for (w, b), (stride, padding) in zip(self.stem, self.stem_args):
            x = F.conv2d(x, w, b, stride, padding).relu_()
        for (w1, b1), (w2, b2) in self.res:
            x = F.conv2d(F.conv2d(x, w1, b1, 1, 1).relu_(), w2, b2, 1, 1) + x
        for w, b, p, op in self.up:
            n = 2 * x.shape[-1] - 2 * p + 2 + op  # the transposed conv's output side
            x = F.pixel_shuffle(F.conv2d(x, w, b, 1, 1), 2)[..., p:p + n, p:p + n].relu_()
        return x

    def maps(self, features: torch.Tensor, rows: tuple[int, int], cols: tuple[int, int]) -> torch.Tensor:
        """(B, 4, r1 - r0, c1 - c0): q, cos, sin and width on output rows ``r0:r1`` and columns ``c0:c1``.

        Columns are computed in pairs from an even column (the window is widened by one where needed
        and cut back), so a pixel's bits depend on its place in the map only, not on the window."""
        (r0, r1), (c0, c1) = rows, cols
        a0 = c0 - c0 % 2
        a1 = c1 + (c1 - a0) % 2
        n = features.shape[-1]
        y0, y1 = r0 - self.pad, r1 - 1 - self.pad + self.reach
        x0, x1 = a0 - self.pad, a1 - 1 - self.pad + self.reach
        x = features[..., max(0, y0):min(n, y1), max(0, x0):min(n, x1)]
        x = F.pad(x, (max(0, -x0), max(0, x1 - n), max(0, -y0), max(0, y1 - n)))
        y = F.conv2d(x, self.kernel, self.bias, stride=(1, 2))  # (B, 8, h, (a1 - a0) / 2)
        b, _, h, w = y.shape
        y = y.view(b, 4, 2, h, w).permute(0, 1, 3, 4, 2).reshape(b, 4, h, 2 * w)
        return y[..., c0 - a0:c1 - a0]


def from_spec(spec) -> GenerativeResnet:
    """A freshly initialised ``grconvnet3`` net of a :class:`~graspnet.netspec.NetSpec`."""
    return GenerativeResnet(spec.in_channels, 1, spec.channel_size, spec.dropout, spec.prob)
