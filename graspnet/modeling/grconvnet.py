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
        x = F.relu(self.bn1(self.conv1(x_in)))
        x = F.relu(self.bn2(self.conv2(x)))
        x = F.relu(self.bn3(self.conv3(x)))
        x = self.res5(self.res4(self.res3(self.res2(self.res1(x)))))
        x = F.relu(self.bn4(self.conv4(x)))
        x = F.relu(self.bn5(self.conv5(x)))
        x = self.conv6(x)
        if self.dropout:
            return (self.pos_output(self.dropout_pos(x)), self.cos_output(self.dropout_cos(x)),
                    self.sin_output(self.dropout_sin(x)), self.width_output(self.dropout_wid(x)))
        return self.pos_output(x), self.cos_output(x), self.sin_output(x), self.width_output(x)


def from_spec(spec) -> GenerativeResnet:
    """A freshly initialised ``grconvnet3`` net of a :class:`~graspnet.netspec.NetSpec`."""
    return GenerativeResnet(spec.in_channels, 1, spec.channel_size, spec.dropout, spec.prob)
