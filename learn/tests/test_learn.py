"""Unit tests of learn/ (run: /usr/bin/python3 -m unittest discover -s learn/tests -t .)."""

import os
import tempfile
import unittest

import cv2
import numpy as np
import torch

from learn import data as D
from learn import evaluate as E
from learn import loss as L
from learn import model as M


class Letterbox(unittest.TestCase):
    def test_matches_detect_onnx_rule(self):
        # 640 x 427 into 384: scale 0.6, 384 x 256 placed with 64 px above and below.
        image = np.zeros((427, 640, 3), np.uint8)
        out, rx, ry, left, top = D.letterbox(image, 384)
        self.assertEqual(out.shape, (384, 384, 3))
        self.assertEqual((left, top), (0, 64))
        self.assertAlmostEqual(rx, 384 / 640)
        # Odd padding: 100 x 33 into 64 -> 64 x 21, 43 rows of padding, 21 above (odd one below).
        out, _, _, left, top = D.letterbox(np.zeros((33, 100, 3), np.uint8), 64)
        self.assertEqual((left, top), (0, 21))
        self.assertEqual(out[63, 0, 0], 114)


class Labels(unittest.TestCase):
    def test_bad_lines_name_file_and_line(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "a.txt")
            with open(path, "w") as f:
                f.write("0 0.5 0.5 0.2 0.2\n1 0.5 nan 0.2 0.2\n")
            with self.assertRaisesRegex(D.DataError, r"a\.txt:2"):
                D.read_labels(path, 100, 100)
            with open(path, "w") as f:
                f.write("7 0.5 0.5 0.2 0.2\n")
            with self.assertRaisesRegex(D.DataError, r"a\.txt:1: class 7"):
                D.read_labels(path, 100, 100)

    def test_folder_without_images_is_an_error(self):
        with tempfile.TemporaryDirectory() as d:
            os.makedirs(os.path.join(d, "images"))
            with self.assertRaisesRegex(D.DataError, "no JPEG or PNG"):
                D.load_folder(d)


class Augmentation(unittest.TestCase):
    def test_boxes_follow_the_object(self):
        # A red square on grey: after every augmentation the box still frames red pixels.
        image = np.full((300, 400, 3), 128, np.uint8)
        image[100:160, 250:330] = (0, 0, 255)
        sample = D.Sample("a", image, np.array([[0, 250, 100, 330, 160]], np.float32))
        train = D.TrainSet([sample], 256, seed=3, mosaic=0.5)
        checked = 0
        for _ in range(40):
            out, boxes = train.draw()
            for c, x0, y0, x1, y1 in boxes:
                inner = out[int(y0) + 3:int(y1) - 3, int(x0) + 3:int(x1) - 3].astype(int)
                if inner.size == 0:
                    continue
                # HSV jitter changes the shade, not the hue: red stays the dominant channel.
                self.assertGreater((inner[..., 2] - inner[..., 1]).mean(), 30)
                checked += 1
        self.assertGreater(checked, 20)


class Assigner(unittest.TestCase):
    def test_box_smaller_than_a_stride_gets_positives(self):
        size = 64
        points, strides = M.anchor_points(size, size)
        n = len(points)
        scores = torch.full((1, n, 4), 0.01)
        # As at initialisation: a box of about one stride around each grid point.
        pred = M.decode_xyxy(torch.full((1, n, 4), 0.6), points, strides)
        gt = torch.tensor([[[30.0, 30, 34, 33]]])  # 4 x 3 px, smaller than a stride-8 cell
        boxes, target_scores, positive = L.assign(scores, pred, points, strides, gt,
                                                  torch.tensor([[1]]), torch.tensor([[True]]), 4)
        self.assertGreater(int(positive.sum()), 0)
        self.assertTrue(torch.allclose(boxes[positive], gt[0, 0]))
        self.assertEqual(int(target_scores[positive].argmax(-1).unique()), 1)
        self.assertGreater(float(target_scores[positive].max()), 0)

    def test_loss_falls_when_fitting_one_batch(self):
        torch.manual_seed(0)
        model = M.build("tiny")
        points, strides = M.anchor_points(64, 64)
        x = torch.rand(2, 3, 64, 64)
        targets = [np.array([[0, 8, 4, 40, 60]], np.float32), np.array([[1, 20, 20, 30, 28]],
                                                                      np.float32)]
        optimiser = torch.optim.AdamW(model.parameters(), lr=3e-3)
        losses = []
        for _ in range(30):
            d, logits = model(x)
            loss, _ = L.detection_loss(d, logits, points, strides, targets, 4)
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            losses.append(float(loss))
        self.assertLess(np.mean(losses[-5:]), 0.5 * np.mean(losses[:5]))


class Scores(unittest.TestCase):
    def test_average_precision_hand_worked(self):
        # Two truths; ranked hit, miss, hit -> AP = 0.5 * 1 + 0.5 * 2/3.
        gt = D.Sample("a", np.zeros((100, 100, 3), np.uint8),
                      np.array([[0, 0, 0, 10, 10], [0, 50, 50, 60, 60]], np.float32))
        pred = np.array([[0, 0, 10, 10, 0.9, 0], [80, 80, 90, 90, 0.8, 0],
                         [50, 50, 60, 60, 0.7, 0]], np.float32)
        s = E.score([gt], [pred], num_classes=1, f1_threshold=0.75)
        self.assertAlmostEqual(s["ap"][0], 0.5 + 0.5 * 2 / 3)
        self.assertAlmostEqual(s["precision"][0], 0.5)  # two boxes above 0.75, one hit


class Export(unittest.TestCase):
    def test_layout_is_centre_size_then_probabilities(self):
        model = M.build("tiny").eval()
        wrapper = M.ExportWrapper(model, 64, 64).eval()
        x = torch.rand(1, 3, 64, 64)
        with torch.no_grad():
            out = wrapper(x)
            d, logits = model(x)
        points, strides = M.anchor_points(64, 64)
        xyxy = M.decode_xyxy(d, points, strides)[0]
        self.assertEqual(tuple(out.shape), (1, 8, len(points)))
        self.assertTrue(torch.allclose(out[0, 0], (xyxy[:, 0] + xyxy[:, 2]) / 2, atol=1e-4))
        self.assertTrue(torch.allclose(out[0, 2], xyxy[:, 2] - xyxy[:, 0], atol=1e-4))
        self.assertTrue(torch.allclose(out[0, 4:].T, logits[0].sigmoid(), atol=1e-6))


if __name__ == "__main__":
    unittest.main()
