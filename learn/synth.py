#!/usr/bin/python3
"""Seeded generator of labelled synthetic indoor photos for the door/handle detector.

Every scene is a random scenario YAML for lintel's ray-tracing simulator (docs/sim.md),
rendered with ``lintel sim``; the simulator writes the YOLO boxes itself (class 0 = the
visible pixels of a door leaf, class 1 = of its handle; leaves under 400 pixels and handles
under 12 pixels are not labelled, fixed in sim/image_labels.cpp). The colour camera rides on
the simulator's "arm" so that every frame of a scene is an independent 6-DoF viewpoint
(height, pitch and roll included), not just a planar robot pose.

Output (the layout of the real photo sets, e.g. /work/shared/data/doordetect-train/):

    DIR/images/sNNNNN_fKKK.jpg   JPEG quality 90 (PNG from the sim, converted with PIL)
    DIR/labels/sNNNNN_fKKK.txt   YOLO lines "class cx cy w h", normalised
    DIR/classes.txt              door, handle, cabinet door, refrigerator door

The set is written into DIR.partial and renamed to DIR at the end, so a half-finished set is
never mistaken for a complete one. The same --seed gives the same set whatever --jobs is
(scene i is drawn from its own random stream, frames are kept in scene order). Frames with no
box are dropped except for enough of them to make about 10% of the set (negatives).

What is varied and why: the detector is mixed with / fine-tuned on real Open-Images-style
indoor photos, so variety matters more than realism. Per scene:

- layout: a room (3-9 m x 3-9 m) or a corridor (8-20 m x 1.6-3 m), wall height 2.4-3.2 m,
  thickness 0.1-0.25 m; rooms behind walls with doors (so open doors show a room, and some
  views are from the other side of the door); a ceiling most of the time;
- 1-3 doors (sometimes a double door): leaf 0.7-1.2 m wide, 1.95-2.3 m high, 3.5-5 cm thick,
  inset/proud, leaf colour white / grey / wood / saturated / dark with wood, noise or no
  texture, sometimes glass; casing (or none) coloured independently; closed, ajar or wide
  open, push or pull, hinge left/right; lever or knob handle (rarely none) in metal, brass,
  black or a colour, 0.9-1.1 m high, sizes varied;
- empty doorways and windows (some glazed, some with frames), posters, skirting boards:
  unlabelled door-like negatives;
- walls, floor and ceiling colours and textures; a directional light from a random
  direction with ambient 0.2-0.6 and diffuse 0.4-0.9;
- clutter: boxes, tables, chairs, benches, open shelves (no door-like fronts: the real data
  labels cabinet and refrigerator doors as classes 2 and 3, so nothing resembling them is
  built unlabelled); sometimes 1-2 person-like occluders (cylinder + head);
- camera: 640x480 (55%), 480x640 portrait (30%) or 640x360 (15%), horizontal FOV 50-80 deg,
  sometimes lens distortion, pixel noise sigma 0.003-0.03, motion blur in ~15% of scenes.

Per frame: a target door (or, for ~10% of frames, a random wall spot), camera 0.8-7 m from it
(log-uniform), up to ~60 deg oblique (a little more in corridors), height 0.8-1.8 m, aimed at
the door with jitter, pitch within +-15 deg, roll within +-5 deg, and for ~20% of frames
turned so that the door is cut by the image border.

Usage:
    /usr/bin/python3 learn/synth.py --out /work/data-synth --count 4000 --seed 1 --jobs 2
"""

from __future__ import annotations

import argparse
import colorsys
import concurrent.futures
import copy
import math
import os
import queue
import random
import shutil
import subprocess
import sys
import threading
import time
from pathlib import Path

try:
    import yaml  # PyYAML
except ImportError:  # pragma: no cover - written by hand below
    yaml = None

try:
    from PIL import Image
except ImportError:  # pragma: no cover - keep PNG then
    Image = None

REPO = Path(__file__).resolve().parent.parent
CLASSES = ["door", "handle", "cabinet door", "refrigerator door"]


class SimFailed(RuntimeError):
    pass


# --------------------------------------------------------------------------------------------
# small helpers


def lin(c):
    """sRGB-ish [0, 1] colour -> the simulator's linear albedo (it applies gamma 1/2.2)."""
    return [round(min(max(v, 0.0), 1.0) ** 2.2, 4) for v in c]


def hsv(h, s, v):
    return list(colorsys.hsv_to_rgb(h % 1.0, s, v))


def r3(v):
    return [round(float(x), 4) for x in v]


def seg_dist(p, a, b):
    ax, ay = a
    bx, by = b
    px, py = p
    dx, dy = bx - ax, by - ay
    L2 = dx * dx + dy * dy
    t = 0.0 if L2 < 1e-12 else max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy) / L2))
    return math.hypot(px - (ax + t * dx), py - (ay + t * dy))


def matmul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return [[1, 0, 0], [0, c, -s], [0, s, c]]


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]]


def camera_rpy(yaw, pitch_down, roll):
    """rpy_deg (R = Rz Ry Rx) of an optical frame looking along world yaw, pitched down by
    pitch_down and rolled about its optical axis (all radians)."""
    R = matmul(matmul(rot_z(yaw - math.pi / 2), rot_x(-math.pi / 2 - pitch_down)), rot_z(roll))
    b = -math.asin(max(-1.0, min(1.0, R[2][0])))
    a = math.atan2(R[2][1], R[2][2])
    c = math.atan2(R[1][0], R[0][0])
    return [round(math.degrees(a), 3), round(math.degrees(b), 3), round(math.degrees(c), 3)]


# --------------------------------------------------------------------------------------------
# colours and materials


class Materials:
    def __init__(self):
        self.table = {}

    def add(self, name, color, texture="none", specular=False, glass=False, reflectivity=0.5):
        self.table[name] = {"color": lin(color), "reflectivity": reflectivity,
                            "specular": bool(specular), "glass": bool(glass), "texture": texture}
        return name


def wood_color(rng):
    return hsv(rng.uniform(0.04, 0.11), rng.uniform(0.35, 0.75), rng.uniform(0.3, 0.8))


def door_color(rng):
    k = rng.random()
    if k < 0.28:  # white / off-white
        v = rng.uniform(0.82, 0.97)
        return hsv(rng.random(), rng.uniform(0, 0.08), v), rng.choice(["none"] * 3 + ["noise"])
    if k < 0.42:  # greys
        return hsv(rng.random(), rng.uniform(0, 0.06), rng.uniform(0.25, 0.75)), \
            rng.choice(["none", "noise"])
    if k < 0.72:  # wood
        return wood_color(rng), rng.choice(["wood"] * 6 + ["noise", "none"])
    if k < 0.90:  # saturated colours
        return hsv(rng.random(), rng.uniform(0.45, 0.95), rng.uniform(0.35, 0.9)), \
            rng.choice(["none", "none", "noise", "wood"])
    return hsv(rng.random(), rng.uniform(0, 0.3), rng.uniform(0.06, 0.25)), \
        rng.choice(["none", "noise", "wood"])


def wall_color(rng):
    k = rng.random()
    if k < 0.40:
        return hsv(rng.random(), rng.uniform(0, 0.06), rng.uniform(0.8, 0.97))
    if k < 0.65:  # beige / pastel
        return hsv(rng.uniform(0.05, 0.18) if rng.random() < 0.6 else rng.random(),
                   rng.uniform(0.08, 0.3), rng.uniform(0.7, 0.95))
    if k < 0.80:  # greys
        return hsv(rng.random(), rng.uniform(0, 0.08), rng.uniform(0.35, 0.8))
    return hsv(rng.random(), rng.uniform(0.3, 0.85), rng.uniform(0.3, 0.9))  # bold paint


def floor_color(rng):
    k = rng.random()
    if k < 0.4:
        return wood_color(rng), "wood"
    if k < 0.75:
        return hsv(rng.random(), rng.uniform(0, 0.12), rng.uniform(0.2, 0.8)), "noise"
    return hsv(rng.random(), rng.uniform(0.1, 0.6), rng.uniform(0.2, 0.8)), \
        rng.choice(["noise", "none"])


def any_color(rng):
    return hsv(rng.random(), rng.uniform(0, 0.9), rng.uniform(0.1, 0.95))


def handle_material(rng, mats, name):
    k = rng.random()
    if k < 0.45:
        v = rng.uniform(0.55, 0.85)
        return mats.add(name, [v, v, v * rng.uniform(0.98, 1.04)], specular=True)
    if k < 0.62:
        return mats.add(name, hsv(rng.uniform(0.1, 0.14), rng.uniform(0.45, 0.7),
                                  rng.uniform(0.65, 0.9)), specular=True)
    if k < 0.88:
        v = rng.uniform(0.03, 0.15)
        return mats.add(name, [v, v, v], specular=rng.random() < 0.5)
    return mats.add(name, any_color(rng), specular=rng.random() < 0.5)


# --------------------------------------------------------------------------------------------
# scene construction


class Wall:
    """A wall from start to end; its front face (left of start -> end) faces `space`."""

    def __init__(self, wid, start, end, height, thickness, material, space):
        self.id, self.start, self.end = wid, start, end
        self.height, self.thickness, self.material = height, thickness, material
        self.length = math.dist(start, end)
        self.u = ((end[0] - start[0]) / self.length, (end[1] - start[1]) / self.length)
        self.n = (-self.u[1], self.u[0])
        self.space = space
        self.back_space = None
        self.openings = []  # dicts for the YAML
        self.busy = []      # (a0, a1) along-wall intervals taken by openings + casing + margin

    def at(self, along, off=0.0):
        return (self.start[0] + along * self.u[0] + off * self.n[0],
                self.start[1] + along * self.u[1] + off * self.n[1])

    def free(self, a0, a1, margin=0.15):
        if a0 < 0.25 or a1 > self.length - 0.25:
            return False
        return all(a1 + margin <= b0 or a0 - margin >= b1 for b0, b1 in self.busy)

    def yaml(self):
        d = {"id": self.id, "start": r3(self.start), "end": r3(self.end),
             "height": round(self.height, 3), "thickness": round(self.thickness, 3),
             "material": self.material}
        if self.openings:
            d["openings"] = sorted(self.openings, key=lambda o: o["offset"])
        return d


class Space:
    """An axis-aligned rectangular free floor area (a room or corridor interior)."""

    def __init__(self, x0, y0, x1, y1, margin):
        self.x0, self.y0, self.x1, self.y1 = x0 + margin, y0 + margin, x1 - margin, y1 - margin

    def inside(self, p, m=0.0):
        return self.x0 + m <= p[0] <= self.x1 - m and self.y0 + m <= p[1] <= self.y1 - m


def rect_walls(prefix, x0, y0, x1, y1, height, thickness, material, space, skip=()):
    """Walls around a rectangle, counter-clockwise so every front face points inside."""
    corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    names = ["s", "e", "n", "w"]
    walls = []
    for i in range(4):
        if names[i] in skip:
            continue
        walls.append(Wall(f"{prefix}{names[i]}", corners[i], corners[(i + 1) % 4], height,
                          thickness, material, space))
    return walls


class SceneBuilder:
    def __init__(self, rng, index):
        self.rng = rng
        self.index = index
        self.mats = Materials()
        self.walls = []
        self.boxes = []
        self.footprints = []  # (cx, cy, half_x, half_y) keep-out for the camera
        self.doors = []       # per leaf: dict(center, normal, wall, width, leaf segment, ...)
        self.keepout = []     # floor rectangles in front of doorways (no clutter)
        self.people = []
        self.nbox = 0
        self.open_handles = []  # doors not shut, with a handle: one handle face per render

    # ---------------------------------------------------------------------------------------
    def box(self, center, size, material, yaw=0.0, keep=True):
        self.nbox += 1
        self.boxes.append({"id": f"clutter{self.nbox}", "center": r3(center), "size": r3(size),
                           "yaw_deg": round(yaw, 2), "material": material})
        if keep:
            c, s = abs(math.cos(math.radians(yaw))), abs(math.sin(math.radians(yaw)))
            hx = (size[0] * c + size[1] * s) / 2
            hy = (size[0] * s + size[1] * c) / 2
            self.footprints.append((center[0], center[1], hx, hy))

    def blocked(self, p, margin):
        for cx, cy, hx, hy in self.footprints:
            if abs(p[0] - cx) < hx + margin and abs(p[1] - cy) < hy + margin:
                return True
        return False

    def in_keepout(self, cx, cy, hx, hy):
        for x0, y0, x1, y1 in self.keepout:
            if cx + hx > x0 and cx - hx < x1 and cy + hy > y0 and cy - hy < y1:
                return True
        return False

    # ---------------------------------------------------------------------------------------
    def build(self):
        rng = self.rng
        corridor = rng.random() < 0.35
        if corridor:
            L, W = rng.uniform(8, 20), rng.uniform(1.6, 3.0)
            if rng.random() < 0.5:
                Lx, Ly = L, W
            else:
                Lx, Ly = W, L
        else:
            Lx, Ly = rng.uniform(3, 9), rng.uniform(3, 9)
        self.kind = "corridor" if corridor else "room"
        H = rng.uniform(2.4, 3.2)
        T = rng.uniform(0.1, 0.25)
        self.height = H
        self.thickness = T

        # materials shared by the scene
        wall_tex = rng.choice(["noise", "noise", "none", "none", "none"])
        wall_mat = self.mats.add("wall_main", wall_color(rng), wall_tex, reflectivity=0.8)
        fc, ft = floor_color(rng)
        self.mats.add("floor_main", fc, ft)
        self.floor_material = "floor_main"

        main = Space(0, 0, Lx, Ly, T / 2)
        self.main = main
        self.spaces = [main]
        walls = rect_walls("w", 0, 0, Lx, Ly, H, T, wall_mat, main)
        if rng.random() < 0.25:  # one accent wall
            accent = rng.choice(walls)
            accent.material = self.mats.add("wall_accent", wall_color(rng),
                                            rng.choice(["noise", "none", "wood"]))
        self.walls = walls

        # doors: 1-3 leaves-in-openings, mostly on the long walls of a corridor
        n_doors = rng.choices([1, 2, 3], weights=[0.35, 0.4, 0.25])[0]
        if corridor:
            long_walls = [w for w in walls if w.length > 4]
            weights = [5.0 if w in long_walls else 1.0 for w in walls]
        else:
            weights = [1.0] * 4
        placed = 0
        attempts = 0
        while placed < n_doors and attempts < 40:
            attempts += 1
            wall = rng.choices(walls, weights=weights)[0]
            if self.add_door(wall, placed):
                placed += 1
        # empty doorways and windows (unlabelled negatives)
        if rng.random() < 0.3:
            for _ in range(20):
                if self.add_empty_doorway(rng.choice(walls)):
                    break
        for wall in walls:
            for _ in range(rng.choices([0, 1, 2], weights=[0.5, 0.35, 0.15])[0]):
                for _ in range(10):
                    if self.add_window(wall):
                        break

        # rooms behind walls that have doorways
        for wall in list(walls):
            if any(o.get("kind", "doorway") == "doorway" for o in wall.openings):
                if rng.random() < 0.85:
                    self.add_back_room(wall)

        self.add_skirting()
        self.add_clutter(Lx, Ly)
        self.add_posters()
        self.add_people()
        self.ceiling = rng.random() < 0.8
        if self.ceiling:
            self.mats.add("ceiling", hsv(rng.random(), rng.uniform(0, 0.1),
                                         rng.uniform(0.7, 0.97)), rng.choice(["none", "noise"]))
            span = max(Lx, Ly) + 12
            self.boxes.append({"id": "ceiling", "center": r3([Lx / 2, Ly / 2, H + 0.05]),
                               "size": r3([span, span, 0.1]), "yaw_deg": 0,
                               "material": "ceiling"})

    # ---------------------------------------------------------------------------------------
    def add_door(self, wall, k):
        rng = self.rng
        double = rng.random() < 0.08
        leaf_w = rng.uniform(0.7, 1.2) if not double else rng.uniform(0.65, 0.95)
        width = leaf_w * (2 if double else 1) + 0.01
        height = rng.uniform(1.95, 2.3)
        casing = rng.random() < 0.85
        cw = rng.uniform(0.04, 0.1) if casing else 0.0
        if height + cw + 0.05 > wall.height:
            height = wall.height - cw - 0.05
        offset = rng.uniform(0.3, wall.length - width - 0.3) if wall.length > width + 0.6 else -1
        if offset < 0 or not wall.free(offset - cw, offset + width + cw, 0.25):
            return False
        did = f"door{k}"
        color, texture = door_color(rng)
        glass = rng.random() < 0.06
        if glass:
            leaf_mat = self.mats.add(f"leaf{k}", hsv(rng.uniform(0.45, 0.6), rng.uniform(0, 0.3),
                                                     rng.uniform(0.7, 0.95)),
                                     specular=True, glass=True)
        else:
            leaf_mat = self.mats.add(f"leaf{k}", color, texture, specular=rng.random() < 0.1)
        state = rng.random()
        if state < 0.55:
            angle = 0.0
        elif state < 0.78:
            angle = rng.uniform(4, 45)
        else:
            angle = rng.uniform(45, 105)
        swing = rng.choice(["push", "pull"])
        hinge = rng.choice(["left", "right"])
        door = {"id": did, "hinge": hinge, "swing": swing, "angle_deg": round(angle, 2),
                "thickness": round(rng.uniform(0.035, 0.05), 3),
                "inset": round(rng.uniform(-0.01, min(0.04, wall.thickness / 3)), 3),
                "material": leaf_mat}
        if double:
            door["double"] = True
            door["second_id"] = f"door{k}b"
            door["second_angle_deg"] = round(angle if rng.random() < 0.5 else
                                             rng.choice([0.0, rng.uniform(5, 100)]), 2)
        if rng.random() > 0.04 or glass:
            htype = "lever" if rng.random() < 0.65 else "knob"
            handle = {"type": htype, "height": round(rng.uniform(0.9, 1.1), 3),
                      "standoff": round(rng.uniform(0.05, 0.075), 3),
                      "rose_diameter": round(rng.uniform(0.04, 0.07), 3),
                      "edge_offset": round(rng.uniform(0.055, 0.085), 3),
                      "material": handle_material(rng, self.mats, f"handle{k}")}
            if htype == "lever":
                handle["length"] = round(rng.uniform(0.1, 0.16), 3)
                handle["diameter"] = round(rng.uniform(0.016, 0.026), 3)
            else:
                handle["diameter"] = round(rng.uniform(0.045, 0.068), 3)
            door["handle"] = handle
        opening = {"id": f"doorway{k}", "kind": "doorway", "offset": round(offset, 4),
                   "width": round(width, 4), "height": round(height, 4), "door": door}
        if casing:
            k2 = rng.random()
            if k2 < 0.45:
                cmat = self.mats.add(f"casing{k}", hsv(rng.random(), rng.uniform(0, 0.06),
                                                       rng.uniform(0.8, 0.97)))
            elif k2 < 0.65:
                cmat = self.mats.add(f"casing{k}", color, texture)
            else:
                cmat = self.mats.add(f"casing{k}", any_color(rng),
                                     rng.choice(["none", "wood", "noise"]))
            opening["casing"] = {"width": round(cw, 3), "depth": round(rng.uniform(0.008, 0.03), 3),
                                 "material": cmat, "both_faces": rng.random() < 0.85}
        wall.openings.append(opening)
        wall.busy.append((offset - cw, offset + width + cw))
        # floor in front of the doorway: no clutter (both sides)
        a0, a1 = offset - 0.3, offset + width + 0.3
        p0, p1 = wall.at(a0, -(leaf_w + 0.4)), wall.at(a1, leaf_w + 0.4)
        self.keepout.append((min(p0[0], p1[0]), min(p0[1], p1[1]),
                             max(p0[0], p1[0]), max(p0[1], p1[1])))
        # leaves as 2D segments (camera keep-out) and door centres (camera targets)
        leaves = []
        if not double:
            leaves.append((hinge, angle, offset, offset + width))
        else:
            mid = offset + width / 2
            first_left = hinge == "left"
            leaves.append((hinge, angle, mid, offset + width) if first_left else
                          (hinge, angle, offset, mid))
            other = "right" if first_left else "left"
            leaves.append((other, door["second_angle_deg"], offset, mid) if first_left else
                          (other, door["second_angle_deg"], mid, offset + width))
        entry = {"door": door, "leaves": [], "glass": glass}
        for h, ang, b0, b1 in leaves:
            lw = b1 - b0
            along_h = b1 if h == "left" else b0  # "left" seen from the front is +u
            X0 = (-wall.u[0], -wall.u[1]) if h == "left" else wall.u
            psi = math.radians(ang)
            sgn = 1 if swing == "pull" else -1
            X = (math.cos(psi) * X0[0] + sgn * math.sin(psi) * wall.n[0],
                 math.cos(psi) * X0[1] + sgn * math.sin(psi) * wall.n[1])
            N = (-sgn * math.sin(psi) * X0[0] + math.cos(psi) * wall.n[0],
                 -sgn * math.sin(psi) * X0[1] + math.cos(psi) * wall.n[1])
            Hp = wall.at(along_h, wall.thickness / 2)
            self.doors.append({"wall": wall, "center": wall.at(offset + width / 2, 0.0),
                               "segment": (Hp, (Hp[0] + lw * X[0], Hp[1] + lw * X[1]))})
            entry["leaves"].append({"angle": ang, "hinge": Hp, "normal": N, "along": X,
                                    "width": lw})
        if "handle" in door and (glass or max(l["angle"] for l in entry["leaves"]) > 0.0):
            self.open_handles.append(entry)
        return True

    def add_empty_doorway(self, wall):
        rng = self.rng
        width = rng.uniform(0.8, 1.6)
        height = min(rng.uniform(1.95, 2.3), wall.height - 0.15)
        if wall.length < width + 0.6:
            return False
        offset = rng.uniform(0.3, wall.length - width - 0.3)
        cw = 0.07
        if not wall.free(offset - cw, offset + width + cw, 0.25):
            return False
        op = {"id": f"{wall.id}_gap", "kind": "doorway", "offset": round(offset, 4),
              "width": round(width, 4), "height": round(height, 4)}
        if rng.random() < 0.6:
            op["casing"] = {"width": round(rng.uniform(0.04, 0.09), 3), "depth": 0.015,
                            "material": self.mats.add(f"{wall.id}_gapcasing", any_color(rng))}
        wall.openings.append(op)
        wall.busy.append((offset - cw, offset + width + cw))
        p0, p1 = wall.at(offset - 0.3, -1.0), wall.at(offset + width + 0.3, 1.0)
        self.keepout.append((min(p0[0], p1[0]), min(p0[1], p1[1]),
                             max(p0[0], p1[0]), max(p0[1], p1[1])))
        return True

    def add_window(self, wall):
        rng = self.rng
        width = rng.uniform(0.5, 2.2)
        sill = rng.uniform(0.6, 1.1)
        height = min(rng.uniform(0.8, 1.6), wall.height - sill - 0.2)
        if height < 0.4 or wall.length < width + 0.6:
            return False
        offset = rng.uniform(0.3, wall.length - width - 0.3)
        cw = rng.uniform(0.04, 0.09) if rng.random() < 0.5 else 0.0
        if not wall.free(offset - cw, offset + width + cw, 0.2):
            return False
        nwin = sum(1 for o in wall.openings if o["kind"] == "window")
        op = {"id": f"{wall.id}_win{nwin}", "kind": "window", "offset": round(offset, 4),
              "width": round(width, 4), "height": round(height, 4), "sill": round(sill, 4)}
        if rng.random() < 0.7:
            op["glass_recess"] = round(rng.uniform(0.01, wall.thickness * 0.8), 3)
        if cw > 0:
            op["casing"] = {"width": round(cw, 3), "depth": round(rng.uniform(0.01, 0.03), 3),
                            "material": self.mats.add(f"{wall.id}_wincasing{nwin}",
                                                      any_color(rng) if rng.random() < 0.4
                                                      else [0.92, 0.92, 0.9]),
                            "both_faces": True}
        wall.openings.append(op)
        wall.busy.append((offset - cw, offset + width + cw))
        return True

    def add_back_room(self, wall):
        """A room behind `wall` (on its back side), closed by three walls."""
        rng = self.rng
        depth = rng.uniform(1.5, 4.5)
        m = self.mats.add(f"{wall.id}_behind", wall_color(rng), rng.choice(["noise", "none"]))
        ox, oy = -wall.n[0], -wall.n[1]  # outward
        a, b = wall.start, wall.end
        # rectangle spanned by the wall and the outward offset
        xs = [a[0], b[0], a[0] + ox * depth, b[0] + ox * depth]
        ys = [a[1], b[1], a[1] + oy * depth, b[1] + oy * depth]
        x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
        space = Space(x0, y0, x1, y1, self.thickness / 2 + 0.05)
        # which edge of this rectangle is the shared wall: skip it
        if abs(oy) > 0.5:
            skip = "n" if oy < 0 else "s"
        else:
            skip = "e" if ox < 0 else "w"
        new = rect_walls(f"{wall.id}_b", x0, y0, x1, y1, self.height, self.thickness, m, space,
                         skip=(skip,))
        self.walls.extend(new)
        wall.back_space = space
        self.spaces.append(space)
        if rng.random() < 0.6:  # a box or two in there
            for _ in range(rng.randint(1, 2)):
                s = [rng.uniform(0.3, 0.8), rng.uniform(0.3, 0.8), rng.uniform(0.3, 0.9)]
                c = (rng.uniform(space.x0 + 0.4, space.x1 - 0.4),
                     rng.uniform(space.y0 + 0.4, space.y1 - 0.4))
                if not self.in_keepout(c[0], c[1], s[0] / 2, s[1] / 2):
                    self.box([c[0], c[1], s[2] / 2], s,
                             self.mats.add(f"clutter_b{self.nbox}", any_color(rng)))

    def add_skirting(self):
        rng = self.rng
        if rng.random() > 0.4:
            return
        mat = self.mats.add("skirting", hsv(rng.random(), rng.uniform(0, 0.3),
                                            rng.uniform(0.1, 0.95)), rng.choice(["none", "wood"]))
        h = rng.uniform(0.05, 0.12)
        for wall in self.walls[:4]:
            cuts = sorted((o["offset"], o["offset"] + o["width"]) for o in wall.openings
                          if o["kind"] == "doorway")
            cursor = 0.0
            for a0, a1 in cuts + [(wall.length, wall.length)]:
                a0 -= 0.1
                if a0 - cursor > 0.2:
                    mid = (cursor + a0) / 2
                    c = wall.at(mid, wall.thickness / 2 + 0.008)
                    along_x = abs(wall.u[0]) > 0.5
                    size = [a0 - cursor, 0.016, h] if along_x else [0.016, a0 - cursor, h]
                    self.box([c[0], c[1], h / 2], size, mat, keep=False)
                cursor = a1 + 0.1

    def add_clutter(self, Lx, Ly):
        rng = self.rng
        main = self.main
        n = rng.choices([0, 1, 2, 3, 4, 5, 6], weights=[0.08, 0.14, 0.2, 0.2, 0.16, 0.12, 0.1])[0]
        for i in range(n):
            kind = rng.choices(["box", "table", "chair", "bench", "shelf", "bin"],
                               weights=[0.3, 0.2, 0.18, 0.1, 0.12, 0.1])[0]
            for _ in range(15):
                if self.place_item(kind, i, main):
                    break

    def place_item(self, kind, i, space):
        rng = self.rng
        against_wall = rng.random() < 0.6
        if kind == "box":
            size = [rng.uniform(0.25, 0.9), rng.uniform(0.25, 0.9), rng.uniform(0.2, 0.85)]
        elif kind == "bin":
            size = [rng.uniform(0.25, 0.45), rng.uniform(0.25, 0.45), rng.uniform(0.3, 0.7)]
        elif kind == "table":
            size = [rng.uniform(0.6, 1.8), rng.uniform(0.5, 0.95), rng.uniform(0.68, 0.8)]
        elif kind == "chair":
            size = [0.45, 0.45, 0.9]
            against_wall = False
        elif kind == "bench":
            size = [rng.uniform(1.0, 2.0), rng.uniform(0.4, 0.6), rng.uniform(0.4, 0.5)]
        else:  # open shelf (sides, back, shelves, books: no door-like front)
            size = [rng.uniform(0.6, 1.2), rng.uniform(0.28, 0.4), rng.uniform(0.8, 2.0)]
            against_wall = True
        if against_wall:
            wall = rng.choice(self.walls[:4])
            if wall.length < size[0] + 0.8:
                return False
            a = rng.uniform(0.4 + size[0] / 2, wall.length - 0.4 - size[0] / 2)
            if kind == "shelf" and any(o["offset"] - 0.1 < a + size[0] / 2 and
                                       o["offset"] + o["width"] + 0.1 > a - size[0] / 2
                                       for o in wall.openings):
                return False  # not in front of windows
            center = wall.at(a, wall.thickness / 2 + size[1] / 2 + 0.02)
            yaw = math.degrees(math.atan2(wall.n[1], wall.n[0])) - 90  # local +y = into room
        else:
            if space.x1 - space.x0 < 1.2 or space.y1 - space.y0 < 1.2:
                return False
            center = (rng.uniform(space.x0 + 0.5, space.x1 - 0.5),
                      rng.uniform(space.y0 + 0.5, space.y1 - 0.5))
            yaw = rng.uniform(-180, 180)
        c, s = abs(math.cos(math.radians(yaw))), abs(math.sin(math.radians(yaw)))
        hx = (size[0] * c + size[1] * s) / 2
        hy = (size[0] * s + size[1] * c) / 2
        if self.in_keepout(center[0], center[1], hx, hy):
            return False
        if any(abs(center[0] - fx) < hx + fhx + 0.05 and abs(center[1] - fy) < hy + fhy + 0.05
               for fx, fy, fhx, fhy in self.footprints):
            return False  # overlaps other furniture
        self.furniture(kind, f"f{i}", center, size, yaw)
        self.footprints.append((center[0], center[1], hx, hy))
        return True

    def furniture(self, kind, name, center, size, yaw):
        rng = self.rng
        cy_, sy_ = math.cos(math.radians(yaw)), math.sin(math.radians(yaw))

        def part(lx, ly, lz, sx, sy, sz, mat):
            wx = center[0] + cy_ * lx - sy_ * ly
            wy = center[1] + sy_ * lx + cy_ * ly
            self.box([wx, wy, lz], [sx, sy, sz], mat, yaw, keep=False)

        W, D, Hh = size
        if kind in ("box", "bin"):
            col = wood_color(rng) if rng.random() < 0.35 else any_color(rng)
            m = self.mats.add(name, col, rng.choice(["none", "noise"]))
            part(0, 0, Hh / 2, W, D, Hh, m)
        elif kind == "table":
            top = self.mats.add(name + "_top", wood_color(rng) if rng.random() < 0.5
                                else any_color(rng), rng.choice(["wood", "none", "noise"]))
            legs = top if rng.random() < 0.5 else self.mats.add(name + "_legs", any_color(rng),
                                                                specular=rng.random() < 0.5)
            t = rng.uniform(0.02, 0.05)
            part(0, 0, Hh - t / 2, W, D, t, top)
            lw = rng.uniform(0.03, 0.07)
            for sx in (-1, 1):
                for sy in (-1, 1):
                    part(sx * (W / 2 - lw), sy * (D / 2 - lw), (Hh - t) / 2, lw, lw, Hh - t, legs)
        elif kind == "chair":
            m = self.mats.add(name, any_color(rng), rng.choice(["none", "wood", "noise"]))
            legs = self.mats.add(name + "_legs", any_color(rng), specular=rng.random() < 0.5)
            seat = rng.uniform(0.42, 0.48)
            part(0, 0, seat, W, D, 0.04, m)
            part(0, -D / 2 + 0.02, seat + 0.24, W, 0.04, 0.44, m)
            for sx in (-1, 1):
                for sy in (-1, 1):
                    part(sx * (W / 2 - 0.03), sy * (D / 2 - 0.03), seat / 2, 0.03, 0.03, seat,
                         legs)
        elif kind == "bench":
            m = self.mats.add(name, any_color(rng), rng.choice(["none", "wood", "noise"]))
            part(0, 0, Hh - 0.03, W, D, 0.06, m)
            for sx in (-1, 1):
                part(sx * (W / 2 - 0.04), 0, (Hh - 0.06) / 2, 0.06, D, Hh - 0.06, m)
        else:  # shelf
            m = self.mats.add(name, wood_color(rng) if rng.random() < 0.5 else any_color(rng),
                              rng.choice(["wood", "none"]))
            t = 0.02
            part(0, -D / 2 + 0.005, Hh / 2, W, 0.01, Hh, m)
            for sx in (-1, 1):
                part(sx * (W / 2 - t / 2), 0, Hh / 2, t, D, Hh, m)
            levels = max(2, int(Hh / rng.uniform(0.3, 0.42)))
            for k in range(levels + 1):
                z = 0.05 + k * (Hh - 0.07) / levels
                part(0, 0, z, W - 2 * t, D, t, m)
                if k < levels and rng.random() < 0.75:  # a row of books
                    x = -W / 2 + t + 0.01
                    gap = (Hh - 0.07) / levels
                    while x < W / 2 - 0.12:
                        bw = rng.uniform(0.02, 0.06)
                        bh = rng.uniform(0.5, 0.85) * gap
                        bm = self.mats.add(f"{name}_b{k}_{int(x * 1000)}", any_color(rng))
                        part(x + bw / 2, rng.uniform(-0.03, 0.02), z + t / 2 + bh / 2,
                             bw, D * rng.uniform(0.6, 0.85), bh, bm)
                        x += bw + (rng.uniform(0.0, 0.01) if rng.random() < 0.85
                                   else rng.uniform(0.05, 0.2))

    def add_posters(self):
        rng = self.rng
        n = rng.choices([0, 1, 2, 3, 4], weights=[0.2, 0.3, 0.25, 0.15, 0.1])[0]
        taken = {}
        for i in range(n):
            for _ in range(10):
                wall = rng.choice(self.walls[:4])
                w, h = rng.uniform(0.25, 1.2), rng.uniform(0.3, 1.0)
                if wall.length < w + 1:
                    continue
                a = rng.uniform(0.4, wall.length - 0.4 - w)
                if not wall.free(a, a + w, 0.1):
                    continue
                if any(a < b1 + 0.1 and a + w > b0 - 0.1 for b0, b1 in taken.get(wall.id, [])):
                    continue
                z = rng.uniform(max(1.0, h / 2 + 0.5), min(2.0, wall.height - h / 2 - 0.1))
                taken.setdefault(wall.id, []).append((a, a + w))
                yaw = math.degrees(math.atan2(wall.n[1], wall.n[0])) - 90
                board = self.mats.add(f"poster{i}", any_color(rng) if rng.random() < 0.6
                                      else [0.95, 0.95, 0.93], rng.choice(["none", "noise"]))
                c = wall.at(a + w / 2, wall.thickness / 2 + 0.004)
                self.box([c[0], c[1], z], [w, 0.008, h], board, yaw, keep=False)
                if rng.random() < 0.7:  # the picture on it
                    inner = self.mats.add(f"poster{i}_img", any_color(rng),
                                          rng.choice(["noise", "none", "wood"]))
                    f = rng.uniform(0.6, 0.9)
                    c2 = wall.at(a + w / 2, wall.thickness / 2 + 0.0095)
                    self.box([c2[0], c2[1], z + rng.uniform(-0.05, 0.05) * h],
                             [w * f, 0.003, h * f * rng.uniform(0.7, 1.0)], inner, yaw, keep=False)
                break

    def add_people(self):
        rng = self.rng
        if rng.random() > 0.14:
            return
        m = self.main
        for i in range(rng.randint(1, 2)):
            p = (rng.uniform(m.x0 + 0.4, m.x1 - 0.4), rng.uniform(m.y0 + 0.4, m.y1 - 0.4))
            r = rng.uniform(0.17, 0.27)
            mat = self.mats.add(f"person{i}", any_color(rng), "noise", reflectivity=0.35)
            self.people.append({"id": f"person{i}", "radius": round(r, 3),
                                "height": round(rng.uniform(1.5, 1.9), 3),
                                "waypoints": [r3(p)], "speed": 0.0, "material": mat})
            self.footprints.append((p[0], p[1], r, r))

    # ---------------------------------------------------------------------------------------
    def camera(self):
        rng = self.rng
        k = rng.random()
        if k < 0.55:
            W, H = 640, 480
        elif k < 0.85:
            W, H = 480, 640
        else:
            W, H = 640, 360
        hfov = math.radians(rng.uniform(50, 80))
        f = (W / 2) / math.tan(hfov / 2)
        intr = {"width": W, "height": H, "fx": round(f, 3), "fy": round(f, 3),
                "cx": round((W - 1) / 2 + rng.uniform(-4, 4), 3),
                "cy": round((H - 1) / 2 + rng.uniform(-4, 4), 3)}
        cam = {"mount": {"xyz": [0, 0, 0], "rpy_deg": [0, 0, 0]}, "intrinsics": intr,
               "noise": True, "noise_sigma": round(rng.uniform(0.003, 0.03), 4)}
        if rng.random() < 0.1:
            cam["distortion"] = [round(rng.uniform(-0.12, 0.05), 4), round(rng.uniform(-0.02, 0.03), 4),
                                 0.0, 0.0, 0.0]
        self.blur = rng.random() < 0.15
        if self.blur:
            cam["blur_samples"] = rng.choice([3, 4])
            cam["exposure_s"] = round(rng.uniform(0.01, 0.04), 4)  # fraction of a frame step
        self.hfov = hfov
        self.vfov = 2 * math.atan((H / 2) / f)
        return cam

    def pose(self):
        rng = self.rng
        for attempt in range(80):
            negative = rng.random() < 0.1 or not self.doors
            if negative:
                wall = rng.choice(self.walls[:4])
                target = wall.at(rng.uniform(0, wall.length), 0.0)
                front = True
            else:
                door = rng.choice(self.doors)
                wall = door["wall"]
                target = door["center"]
                front = not (wall.back_space is not None and rng.random() < 0.15)
            space = wall.space if front else wall.back_space
            n = wall.n if front else (-wall.n[0], -wall.n[1])
            max_ang = 60.0
            if self.kind == "corridor" and rng.random() < 0.3:
                max_ang = 72.0
            ang = math.radians(rng.uniform(-max_ang, max_ang))
            if rng.random() < 0.15:
                d = rng.uniform(0.8, 1.3)  # close-ups
            else:
                d = math.exp(rng.uniform(math.log(1.3), math.log(7.5)))
            if attempt > 40:
                d = min(d, 2.5)
            dx = math.cos(ang) * n[0] - math.sin(ang) * n[1]
            dy = math.sin(ang) * n[0] + math.cos(ang) * n[1]
            p = (target[0] + d * dx, target[1] + d * dy)
            if not space.inside(p, 0.25) and rng.random() < 0.6:
                # step back only as far as the room allows (people photograph a door from
                # against the opposite wall)
                lo, hi = min(d, 0.8), d
                if not space.inside((target[0] + lo * dx, target[1] + lo * dy), 0.25):
                    continue
                for _ in range(20):
                    mid = (lo + hi) / 2
                    if space.inside((target[0] + mid * dx, target[1] + mid * dy), 0.25):
                        lo = mid
                    else:
                        hi = mid
                d = lo
                p = (target[0] + d * dx, target[1] + d * dy)
            if not space.inside(p, 0.25) or self.blocked(p, 0.25):
                continue
            if any(seg_dist(p, *dd["segment"]) < 0.35 for dd in self.doors):
                continue
            break
        else:
            return None
        h = rng.uniform(0.8, 1.8)
        aim = (target[0] + rng.gauss(0, 0.15), target[1] + rng.gauss(0, 0.15))
        z_aim = rng.uniform(0.7, 1.4)
        dist = math.dist(p, aim)
        yaw = math.atan2(aim[1] - p[1], aim[0] - p[0]) + rng.gauss(0, 0.07 * self.hfov)
        pitch = math.atan2(h - z_aim, dist) + math.radians(rng.gauss(0, 3))
        if rng.random() < 0.2:  # a partial view: the target towards or past the border
            if rng.random() < 0.7:
                yaw += rng.choice([-1, 1]) * rng.uniform(0.3, 0.6) * self.hfov
            else:
                pitch += rng.choice([-1, 1]) * rng.uniform(0.25, 0.5) * self.vfov
        pitch = max(-math.radians(15), min(math.radians(15), pitch))
        roll = math.radians(max(-5.0, min(5.0, rng.gauss(0, 2.0))))
        return {"xyz": r3([p[0], p[1], h]), "rpy_deg": camera_rpy(yaw, pitch, roll),
                "_yaw": yaw}

    def scenario(self, frames):
        self.build()
        rng = self.rng
        cam = self.camera()
        poses = [p for p in (self.pose() for _ in range(frames)) if p is not None]
        if not poses:
            return None
        if self.blur and len(poses) > 2:  # nearest-neighbour order: blur from a nearby pose
            order = [poses.pop(0)]
            while poses:
                last = order[-1]
                j = min(range(len(poses)), key=lambda i: math.dist(last["xyz"], poses[i]["xyz"])
                        + abs(math.remainder(last["_yaw"] - poses[i]["_yaw"], math.tau)))
                order.append(poses.pop(j))
            poses = order
        for p in poses:
            del p["_yaw"]
        az = rng.uniform(0, math.tau)
        el = math.radians(rng.uniform(25, 85))
        amb = rng.uniform(0.2, 0.6)
        diff = rng.uniform(0.4, 0.9)
        if amb + diff > 1.35:
            diff = 1.35 - amb
        scene = {"floor": {"material": self.floor_material},
                 "light": {"direction": r3([math.cos(el) * math.cos(az),
                                            math.cos(el) * math.sin(az), -math.sin(el)]),
                           "ambient": round(amb, 3), "diffuse": round(diff, 3)},
                 "walls": [w.yaml() for w in self.walls]}
        if self.boxes:
            scene["boxes"] = self.boxes
        if self.people:
            scene["occluders"] = self.people
        return {"name": f"synth_{self.index:05d}",
                "description": f"learn/synth.py {self.kind}, {len(self.doors)} leaves",
                "frames": len(poses), "rate_hz": 1,
                "materials": self.mats.table, "scene": scene,
                "sensors": {"color": cam}, "main_sensor": "color",
                "trajectory": {"type": "static", "pose": [0, 0, 0]},
                "odometry": {"x_sigma_per_sqrt_m": 0, "y_sigma_per_sqrt_m": 0,
                             "yaw_sigma_deg_per_sqrt_m": 0},
                "arm": {"sensors": ["color"], "poses": poses}}


# --------------------------------------------------------------------------------------------
# YAML writing


def to_yaml(doc):
    if yaml is not None:
        return yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=100)
    return _yaml_text(doc, 0)


def _scalar(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    return '"' + str(v).replace('"', '\\"') + '"'


def _yaml_text(v, indent):
    pad = "  " * indent
    if isinstance(v, dict):
        out = ""
        for k, x in v.items():
            if isinstance(x, (dict, list)) and x and not _flat(x):
                out += f"{pad}{k}:\n{_yaml_text(x, indent + 1)}"
            else:
                out += f"{pad}{k}: {_inline(x)}\n"
        return out
    out = ""
    for x in v:
        if isinstance(x, dict):
            body = _yaml_text(x, indent + 1)
            out += f"{pad}- {body.lstrip()}"
        else:
            out += f"{pad}- {_inline(x)}\n"
    return out


def _flat(x):
    return isinstance(x, list) and all(not isinstance(e, (dict, list)) for e in x) or \
        isinstance(x, list) and all(isinstance(e, list) and _flat(e) for e in x)


def _inline(x):
    if isinstance(x, list):
        return "[" + ", ".join(_inline(e) for e in x) + "]"
    if isinstance(x, dict):
        return "{" + ", ".join(f"{k}: {_inline(e)}" for k, e in x.items()) + "}"
    return _scalar(x)


# --------------------------------------------------------------------------------------------
# rendering


def scene_rng(seed, index):
    return random.Random(f"lintel-synth/{seed}/{index}")


def make_scenario(seed, index, frames_per_scene):
    """The scene's scenario documents: [(doc, [frame index, ...]), ...].

    The simulator makes both handles of a leaf one object, so when a door is not shut and the
    camera is past the leaf's latch edge (where it can see the handles on both faces), one box
    would span both; through a glass leaf the far handle is seen but not labelled. For such
    frames (and all views of glass leaves) that door gets its handle only on the face the camera
    is on (its side of the leaf plane); frames that need different faces are rendered as separate
    scenarios of the same scene (lintel start-up costs ~0.4 s, so they are merged when they
    agree). Doors with no such frame keep handles on both faces."""
    rng = scene_rng(seed, index)
    frames = rng.randint(max(1, frames_per_scene - 2), frames_per_scene + 2)
    for attempt in range(20):
        builder = SceneBuilder(rng, index)
        doc = builder.scenario(frames)
        if doc is not None:
            break
    else:
        raise RuntimeError(f"scene {index}: could not place a camera")
    poses = doc["arm"]["poses"]
    groups = []  # [assignment {door number: face}, [frame indices]]
    for k, pose in enumerate(poses):
        need = {}
        for j, entry in enumerate(builder.open_handles):
            for leaf in entry["leaves"]:
                if leaf["angle"] <= 0 and not entry["glass"]:
                    continue
                H, N, X = leaf["hinge"], leaf["normal"], leaf["along"]
                d = (pose["xyz"][0] - H[0], pose["xyz"][1] - H[1])
                # past the latch edge, or any view of a glass leaf (the far handle shows
                # through the glass but is not labelled: its pixels hit the glass first)
                if entry["glass"] or d[0] * X[0] + d[1] * X[1] > leaf["width"] - 0.1:
                    side = d[0] * N[0] + d[1] * N[1]
                    need[j] = "front" if side >= 0 else "back"
        for assignment, ks in groups:
            if all(assignment.get(j, face) == face for j, face in need.items()):
                assignment.update(need)
                ks.append(k)
                break
        else:
            groups.append((dict(need), [k]))
    out = []
    for assignment, ks in groups:
        for j, entry in enumerate(builder.open_handles):
            entry["door"]["handle"]["faces"] = assignment.get(j, "both")
        variant = copy.deepcopy(doc)
        variant["frames"] = len(ks)
        variant["arm"]["poses"] = [poses[k] for k in ks]
        out.append((variant, ks))
    return out


class CorePool:
    """Pins each running lintel to its own CPU (taskset) so J jobs use J cores."""

    def __init__(self, jobs):
        self.q = queue.Queue()
        try:
            cpus = sorted(os.sched_getaffinity(0))
        except AttributeError:
            cpus = []
        self.taskset = shutil.which("taskset") if len(cpus) >= jobs else None
        for j in range(jobs):
            self.q.put(cpus[j] if self.taskset else None)


def render_scene(args, index, work, images, labels, cores):
    sdir = work / f"s{index:05d}"
    if sdir.exists():
        shutil.rmtree(sdir)
    sdir.mkdir(parents=True)
    frames = []
    elapsed = 0.0
    for g, (doc, ks) in enumerate(make_scenario(args.seed, index, args.frames_per_scene)):
        scen = sdir / f"s{index:05d}_{g}.yaml"
        scen.write_text(f"# generated by learn/synth.py, seed {args.seed}, scene {index}, "
                        f"frames {ks}\n" + to_yaml(doc))
        out = sdir / f"out{g}"
        sim_seed = (args.seed * 1000003 + index * 101 + g) % (2 ** 32)
        cmd = [str(args.lintel), "sim", str(scen), "--out", str(out), "--seed", str(sim_seed),
               "-q"]
        core = cores.q.get()
        try:
            if core is not None:
                cmd = [cores.taskset, "-c", str(core)] + cmd
            t0 = time.monotonic()
            proc = subprocess.run(cmd, capture_output=True, text=True)
            elapsed += time.monotonic() - t0
        finally:
            cores.q.put(core)
        if proc.returncode != 0:
            raise SimFailed(f"lintel sim failed (exit {proc.returncode}) on scenario {scen} "
                            f"(scene {index}): {(proc.stderr or proc.stdout).strip()[-2000:]}")
        for j, k in enumerate(ks):
            png = out / "color" / f"{j:06d}.png"
            stem = f"s{index:05d}_f{k:03d}"
            text = (out / "labels" / f"{j:06d}.txt").read_text()
            if Image is not None:
                dst = images / (stem + ".jpg")
                with Image.open(png) as im:
                    im.convert("RGB").save(dst, "JPEG", quality=args.quality)
            else:
                dst = images / (stem + ".png")
                shutil.copy(png, dst)
            (labels / (stem + ".txt")).write_text(text)
            frames.append((k, stem, dst, text))
        shutil.copy(scen, Path(args.scenario_dir) / scen.name)
    shutil.rmtree(sdir)
    frames.sort()
    return index, [f[1:] for f in frames], elapsed


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True, help="output folder (written as OUT.partial first)")
    ap.add_argument("--count", type=int, required=True, help="number of images to keep")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--jobs", type=int, default=2, help="lintel sim processes in parallel")
    ap.add_argument("--frames-per-scene", type=int, default=10,
                    help="mean viewpoints per scene (each scene draws this +-2)")
    ap.add_argument("--empty-fraction", type=float, default=0.10,
                    help="keep frames without boxes up to this fraction of the set")
    ap.add_argument("--quality", type=int, default=90, help="JPEG quality")
    ap.add_argument("--lintel", default=str(REPO / "build" / "lintel"))
    ap.add_argument("--scenarios-only", action="store_true",
                    help="write the scenario YAMLs of the first --count scenes to OUT, no render")
    args = ap.parse_args(argv)
    if args.count < 1 or args.jobs < 1:
        ap.error("--count and --jobs must be >= 1")

    out = Path(args.out).resolve()
    if args.scenarios_only:
        out.mkdir(parents=True, exist_ok=True)
        for i in range(args.count):
            for g, (doc, ks) in enumerate(make_scenario(args.seed, i, args.frames_per_scene)):
                (out / f"s{i:05d}_{g}.yaml").write_text(f"# frames {ks}\n" + to_yaml(doc))
        return 0
    if not Path(args.lintel).exists():
        print(f"error: {args.lintel} not found (build lintel first)", file=sys.stderr)
        return 2
    partial = out.with_name(out.name + ".partial")
    marker = ".synth-partial"
    if partial.exists():
        if not (partial / marker).exists():
            print(f"error: {partial} exists and is not a synth.py leftover", file=sys.stderr)
            return 2
        shutil.rmtree(partial)
    if out.exists() and any(out.iterdir()) and not (out / "synth.txt").exists():
        print(f"error: {out} exists and is not a synth.py set; not replacing it", file=sys.stderr)
        return 2
    images, labels, work = partial / "images", partial / "labels", partial / "_work"
    args.scenario_dir = partial / "scenarios"
    for d in (images, labels, work, args.scenario_dir):
        d.mkdir(parents=True)
    (partial / marker).write_text("written by learn/synth.py; renamed when complete\n")
    (partial / "classes.txt").write_text("\n".join(CLASSES) + "\n")

    cores = CorePool(args.jobs)
    t_start = time.monotonic()
    kept = empty_kept = 0
    boxes = [0] * len(CLASSES)
    scenes_used = 0
    sim_seconds = 0.0
    next_index = 0
    pending = {}
    results = {}
    done_in_order = 0
    failure = None
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        def submit():
            nonlocal next_index
            fut = pool.submit(render_scene, args, next_index, work, images, labels, cores)
            pending[fut] = next_index
            next_index += 1

        for _ in range(args.jobs + 1):
            submit()
        while pending:
            done, _ = concurrent.futures.wait(pending, return_when=concurrent.futures.FIRST_COMPLETED)
            for fut in done:
                index = pending.pop(fut)
                if fut.cancelled():
                    continue
                try:
                    results[index] = fut.result()
                except Exception as e:  # noqa: BLE001 - report, stop the others
                    failure = failure or e
            if failure:
                for fut in pending:
                    fut.cancel()
                continue
            # consume finished scenes in order (determinism)
            while done_in_order in results and kept < args.count:
                _, frames, elapsed = results.pop(done_in_order)
                sim_seconds += elapsed
                scenes_used += 1
                for stem, img, text in frames:
                    lines = [l for l in text.splitlines() if l.strip()]
                    keep = kept < args.count
                    if keep and not lines:
                        keep = empty_kept + 1 <= args.empty_fraction * (kept + 1)
                    if keep:
                        kept += 1
                        empty_kept += 0 if lines else 1
                        for l in lines:
                            boxes[int(l.split()[0])] += 1
                    else:
                        img.unlink()
                        (labels / (stem + ".txt")).unlink()
                done_in_order += 1
                wall = time.monotonic() - t_start
                rate = kept / wall if wall > 0 else 0
                eta = (args.count - kept) / rate if rate > 0 else float("nan")
                print(f"rendered {kept}/{args.count} images (scene {done_in_order}, "
                      f"{boxes[0]} doors, {boxes[1]} handles, {empty_kept} empty; "
                      f"{wall:.0f} s, eta {eta / 60:.1f} min)", file=sys.stderr, flush=True)
            if kept < args.count:
                while len(pending) < args.jobs + 1:
                    submit()
            else:  # enough: drop what is still running or waiting
                for fut in pending:
                    fut.cancel()
    if failure:
        print(f"error: {failure}", file=sys.stderr)
        print(f"error: the partial set is left in {partial}", file=sys.stderr)
        return 1
    # scenes rendered beyond the count
    for index, (_, frames, _) in results.items():
        for stem, img, _ in frames:
            img.unlink(missing_ok=True)
            (labels / (stem + ".txt")).unlink(missing_ok=True)
    for index in range(scenes_used, next_index):
        for f in args.scenario_dir.glob(f"s{index:05d}_*.yaml"):
            f.unlink()
    shutil.rmtree(work, ignore_errors=True)
    wall = time.monotonic() - t_start
    (partial / "synth.txt").write_text(
        f"generator: learn/synth.py\nseed: {args.seed}\ncount: {args.count}\n"
        f"frames_per_scene: {args.frames_per_scene}\nempty_fraction: {args.empty_fraction}\n"
        f"scenes: {scenes_used}\nimages: {kept}\nempty_images: {empty_kept}\n"
        + "".join(f"boxes_{c.replace(' ', '_')}: {n}\n" for c, n in zip(CLASSES, boxes))
        + f"wall_seconds: {wall:.0f}\nsim_process_seconds: {sim_seconds:.0f}\njobs: {args.jobs}\n")
    (partial / marker).unlink()
    if out.exists():
        shutil.rmtree(out)
    partial.rename(out)
    print(f"done: {kept} images from {scenes_used} scenes, {boxes[0]} door and {boxes[1]} handle "
          f"boxes, {empty_kept} empty, in {wall / 60:.1f} min -> {out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
