"""GG-CNN (Morrison et al.), the original small generative grasping network, in torch.

Same four output maps as GR-ConvNet (:mod:`graspnet.modeling.grconvnet`): quality, cos(2t), sin(2t) and
width / width scale, each the size of the input. Three strided convs (9x9/3, 5x5/2, 3x3/2 with 32, 16,
8 filters), three transposed convs back up (3x3/2, 5x5/2, 9x9/3 with 8, 16, 32 filters), ReLU after each,
and one 2x2 conv per map. The published net takes a 300x300 depth image (1 channel); sides of the form
12k give an output of the input's size. Attribute names follow the public release, so its state dicts
load unchanged. Input channels and their preprocessing: :func:`graspnet.netspec.net_input`.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import nn

FILTERS = (32, 16, 8, 8, 16, 32)
KERNELS = (9, 5, 3, 3, 5, 9)
STRIDES = (3, 2, 2, 2, 2, 3)


class GGCNN(nn.Module):
    """``forward(x)``: (B, input_channels, N, N) float32 -> ``(q, cos, sin, width)``, each (B, 1, N, N)."""

    def __init__(self, input_channels: int = 1):
        super().__init__()
        f, k, s = FILTERS, KERNELS, STRIDES
        self.conv1 = nn.Conv2d(input_channels, f[0], k[0], stride=s[0], padding=3)
        self.conv2 = nn.Conv2d(f[0], f[1], k[1], stride=s[1], padding=2)
        self.conv3 = nn.Conv2d(f[1], f[2], k[2], stride=s[2], padding=1)
        self.convt1 = nn.ConvTranspose2d(f[2], f[3], k[3], stride=s[3], padding=1, output_padding=1)
        self.convt2 = nn.ConvTranspose2d(f[3], f[4], k[4], stride=s[4], padding=2, output_padding=1)
        self.convt3 = nn.ConvTranspose2d(f[4], f[5], k[5], stride=s[5], padding=3, output_padding=1)
        self.pos_output = nn.Conv2d(f[5], 1, kernel_size=2)
        self.cos_output = nn.Conv2d(f[5], 1, kernel_size=2)
        self.sin_output = nn.Conv2d(f[5], 1, kernel_size=2)
        self.width_output = nn.Conv2d(f[5], 1, kernel_size=2)
        for m in self.modules():
            if isinstance(m, (nn.Conv2d, nn.ConvTranspose2d)):
                nn.init.xavier_uniform_(m.weight, gain=1)

    def forward(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
        x = F.relu(self.conv1(x))
        x = F.relu(self.conv2(x))
        x = F.relu(self.conv3(x))
        x = F.relu(self.convt1(x))
        x = F.relu(self.convt2(x))
        x = F.relu(self.convt3(x))
        return self.pos_output(x), self.cos_output(x), self.sin_output(x), self.width_output(x)


def from_spec(spec) -> GGCNN:
    """A freshly initialised ``ggcnn`` net of a :class:`~graspnet.netspec.NetSpec`."""
    return GGCNN(spec.in_channels)
