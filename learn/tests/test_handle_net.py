"""Unit tests of the handle heat-map network, its loss, training loop and ONNX export
(ctest learn_python_units). Samples come from a tiny generator here, in the dict layout of
learn/handle_data.py's HandleSamples: a grey door, a bright bar (the handle) 5 cm in front of
it in the depth, a Gaussian centre blob and the quaternion written around the centre."""

import math
import os
import tempfile
import unittest

import numpy as np

try:
    import torch
    from learn import handle_net as H
    from learn import train_handle as T
    from learn import export_handle as X
except ImportError as e:  # python3-torch missing
    torch = None
    MISSING = str(e)

SIZE = 64


def fake_sample(rng, size=SIZE):
    color = np.full((size, size, 3), 90, np.uint8)
    depth = np.full((size, size), 1.5, np.float32)
    target = np.zeros((5, size, size), np.float32)
    cx, cy = rng.uniform(12, size - 12, 2)
    x0, x1, y0, y1 = int(cx) - 6, int(cx) + 6, int(cy) - 2, int(cy) + 2
    color[y0:y1, x0:x1] = (200, 210, 220)
    depth[y0:y1, x0:x1] = 1.45
    ys, xs = np.mgrid[0:size, 0:size]
    d2 = (xs - cx) ** 2 + (ys - cy) ** 2
    target[0] = np.exp(-d2 / (2 * 2.0 ** 2))
    angle = rng.uniform(-1, 1)
    q = np.array([0, math.sin(angle / 2), 0, math.cos(angle / 2)], np.float32)
    target[1:, d2 <= 9] = q[:, None]
    return {"color": color, "depth": depth, "target": target, "handle": None,
            "camera": {"fx": 50, "fy": 50, "cx": size / 2, "cy": size / 2, "width": size,
                       "height": size}, "source": "fake"}


def args_for(out, **more):
    ns = T.parser().parse_args(["--out", out, "--data", "unused", "--model", "tiny", "--size",
                                str(SIZE), "--batch", "4", "--threads", "1", "--epochs", "2"])
    for k, v in more.items():
        setattr(ns, k, v)
    return ns


@unittest.skipIf(torch is None, "python3-torch is not installed")
class HandleNetTest(unittest.TestCase):
    def setUp(self):
        torch.set_num_threads(1)
        torch.manual_seed(0)

    def test_output_shape_and_ranges(self):
        model = H.build("tiny").eval()
        for size in (SIZE, 448):
            with torch.no_grad():
                out = model(torch.rand(1, 4, size, size))
            self.assertEqual(tuple(out.shape), (1, 5, size // 4, size // 4))
            self.assertTrue(bool(((out[:, 0] > 0) & (out[:, 0] < 1)).all()))
        self.assertLess(H.parameter_count(H.build("small")) * 4, 20e6)

    def test_input_planes_are_rgb_then_normalised_depth(self):
        color = np.zeros((2, 2, 3), np.uint8)
        color[..., 0], color[..., 2] = 255, 51  # B, R
        depth = np.array([[2.0, 0.0], [np.nan, 20.0]], np.float32)
        x = H.to_input(color, depth)
        self.assertEqual(x.shape, (4, 2, 2))
        np.testing.assert_allclose(x[0], 0.2)  # R first (swap_rb)
        np.testing.assert_allclose(x[2], 1.0)  # B last
        np.testing.assert_allclose(x[3], [[2.0 / H.DEPTH_MAX_M, 0], [0, 1.0]])
        self.assertEqual(H.to_input(color, depth, 3).shape, (3, 2, 2))

    def test_downsample_keeps_the_peak_and_the_written_quaternion(self):
        t = torch.zeros(1, 5, 8, 8)
        t[0, 0, 5, 6] = 1.0
        t[0, 1:, 5, 6] = torch.tensor([0.0, 0.6, 0.0, 0.8])
        d = H.downsample_target(t)
        self.assertEqual(tuple(d.shape), (1, 5, 2, 2))
        self.assertEqual(float(d[0, 0, 1, 1]), 1.0)
        self.assertEqual(float(d[0, 0].sum()), 1.0)
        np.testing.assert_allclose(d[0, 1:, 1, 1].numpy(), [0, 0.6, 0, 0.8], atol=1e-6)
        self.assertEqual(float(d[0, 1:, 0, 0].abs().sum()), 0.0)

    def test_loss_is_sign_invariant_and_masked(self):
        t = torch.zeros(1, 5, 4, 4)
        t[0, 1:, 1, 1] = torch.tensor([0.0, 0.0, 0.0, 1.0])
        p = torch.zeros(1, 5, 4, 4)
        p[0, 1:, 1, 1] = torch.tensor([0.0, 0.0, 0.0, -1.0])
        p[0, 1:, 3, 3] = 5.0  # not written in the target: ignored
        _, parts = T.handle_loss(p, t)
        self.assertAlmostEqual(parts["quat"], 0.0)
        p[0, 1:, 1, 1] = torch.tensor([1.0, 0.0, 0.0, 0.0])
        _, parts = T.handle_loss(p, t)
        self.assertAlmostEqual(parts["quat"], 2.0 / 4)

    def test_loss_falls_on_a_fixed_batch(self):
        rng = np.random.default_rng(3)
        samples = [fake_sample(rng) for _ in range(4)]
        x, t = T.make_batch(samples, range(4), 4)
        model = H.build("tiny")
        optimiser = torch.optim.AdamW(model.parameters(), lr=5e-3)
        losses = []
        for _ in range(40):
            loss, _ = T.handle_loss(model(x), t)
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            losses.append(float(loss))
        self.assertLess(np.mean(losses[-5:]), 0.5 * np.mean(losses[:3]), losses)

    def test_augmentation_keeps_shapes_and_holes(self):
        rng = np.random.default_rng(0)
        s = fake_sample(rng)
        color, depth = T.augment(s["color"], s["depth"], rng)
        self.assertEqual(color.shape, s["color"].shape)
        self.assertEqual(color.dtype, np.uint8)
        self.assertEqual(depth.shape, s["depth"].shape)
        self.assertTrue(np.all((depth == 0) | (np.abs(depth - s["depth"]) < 0.1)))

    def test_train_checkpoints_history_and_resume(self):
        rng = np.random.default_rng(1)
        samples = [fake_sample(rng) for _ in range(8)]
        with tempfile.TemporaryDirectory() as out:
            T.train(args_for(out, epochs=1), samples, samples[:4])
            for f in ("last.pt", "best.pt", "final.pt", "history.csv", "args.json"):
                self.assertTrue(os.path.getsize(os.path.join(out, f)) > 0, f)
            T.train(args_for(out, epochs=2), samples, samples[:4])
            with open(os.path.join(out, "history.csv")) as f:
                lines = f.read().splitlines()
            self.assertEqual(len(lines), 3, lines)  # header + one row per epoch, not restarted
            self.assertTrue(lines[0].startswith("epoch,"))
            self.assertTrue(lines[2].startswith("2,"))
            self.assertEqual(torch.load(os.path.join(out, "last.pt"))["epoch"], 2)

    def test_export_round_trip_through_opencv(self):
        try:
            import cv2  # noqa: F401
            import onnx  # noqa: F401
        except ImportError:
            self.skipTest("python3-opencv / python3-onnx missing")
        model = H.build("tiny")
        with torch.no_grad():  # a head that depends on the input, so the check can fail
            model.head.weight.normal_(0, 0.5)
        model.train()
        model(torch.rand(2, 4, SIZE, SIZE))  # BatchNorm statistics that are not the defaults
        model.eval()
        with tempfile.TemporaryDirectory() as out:
            ckpt, onnx_path = os.path.join(out, "m.pt"), os.path.join(out, "m.onnx")
            torch.save({"model": model.state_dict(), "config": "tiny", "size": SIZE,
                        "in_channels": 4}, ckpt)
            self.assertEqual(X.main([ckpt, onnx_path, "--check-count", "2"]), 0)
            loaded, _ = X.load_checkpoint(ckpt)
            rng = np.random.default_rng(5)
            x = rng.random((4, SIZE, SIZE), dtype=np.float32)
            import cv2
            net = cv2.dnn.readNetFromONNX(onnx_path)
            net.setInput(x[None])
            ours = net.forward()
            self.assertEqual(ours.shape, (1, 5, SIZE // 4, SIZE // 4))
            with torch.no_grad():
                ref = loaded(torch.from_numpy(x[None])).numpy()
            self.assertGreater(float(ref[:, 1:].std()), 1e-3)  # not a constant output
            self.assertLess(float(np.abs(ours - ref).max()), 1e-4)

    def test_import_of_an_export_computes_the_same_function(self):
        try:
            import onnx  # noqa: F401
        except ImportError:
            self.skipTest("python3-onnx missing")
        from learn import import_handle as I
        from learn import onnx_tools
        model = H.build("tiny")
        with torch.no_grad():
            model.head.weight.normal_(0, 0.5)
        model.train()
        model(torch.rand(4, 4, SIZE, SIZE))  # BatchNorm statistics that are not the defaults
        model.eval()
        rng = np.random.default_rng(7)
        x = torch.from_numpy(rng.random((8, 4, SIZE, SIZE), dtype=np.float32))
        with tempfile.TemporaryDirectory() as out:
            path = os.path.join(out, "m.onnx")
            onnx_tools.export_for_opencv(model, torch.zeros(1, 4, SIZE, SIZE), path)
            imported = I.import_onnx(path, "tiny", 4, x)
            with self.assertRaises(ValueError):  # another width: the shapes do not fit
                I.import_onnx(path, "small", 4, x)
        with torch.no_grad():
            ref, got = model(x), imported.eval()(x)
            self.assertGreater(float(ref[:, 1:].std()), 1e-3)
            self.assertLess(float((got - ref).abs().max()), 1e-4)
            # Train mode normalises by the batch's statistics; on the calibration batch those
            # are the calibration statistics, so the function stays the same.
            train_out = imported.train()(x)
            self.assertLess(float((train_out - ref).abs().max()), 1e-3)


if __name__ == "__main__":
    unittest.main()
