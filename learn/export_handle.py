"""Exports a handle-network checkpoint (learn/train_handle.py) to ONNX for lintel's
`detect.handle_heatmap` and checks OpenCV DNN (lintel's runtime) against PyTorch.

  /usr/bin/python3 -m learn.export_handle runs/handle/best.pt models/handle_net.onnx \
      --check /work/data-handles/val --time 20

Opset 12, a static input [1, C, S, S] (`--size`, default the training size; C = 4 for RGB-D),
output `[1, 5, S / 4, S / 4]` (channel 0 probability, 1-4 quaternion x y z w). Identity nodes
are removed (learn/onnx_tools.py: OpenCV 4.6 rejects those on constants). `--check DIRS` runs
the first `--check-count` samples of those datasets (learn/handle_data.py) through both,
otherwise seeded random inputs; exits non-zero when the largest difference exceeds
`--tolerance`. `--time N` reports OpenCV DNN's mean milliseconds per frame on one thread.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np
import torch

from learn import handle_net as H
from learn import onnx_tools


def load_checkpoint(path: str):
    state = torch.load(path, map_location="cpu")
    model = H.build(state.get("config", "small"), state.get("in_channels", 4))
    model.load_state_dict(state["model"])
    return model.eval(), state


def export(model, size: int, out: str) -> None:
    onnx_tools.export_for_opencv(model.eval(), torch.zeros(1, model.in_channels, size, size), out)


def check(model, onnx_path: str, inputs: list[np.ndarray]) -> float:
    """Largest |OpenCV - PyTorch| over `inputs` (each C x S x S float32)."""
    import cv2
    net = cv2.dnn.readNetFromONNX(onnx_path)
    worst = 0.0
    for x in inputs:
        blob = np.ascontiguousarray(x[None], dtype=np.float32)
        net.setInput(blob)
        ours = net.forward()
        with torch.no_grad():
            ref = model(torch.from_numpy(blob)).numpy()
        if ours.shape != ref.shape:
            raise RuntimeError(f"OpenCV output shape {ours.shape} != PyTorch {ref.shape}")
        worst = max(worst, float(np.abs(ours - ref).max()))
    return worst


def time_opencv(onnx_path: str, in_channels: int, size: int, runs: int) -> float:
    """Mean ms per forward of OpenCV DNN on one thread (after two warm-up runs)."""
    import cv2
    cv2.setNumThreads(1)
    net = cv2.dnn.readNetFromONNX(onnx_path)
    net.setPreferableBackend(cv2.dnn.DNN_BACKEND_OPENCV)
    net.setPreferableTarget(cv2.dnn.DNN_TARGET_CPU)
    blob = np.random.default_rng(0).random((1, in_channels, size, size), dtype=np.float32)
    for _ in range(2):
        net.setInput(blob)
        net.forward()
    started = time.perf_counter()
    for _ in range(runs):
        net.setInput(blob)
        net.forward()
    return (time.perf_counter() - started) / runs * 1000


def check_inputs(dirs, count, size, in_channels, seed=0):
    if dirs:
        from learn import handle_data
        samples = handle_data.HandleSamples(dirs, size=size)
        return [H.to_input(s["color"], s["depth"], in_channels)
                for s in (samples[i] for i in range(min(count, len(samples))))]
    rng = np.random.default_rng(seed)
    return [rng.random((in_channels, size, size), dtype=np.float32) for _ in range(count)]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("checkpoint")
    ap.add_argument("out")
    ap.add_argument("--size", type=int, help="input size, px (default: the training size)")
    ap.add_argument("--check", action="append", default=[],
                    help="dataset folder whose first samples are compared (repeatable; "
                         "default: random inputs)")
    ap.add_argument("--check-count", type=int, default=4)
    ap.add_argument("--tolerance", type=float, default=1e-3,
                    help="largest allowed difference (probability / quaternion units)")
    ap.add_argument("--time", type=int, default=0, metavar="N",
                    help="time N OpenCV DNN forwards on one thread")
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    model, state = load_checkpoint(args.checkpoint)
    size = args.size or state.get("size", 448)
    if size % 32:
        ap.error("--size must be a multiple of 32")
    export(model, size, args.out)
    out_side = size // H.OUTPUT_STRIDE
    print(f"wrote {args.out} ({os.path.getsize(args.out) / 1e6:.2f} MB, input "
          f"[1, {model.in_channels}, {size}, {size}], output [1, 5, {out_side}, {out_side}])",
          file=sys.stderr)
    inputs = check_inputs(args.check, args.check_count, size, model.in_channels)
    worst = check(model, args.out, inputs)
    print(f"OpenCV DNN vs PyTorch on {len(inputs)} inputs: largest difference {worst:.2e}",
          file=sys.stderr)
    if args.time:
        ms = time_opencv(args.out, model.in_channels, size, args.time)
        print(f"OpenCV DNN, 1 thread, {size}x{size}: {ms:.1f} ms per frame", file=sys.stderr)
    if not worst <= args.tolerance:
        print(f"error: difference {worst:.2e} exceeds --tolerance {args.tolerance}",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
