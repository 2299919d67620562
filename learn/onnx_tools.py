"""ONNX export helpers for OpenCV 4.6's DNN importer."""

from __future__ import annotations

import onnx


def drop_identities(path: str) -> int:
    """Removes Identity nodes (torch.onnx emits them for buffers; OpenCV 4.6 rejects an
    Identity whose input is an initializer) by wiring their consumers to their input."""
    model = onnx.load(path)
    graph = model.graph
    outputs = {o.name for o in graph.output}
    rename = {}
    keep = []
    for node in graph.node:
        if node.op_type == "Identity" and node.output[0] not in outputs:
            rename[node.output[0]] = node.input[0]
        else:
            keep.append(node)
    if not rename:
        return 0

    def resolve(name):
        while name in rename:
            name = rename[name]
        return name

    del graph.node[:]
    for node in keep:
        for i, name in enumerate(node.input):
            node.input[i] = resolve(name)
        graph.node.append(node)
    onnx.checker.check_model(model)
    onnx.save(model, path)
    return len(rename)


def export_for_opencv(module, example, out: str) -> None:
    """torch.onnx.export at opset 12 (what OpenCV 4.6 reads), input "images", output "output0",
    Identity nodes dropped; written to `out.partial` and renamed, so a failed export leaves no
    file that looks finished."""
    import os

    import torch

    tmp = out + ".partial"
    torch.onnx.export(module, example, tmp, opset_version=12, input_names=["images"],
                      output_names=["output0"], do_constant_folding=True)
    drop_identities(tmp)
    os.replace(tmp, out)
