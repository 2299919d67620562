"""A small single-stage, anchor-free detector for CPU training and inference.

Layout (YOLOv8-style, written here from the published description, not copied): a CSP
backbone with stride 8/16/32 features, an FPN + PAN neck, and a decoupled head per level
that predicts the distances from each grid point to the four box sides (in units of the
level's stride, through softplus) and one logit per class. ``forward`` returns training
tensors; ``export_forward`` returns the `[1, 4 + C, N]` layout that lintel's `detect.onnx`
decodes (cx, cy, w, h in input pixels, then sigmoid class scores, no objectness).
"""

from __future__ import annotations

import math

import torch
from torch import nn
import torch.nn.functional as F


class ConvBnAct(nn.Module):
    def __init__(self, c_in: int, c_out: int, k: int = 3, s: int = 1, groups: int = 1):
        super().__init__()
        self.conv = nn.Conv2d(c_in, c_out, k, s, k // 2, groups=groups, bias=False)
        self.bn = nn.BatchNorm2d(c_out, momentum=0.1, eps=1e-3)
        self.act = nn.SiLU(inplace=True)

    def forward(self, x):
        return self.act(self.bn(self.conv(x)))


class Bottleneck(nn.Module):
    def __init__(self, c: int, shortcut: bool = True):
        super().__init__()
        self.a = ConvBnAct(c, c, 3)
        self.b = ConvBnAct(c, c, 3)
        self.shortcut = shortcut

    def forward(self, x):
        y = self.b(self.a(x))
        return x + y if self.shortcut else y


class CSPBlock(nn.Module):
    """Split into two halves, run n bottlenecks on one, concatenate every stage's output."""

    def __init__(self, c_in: int, c_out: int, n: int = 1, shortcut: bool = True):
        super().__init__()
        self.hidden = c_out // 2
        self.enter = ConvBnAct(c_in, 2 * self.hidden, 1)
        self.blocks = nn.ModuleList(Bottleneck(self.hidden, shortcut) for _ in range(n))
        self.leave = ConvBnAct((2 + n) * self.hidden, c_out, 1)

    def forward(self, x):
        parts = list(self.enter(x).split(self.hidden, dim=1))
        for block in self.blocks:
            parts.append(block(parts[-1]))
        return self.leave(torch.cat(parts, dim=1))


class SpatialPyramidPool(nn.Module):
    """Three chained 5x5 max-pools concatenated (the fast SPP form)."""

    def __init__(self, c: int):
        super().__init__()
        self.enter = ConvBnAct(c, c // 2, 1)
        self.leave = ConvBnAct(c // 2 * 4, c, 1)

    def forward(self, x):
        x = self.enter(x)
        a = F.max_pool2d(x, 5, 1, 2)
        b = F.max_pool2d(a, 5, 1, 2)
        c = F.max_pool2d(b, 5, 1, 2)
        return self.leave(torch.cat([x, a, b, c], dim=1))


class Detector(nn.Module):
    STRIDES = (8, 16, 32)

    def __init__(self, num_classes: int = 4, widths=(16, 32, 64, 96, 128), depths=(1, 2, 2, 1),
                 head_convs: int = 1):
        super().__init__()
        self.num_classes = num_classes
        w0, w1, w2, w3, w4 = widths
        self.stem = ConvBnAct(3, w0, 3, 2)  # /2
        self.stage1 = nn.Sequential(ConvBnAct(w0, w1, 3, 2), CSPBlock(w1, w1, depths[0]))  # /4
        self.stage2 = nn.Sequential(ConvBnAct(w1, w2, 3, 2), CSPBlock(w2, w2, depths[1]))  # /8
        self.stage3 = nn.Sequential(ConvBnAct(w2, w3, 3, 2), CSPBlock(w3, w3, depths[2]))  # /16
        self.stage4 = nn.Sequential(ConvBnAct(w3, w4, 3, 2), CSPBlock(w4, w4, depths[3]),
                                    SpatialPyramidPool(w4))  # /32
        # Top-down (FPN) then bottom-up (PAN).
        self.td4 = CSPBlock(w4 + w3, w3, 1, shortcut=False)
        self.td3 = CSPBlock(w3 + w2, w2, 1, shortcut=False)
        self.down3 = ConvBnAct(w2, w2, 3, 2)
        self.bu4 = CSPBlock(w2 + w3, w3, 1, shortcut=False)
        self.down4 = ConvBnAct(w3, w3, 3, 2)
        self.bu5 = CSPBlock(w3 + w4, w4, 1, shortcut=False)
        self.box_heads = nn.ModuleList()
        self.cls_heads = nn.ModuleList()
        for c in (w2, w3, w4):
            self.box_heads.append(nn.Sequential(*[ConvBnAct(c, c, 3) for _ in range(head_convs)],
                                                nn.Conv2d(c, 4, 1)))
            self.cls_heads.append(nn.Sequential(*[ConvBnAct(c, c, 3) for _ in range(head_convs)],
                                                nn.Conv2d(c, num_classes, 1)))
        self._init_biases()

    def _init_biases(self):
        for box, cls in zip(self.box_heads, self.cls_heads):
            nn.init.constant_(box[-1].bias, 1.0)  # softplus(1) ~ 1.3 strides to each side
            nn.init.constant_(cls[-1].bias, -math.log((1 - 0.01) / 0.01))  # prior 1 %

    def features(self, x):
        x = self.stage1(self.stem(x))
        p3 = self.stage2(x)
        p4 = self.stage3(p3)
        p5 = self.stage4(p4)
        t4 = self.td4(torch.cat([F.interpolate(p5, scale_factor=2.0, mode="nearest"), p4], 1))
        n3 = self.td3(torch.cat([F.interpolate(t4, scale_factor=2.0, mode="nearest"), p3], 1))
        n4 = self.bu4(torch.cat([self.down3(n3), t4], 1))
        n5 = self.bu5(torch.cat([self.down4(n4), p5], 1))
        return n3, n4, n5

    def forward(self, x):
        """Returns (distances [B, N, 4] in stride units, class logits [B, N, C]) over all levels."""
        boxes, logits = [], []
        for feature, box_head, cls_head in zip(self.features(x), self.box_heads, self.cls_heads):
            b = F.softplus(box_head(feature))
            c = cls_head(feature)
            boxes.append(b.flatten(2))
            logits.append(c.flatten(2))
        return torch.cat(boxes, 2).transpose(1, 2), torch.cat(logits, 2).transpose(1, 2)


def anchor_points(height: int, width: int, strides=Detector.STRIDES):
    """Grid-cell centres in input pixels [N, 2] and each one's stride [N] (level order)."""
    points, stride_of = [], []
    for s in strides:
        h, w = height // s, width // s
        ys, xs = torch.meshgrid(torch.arange(h, dtype=torch.float32),
                                torch.arange(w, dtype=torch.float32), indexing="ij")
        points.append(torch.stack([(xs.flatten() + 0.5) * s, (ys.flatten() + 0.5) * s], 1))
        stride_of.append(torch.full((h * w,), float(s)))
    return torch.cat(points), torch.cat(stride_of)


def decode_xyxy(distances, points, strides):
    """distances [B, N, 4] (l, t, r, b in strides) -> boxes [B, N, 4] x0 y0 x1 y1 in pixels."""
    d = distances * strides[None, :, None]
    return torch.cat([points[None] - d[..., :2], points[None] + d[..., 2:]], dim=-1)


class ExportWrapper(nn.Module):
    """`[1, 4 + C, N]`: cx, cy, w, h in input pixels, then per-class probabilities."""

    def __init__(self, model: Detector, height: int, width: int):
        super().__init__()
        self.model = model
        points, strides = anchor_points(height, width)
        self.register_buffer("points", points)
        self.register_buffer("strides", strides)

    def forward(self, x):
        distances, logits = self.model(x)
        xyxy = decode_xyxy(distances, self.points, self.strides)
        x0y0, x1y1 = xyxy[..., :2], xyxy[..., 2:]
        centre = (x0y0 + x1y1) * 0.5
        size = x1y1 - x0y0
        out = torch.cat([centre, size, torch.sigmoid(logits)], dim=-1)
        return out.transpose(1, 2)


def build(name: str = "small", num_classes: int = 4) -> Detector:
    configs = {
        "tiny": dict(widths=(16, 24, 48, 72, 96), depths=(1, 1, 1, 1)),
        "small": dict(widths=(16, 32, 64, 96, 128), depths=(1, 2, 2, 1)),
        "medium": dict(widths=(24, 48, 96, 128, 192), depths=(1, 2, 2, 1)),
        "small2": dict(widths=(16, 32, 64, 96, 128), depths=(1, 2, 2, 1), head_convs=2),
    }
    if name not in configs:
        raise ValueError(f"unknown model size '{name}' (one of {', '.join(configs)})")
    return Detector(num_classes, **configs[name])
