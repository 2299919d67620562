"""What the handle heat-map network's 2D peak does on real photos without depth (issue 18):
DoorDetect-style folders (images/ + labels/, class 1 = handle), each photo stretched to the
network input as detect.handle_heatmap does (`resize: stretch`), the depth plane all holes (0,
what the node feeds for a frame without depth), one forward pass through OpenCV DNN on one
thread. A peak (channel 0 maximum) >= --min-score counts as a handle claim; it hits when it lies
inside a labelled handle box (grown by --margin of the box size: the label marks the whole
handle, the network its grasp point).

    /usr/bin/python3 -m learn.handle_photos models/handle_net.onnx ../shared/data/doordetect-dev \\
        --out results/handle_photos --pictures 12

Prints a table (photos with handles: hit / claim elsewhere / no claim; photos without: claims)
and writes overlay pictures (handle labels green, the peak a red cross with its score) for the
first --pictures photos with a handle label, to --out (not into the repository: the photos'
licence is per image, see ../shared/data/README.md).
"""

from __future__ import annotations

import argparse
import os
import sys

import cv2
import numpy as np

from learn import data as D
from learn import handle_net as H

HANDLE_CLASS = 1


def peak(net, bgr, size):
    """(x, y, score) of the channel-0 maximum in image pixels."""
    x = H.to_input(cv2.resize(bgr, (size, size), interpolation=cv2.INTER_LINEAR), None)
    net.setInput(x[None])
    out = net.forward()[0]
    heat = out[0]
    iy, ix = np.unravel_index(int(np.argmax(heat)), heat.shape)
    stride = size / heat.shape[1]
    u = ((ix + 0.5) * stride - 0.5 + 0.5) * bgr.shape[1] / size - 0.5
    v = ((iy + 0.5) * stride - 0.5 + 0.5) * bgr.shape[0] / size - 0.5
    return float(u), float(v), float(heat[iy, ix])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("model")
    ap.add_argument("folder", help="images/ + labels/ (YOLO), e.g. ../shared/data/doordetect-dev")
    ap.add_argument("--size", type=int, default=448)
    ap.add_argument("--min-score", type=float, default=0.5, help="pipelines/handle_cnn_rgbd.yaml's")
    ap.add_argument("--margin", type=float, default=0.25)
    ap.add_argument("--out", help="folder for the overlay pictures")
    ap.add_argument("--pictures", type=int, default=12)
    args = ap.parse_args(argv)
    cv2.setNumThreads(1)
    if not os.path.isfile(args.model):
        sys.exit(f"error: {args.model}: no such model (bash scripts/train_handle_net.sh)")
    net = cv2.dnn.readNetFromONNX(args.model)
    images, labels = D._label_folder(args.folder)
    names = sorted(n for n in os.listdir(images) if n.lower().endswith((".jpg", ".jpeg", ".png")))
    if not names:
        sys.exit(f"error: {images}: no photos")
    counts = {"with": 0, "hit": 0, "elsewhere": 0, "none": 0, "without": 0, "false": 0}
    scores = {"hit": [], "elsewhere": [], "false": []}
    drawn = 0
    if args.out:
        os.makedirs(args.out, exist_ok=True)
    for name in names:
        bgr = cv2.imread(os.path.join(images, name), cv2.IMREAD_COLOR)
        if bgr is None:
            sys.exit(f"error: {name}: not a readable image")
        h, w = bgr.shape[:2]
        boxes = D.read_labels(os.path.join(labels, os.path.splitext(name)[0] + ".txt"), w, h)
        handles = boxes[boxes[:, 0] == HANDLE_CLASS, 1:]
        u, v, s = peak(net, bgr, args.size)
        claimed = s >= args.min_score
        if len(handles) == 0:
            counts["without"] += 1
            if claimed:
                counts["false"] += 1
                scores["false"].append(s)
            continue
        counts["with"] += 1
        bw, bh = handles[:, 2] - handles[:, 0], handles[:, 3] - handles[:, 1]
        inside = ((u >= handles[:, 0] - args.margin * bw) & (u <= handles[:, 2] + args.margin * bw) &
                  (v >= handles[:, 1] - args.margin * bh) & (v <= handles[:, 3] + args.margin * bh))
        key = "none" if not claimed else ("hit" if inside.any() else "elsewhere")
        counts[key] += 1
        if key != "none":
            scores[key].append(s)
        if args.out and drawn < args.pictures:
            picture = bgr.copy()
            for x0, y0, x1, y1 in handles.astype(int):
                cv2.rectangle(picture, (x0, y0), (x1, y1), (0, 200, 0), 2)
            colour = (0, 0, 255) if claimed else (160, 160, 160)
            cv2.drawMarker(picture, (int(round(u)), int(round(v))), colour, cv2.MARKER_CROSS, 24, 3)
            cv2.putText(picture, f"{s:.2f} {key}", (8, 24), cv2.FONT_HERSHEY_SIMPLEX, 0.7, colour, 2)
            cv2.imwrite(os.path.join(args.out, os.path.splitext(name)[0] + "_handle.jpg"), picture)
            drawn += 1

    def pct(a, b):
        return f"{100 * a / b:.1f}" if b else "-"

    def med(k):
        return f"{np.median(scores[k]):.2f}" if scores[k] else "-"

    print(f"| photos | count | share % | median peak |\n|---|---:|---:|---:|")
    print(f"| with a handle label | {counts['with']} | | |")
    print(f"| ... peak >= {args.min_score} inside a handle box | {counts['hit']} | "
          f"{pct(counts['hit'], counts['with'])} | {med('hit')} |")
    print(f"| ... peak >= {args.min_score} elsewhere | {counts['elsewhere']} | "
          f"{pct(counts['elsewhere'], counts['with'])} | {med('elsewhere')} |")
    print(f"| ... no peak >= {args.min_score} | {counts['none']} | "
          f"{pct(counts['none'], counts['with'])} | |")
    print(f"| without a handle label | {counts['without']} | | |")
    print(f"| ... peak >= {args.min_score} (false handle) | {counts['false']} | "
          f"{pct(counts['false'], counts['without'])} | {med('false')} |")
    if args.out:
        print(f"\n{drawn} pictures in {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
