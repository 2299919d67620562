"""Labelled photo sets for the detector: readers, an in-memory cache and augmentation.

Two folder kinds are read:
- a YOLO photo folder (`images/NAME.jpg|png` + `labels/NAME.txt`, lines `class cx cy w h`
  normalised to 0..1, `classes.txt`), as ../shared/data/doordetect-*/ and learn/synth.py write;
- a `lintel sim` dataset (`sensor.yaml`, colour frames in `color/`, labels in `labels/`).

Augmentation (training only) follows the YOLOv5/v8 recipe as published: mosaic of four photos on
a 2S x 2S canvas followed by a random affine (scale, translation) back to S x S, or a single
photo letterboxed with a random scale; horizontal flip; HSV jitter. Evaluation letterboxes
exactly as `detect.onnx` does (nodes/detect/onnx_model.cpp).
"""

from __future__ import annotations

import math
import os
import random
from dataclasses import dataclass, field

import cv2
import numpy as np

IMAGE_EXTENSIONS = (".jpg", ".jpeg", ".png")
CLASSES = ("door", "handle", "cabinet door", "refrigerator door")


class DataError(Exception):
    pass


@dataclass
class Sample:
    name: str
    image: np.ndarray  # BGR uint8, long side <= cache size
    boxes: np.ndarray  # [K, 5] class, x0, y0, x1, y1 in this image's pixels
    source: str = ""
    weight: float = 1.0
    extra: dict = field(default_factory=dict)


def _label_folder(root: str):
    """Returns (image folder, label folder) for a YOLO photo folder or a lintel sim dataset."""
    if os.path.isdir(os.path.join(root, "images")):
        return os.path.join(root, "images"), os.path.join(root, "labels")
    if os.path.isfile(os.path.join(root, "sensor.yaml")):
        for name in ("color", "colour", "rgb", "left"):
            if os.path.isdir(os.path.join(root, name)):
                return os.path.join(root, name), os.path.join(root, "labels")
        raise DataError(f"{root}: a lintel dataset without a colour camera folder")
    raise DataError(f"{root}: neither a photo folder (images/ + labels/) nor a lintel dataset")


def read_labels(path: str, width: int, height: int) -> np.ndarray:
    rows = []
    if not os.path.exists(path):
        return np.zeros((0, 5), np.float32)
    with open(path) as f:
        for number, line in enumerate(f, 1):
            parts = line.split()
            if not parts:
                continue
            if len(parts) != 5:
                raise DataError(f"{path}:{number}: expected 'class cx cy w h', got '{line.strip()}'")
            try:
                c = int(parts[0])
                cx, cy, w, h = (float(v) for v in parts[1:])
            except ValueError:
                raise DataError(f"{path}:{number}: not numbers: '{line.strip()}'") from None
            if not all(math.isfinite(v) for v in (cx, cy, w, h)) or w <= 0 or h <= 0:
                raise DataError(f"{path}:{number}: box must be finite with positive size")
            if c < 0 or c >= len(CLASSES):
                raise DataError(f"{path}:{number}: class {c} outside 0..{len(CLASSES) - 1}")
            rows.append([c, (cx - w / 2) * width, (cy - h / 2) * height,
                         (cx + w / 2) * width, (cy + h / 2) * height])
    boxes = np.array(rows, np.float32).reshape(-1, 5)
    boxes[:, [1, 3]] = boxes[:, [1, 3]].clip(0, width)
    boxes[:, [2, 4]] = boxes[:, [2, 4]].clip(0, height)
    return boxes


def load_folder(root: str, long_side: int = 640, limit: int | None = None,
                progress=None) -> list[Sample]:
    image_dir, label_dir = _label_folder(root)
    names = sorted(n for n in os.listdir(image_dir) if n.lower().endswith(IMAGE_EXTENSIONS))
    if limit is not None:
        names = names[:limit]
    if not names:
        raise DataError(f"{image_dir}: no JPEG or PNG images")
    samples = []
    for i, name in enumerate(names):
        path = os.path.join(image_dir, name)
        image = cv2.imread(path, cv2.IMREAD_COLOR)
        if image is None:
            raise DataError(f"{path}: cannot be decoded as an image")
        h, w = image.shape[:2]
        boxes = read_labels(os.path.join(label_dir, os.path.splitext(name)[0] + ".txt"), w, h)
        r = long_side / max(h, w)
        if r < 1:
            image = cv2.resize(image, (round(w * r), round(h * r)), interpolation=cv2.INTER_AREA)
            boxes[:, 1:] *= r
        samples.append(Sample(name, image, boxes, source=root))
        if progress and (i + 1) % 200 == 0:
            progress(f"{root}: {i + 1}/{len(names)} images read")
    return samples


def repeat_factors(samples: list[Sample], threshold: float = 0.3) -> np.ndarray:
    """LVIS repeat-factor sampling: an image is drawn max(1, sqrt(t / f_c)) times as often,
    where f_c is the fraction of images holding its rarest class."""
    counts = np.zeros(len(CLASSES))
    for s in samples:
        for c in set(s.boxes[:, 0].astype(int).tolist()):
            counts[c] += 1
    freq = counts / max(len(samples), 1)
    factors = np.ones(len(samples))
    for i, s in enumerate(samples):
        for c in set(s.boxes[:, 0].astype(int).tolist()):
            if freq[c] > 0:
                factors[i] = max(factors[i], math.sqrt(threshold / freq[c]))
    return factors


def letterbox(image: np.ndarray, size: int, pad: int = 114):
    """As detect.onnx: keep aspect, scale to fit, pad evenly (odd pixel right/bottom)."""
    h, w = image.shape[:2]
    r = min(size / w, size / h)
    nw, nh = max(1, round(w * r)), max(1, round(h * r))
    resized = image if (nw, nh) == (w, h) else cv2.resize(image, (nw, nh),
                                                          interpolation=cv2.INTER_LINEAR)
    left = round((size - nw) / 2 - 0.1)
    top = round((size - nh) / 2 - 0.1)
    out = cv2.copyMakeBorder(resized, top, size - nh - top, left, size - nw - left,
                             cv2.BORDER_CONSTANT, value=(pad, pad, pad))
    return out, nw / w, nh / h, left, top


def _hsv_jitter(image, rng, h_gain=0.015, s_gain=0.7, v_gain=0.4):
    gains = rng.uniform(-1, 1, 3) * (h_gain, s_gain, v_gain) + 1
    hue, sat, val = cv2.split(cv2.cvtColor(image, cv2.COLOR_BGR2HSV))
    x = np.arange(256, dtype=np.float32)
    lut_h = ((x * gains[0]) % 180).astype(np.uint8)
    lut_s = np.clip(x * gains[1], 0, 255).astype(np.uint8)
    lut_v = np.clip(x * gains[2], 0, 255).astype(np.uint8)
    hsv = cv2.merge((cv2.LUT(hue, lut_h), cv2.LUT(sat, lut_s), cv2.LUT(val, lut_v)))
    return cv2.cvtColor(hsv, cv2.COLOR_HSV2BGR)


def _clip_boxes(b, x0, y0, x1, y1):
    """Boxes [K, 5] clipped to the window [x0, x1] x [y0, y1]; those left under 2 px wide or
    high, or with less than a quarter of their area, are dropped."""
    area0 = (b[:, 3] - b[:, 1]) * (b[:, 4] - b[:, 2])
    b[:, [1, 3]] = b[:, [1, 3]].clip(x0, x1)
    b[:, [2, 4]] = b[:, [2, 4]].clip(y0, y1)
    bw, bh = b[:, 3] - b[:, 1], b[:, 4] - b[:, 2]
    return b[(bw > 2) & (bh > 2) & (bw * bh > 0.25 * np.maximum(area0, 1e-6))]


def _affine(image, boxes, out_size, scale, dx, dy, rng_flip):
    """Scales about the canvas centre, then shifts so that the canvas centre lands at
    (out/2 + dx, out/2 + dy); boxes follow; boxes mostly cut away are dropped."""
    h, w = image.shape[:2]
    m = np.array([[scale, 0, out_size / 2 + dx - scale * w / 2],
                  [0, scale, out_size / 2 + dy - scale * h / 2]], np.float32)
    out = cv2.warpAffine(image, m, (out_size, out_size), flags=cv2.INTER_LINEAR,
                         borderValue=(114, 114, 114))
    if len(boxes):
        b = boxes.copy()
        b[:, [1, 3]] = b[:, [1, 3]] * scale + m[0, 2]
        b[:, [2, 4]] = b[:, [2, 4]] * scale + m[1, 2]
        boxes = _clip_boxes(b, 0, 0, out_size, out_size)
    if rng_flip:
        out = out[:, ::-1].copy()
        if len(boxes):
            x0 = out_size - boxes[:, 3]
            x1 = out_size - boxes[:, 1]
            boxes[:, 1], boxes[:, 3] = x0, x1
    return out, boxes


class TrainSet:
    """Draws augmented S x S training images; an epoch is `len(self)` draws."""

    def __init__(self, samples: list[Sample], size: int, seed: int, mosaic: float = 0.5,
                 scale=(0.5, 1.5), weights: np.ndarray | None = None):
        self.samples = samples
        self.size = size
        self.mosaic = mosaic
        self.scale = scale
        self.rng = np.random.default_rng(seed)
        w = np.ones(len(samples)) if weights is None else np.asarray(weights, float)
        self.p = w / w.sum()
        self.epoch_len = int(round(w.sum()))

    def __len__(self):
        return self.epoch_len

    def _pick(self):
        return self.samples[self.rng.choice(len(self.samples), p=self.p)]

    def _single(self):
        s = self._pick()
        image, r, _, left, top = letterbox(s.image, self.size)
        boxes = s.boxes.copy()
        boxes[:, 1:] *= r
        boxes[:, [1, 3]] += left
        boxes[:, [2, 4]] += top
        scale = self.rng.uniform(*self.scale)
        shift = (1 - 0.5 * min(scale, 1)) * 0.3 * self.size
        return image, boxes, scale, self.rng.uniform(-shift, shift), self.rng.uniform(-shift, shift)

    def _mosaic(self):
        S = self.size
        canvas = np.full((2 * S, 2 * S, 3), 114, np.uint8)
        xc, yc = (int(self.rng.uniform(0.5 * S, 1.5 * S)) for _ in range(2))
        all_boxes = []
        for k in range(4):
            s = self._pick()
            h0, w0 = s.image.shape[:2]
            r = S / max(h0, w0)
            img = cv2.resize(s.image, (max(1, round(w0 * r)), max(1, round(h0 * r))),
                             interpolation=cv2.INTER_LINEAR)
            h, w = img.shape[:2]
            if k == 0:
                x0, y0, x1, y1 = max(xc - w, 0), max(yc - h, 0), xc, yc
                sx0, sy0 = w - (x1 - x0), h - (y1 - y0)
            elif k == 1:
                x0, y0, x1, y1 = xc, max(yc - h, 0), min(xc + w, 2 * S), yc
                sx0, sy0 = 0, h - (y1 - y0)
            elif k == 2:
                x0, y0, x1, y1 = max(xc - w, 0), yc, xc, min(2 * S, yc + h)
                sx0, sy0 = w - (x1 - x0), 0
            else:
                x0, y0, x1, y1 = xc, yc, min(xc + w, 2 * S), min(2 * S, yc + h)
                sx0, sy0 = 0, 0
            canvas[y0:y1, x0:x1] = img[sy0:sy0 + (y1 - y0), sx0:sx0 + (x1 - x0)]
            b = s.boxes.copy()
            b[:, 1:] *= r
            b[:, [1, 3]] += x0 - sx0
            b[:, [2, 4]] += y0 - sy0
            all_boxes.append(_clip_boxes(b, x0, y0, x1, y1))  # what falls outside this tile goes
        boxes = np.concatenate(all_boxes) if all_boxes else np.zeros((0, 5), np.float32)
        scale = self.rng.uniform(*self.scale)
        # Keep the mosaic centre near the output centre (YOLOv5 crops a S x S window).
        dx = (S - xc) * scale + self.rng.uniform(-0.1, 0.1) * S
        dy = (S - yc) * scale + self.rng.uniform(-0.1, 0.1) * S
        return canvas, boxes, scale, dx, dy

    def draw(self):
        if self.rng.random() < self.mosaic:
            image, boxes, scale, dx, dy = self._mosaic()
        else:
            image, boxes, scale, dx, dy = self._single()
        image, boxes = _affine(image, boxes, self.size, scale, dx, dy, self.rng.random() < 0.5)
        image = _hsv_jitter(image, self.rng)
        return image, boxes.astype(np.float32)

    def batch(self, n: int):
        images, targets = [], []
        for i in range(n):
            image, boxes = self.draw()
            images.append(image[:, :, ::-1].transpose(2, 0, 1))  # BGR HWC -> RGB CHW
            targets.append(boxes)
        return np.ascontiguousarray(np.stack(images)), targets


def seed_everything(seed: int):
    random.seed(seed)
    np.random.seed(seed)
