"""The handle heat-map network (Mochurad et al., door-handle-cnn-rgbd, "MobileIsometryDet"):
a MobileNetV2 encoder and an up-sampling decoder with skip connections, giving per pixel the
probability of being the handle centre (channel 0) and the handle's orientation quaternion
x y z w in the camera optical frame (channels 1-4), the `[1, 5, H, W]` layout lintel's
`detect.handle_heatmap` decodes (nodes/detect/handle_heatmap.cpp).

Written here from the MobileNetV2 paper (Sandler et al. 2018: inverted residual blocks with a
linear bottleneck, width multiplier) and the handle paper's description; no code or weights
taken from elsewhere. Departure from MobileNetV2: ReLU, not ReLU6. torch exports ReLU6 as an
opset-12 Clip with min / max as inputs, which OpenCV 4.6's importer rejects ("expected
node_proto.input_size() == 1"); ReLU and nearest up-sampling import, and OpenCV fuses every
ReLU (with its BatchNorm) into the convolution.

Input: 4 planes, RGB scaled to 0..1 and depth min(d, DEPTH_MAX_M) / DEPTH_MAX_M with holes 0
(`to_input`, what detect.handle_heatmap feeds with `input_channels: rgbd`). Output: at stride
`OUTPUT_STRIDE` (4: 112 x 112 for a 448 x 448 input); channel 0 through a sigmoid, channels
1-4 raw (the node normalises the quaternion). `downsample_target` brings a full-resolution
target of learn/handle_data.py to the output's resolution.
"""

from __future__ import annotations

import numpy as np
import torch
from torch import nn
import torch.nn.functional as F

DEPTH_MAX_M = 8.0  # detect.handle_heatmap's depth_max_m
OUTPUT_STRIDE = 4
CONFIGS = {
    # width multiplier, decoder widths (stride 8, stride 4)
    "tiny": (0.25, (24, 16)),
    "small": (0.5, (48, 32)),
    "base": (1.0, (64, 48)),
}


def _channels(c: float, divisor: int = 8) -> int:
    """MobileNetV2's rounding of widths to multiples of 8 (never below 90 % of c)."""
    rounded = max(divisor, int(c + divisor / 2) // divisor * divisor)
    return rounded + divisor if rounded < 0.9 * c else rounded


class ConvBnRelu(nn.Sequential):
    def __init__(self, c_in, c_out, k=3, s=1, groups=1):
        super().__init__(nn.Conv2d(c_in, c_out, k, s, k // 2, groups=groups, bias=False),
                         nn.BatchNorm2d(c_out), nn.ReLU(inplace=True))


class InvertedResidual(nn.Module):
    """1x1 expansion (factor t), 3x3 depthwise (stride s), 1x1 linear projection; a residual
    connection when the shape is kept."""

    def __init__(self, c_in, c_out, s, t):
        super().__init__()
        hidden = c_in * t
        layers = [ConvBnRelu(c_in, hidden, 1)] if t != 1 else []
        layers += [ConvBnRelu(hidden, hidden, 3, s, groups=hidden),
                   nn.Conv2d(hidden, c_out, 1, bias=False), nn.BatchNorm2d(c_out)]
        self.block = nn.Sequential(*layers)
        self.residual = s == 1 and c_in == c_out

    def forward(self, x):
        y = self.block(x)
        return x + y if self.residual else y


class SeparableBlock(nn.Sequential):
    """Decoder block: 3x3 depthwise then 1x1 pointwise, both BN + ReLU."""

    def __init__(self, c_in, c_out):
        super().__init__(ConvBnRelu(c_in, c_in, 3, groups=c_in), ConvBnRelu(c_in, c_out, 1))


class HandleNet(nn.Module):
    # MobileNetV2's table (t, c, n, s) up to stride 16, where the handle paper's encoder ends
    # (448 -> 28); the 160- and 320-wide stride-32 stages are left out.
    STAGES = [(1, 16, 1, 1), (6, 24, 2, 2), (6, 32, 3, 2), (6, 64, 4, 2), (6, 96, 3, 1)]

    def __init__(self, width: float = 0.5, decoder=(48, 32), in_channels: int = 4):
        super().__init__()
        self.in_channels = in_channels
        c = _channels(32 * width)
        self.stem = ConvBnRelu(in_channels, c, 3, 2)  # stride 2
        stages, widths = [], []
        for t, c_out, n, s in self.STAGES:
            c_out = _channels(c_out * width)
            blocks = [InvertedResidual(c if i == 0 else c_out, c_out, s if i == 0 else 1, t)
                      for i in range(n)]
            stages.append(nn.Sequential(*blocks))
            widths.append(c_out)
            c = c_out
        # stage outputs: 0 stride 2, 1 stride 4, 2 stride 8, 3 and 4 stride 16
        self.stages = nn.ModuleList(stages)
        d8, d4 = decoder
        self.up8 = SeparableBlock(widths[4] + widths[2], d8)
        self.up4 = SeparableBlock(d8 + widths[1], d4)
        self.refine = SeparableBlock(d4, d4)
        self.head = nn.Conv2d(d4, 5, 1)
        nn.init.zeros_(self.head.weight)
        with torch.no_grad():  # start near "no handle anywhere", quaternion (0, 0, 0, 1)
            self.head.bias.copy_(torch.tensor([-4.0, 0, 0, 0, 1.0]))

    def forward(self, x):
        x = self.stem(x)
        skips = []
        for stage in self.stages:
            x = stage(x)
            skips.append(x)
        y = F.interpolate(skips[4], scale_factor=2.0, mode="nearest")
        y = self.up8(torch.cat([y, skips[2]], 1))
        y = F.interpolate(y, scale_factor=2.0, mode="nearest")
        y = self.refine(self.up4(torch.cat([y, skips[1]], 1)))
        out = self.head(y)
        return torch.cat([torch.sigmoid(out[:, :1]), out[:, 1:]], 1)


def build(config: str = "small", in_channels: int = 4) -> HandleNet:
    if config not in CONFIGS:
        raise ValueError(f"unknown handle network config {config!r} (one of {sorted(CONFIGS)})")
    width, decoder = CONFIGS[config]
    return HandleNet(width, decoder, in_channels)


def to_input(color_bgr: np.ndarray, depth_m: np.ndarray | None, in_channels: int = 4) -> np.ndarray:
    """One sample as the network's C x H x W float32 input, exactly as detect.handle_heatmap
    builds it: RGB / 255 (the node's swap_rb), then for 4 channels the depth plane."""
    rgb = color_bgr[:, :, ::-1].astype(np.float32).transpose(2, 0, 1) / 255.0
    if in_channels == 3:
        return np.ascontiguousarray(rgb)
    d = np.zeros(color_bgr.shape[:2], np.float32) if depth_m is None else depth_m
    d = np.where(np.isfinite(d) & (d > 0), np.minimum(d, DEPTH_MAX_M) / DEPTH_MAX_M, 0)
    return np.concatenate([rgb, d[None].astype(np.float32)], 0)


def downsample_target(target: torch.Tensor, stride: int = OUTPUT_STRIDE) -> torch.Tensor:
    """[B, 5, H, W] full-resolution targets -> [B, 5, H / stride, W / stride]: the centre
    probability by max-pooling (the peak survives), the quaternion averaged over the written
    (non-zero) pixels of each cell, 0 where none is written."""
    if stride == 1:
        return target
    heat = F.max_pool2d(target[:, :1], stride)
    q = target[:, 1:]
    written = (q.abs().sum(1, keepdim=True) > 0).float()
    count = F.avg_pool2d(written, stride)
    mean = F.avg_pool2d(q * written, stride) / count.clamp_min(1e-6)
    return torch.cat([heat, mean * (count > 0).float()], 1)


def parameter_count(model: nn.Module) -> int:
    return sum(p.numel() for p in model.parameters())
