#!/usr/bin/python3
"""Simulated RGB-D training data for the handle heat-map network (issue 18).

The network is the handle paper's MobileIsometryDet (/work/shared/papers/door-handle-cnn-rgbd.md):
a 448 x 448 input and a 448 x 448 x 5 output, channel 0 the probability that a pixel is the
handle's centre and channels 1-4 the handle's orientation as a quaternion. This module makes
the data for it in two steps:

- ``render(out_dir, scenes, seed, split)`` writes one random scenario YAML per scene (one wall
  with one door carrying a lever or a knob, distractors, clutter, occluders, a colour camera and
  a depth camera mounted identically on the simulator's ``arm``, one 6-DoF viewpoint per frame)
  and runs ``lintel sim`` on each, giving one lintel dataset folder per scene
  (docs/formats.md: ``color/``, ``depth/``, ``labels/``, ``groundtruth.json``).
- ``HandleSamples(dataset_dirs)`` reads those folders and gives per frame the colour image, the
  registered depth, the 5-channel target and the handle's pose in the camera optical frame.

``split`` "train" and "test" are held out by construction: the scene's random stream is keyed
on the split and the seed, and the handle dimensions (lever length, bar diameter, knob diameter,
standoff) and the colours of leaves, walls, casings and handles come from disjoint bands /
colour families per split (``HANDLE_BANDS``, ``PALETTES``). docs/learn.md, "Handle heat-map
data", describes what is varied and the target definition.

Usage:
    /usr/bin/python3 -m learn.handle_data render --out /work/data-handles/train --split train \
        --scenes 300 --seed 1
    /usr/bin/python3 -m learn.handle_data stats /work/data-handles/train
"""

from __future__ import annotations

import argparse
import concurrent.futures
import csv
import json
import math
import os
import random
import subprocess
import sys
import time
from pathlib import Path

import cv2
import numpy as np
import yaml

from learn.synth import CorePool, Materials, hsv, r3, to_yaml

REPO = Path(__file__).resolve().parent.parent
SPLITS = ("train", "test")
SET_FILE = "handle_set.json"
GENERATOR = "learn/handle_data.py v1"

# Handle dimensions per split, metres: interleaved bands, so that test shapes are neither all
# larger nor all smaller than the training shapes, but never inside a training band.
HANDLE_BANDS = {
    "train": {
        "lever_length": [(0.09, 0.11), (0.13, 0.15)],
        "lever_diameter": [(0.015, 0.019), (0.022, 0.025)],
        "lever_standoff": [(0.045, 0.056), (0.066, 0.074)],
        "knob_diameter": [(0.045, 0.052), (0.058, 0.064)],
        "knob_standoff": [(0.055, 0.064), (0.072, 0.078)],
    },
    "test": {
        "lever_length": [(0.11, 0.13), (0.15, 0.17)],
        "lever_diameter": [(0.019, 0.022), (0.025, 0.028)],
        "lever_standoff": [(0.056, 0.066), (0.074, 0.082)],
        "knob_diameter": [(0.052, 0.058), (0.064, 0.070)],
        "knob_standoff": [(0.064, 0.072), (0.078, 0.085)],
    },
}

# Colour families per split as HSV boxes (h, s, v ranges in sRGB 0..1, hue wrapping at 1);
# the boxes of one split never overlap those of the other for the same surface.
PALETTES = {
    "train": {
        "leaf": {"white": ((0, 1), (0, 0.06), (0.85, 0.97)),
                 "light_wood": ((0.05, 0.10), (0.35, 0.60), (0.60, 0.85)),
                 "blue_green": ((0.30, 0.70), (0.40, 0.90), (0.35, 0.85))},
        "wall": {"off_white": ((0, 1), (0, 0.05), (0.86, 0.97)),
                 "beige": ((0.08, 0.15), (0.12, 0.30), (0.75, 0.92))},
        "handle": {"silver": ((0, 1), (0, 0.04), (0.60, 0.85)),
                   "brass": ((0.10, 0.14), (0.45, 0.70), (0.65, 0.90))},
    },
    "test": {
        "leaf": {"grey": ((0, 1), (0, 0.06), (0.30, 0.70)),
                 "dark_wood": ((0.05, 0.10), (0.40, 0.70), (0.25, 0.50)),
                 "red_purple": ((0.75, 0.98), (0.40, 0.90), (0.35, 0.85))},
        "wall": {"light_grey": ((0, 1), (0, 0.05), (0.55, 0.80)),
                 "pastel_blue_green": ((0.30, 0.65), (0.12, 0.30), (0.70, 0.90))},
        "handle": {"black": ((0, 1), (0, 0.05), (0.03, 0.12)),
                   "bronze": ((0.05, 0.09), (0.40, 0.65), (0.25, 0.45))},
    },
}

SENSOR_MODELS = (("kinect", 0.4), ("tof", 0.35), ("lidar", 0.25))
SIZE = 448
NO_HANDLE_FRACTION = 0.15    # frames aimed away from the handle
SIGMA_M = 0.02               # heat-map sigma on the handle, metres (docs/learn.md)
SIGMA_MIN_PX = 2.0           # ... but never below this many pixels
QUAT_RADIUS_SIGMAS = 2.0     # quaternion channels written within this many sigmas
VIS_WINDOW_PX = 2            # depth window radius at the projected centre (visibility)
VIS_HANDLE_RADIUS_M = 0.035  # the ray to the centre meets the handle at most this far before it
VIS_TOL_M = 0.03             # + this + 1 % of the distance for depth noise and quantisation


class HandleDataError(Exception):
    pass


# --------------------------------------------------------------------------------------------
# geometry


def look_at(eye, target, roll):
    """Rotation (columns = optical x right, y down, z forward in the world) of a camera at
    `eye` looking at `target`, rolled by `roll` radians about its optical axis."""
    z = np.asarray(target, float) - np.asarray(eye, float)
    z /= np.linalg.norm(z)
    x = np.cross(z, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    c, s = math.cos(roll), math.sin(roll)
    return np.stack([c * x + s * y, -s * x + c * y, z], axis=1)


def rpy_deg(R):
    """[roll, pitch, yaw] in degrees with R = Rz(yaw) Ry(pitch) Rx(roll) (sensor.yaml mounts)."""
    pitch = -math.asin(max(-1.0, min(1.0, R[2, 0])))
    roll = math.atan2(R[2, 1], R[2, 2])
    yaw = math.atan2(R[1, 0], R[0, 0])
    return [round(math.degrees(a), 4) for a in (roll, pitch, yaw)]


def quat_to_matrix(q):
    x, y, z, w = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def matrix_to_quat(R):
    """Unit quaternion [x, y, z, w] of a rotation matrix, with w >= 0 (q and -q are the same
    rotation; the target uses this sign)."""
    t = np.trace(R)
    if t > 0:
        s = 2.0 * math.sqrt(t + 1.0)
        q = [(R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s, s / 4]
    else:
        i = int(np.argmax(np.diag(R)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * math.sqrt(1.0 + R[i, i] - R[j, j] - R[k, k])
        q = [0.0] * 4
        q[i] = s / 4
        q[j] = (R[j, i] + R[i, j]) / s
        q[k] = (R[k, i] + R[i, k]) / s
        q[3] = (R[k, j] - R[j, k]) / s
    q = np.array(q) / np.linalg.norm(q)
    return q if q[3] >= 0 else -q


def handle_frame(axis_cam, up_cam):
    """The handle frame in the camera optical frame: x = the groundtruth axis (a lever: along
    the bar from the spindle to its free end, which points towards the hinge; a knob: out of
    the door face), z = the world's up made orthogonal to x, y = z x x."""
    x = np.asarray(axis_cam, float) / np.linalg.norm(axis_cam)
    z = np.asarray(up_cam, float) - np.dot(up_cam, x) * x
    if np.linalg.norm(z) < 0.1:
        raise HandleDataError("handle axis is vertical: the handle frame is undefined")
    z /= np.linalg.norm(z)
    return np.stack([x, np.cross(z, x), z], axis=1)


# --------------------------------------------------------------------------------------------
# scene generation


def _pick(rng, bands):
    """A value from one of the half-open bands [a, b), to 0.1 mm."""
    a, b = rng.choice(bands)
    return min(round(rng.uniform(a, b), 4), round(b - 1e-4, 4))


def _colour(rng, family):
    (h0, h1), (s0, s1), (v0, v1) = family
    return hsv(rng.uniform(h0, h1), rng.uniform(s0, s1), rng.uniform(v0, v1))


def band_split(kind, value):
    """The split whose band for `kind` (a HANDLE_BANDS key) holds `value`, or None."""
    for split in SPLITS:
        if any(a <= value < b for a, b in HANDLE_BANDS[split][kind]):
            return split
    return None


def handle_split(handle):
    """The split a scenario `handle:` entry belongs to: the one all its dimensions come from,
    or None when they are not all from the same split's bands."""
    t = handle["type"]
    kinds = {"diameter": f"{t}_diameter", "standoff": f"{t}_standoff"}
    if t == "lever":
        kinds["length"] = "lever_length"
    splits = {band_split(kind, handle[key]) for key, kind in kinds.items()}
    return splits.pop() if len(splits) == 1 else None


def scene_rng(split, seed, index):
    return random.Random(f"lintel-handle-data/{split}/{seed}/{index}")


class HandleScene:
    """One scene: a wall along world x (front face towards +y, where the camera is) with a
    door carrying the scene's only handle, a room behind it, distractors and clutter."""

    def __init__(self, rng, split):
        self.rng = rng
        self.split = split
        self.pal = PALETTES[split]
        self.mats = Materials()
        self.boxes = []
        self.people = []

    def material(self, name, surface, texture="none", specular=False):
        fam = self.rng.choice(sorted(self.pal[surface]))
        self.mats.add(name, _colour(self.rng, self.pal[surface][fam]), texture, specular)
        return name, fam

    def build(self):
        rng = self.rng
        L = rng.uniform(5.0, 8.0)
        T = rng.uniform(0.1, 0.2)
        H = rng.uniform(2.4, 3.0)
        self.T = T
        wall_mat, self.wall_family = self.material("wall", "wall",
                                                   rng.choice(["none", "none", "noise"]))
        leaf_tex = {"white": "none", "grey": "noise"}
        leaf_mat, self.leaf_family = self.material("leaf", "leaf")
        if "wood" in self.leaf_family:
            self.mats.table["leaf"]["texture"] = rng.choice(["wood", "wood", "noise"])
        else:
            self.mats.table["leaf"]["texture"] = leaf_tex.get(self.leaf_family,
                                                              rng.choice(["none", "noise"]))
        frame_mat, _ = self.material("casing", rng.choice(["wall", "leaf"]))
        floor_v = rng.uniform(0.2, 0.8)
        self.mats.add("floor_main", hsv(rng.random(), rng.uniform(0, 0.4), floor_v),
                      rng.choice(["wood", "noise", "none"]))

        # the door with the handle: opening centred within +-1 m of x = 0
        width = rng.uniform(0.8, 1.0)
        x0 = rng.uniform(-1.0, 1.0) - width / 2
        self.hinge = rng.choice(["left", "right"])
        swing = rng.choice(["push", "pull"])
        angle = 0.0 if rng.random() < 0.7 else rng.uniform(3, 30)
        inset = rng.uniform(-0.01, 0.03)
        htype = "lever" if rng.random() < 0.65 else "knob"
        bands = HANDLE_BANDS[self.split]
        handle = {"type": htype, "height": round(rng.uniform(0.86, 1.22), 3),
                  "diameter": _pick(rng, bands[f"{htype}_diameter"]),
                  "standoff": _pick(rng, bands[f"{htype}_standoff"]),
                  "rose_diameter": round(rng.uniform(0.04, 0.07), 3),
                  "edge_offset": round(rng.uniform(0.055, 0.08), 3), "faces": "front"}
        if htype == "lever":
            handle["length"] = _pick(rng, bands["lever_length"])
        hmat, self.handle_family = self.material("handle", "handle", specular=rng.random() < 0.7)
        handle["material"] = hmat
        self.handle = handle
        door = {"id": "door0", "hinge": self.hinge, "swing": swing, "angle_deg": round(angle, 2),
                "thickness": round(rng.uniform(0.035, 0.05), 3), "inset": round(inset, 3),
                "material": leaf_mat, "handle": handle}
        opening = {"id": "doorway0", "kind": "doorway", "offset": round(x0 + L / 2, 3),
                   "width": round(width, 3), "height": round(rng.uniform(2.0, 2.1), 3),
                   "door": door}
        if rng.random() < 0.75:
            opening["casing"] = {"width": round(rng.uniform(0.05, 0.09), 3),
                                 "depth": round(rng.uniform(0.01, 0.02), 3),
                                 "material": frame_mat}
        openings = [opening]
        self.handle_world = self.handle_position(x0, width, angle, swing, inset, handle)

        # a distractor on the same wall: empty doorway, window or a door without a handle
        k = rng.random()
        side = rng.choice([-1, 1])
        dx = side * rng.uniform(width / 2 + 0.5, 1.8)
        w2 = rng.uniform(0.7, 1.0)
        a2 = x0 + width / 2 + dx - w2 / 2
        if -L / 2 + 0.3 < a2 and a2 + w2 < L / 2 - 0.3:
            extra = {"id": "opening1", "offset": round(a2 + L / 2, 3), "width": round(w2, 3)}
            if k < 0.25:
                extra["kind"] = "doorway"
            elif k < 0.55:
                extra.update({"kind": "window", "sill": round(rng.uniform(0.8, 1.0), 3),
                              "height": round(rng.uniform(0.8, 1.2), 3)})
            elif k < 0.7:
                extra.update({"kind": "doorway", "door": {
                    "id": "door1", "hinge": rng.choice(["left", "right"]), "angle_deg": 0,
                    "material": leaf_mat}})
            else:
                extra = None
            if extra is not None:
                openings.append(extra)
        D = rng.uniform(2.5, 4.0)
        walls = [
            {"id": "front", "start": [-L / 2, 0], "end": [L / 2, 0], "height": round(H, 3),
             "thickness": round(T, 3), "material": wall_mat,
             "openings": sorted(openings, key=lambda o: o["offset"])},
            {"id": "back", "start": [-L / 2, -D], "end": [L / 2, -D], "height": round(H, 3),
             "material": wall_mat},
            {"id": "left", "start": [-L / 2, 5.0], "end": [-L / 2, -D], "height": round(H, 3),
             "material": wall_mat},
            {"id": "right", "start": [L / 2, -D], "end": [L / 2, 5.0], "height": round(H, 3),
             "material": wall_mat},
        ]
        for w in walls:
            w["start"], w["end"] = r3(w["start"]), r3(w["end"])
        self.walls = walls

        # clutter in front of the wall (may hide the handle in some views) and people
        hx = self.handle_world[0]
        self.footprints = []
        for i in range(rng.choice([0, 1, 1, 2, 3])):
            sx, sy, sz = rng.uniform(0.2, 0.7), rng.uniform(0.2, 0.6), rng.uniform(0.3, 1.3)
            c = (hx + rng.uniform(-1.8, 1.8), T / 2 + sy / 2 + rng.uniform(0.05, 1.2))
            if abs(c[0] - hx) < 0.35 + sx / 2 and c[1] < 0.5:
                continue  # not in front of the handle's leaf where the camera comes close
            self.mats.add(f"clutter{i}", hsv(rng.random(), rng.uniform(0, 0.8),
                                             rng.uniform(0.15, 0.9)),
                          rng.choice(["none", "noise", "wood"]))
            self.boxes.append({"id": f"box{i}", "center": r3([c[0], c[1], sz / 2]),
                               "size": r3([sx, sy, sz]), "yaw_deg": round(rng.uniform(-20, 20), 1),
                               "material": f"clutter{i}"})
            self.footprints.append((c[0], c[1], max(sx, sy) / 2 + 0.1))
        if rng.random() < 0.1:
            y = rng.uniform(0.8, 2.0)
            self.people.append({"id": "passer_by", "radius": 0.22, "height": 1.75,
                                "waypoints": [r3([hx - 2.5, y]), r3([hx + 2.5, y])],
                                "speed": rng.uniform(0.4, 1.0), "start_time": 0, "loop": True,
                                "material": "person"})

    def handle_position(self, x0, width, angle, swing, inset, handle):
        """Approximate world position of the handle (the simulator's groundtruth has the exact
        one); used only to aim the camera."""
        hinge_x = x0 + width if self.hinge == "left" else x0
        along = np.array([-1.0 if self.hinge == "left" else 1.0, 0.0])
        out = np.array([0.0, 1.0])
        a = math.radians(angle) * (1 if swing == "push" else -1) * (-along[0])
        rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
        along, out = rot @ along, rot @ out
        H = np.array([hinge_x, self.T / 2 - inset])
        grasp = width - handle["edge_offset"]
        if handle["type"] == "lever":
            grasp -= handle["length"] / 2
        p = H + grasp * along + handle["standoff"] * out
        self.handle_out = np.array([out[0], out[1], 0.0])
        return np.array([p[0], p[1], handle["height"]])

    def camera_pose(self, fx, positive):
        """A 6-DoF camera pose (arm pose dict), or None when no free spot was found."""
        rng = self.rng
        h = self.handle_world
        n = self.handle_out
        t = np.array([-n[1], n[0], 0.0])
        for _ in range(40):
            d = math.exp(rng.uniform(math.log(0.3), math.log(2.0)))
            az = math.radians(rng.uniform(-65, 65))
            el = math.radians(rng.uniform(-25, 40))
            eye = h + d * (math.cos(el) * (math.cos(az) * n + math.sin(az) * t)
                           + math.sin(el) * np.array([0.0, 0.0, 1.0]))
            if not (0.3 <= eye[2] <= 1.9) or eye[1] < self.T / 2 + 0.12:
                continue
            if any(math.hypot(eye[0] - cx, eye[1] - cy) < r for cx, cy, r in self.footprints):
                continue
            roll = math.radians(rng.gauss(0, 6))
            if positive:
                # where the handle should land: anywhere, sometimes near the border
                lim = 0.95 if rng.random() < 0.2 else 0.7
                u, v = (rng.uniform(-lim, lim) * SIZE / 2 for _ in range(2))
                R = look_at(eye, h, 0.0)
                target = h - d * (u / fx) * R[:, 0] - d * (v / fx) * R[:, 1]
            else:
                # the plain wall, the hinge side, the floor: the handle must be out of view
                target = np.array([h[0] + rng.choice([-1, 1]) * rng.uniform(0.7, 2.5),
                                   rng.uniform(0.0, 0.3), rng.uniform(0.1, 2.2)])
            R = look_at(eye, target, roll)
            pc = R.T @ (h - eye)
            if not positive:
                margin = 60.0
                if pc[2] > 0 and abs(fx * pc[0] / pc[2]) < SIZE / 2 + margin \
                        and abs(fx * pc[1] / pc[2]) < SIZE / 2 + margin:
                    continue
            return {"xyz": r3(eye), "rpy_deg": rpy_deg(R)}
        return None

    def document(self, name, frames):
        """The scenario YAML document with `frames` viewpoints."""
        rng = self.rng
        hfov = math.radians(rng.uniform(55, 75))
        fx = round(SIZE / 2 / math.tan(hfov / 2), 2)
        cx, cy = round(223.5 + rng.uniform(-4, 4), 2), round(223.5 + rng.uniform(-4, 4), 2)
        intr = {"width": SIZE, "height": SIZE, "fx": fx, "fy": fx, "cx": cx, "cy": cy}
        model = rng.choices([m for m, _ in SENSOR_MODELS], [w for _, w in SENSOR_MODELS])[0]
        mount = {"xyz": [0, 0, 0], "rpy_deg": [0, 0, 0]}
        depth = {"model": model, "mount": mount, "intrinsics": intr}
        if model == "lidar":  # phone LiDAR resolution: half the colour camera's, same view
            depth["intrinsics"] = {"width": SIZE // 2, "height": SIZE // 2, "fx": fx / 2,
                                   "fy": fx / 2, "cx": (cx + 0.5) / 2 - 0.5,
                                   "cy": (cy + 0.5) / 2 - 0.5}
        poses, kinds = [], []
        for _ in range(frames):
            positive = rng.random() >= NO_HANDLE_FRACTION
            pose = self.camera_pose(fx, positive)
            if pose is not None:
                poses.append(pose)
                kinds.append(positive)
        if not poses:
            return None
        az, el = rng.uniform(0, math.tau), math.radians(rng.uniform(25, 85))
        amb = rng.uniform(0.2, 0.6)
        scene = {"floor": {"material": "floor_main"},
                 "light": {"direction": r3([math.cos(el) * math.cos(az),
                                            math.cos(el) * math.sin(az), -math.sin(el)]),
                           "ambient": round(amb, 3),
                           "diffuse": round(min(rng.uniform(0.4, 0.9), 1.35 - amb), 3)},
                 "walls": self.walls}
        if self.boxes:
            scene["boxes"] = self.boxes
        if self.people:
            scene["occluders"] = self.people
        color = {"mount": mount, "intrinsics": intr,
                 "noise_sigma": round(rng.uniform(0.004, 0.02), 4)}
        return {
            "name": name,
            "description": f"{GENERATOR} {self.split}: {self.handle['type']} handle, "
                           f"{model} depth, {sum(kinds)} of {len(kinds)} frames aimed at it",
            "frames": len(poses), "rate_hz": 1, "materials": self.mats.table, "scene": scene,
            # A one-beam laser: with a laser the simulator writes its (tiny) scan as cloud/
            # instead of the depth camera's organised cloud (2.4 MB a frame at 448 x 448).
            "sensors": {"color": color, "depth": depth,
                        "laser": {"mount": {"xyz": [0, 0, 0.3], "rpy_deg": [0, 0, 0]},
                                  "fov_deg": 1, "step_deg": 1, "tilt_min_deg": 0,
                                  "tilt_max_deg": 0}},
            "main_sensor": "color",
            "trajectory": {"type": "static", "pose": [0, 0, 0]},
            "odometry": {"x_sigma_per_sqrt_m": 0, "y_sigma_per_sqrt_m": 0,
                         "yaw_sigma_deg_per_sqrt_m": 0},
            "arm": {"sensors": ["color", "depth"], "poses": poses},
        }


def scene_document(split, seed, index, frames_per_scene):
    """(scenario document, facts) of scene `index` of a split; the same arguments always give
    the same document. `facts` names the handle, the colour families and the depth model."""
    if split not in SPLITS:
        raise ValueError(f"split must be one of {SPLITS}, not {split!r}")
    rng = scene_rng(split, seed, index)
    for _ in range(20):
        scene = HandleScene(rng, split)
        scene.build()
        doc = scene.document(f"handle_{split}_{index:05d}", frames_per_scene)
        if doc is not None:
            facts = {"handle": scene.handle, "leaf": scene.leaf_family,
                     "wall": scene.wall_family, "handle_colour": scene.handle_family,
                     "depth_model": doc["sensors"]["depth"]["model"]}
            return doc, facts
    raise HandleDataError(f"{split} scene {index}: could not place a camera")


# --------------------------------------------------------------------------------------------
# rendering


def dataset_complete(folder, frames):
    """True when `folder` is a finished lintel dataset of `frames` frames whose files exist and
    whose ground truth says which handles each camera sees (frames[].handles_in_view, what
    `lintel eval --metrics handles` scores against; older renders lack it and are redone)."""
    folder = Path(folder)
    try:
        meta = yaml.safe_load((folder / "sensor.yaml").read_text())
        gt = json.loads((folder / "groundtruth.json").read_text())
        with open(folder / "frames.csv") as f:
            rows = list(csv.DictReader(f))
    except (OSError, ValueError, yaml.YAMLError):
        return False
    if not isinstance(meta, dict) or meta.get("format") != "lintel-dataset":
        return False
    if len(rows) != frames or len(gt.get("frames", [])) != frames:
        return False
    if not all("handles_in_view" in f for f in gt["frames"]):
        return False
    if (meta.get("sensors") or {}).get("color", {}).get("mount") != "arm":
        return False  # before sensor.yaml said that the cameras ride on the arm
    return all(not row.get(c) or (folder / row[c]).is_file()
               for row in rows for c in ("depth", "color"))


def _render_one(lintel, scenario, out, sim_seed, cores):
    core = cores.q.get()
    try:
        cmd = [str(lintel), "sim", str(scenario), "--out", str(out), "--seed", str(sim_seed), "-q"]
        if core is not None:
            cmd = [cores.taskset, "-c", str(core)] + cmd
        t0 = time.monotonic()
        proc = subprocess.run(cmd, capture_output=True, text=True)
        elapsed = time.monotonic() - t0
    finally:
        cores.q.put(core)
    if proc.returncode != 0:
        raise HandleDataError(f"lintel sim failed (exit {proc.returncode}) on {scenario}: "
                              f"{(proc.stderr or proc.stdout).strip()[-2000:]}")
    return elapsed


def render(out_dir, scenes, seed, split, lintel="build/lintel", frames_per_scene=10, jobs=2,
           progress=True):
    """Renders scenes 0..scenes-1 of `split` into `out_dir` and returns their dataset folders.

    Writes `out_dir/scenarios/sNNNNN.yaml` and the dataset `out_dir/sNNNNN/` per scene, and
    `out_dir/handle_set.json` (split, seed, frames_per_scene, generator). A scene is skipped
    when its dataset is complete (`dataset_complete`) and its scenario file is the one this
    code generates, so an interrupted render resumes where it stopped (the simulator writes
    into `sNNNNN.partial` and renames at the end) and a changed generator re-renders. A folder made with another
    split, seed or frames_per_scene is refused. At most `jobs` (<= 2) simulators run at once,
    each pinned to its own core."""
    if split not in SPLITS:
        raise ValueError(f"split must be one of {SPLITS}, not {split!r}")
    if not 1 <= jobs <= 2:
        raise ValueError("jobs must be 1 or 2")
    lintel = Path(lintel)
    if not lintel.is_absolute():
        lintel = (REPO / lintel) if not lintel.exists() else lintel.resolve()
    if not lintel.exists():
        raise HandleDataError(f"{lintel} not found (build the lintel target first)")
    out_dir = Path(out_dir)
    (out_dir / "scenarios").mkdir(parents=True, exist_ok=True)
    params = {"generator": GENERATOR, "split": split, "seed": seed,
              "frames_per_scene": frames_per_scene}
    set_file = out_dir / SET_FILE
    if set_file.exists():
        old = json.loads(set_file.read_text())
        if {k: old.get(k) for k in params} != params:
            raise HandleDataError(f"{out_dir} holds another set ({old}); not mixing in {params}")
    else:
        set_file.write_text(json.dumps(params, indent=1) + "\n")

    folders, todo = [], []
    for i in range(scenes):
        doc, _ = scene_document(split, seed, i, frames_per_scene)
        folder = out_dir / f"s{i:05d}"
        folders.append(folder)
        scenario = out_dir / "scenarios" / f"s{i:05d}.yaml"
        text = f"# {GENERATOR}, split {split}, seed {seed}, scene {i}\n" + to_yaml(doc)
        if scenario.exists() and scenario.read_text() == text and \
                dataset_complete(folder, doc["frames"]):
            continue
        scenario.write_text(text)
        todo.append((i, scenario, folder, doc["frames"]))
    if progress:
        print(f"{split}: {scenes - len(todo)} of {scenes} scenes already complete, "
              f"rendering {len(todo)}", file=sys.stderr, flush=True)
    cores = CorePool(jobs)
    t0 = time.monotonic()
    done = frames = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = {pool.submit(_render_one, lintel, scenario, folder,
                               (seed * 1000003 + i * 7919 + (0 if split == "train" else 1))
                               % 2 ** 32, cores): (i, n)
                   for i, scenario, folder, n in todo}
        try:
            for fut in concurrent.futures.as_completed(futures):
                fut.result()
                done += 1
                frames += futures[fut][1]
                if progress:
                    wall = time.monotonic() - t0
                    eta = wall / done * (len(todo) - done)
                    print(f"{split}: {done}/{len(todo)} scenes, {frames} frames, {wall:.0f} s, "
                          f"eta {eta / 60:.1f} min", file=sys.stderr, flush=True)
        except BaseException:
            for f in futures:
                f.cancel()
            raise
    return folders


# --------------------------------------------------------------------------------------------
# samples


def _nearest_index(n_out, n_in):
    """Source index of each output pixel when an image of n_in pixels is stretched to n_out
    (pixel centres aligned: the same mapping as scaling intrinsics by n_out / n_in)."""
    return np.minimum(((np.arange(n_out) + 0.5) * n_in / n_out).astype(np.int64), n_in - 1)


def _scaled(k, width, height):
    sx, sy = width / k["width"], height / k["height"]
    return {"fx": k["fx"] * sx, "fy": k["fy"] * sy, "cx": (k["cx"] + 0.5) * sx - 0.5,
            "cy": (k["cy"] + 0.5) * sy - 0.5, "width": width, "height": height}


def _pose(entry):
    t = np.asarray(entry["xyz"], float)
    return quat_to_matrix(entry["quat_xyzw"]), t


class _Dataset:
    def __init__(self, folder):
        self.folder = Path(folder)
        meta = yaml.safe_load((self.folder / "sensor.yaml").read_text())
        sensors = meta.get("sensors", {}) if isinstance(meta, dict) else {}
        if "color" not in sensors or "depth" not in sensors:
            raise HandleDataError(f"{folder}: needs a color and a depth sensor")
        self.color_k = sensors["color"]["intrinsics"]
        self.depth_k = sensors["depth"]["intrinsics"]
        self.depth_scale = float(sensors["depth"]["depth_scale"])
        if sensors["color"]["T_base_sensor"] != sensors["depth"]["T_base_sensor"] or \
                any(abs(a - b) > 1e-3 for a, b in zip(
                    _scaled(self.depth_k, self.color_k["width"], self.color_k["height"]).values(),
                    _scaled(self.color_k, self.color_k["width"], self.color_k["height"]).values())):
            raise HandleDataError(f"{folder}: depth is not registered to the colour camera "
                                  "(different mount or field of view)")
        with open(self.folder / "frames.csv") as f:
            self.rows = [r for r in csv.DictReader(f) if r["color"] and r["depth"]]
        gt = json.loads((self.folder / "groundtruth.json").read_text())
        self.gt_frames = {fr["frame"]: fr for fr in gt["frames"]}
        self.handles = [(d["handle"]["position"], d["handle"]["axis"], d["handle"]["type"])
                        for d in gt["doors"] if d.get("handle")]


class HandleSamples:
    """Frames of lintel datasets (colour + registered depth + groundtruth.json) as training
    samples for the handle heat-map network, stretched to size x size.

    `[i]` is a dict:
    - `color`: uint8 [size, size, 3] BGR; `depth`: float32 [size, size] metres, 0 = no return,
      registered to the colour camera (nearest neighbour when the depth camera is coarser);
    - `target`: float32 [5, size, size]: channel 0 a Gaussian of peak 1 at the projected
      handle centre, sigma = max(SIGMA_MIN_PX, f * SIGMA_M / z) pixels (truncated at 4 sigma);
      channels 1-4 the quaternion x, y, z, w (w >= 0) of the handle frame (`handle_frame`) in
      the camera optical frame, within QUAT_RADIUS_SIGMAS sigmas of the centre, 0 elsewhere;
      all zero when no handle is visible;
    - `handle`: None when no handle is visible, else `position_cam` (m, optical frame),
      `axis_cam`, `quaternion_xyzw`, `distance_m` (camera centre to handle centre), `type`,
      `pixel` (u, v at this size) and `sigma_px`; with several visible handles the nearest;
    - `handle_box`: the simulator's label box [x0, y0, x1, y1] of the handle pixels at this size
      (None when it wrote none: no handle pixels, or fewer than 12);
    - `camera`: fx, fy, cx, cy, width, height at this size; `source`: dataset folder and frame.

    A handle is visible when its centre is in front of the camera, projects inside the image
    and is not hidden: the median of the valid depths within VIS_WINDOW_PX of the projected
    centre is no nearer than z - VIS_HANDLE_RADIUS_M - (VIS_TOL_M + 0.01 z) (the ray to the
    centre meets the handle's own surface first, at most a handle radius before the centre).
    Without a valid depth there (specular dropouts, out of the sensor's range) the simulator's
    handle label box decides: visible when the centre lies inside it."""

    def __init__(self, dataset_dirs, size=SIZE):
        if isinstance(dataset_dirs, (str, os.PathLike)):
            dataset_dirs = [dataset_dirs]
        self.size = size
        self.datasets = [_Dataset(d) for d in dataset_dirs]
        self.index = [(k, j) for k, ds in enumerate(self.datasets) for j in range(len(ds.rows))]

    def __len__(self):
        return len(self.index)

    def __getitem__(self, i):
        ds_k, row_k = self.index[i]
        ds = self.datasets[ds_k]
        row = ds.rows[row_k]
        frame = int(row["frame"])
        color = cv2.imread(str(ds.folder / row["color"]), cv2.IMREAD_COLOR)
        raw = cv2.imread(str(ds.folder / row["depth"]), cv2.IMREAD_UNCHANGED)
        if color is None or raw is None:
            raise HandleDataError(f"{ds.folder}: cannot read frame {frame}")
        depth = raw.astype(np.float32) * np.float32(ds.depth_scale)
        S = self.size
        depth = depth[_nearest_index(S, depth.shape[0])][:, _nearest_index(S, depth.shape[1])]
        if color.shape[:2] != (S, S):
            color = cv2.resize(color, (S, S), interpolation=cv2.INTER_AREA)
        cam = _scaled(ds.color_k, S, S)
        box = self._label_box(ds, row, cam)

        R, t = _pose(ds.gt_frames[frame]["sensors"]["color"]["T_world_sensor"])
        up_cam = R.T @ np.array([0.0, 0.0, 1.0])
        visible = []
        for position, axis, htype in ds.handles:
            p = R.T @ (np.asarray(position, float) - t)
            if p[2] <= 0:
                continue
            u = cam["fx"] * p[0] / p[2] + cam["cx"]
            v = cam["fy"] * p[1] / p[2] + cam["cy"]
            if not (-0.5 <= u < S - 0.5 and -0.5 <= v < S - 0.5):
                continue
            if not self._unoccluded(depth, u, v, p[2], box):
                continue
            a = R.T @ np.asarray(axis, float)
            q = matrix_to_quat(handle_frame(a, up_cam))
            visible.append({"position_cam": p, "axis_cam": a / np.linalg.norm(a),
                            "quaternion_xyzw": q, "distance_m": float(np.linalg.norm(p)),
                            "type": htype, "pixel": (float(u), float(v)),
                            "sigma_px": max(SIGMA_MIN_PX, cam["fx"] * SIGMA_M / p[2])})
        target = np.zeros((5, S, S), np.float32)
        for h in sorted(visible, key=lambda h: -h["distance_m"]):  # the nearest drawn last
            self._draw(target, h)
        return {"color": color, "depth": depth, "target": target,
                "handle": min(visible, key=lambda h: h["distance_m"]) if visible else None,
                "handle_box": box, "camera": cam,
                "source": {"dataset": str(ds.folder), "frame": frame}}

    @staticmethod
    def _label_box(ds, row, cam):
        """The handle's label box (class 1) scaled to the sample size, or None."""
        path = ds.folder / "labels" / (Path(row["color"]).stem + ".txt")
        if not path.exists():
            return None
        for line in path.read_text().splitlines():
            parts = line.split()
            if len(parts) == 5 and parts[0] == "1":
                cx, cy, w, h = (float(x) for x in parts[1:])
                W, H = cam["width"], cam["height"]
                return [(cx - w / 2) * W, (cy - h / 2) * H, (cx + w / 2) * W, (cy + h / 2) * H]
        return None

    @staticmethod
    def _unoccluded(depth, u, v, z, box):
        S = depth.shape[0]
        iu, iv = int(round(u)), int(round(v))
        r = VIS_WINDOW_PX
        win = depth[max(0, iv - r):min(S, iv + r + 1), max(0, iu - r):min(S, iu + r + 1)]
        valid = win[win > 0]
        if valid.size:
            return float(np.median(valid)) >= z - VIS_HANDLE_RADIUS_M - (VIS_TOL_M + 0.01 * z)
        return box is not None and box[0] <= u + 0.5 <= box[2] and box[1] <= v + 0.5 <= box[3]

    @staticmethod
    def _draw(target, h):
        S = target.shape[1]
        u, v = h["pixel"]
        s = h["sigma_px"]
        r = int(math.ceil(4 * s))
        u0, u1 = max(0, int(u) - r), min(S, int(u) + r + 2)
        v0, v1 = max(0, int(v) - r), min(S, int(v) + r + 2)
        du = np.arange(u0, u1, dtype=np.float32) - np.float32(u)
        dv = np.arange(v0, v1, dtype=np.float32) - np.float32(v)
        d2 = dv[:, None] ** 2 + du[None, :] ** 2
        g = np.exp(-d2 / np.float32(2 * s * s))
        g[d2 > (4 * s) ** 2] = 0
        patch = target[:, v0:v1, u0:u1]
        mine = g >= patch[0]
        patch[0] = np.where(mine, g, patch[0])
        inner = mine & (d2 <= (QUAT_RADIUS_SIGMAS * s) ** 2)
        for c in range(4):
            patch[1 + c][inner] = h["quaternion_xyzw"][c]


# --------------------------------------------------------------------------------------------
# command line


def stats(folders):
    """Counts of a rendered set: frames, frames with a visible handle, distance deciles, and
    how many visible handles have a label box that holds their projected centre."""
    samples = HandleSamples(folders)
    dist, types = [], {}
    boxed = inside = 0
    for i in range(len(samples)):
        s = samples[i]
        h, box = s["handle"], s["handle_box"]
        if h is not None:
            dist.append(h["distance_m"])
            types[h["type"]] = types.get(h["type"], 0) + 1
            if box is not None:
                boxed += 1
                u, v = h["pixel"]
                inside += box[0] <= u + 0.5 <= box[2] and box[1] <= v + 0.5 <= box[3]
    n = len(samples)
    dec = np.percentile(dist, range(0, 101, 10)).round(2).tolist() if dist else []
    hist = np.histogram(dist, bins=[0.2, 0.5, 0.8, 1.1, 1.4, 1.7, 2.0, 2.6])[0].tolist()
    return {"scenes": len(folders), "frames": n, "with_handle": len(dist),
            "without_handle": n - len(dist),
            "fraction_without_handle": round((n - len(dist)) / n, 3) if n else None,
            "types": types, "with_label_box": boxed, "centre_inside_label_box": inside,
            "distance_deciles_m": dec,
            "distance_histogram": {"edges_m": [0.2, 0.5, 0.8, 1.1, 1.4, 1.7, 2.0, 2.6],
                                   "counts": hist}}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)
    r = sub.add_parser("render", help="render (or resume) one split")
    r.add_argument("--out", required=True)
    r.add_argument("--split", choices=SPLITS, required=True)
    r.add_argument("--scenes", type=int, required=True)
    r.add_argument("--seed", type=int, required=True)
    r.add_argument("--frames-per-scene", type=int, default=10)
    r.add_argument("--jobs", type=int, default=2)
    r.add_argument("--lintel", default=str(REPO / "build" / "lintel"))
    s = sub.add_parser("stats", help="counts and distances of rendered sets")
    s.add_argument("dirs", nargs="+", help="folders written by render")
    args = ap.parse_args(argv)
    if args.command == "render":
        t0 = time.monotonic()
        folders = render(args.out, args.scenes, args.seed, args.split, args.lintel,
                         args.frames_per_scene, args.jobs)
        print(f"{args.split}: {len(folders)} scenes in {args.out}, "
              f"{time.monotonic() - t0:.0f} s", file=sys.stderr)
        return 0
    for d in args.dirs:
        folders = sorted(p for p in Path(d).iterdir() if p.is_dir() and p.name[0] == "s"
                         and p.name[1:].isdigit())
        print(json.dumps({"dir": d, **stats(folders)}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
