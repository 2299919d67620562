"""Exports a trained checkpoint to ONNX for lintel's `detect.onnx` and checks that OpenCV's DNN
module (the runtime lintel uses) gives the same outputs as PyTorch.

  /usr/bin/python3 -m learn.export runs/real/best.pt models/doors.onnx --size 384 \
      --check ../shared/data/doordetect-dev

Opset 12, a static input size (`--size`), output `[1, 4 + C, N]` (cx, cy, w, h in input pixels,
then class probabilities). Identity nodes are removed (OpenCV 4.6 rejects those on constants).
Exits non-zero when the largest difference between the runtimes exceeds `--tolerance`.
"""

from __future__ import annotations

import argparse
import os
import sys

import numpy as np
import torch

from learn import data as D
from learn import model as M
from learn import onnx_tools


def load_checkpoint(path: str):
    state = torch.load(path, map_location="cpu")
    model = M.build(state.get("config", "small"), len(D.CLASSES))
    model.load_state_dict(state["model"] if "model" in state else state)
    return model.eval(), state


def export(model, size: int, out: str):
    wrapper = M.ExportWrapper(model, size, size).eval()
    onnx_tools.export_for_opencv(wrapper, torch.zeros(1, 3, size, size), out)
    return wrapper


def check(wrapper, onnx_path: str, images: list[np.ndarray], size: int) -> float:
    import cv2
    net = cv2.dnn.readNetFromONNX(onnx_path)
    worst = 0.0
    for image in images:
        boxed = D.letterbox(image, size)[0]
        blob = cv2.dnn.blobFromImage(boxed, 1 / 255.0, swapRB=True)
        net.setInput(blob)
        ours = net.forward()
        with torch.no_grad():
            ref = wrapper(torch.from_numpy(blob)).numpy()
        if ours.shape != ref.shape:
            raise RuntimeError(f"OpenCV output shape {ours.shape} != PyTorch {ref.shape}")
        worst = max(worst, float(np.abs(ours - ref).max()))
    return worst


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("checkpoint")
    ap.add_argument("out")
    ap.add_argument("--size", type=int, default=None, help="input size (default: training size)")
    ap.add_argument("--check", help="photo folder whose first images are run through both")
    ap.add_argument("--check-count", type=int, default=4)
    ap.add_argument("--tolerance", type=float, default=1e-2,
                    help="largest allowed difference (pixels for boxes, probability for scores)")
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    model, state = load_checkpoint(args.checkpoint)
    size = args.size or state.get("size", 384)
    if size % 32:
        ap.error("--size must be a multiple of 32")
    wrapper = export(model, size, args.out)
    print(f"wrote {args.out} ({os.path.getsize(args.out) / 1e6:.1f} MB, input {size}x{size}, "
          f"output [1, {4 + len(D.CLASSES)}, {wrapper.points.shape[0]}])", file=sys.stderr)
    if args.check:
        images = [s.image for s in D.load_folder(args.check, limit=args.check_count)]
        worst = check(wrapper, args.out, images, size)
        print(f"OpenCV DNN vs PyTorch on {len(images)} images: largest difference {worst:.2e}",
              file=sys.stderr)
        if not worst <= args.tolerance:
            print(f"error: difference {worst:.2e} exceeds --tolerance {args.tolerance}",
                  file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
