"""Scoring boxes: per-class AP@0.5 (all-point interpolation of the precision/recall curve,
PASCAL VOC 2010+ style), and precision / recall / F1 at a score threshold. Used during
training for model selection; the figures in docs/accuracy.md come from `lintel eval`."""

from __future__ import annotations

import numpy as np
import torch
import torchvision

from learn import data as D
from learn.model import anchor_points, decode_xyxy


def iou_matrix(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    if len(a) == 0 or len(b) == 0:
        return np.zeros((len(a), len(b)))
    x0 = np.maximum(a[:, None, 0], b[None, :, 0])
    y0 = np.maximum(a[:, None, 1], b[None, :, 1])
    x1 = np.minimum(a[:, None, 2], b[None, :, 2])
    y1 = np.minimum(a[:, None, 3], b[None, :, 3])
    inter = np.clip(x1 - x0, 0, None) * np.clip(y1 - y0, 0, None)
    area_a = (a[:, 2] - a[:, 0]) * (a[:, 3] - a[:, 1])
    area_b = (b[:, 2] - b[:, 0]) * (b[:, 3] - b[:, 1])
    return inter / (area_a[:, None] + area_b[None, :] - inter + 1e-9)


@torch.no_grad()
def predict(model, samples, size: int, score_threshold=0.001, nms_iou=0.45, batch=16,
            max_detections=100):
    """Boxes per sample, [K, 6] x0 y0 x1 y1 score class in the sample's pixels."""
    model.eval()
    points, strides = anchor_points(size, size)
    results = []
    for start in range(0, len(samples), batch):
        chunk = samples[start:start + batch]
        boxed = [D.letterbox(s.image, size) for s in chunk]
        x = np.stack([b[0][:, :, ::-1].transpose(2, 0, 1) for b in boxed])
        x = torch.from_numpy(np.ascontiguousarray(x)).float() / 255
        distances, logits = model(x)
        boxes = decode_xyxy(distances, points, strides)
        scores = logits.sigmoid()
        for i, (_, rx, ry, left, top) in enumerate(boxed):
            s, c = scores[i].max(-1)
            keep = s > score_threshold
            b, s, c = boxes[i][keep], s[keep], c[keep]
            kept = torchvision.ops.batched_nms(b, s, c, nms_iou)[:max_detections]
            b, s, c = b[kept].numpy(), s[kept].numpy(), c[kept].numpy()
            b[:, [0, 2]] = (b[:, [0, 2]] - left) / rx
            b[:, [1, 3]] = (b[:, [1, 3]] - top) / ry
            h, w = chunk[i].image.shape[:2]
            b[:, [0, 2]] = b[:, [0, 2]].clip(0, w)
            b[:, [1, 3]] = b[:, [1, 3]].clip(0, h)
            results.append(np.concatenate([b, s[:, None], c[:, None]], 1))
    return results


def rankings(samples, predictions, num_classes=len(D.CLASSES), iou=0.5):
    """Per class: (scores, hits, truths) over every predicted box, best score first; a box is a
    hit when it takes an unmatched ground-truth box of its class in its image at IoU >= `iou`
    (greedy by score, best IoU first). Matching in score order makes the boxes above any
    threshold match exactly as they would alone, so one ranking serves every threshold."""
    out = []
    for c in range(num_classes):
        scores, hits, truths = [], [], 0
        for sample, pred in zip(samples, predictions):
            gt = sample.boxes[sample.boxes[:, 0] == c][:, 1:]
            truths += len(gt)
            p = pred[pred[:, 5] == c]
            p = p[np.argsort(-p[:, 4])]
            used = np.zeros(len(gt), bool)
            m = iou_matrix(p[:, :4], gt)
            for j in range(len(p)):
                hit = False
                if len(gt):
                    candidates = np.where(~used & (m[j] >= iou))[0]
                    if len(candidates):
                        used[candidates[np.argmax(m[j, candidates])]] = True
                        hit = True
                scores.append(p[j, 4])
                hits.append(hit)
        order = np.argsort(-np.asarray(scores, float), kind="stable")
        out.append((np.asarray(scores, float)[order], np.asarray(hits, bool)[order], truths))
    return out


def _average_precision(hits, truths):
    tp = np.cumsum(hits)
    fp = np.cumsum(~hits)
    recall = tp / truths
    precision = tp / np.maximum(tp + fp, 1e-9)
    mrec = np.concatenate([[0], recall, [1]])
    mpre = np.concatenate([[1], precision, [0]])
    mpre = np.maximum.accumulate(mpre[::-1])[::-1]
    steps = np.where(mrec[1:] != mrec[:-1])[0]
    return float(np.sum((mrec[steps + 1] - mrec[steps]) * mpre[steps + 1]))


def _precision_recall_f1(scores, hits, truths, threshold):
    counted = hits[scores >= threshold]
    tp = int(counted.sum())
    p = tp / max(len(counted), 1)
    r = tp / truths
    return p, r, 2 * p * r / max(p + r, 1e-9)


def score(samples, predictions, num_classes=len(D.CLASSES), iou=0.5, f1_threshold=0.25):
    """Returns {'ap': [C], 'map': float, 'f1': [C], 'precision': [C], 'recall': [C]}."""
    aps, f1s, precisions, recalls = [], [], [], []
    for scores, hits, truths in rankings(samples, predictions, num_classes, iou):
        if truths == 0:
            for values in (aps, f1s, precisions, recalls):
                values.append(float("nan"))
            continue
        aps.append(_average_precision(hits, truths))
        p, r, f = _precision_recall_f1(scores, hits, truths, f1_threshold)
        precisions.append(p)
        recalls.append(r)
        f1s.append(f)
    valid = [a for a in aps if a == a]
    return {"ap": aps, "map": float(np.mean(valid)) if valid else float("nan"), "f1": f1s,
            "precision": precisions, "recall": recalls}


def best_f1_thresholds(samples, predictions, num_classes=len(D.CLASSES)):
    """Per class, the score threshold (0.05, 0.10, ... 0.85) that maximises F1, and that F1."""
    best = []
    for scores, hits, truths in rankings(samples, predictions, num_classes):
        if truths == 0:
            best.append((0.05, float("nan")))
            continue
        f1 = [(float(t), _precision_recall_f1(scores, hits, truths, t)[2])
              for t in np.arange(0.05, 0.9, 0.05)]
        best.append(max(f1, key=lambda x: x[1]))
    return best


def main(argv=None):
    """Scores a checkpoint on a photo folder at several input sizes (PyTorch, for choosing the
    export size and the threshold; the shipped figures come from `lintel eval`)."""
    import argparse
    import sys
    import time

    from learn.export import load_checkpoint

    ap = argparse.ArgumentParser(description="score a checkpoint at several input sizes")
    ap.add_argument("checkpoint")
    ap.add_argument("--dev", required=True)
    ap.add_argument("--sizes", default="320,384,448,512")
    ap.add_argument("--threshold", type=float, default=None,
                    help="F1 at this score (default: also list the best threshold per class)")
    ap.add_argument("--threads", type=int, default=2)
    args = ap.parse_args(argv)
    torch.set_num_threads(args.threads)
    model, _ = load_checkpoint(args.checkpoint)
    dev = D.load_folder(args.dev)
    names = [c.replace(" door", "") for c in D.CLASSES]
    print("| input | mAP@0.5 | " + " | ".join(f"AP {n}" for n in names) + " | " +
          " | ".join(f"F1 {n}" for n in names) + " | thresholds (best F1 per class) |")
    print("|---" * (3 + 2 * len(names)) + "|")
    for size in (int(s) for s in args.sizes.split(",")):
        started = time.time()
        predictions = predict(model, dev, size)
        seconds = time.time() - started
        t = args.threshold if args.threshold is not None else 0.25
        s = score(dev, predictions, f1_threshold=t)
        best = best_f1_thresholds(dev, predictions)
        print(f"| {size} | {s['map']:.3f} | " + " | ".join(f"{a:.3f}" for a in s["ap"]) + " | " +
              " | ".join(f"{f:.3f}" for f in s["f1"]) + " | " +
              ", ".join(f"{t:.2f}->{f:.2f}" for t, f in best) + " |", flush=True)
        print(f"  ({seconds:.0f} s for {len(dev)} photos, F1 at {t})", file=sys.stderr)


if __name__ == "__main__":
    main()
