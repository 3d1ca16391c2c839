"""The keypoint network: an image in, one belief map per keypoint out (DOPE's idea, small).

DOPE (Tremblay et al., CoRL 2018) regresses belief maps of a cuboid's corners with a VGG
trunk and six refinement stages. The board fills a known part of a wrist camera's view, so a
small encoder-decoder does here: three stride-2 stages (16, 32, 64 channels) and a dilated
context block at 1/8 of the input, then two upsampling stages with skip connections back to
1/2 of the input, where a 1x1 convolution gives the K belief maps. For a 160 x 120 input the
maps are 80 x 60 (one cell = 8 px of a 640 x 480 frame); a keypoint is the peak's weighted
centroid, to a fraction of a cell. About 0.15 M parameters: it trains on two CPU cores in
minutes and runs in a few ms.
"""

from __future__ import annotations

import torch
from torch import nn


def _block(c_in: int, c_out: int, stride: int = 1, dilation: int = 1) -> nn.Sequential:
    return nn.Sequential(
        nn.Conv2d(c_in, c_out, 3, stride, padding=dilation, dilation=dilation, bias=False),
        nn.BatchNorm2d(c_out),
        nn.ReLU(inplace=True),
    )


class KeypointNet(nn.Module):
    """Belief maps (N, K, H/2, W/2) in [0, 1] of an image batch (N, 3, H, W) in [0, 1].

    H and W must be multiples of 8.
    """

    def __init__(self, keypoints: int) -> None:
        super().__init__()
        self.down1 = _block(3, 16, 2)  # 1/2
        self.down2 = nn.Sequential(_block(16, 32, 2), _block(32, 32))  # 1/4
        self.down3 = nn.Sequential(_block(32, 64, 2), _block(64, 64))  # 1/8
        self.context = nn.Sequential(_block(64, 64, dilation=2), _block(64, 64, dilation=4))
        self.up2 = nn.Sequential(_block(64 + 32, 32), _block(32, 32))
        self.up1 = _block(32 + 16, 24)
        self.head = nn.Conv2d(24, keypoints, 1)
        # every map starts near 0.1 everywhere (CenterNet's prior): the focal loss's first
        # steps are then not swamped by thousands of cells at 0.5
        nn.init.constant_(self.head.bias, -2.19)
        self.upsample = nn.Upsample(scale_factor=2, mode="bilinear", align_corners=False)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        d1 = self.down1(x)
        d2 = self.down2(d1)
        d3 = self.context(self.down3(d2))
        u2 = self.up2(torch.cat([self.upsample(d3), d2], dim=1))
        u1 = self.up1(torch.cat([self.upsample(u2), d1], dim=1))
        return torch.sigmoid(self.head(u1))
