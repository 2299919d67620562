#!/usr/bin/python3
"""Writes small ONNX models with known outputs for the detect tests (Debian's python3-onnx).

Each model takes `images` [1, 3, H, W] and puts out a constant tensor that still depends on the
input in the graph (GlobalAveragePool -> Flatten -> Gemm with zero weights and the constant as
bias -> Reshape), because OpenCV DNN needs a graph that consumes its input.

  make_onnx_models.py constant OUT.onnx WIDTH HEIGHT VALUES.npy-like-json
      VALUES: JSON {"shape": [...], "data": [flat float list]}; data may be given sparsely as
      {"shape": [...], "fill": f, "set": [[flat_index, value], ...]}
  make_onnx_models.py heatmap OUT.onnx WIDTH HEIGHT SPEC.json
      SPEC: {"rows": R, "cols": C, "layout": "nchw"|"nhwc", "peaks": [{"x": fx, "y": fy,
      "sigma": s, "amplitude": a, "quaternion": [4 values]}]} -> channel 0 = sum of Gaussians,
      channels 1-4 = the quaternion of the nearest peak at every pixel
  make_onnx_models.py depth_probe OUT.onnx WIDTH HEIGHT {}
      input [1, 4, H, W] (RGB-D), output [1, 5, H, W]: channel 0 = the input's 4th (depth)
      plane, channels 1-4 = the quaternion (0, 0, 0, 1); the colour planes are ignored
  make_onnx_models.py garbage OUT.onnx     (a file that is not ONNX)
"""
import json
import math
import sys

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper


def constant_model(path, width, height, values):
    values = np.asarray(values, dtype=np.float32)
    nodes = [
        helper.make_node("GlobalAveragePool", ["images"], ["pooled"]),
        helper.make_node("Flatten", ["pooled"], ["flat"], axis=1),
        helper.make_node("Gemm", ["flat", "weights", "bias"], ["gemm"], transB=1),
        helper.make_node("Reshape", ["gemm", "shape"], ["output0"]),
    ]
    initialisers = [
        numpy_helper.from_array(np.zeros((values.size, 3), np.float32), "weights"),
        numpy_helper.from_array(values.reshape(-1), "bias"),
        numpy_helper.from_array(np.array(values.shape, dtype=np.int64), "shape"),
    ]
    graph = helper.make_graph(
        nodes, "lintel_test",
        [helper.make_tensor_value_info("images", TensorProto.FLOAT, [1, 3, height, width])],
        [helper.make_tensor_value_info("output0", TensorProto.FLOAT, list(values.shape))],
        initialisers)
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 12)])
    model.ir_version = 7
    onnx.checker.check_model(model)
    onnx.save(model, path)


def depth_probe_model(path, width, height):
    weights = np.zeros((5, 4, 1, 1), np.float32)
    weights[0, 3, 0, 0] = 1.0
    bias = np.array([0, 0, 0, 0, 1], np.float32)
    graph = helper.make_graph(
        [helper.make_node("Conv", ["images", "weights", "bias"], ["output0"], kernel_shape=[1, 1])],
        "lintel_test",
        [helper.make_tensor_value_info("images", TensorProto.FLOAT, [1, 4, height, width])],
        [helper.make_tensor_value_info("output0", TensorProto.FLOAT, [1, 5, height, width])],
        [numpy_helper.from_array(weights, "weights"), numpy_helper.from_array(bias, "bias")])
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 12)])
    model.ir_version = 7
    onnx.checker.check_model(model)
    onnx.save(model, path)


def dense(spec):
    if "data" in spec:
        return np.asarray(spec["data"], np.float32).reshape(spec["shape"])
    values = np.full(int(np.prod(spec["shape"])), spec.get("fill", 0.0), np.float32)
    for index, value in spec.get("set", []):
        values[int(index)] = value
    return values.reshape(spec["shape"])


def heatmap(spec):
    rows, cols = spec["rows"], spec["cols"]
    out = np.zeros((5, rows, cols), np.float32)
    ys, xs = np.mgrid[0:rows, 0:cols].astype(np.float64)
    nearest = np.full((rows, cols), np.inf)
    for peak in spec["peaks"]:
        d2 = (xs - peak["x"]) ** 2 + (ys - peak["y"]) ** 2
        out[0] += peak.get("amplitude", 1.0) * np.exp(-d2 / (2 * peak["sigma"] ** 2))
        closer = d2 < nearest
        nearest[closer] = d2[closer]
        for c in range(4):
            out[1 + c][closer] = peak["quaternion"][c]
    if spec.get("layout", "nchw") == "nhwc":
        return out.transpose(1, 2, 0)[None]
    return out[None]


def main(argv):
    kind = argv[1]
    if kind == "garbage":
        with open(argv[2], "wb") as f:
            f.write(b"this is not an ONNX model\n")
        return
    path, width, height, spec = argv[2], int(argv[3]), int(argv[4]), json.loads(argv[5])
    if kind == "constant":
        constant_model(path, width, height, dense(spec))
    elif kind == "depth_probe":
        depth_probe_model(path, width, height)
    elif kind == "heatmap":
        constant_model(path, width, height, heatmap(spec))
    else:
        raise SystemExit("unknown model kind " + kind)


if __name__ == "__main__":
    main(sys.argv)
