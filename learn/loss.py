"""Training loss: task-aligned assignment, IoU-aware classification and CIoU box regression.

Written from the descriptions in TOOD (Feng et al. 2021, task-aligned assigner) and YOLOv8's
documentation: each ground-truth box takes the `topk` grid points with the highest alignment
t = s^alpha * IoU^beta among its candidates, where s is the predicted score of the box's class;
a point claimed by several boxes keeps the one it overlaps most. Classification targets are t
normalised so that each box's best point gets that point's IoU; BCE over all points and classes.
Box loss is 1 - CIoU, weighted by the target score.

Departure (for small handles): candidates are the grid points inside the box *or* within one
stride of its centre, so a box smaller than a stride-8 cell still gets points to learn from.
"""

from __future__ import annotations

import math

import torch
import torch.nn.functional as F


def box_iou_pairwise(a, b, eps=1e-7):
    """a [..., 4], b [..., 4] xyxy, broadcast -> IoU [...]."""
    x0 = torch.maximum(a[..., 0], b[..., 0])
    y0 = torch.maximum(a[..., 1], b[..., 1])
    x1 = torch.minimum(a[..., 2], b[..., 2])
    y1 = torch.minimum(a[..., 3], b[..., 3])
    inter = (x1 - x0).clamp(min=0) * (y1 - y0).clamp(min=0)
    area_a = (a[..., 2] - a[..., 0]).clamp(min=0) * (a[..., 3] - a[..., 1]).clamp(min=0)
    area_b = (b[..., 2] - b[..., 0]).clamp(min=0) * (b[..., 3] - b[..., 1]).clamp(min=0)
    return inter / (area_a + area_b - inter + eps)


def ciou(a, b, eps=1e-7):
    iou = box_iou_pairwise(a, b, eps)
    cw = torch.maximum(a[..., 2], b[..., 2]) - torch.minimum(a[..., 0], b[..., 0])
    ch = torch.maximum(a[..., 3], b[..., 3]) - torch.minimum(a[..., 1], b[..., 1])
    c2 = cw ** 2 + ch ** 2 + eps
    rho2 = ((a[..., 0] + a[..., 2] - b[..., 0] - b[..., 2]) ** 2 +
            (a[..., 1] + a[..., 3] - b[..., 1] - b[..., 3]) ** 2) / 4
    wa, ha = a[..., 2] - a[..., 0], (a[..., 3] - a[..., 1]).clamp(min=eps)
    wb, hb = b[..., 2] - b[..., 0], (b[..., 3] - b[..., 1]).clamp(min=eps)
    v = (4 / math.pi ** 2) * (torch.atan(wb / hb) - torch.atan(wa / ha)) ** 2
    with torch.no_grad():
        alpha = v / (v - iou + (1 + eps))
    return iou - (rho2 / c2 + v * alpha)


def pad_targets(targets, device=None):
    """List of [K_i, 5] arrays -> gt [B, M, 4] xyxy, cls [B, M] long, mask [B, M] bool."""
    B = len(targets)
    M = max([len(t) for t in targets] + [1])
    gt = torch.zeros(B, M, 4)
    cls = torch.zeros(B, M, dtype=torch.long)
    mask = torch.zeros(B, M, dtype=torch.bool)
    for i, t in enumerate(targets):
        if len(t):
            t = torch.as_tensor(t)
            gt[i, :len(t)] = t[:, 1:]
            cls[i, :len(t)] = t[:, 0].long()
            mask[i, :len(t)] = True
    return gt, cls, mask


@torch.no_grad()
def assign(scores, pred_boxes, points, strides, gt, gt_cls, gt_mask, num_classes,
           topk=10, alpha=0.5, beta=6.0, eps=1e-9):
    """scores [B, N, C] sigmoid, pred_boxes [B, N, 4] -> target boxes [B, N, 4],
    target scores [B, N, C], positive mask [B, N]."""
    B, N, _ = scores.shape
    M = gt.shape[1]
    px, py = points[:, 0], points[:, 1]
    inside = ((px[None, None] > gt[..., 0:1]) & (px[None, None] < gt[..., 2:3]) &
              (py[None, None] > gt[..., 1:2]) & (py[None, None] < gt[..., 3:4]))
    gcx = (gt[..., 0:1] + gt[..., 2:3]) / 2
    gcy = (gt[..., 1:2] + gt[..., 3:4]) / 2
    near = ((px[None, None] - gcx).abs() < strides[None, None]) & \
           ((py[None, None] - gcy).abs() < strides[None, None])
    candidate = (inside | near) & gt_mask[..., None]  # [B, M, N]
    overlaps = box_iou_pairwise(gt[:, :, None, :], pred_boxes[:, None, :, :]).clamp(min=0)
    cls_index = gt_cls.clamp(max=num_classes - 1)
    class_scores = torch.gather(scores.transpose(1, 2), 1,
                                cls_index[..., None].expand(B, M, N))  # [B, M, N]
    align = class_scores.pow(alpha) * overlaps.pow(beta) * candidate
    # Top-k per box; a fallback score keeps boxes whose predictions do not overlap yet.
    ranking = align + candidate * eps * (1 + overlaps)
    k = min(topk, N)
    top = ranking.topk(k, dim=-1).indices
    chosen = torch.zeros_like(candidate)
    chosen.scatter_(-1, top, True)
    chosen &= candidate
    # A point claimed by several boxes keeps the one it overlaps most.
    claims = chosen.sum(1)  # [B, N]
    if (claims > 1).any():
        best = (overlaps * chosen + chosen * 1e-6).argmax(1)  # [B, N]
        one = F.one_hot(best, M).transpose(1, 2).bool()
        chosen = torch.where((claims > 1)[:, None, :], one & chosen, chosen)
    positive = chosen.any(1)  # [B, N]
    owner = chosen.float().argmax(1)  # [B, N]
    target_boxes = torch.gather(gt, 1, owner[..., None].expand(B, N, 4))
    target_cls = torch.gather(gt_cls, 1, owner)
    align = align * chosen
    max_align = align.amax(-1, keepdim=True)
    max_iou = (overlaps * chosen).amax(-1, keepdim=True)
    norm = (align * max_iou / (max_align + eps)).amax(1)  # [B, N]
    target_scores = F.one_hot(target_cls, num_classes).float() * (norm * positive)[..., None]
    return target_boxes, target_scores, positive


def detection_loss(distances, logits, points, strides, targets, num_classes,
                   box_gain=7.5, cls_gain=1.0):
    from learn.model import decode_xyxy
    gt, gt_cls, gt_mask = pad_targets(targets)
    pred_boxes = decode_xyxy(distances, points, strides)
    scores = logits.sigmoid()
    target_boxes, target_scores, positive = assign(scores.detach(), pred_boxes.detach(), points,
                                                   strides, gt, gt_cls, gt_mask, num_classes)
    norm = target_scores.sum().clamp(min=1)
    cls_loss = F.binary_cross_entropy_with_logits(logits, target_scores, reduction="sum") / norm
    if positive.any():
        weight = target_scores.sum(-1)[positive]
        box_loss = ((1 - ciou(pred_boxes[positive], target_boxes[positive])) * weight).sum() / norm
    else:
        box_loss = distances.sum() * 0
    total = box_gain * box_loss + cls_gain * cls_loss
    return total, {"box": float(box_loss), "cls": float(cls_loss),
                   "positives": int(positive.sum())}
