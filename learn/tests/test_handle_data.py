"""Tests of learn/handle_data.py: rendering, targets, held-out splits, resuming.

The rendering tests need the lintel binary (LINTEL, else build/lintel) and skip without it.
"""

import copy
import json
import os
import shutil
import subprocess
import tempfile
import unittest
from pathlib import Path

import numpy as np

from learn import handle_data as H
from learn.synth import to_yaml

LINTEL = Path(os.environ.get("LINTEL", H.REPO / "build" / "lintel"))
FRAMES = 4


def seed_with_negative(split):
    """A seed whose scene 0 has a frame aimed away from the handle (FRAMES frames a scene)."""
    for seed in range(100):
        doc, _ = H.scene_document(split, seed, 0, FRAMES)
        aimed = int(doc["description"].split(", ")[-1].split()[0])
        if aimed < doc["frames"]:
            return seed
    raise AssertionError("no scene with a negative frame in 100 seeds")


class Geometry(unittest.TestCase):
    def test_quaternion_round_trip(self):
        rng = np.random.default_rng(3)
        for _ in range(200):
            q = rng.normal(size=4)
            q /= np.linalg.norm(q)
            R = H.quat_to_matrix(q)
            back = H.matrix_to_quat(R)
            self.assertGreaterEqual(back[3], 0)
            np.testing.assert_allclose(H.quat_to_matrix(back), R, atol=1e-9)
            np.testing.assert_allclose(abs(np.dot(back, q)), 1, atol=1e-9)

    def test_mount_rpy_matches_look_at(self):
        # rpy_deg must give back the rotation (R = Rz(yaw) Ry(pitch) Rx(roll), as sim mounts).
        R = H.look_at([0.3, 1.2, 0.8], [0, 0.1, 1.0], 0.2)
        r, p, y = np.radians(H.rpy_deg(R))
        Rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
        Ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
        Rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
        np.testing.assert_allclose(Rz @ Ry @ Rx, R, atol=1e-5)

    def test_handle_frame(self):
        # A lever along camera x with the world's up = camera -y: z up, y = z x x.
        R = H.handle_frame([1, 0, 0], [0, -1, 0])
        np.testing.assert_allclose(R, [[1, 0, 0], [0, 0, -1], [0, 1, 0]], atol=1e-12)
        with self.assertRaises(H.HandleDataError):
            H.handle_frame([0, 1, 0], [0, -1, 0])

    def test_nearest_index_matches_scaled_intrinsics(self):
        # 224 -> 448: output pixel u comes from u // 2, and a point at the depth camera's
        # principal point lands at the colour camera's.
        np.testing.assert_array_equal(H._nearest_index(448, 224), np.arange(448) // 2)
        k = H._scaled({"fx": 100, "fy": 100, "cx": 111.5, "cy": 111.5, "width": 224,
                       "height": 224}, 448, 448)
        self.assertEqual((k["fx"], k["cx"]), (200, 223.5))


class Splits(unittest.TestCase):
    def test_train_and_test_are_disjoint_by_construction(self):
        seen = {s: {"handles": set(), "leaf": set(), "wall": set(), "colour": set()}
                for s in H.SPLITS}
        for split in H.SPLITS:
            for i in range(60):
                _, facts = H.scene_document(split, 1, i, FRAMES)
                h = facts["handle"]
                self.assertEqual(H.handle_split(h), split, h)
                self.assertTrue(0.86 <= h["height"] <= 1.22)
                shape = (h["type"], h.get("length"), h["diameter"], h["standoff"])
                seen[split]["handles"].add(shape)
                seen[split]["leaf"].add(facts["leaf"])
                seen[split]["wall"].add(facts["wall"])
                seen[split]["colour"].add(facts["handle_colour"])
        for key in ("handles", "leaf", "wall", "colour"):
            self.assertFalse(seen["train"][key] & seen["test"][key], key)
        # every dimension of a test handle lies outside every training band
        for t, length, diameter, standoff in seen["test"]["handles"]:
            self.assertNotEqual(H.band_split(f"{t}_diameter", diameter), "train")
            self.assertNotEqual(H.band_split(f"{t}_standoff", standoff), "train")
            if t == "lever":
                self.assertNotEqual(H.band_split("lever_length", length), "train")
        self.assertEqual({t for t, *_ in seen["test"]["handles"]}, {"lever", "knob"})

    def test_same_seed_other_split_is_another_scene(self):
        a, _ = H.scene_document("train", 4, 0, FRAMES)
        b, _ = H.scene_document("test", 4, 0, FRAMES)
        self.assertNotEqual(a["arm"]["poses"], b["arm"]["poses"])
        self.assertEqual(a, H.scene_document("train", 4, 0, FRAMES)[0])


@unittest.skipUnless(LINTEL.exists(), f"{LINTEL} not built")
class Rendered(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="handle_data_")
        cls.out = Path(cls.tmp) / "train"
        cls.seed = seed_with_negative("train")
        cls.folders = H.render(cls.out, 2, cls.seed, "train", lintel=LINTEL,
                               frames_per_scene=FRAMES, progress=False)
        cls.samples = H.HandleSamples(cls.folders)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def test_samples(self):
        self.assertEqual(len(self.samples), sum(
            H.scene_document("train", self.seed, i, FRAMES)[0]["frames"] for i in range(2)))
        s = self.samples[0]
        self.assertEqual(s["color"].shape, (448, 448, 3))
        self.assertEqual(s["color"].dtype, np.uint8)
        self.assertEqual(s["depth"].shape, (448, 448))
        self.assertEqual(s["depth"].dtype, np.float32)
        self.assertEqual(s["target"].shape, (5, 448, 448))
        self.assertEqual(s["camera"]["width"], 448)
        self.assertEqual(s["source"]["dataset"], str(self.folders[0]))

    def test_peak_at_projected_centre_inside_label_box(self):
        checked = 0
        for i in range(len(self.samples)):
            s = self.samples[i]
            h = s["handle"]
            if h is None:
                continue
            t = s["target"]
            u, v = h["pixel"]
            peak = np.unravel_index(np.argmax(t[0]), t[0].shape)
            self.assertEqual(peak, (int(round(v)), int(round(u))), s["source"])
            self.assertGreater(t[0][peak], 0.8)
            # the projection of groundtruth.json's handle lands on the handle's own pixels
            box = s["handle_box"]
            if box is not None:
                self.assertTrue(box[0] <= u + 0.5 <= box[2] and box[1] <= v + 0.5 <= box[3],
                                (s["source"], h["pixel"], box))
                checked += 1
            # quaternion channels: unit length where written, the handle's, and zero elsewhere
            written = np.any(t[1:] != 0, axis=0)
            self.assertTrue(written[peak])
            q = t[1:, written]
            np.testing.assert_allclose(np.linalg.norm(q, axis=0), 1, atol=1e-5)
            np.testing.assert_allclose(q[:, 0], h["quaternion_xyzw"], atol=1e-6)
            self.assertTrue(np.all(t[0][written] >= np.exp(-2) - 1e-6))
            R = H.quat_to_matrix(h["quaternion_xyzw"])
            np.testing.assert_allclose(R[:, 0], h["axis_cam"], atol=1e-6)
            self.assertAlmostEqual(h["distance_m"], np.linalg.norm(h["position_cam"]))
            self.assertTrue(0.25 < h["distance_m"] < 2.2)
        self.assertGreater(checked, 2)

    def test_no_handle_frame_has_zero_target(self):
        empty = [self.samples[i] for i in range(len(self.samples))
                 if self.samples[i]["handle"] is None]
        self.assertTrue(empty, "the chosen seed has a frame aimed away from the handle")
        for s in empty:
            self.assertFalse(np.any(s["target"]))

    def test_occluded_handle_is_not_visible(self):
        # Scene 0 again with a box between the camera and the handle in its first frame that
        # sees the handle: the centre still projects into the image but is hidden.
        first = next(i for i in range(len(self.samples)) if self.samples[i]["handle"] is not None
                     and self.samples[i]["source"]["dataset"] == str(self.folders[0]))
        s = self.samples[first]
        gt = json.loads((self.folders[0] / "groundtruth.json").read_text())
        handle = np.array(gt["doors"][0]["handle"]["position"])
        eye = np.array(gt["frames"][s["source"]["frame"]]["sensors"]["color"]
                       ["T_world_sensor"]["xyz"])
        doc, _ = H.scene_document("train", self.seed, 0, FRAMES)
        doc = copy.deepcopy(doc)
        doc["arm"]["poses"] = [doc["arm"]["poses"][s["source"]["frame"]]]
        doc["frames"] = 1
        mid = eye + 0.5 * (handle - eye)
        doc["scene"]["boxes"] = [{"id": "blocker", "center": mid.round(4).tolist(),
                                  "size": [0.2, 0.2, 0.2], "material": "clutter"}]
        folder = Path(self.tmp) / "occluded"
        scenario = Path(self.tmp) / "occluded.yaml"
        scenario.write_text(to_yaml(doc))
        subprocess.run([str(LINTEL), "sim", str(scenario), "--out", str(folder), "-q"],
                       check=True)
        hidden = H.HandleSamples([folder])[0]
        self.assertIsNone(hidden["handle"])
        self.assertFalse(np.any(hidden["target"]))

    def test_resume_renders_nothing_twice(self):
        stamp = [(f / "groundtruth.json").stat().st_mtime_ns for f in self.folders]
        # a second call finds both scenes complete: a lintel that always fails is never run
        again = H.render(self.out, 2, self.seed, "train", lintel="/bin/false",
                         frames_per_scene=FRAMES, progress=False)
        self.assertEqual(again, self.folders)
        self.assertEqual(stamp, [(f / "groundtruth.json").stat().st_mtime_ns
                                 for f in self.folders])
        with self.assertRaises(H.HandleDataError):  # another seed into the same folder
            H.render(self.out, 2, self.seed + 1, "train", lintel=LINTEL,
                     frames_per_scene=FRAMES, progress=False)
        # an incomplete scene (its ground truth lost) is rendered again, the other kept
        (self.folders[1] / "groundtruth.json").unlink()
        frames = H.scene_document("train", self.seed, 1, FRAMES)[0]["frames"]
        self.assertFalse(H.dataset_complete(self.folders[1], frames))
        H.render(self.out, 2, self.seed, "train", lintel=LINTEL, frames_per_scene=FRAMES,
                 progress=False)
        self.assertTrue((self.folders[1] / "groundtruth.json").exists())
        self.assertEqual(stamp[0], (self.folders[0] / "groundtruth.json").stat().st_mtime_ns)


if __name__ == "__main__":
    unittest.main()
