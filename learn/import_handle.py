"""An exported handle network (learn/export_handle.py's ONNX, e.g. the shipped
models/handle_net.onnx) back into a checkpoint that learn/train_handle.py can start from
(`--init`): fine-tune the shipped model on your own frames without its training run.

  /usr/bin/python3 -m learn.import_handle models/handle_net.onnx runs/shipped/final.pt \
      --calibrate DATASET ... [--model small]

The export folds every BatchNorm into the convolution before it (a weight W and a bias b per
convolution). The import puts W back into the convolution and rebuilds the BatchNorm so that
in eval mode the network computes exactly the ONNX function, and in train mode (batch
statistics) nearly so: with u = W x the convolution's output, mean m and variance v of u over
the `--calibrate` frames, the BatchNorm gets running mean m, running variance v, weight
sqrt(v + eps) and bias m + b. Eval: sqrt(v + eps) (u - m) / sqrt(v + eps) + m + b = u + b,
whatever m and v are; train: the same with a batch's m and v, close to u + b when the
calibration frames look like the training batches. Without that, the first training step would
normalise every layer by statistics the weights were never trained under.

Checks: OpenCV DNN on the ONNX against the imported model (eval) on the calibration frames;
exits non-zero above `--tolerance`.
"""

from __future__ import annotations

import argparse
import os
import sys

import numpy as np
import torch
from torch import nn

from learn import export_handle as X
from learn import handle_net as H
from learn.train import save_atomic
from learn.train_handle import checkpoint_meta


def onnx_convolutions(path: str) -> list[tuple[np.ndarray, np.ndarray | None]]:
    """(weight, bias) of every Conv node, in graph order."""
    import onnx
    from onnx import numpy_helper

    model = onnx.load(path)
    init = {t.name: numpy_helper.to_array(t) for t in model.graph.initializer}
    convs = []
    for node in model.graph.node:
        if node.op_type != "Conv":
            continue
        missing = [name for name in node.input[1:] if name not in init]
        if missing:
            raise ValueError(f"{path}: Conv {node.name}: weights {missing} are not constants")
        bias = init[node.input[2]] if len(node.input) > 2 else None
        convs.append((init[node.input[1]], bias))
    return convs


def conv_bn_pairs(model: nn.Module) -> list[tuple[nn.Conv2d, nn.BatchNorm2d | None]]:
    """Each convolution in forward order with the BatchNorm right after it (None for the head).
    HandleNet registers its modules in the order it runs them, as torch.onnx writes nodes."""
    modules = list(model.modules())
    pairs = []
    for i, m in enumerate(modules):
        if isinstance(m, nn.Conv2d):
            following = modules[i + 1] if i + 1 < len(modules) else None
            pairs.append((m, following if isinstance(following, nn.BatchNorm2d) else None))
    return pairs


def import_onnx(path: str, config: str, in_channels: int, calibration: torch.Tensor) -> H.HandleNet:
    """The network of `path` as a HandleNet of `config`, BatchNorms rebuilt from `calibration`
    ([N, C, S, S] inputs)."""
    model = H.build(config, in_channels).eval()
    convs, pairs = onnx_convolutions(path), conv_bn_pairs(model)
    if len(convs) != len(pairs):
        raise ValueError(f"{path} has {len(convs)} convolutions, the {config!r} network "
                         f"{len(pairs)}: another config (--model) or not a handle network")
    with torch.no_grad():
        for k, ((w, b), (conv, bn)) in enumerate(zip(convs, pairs)):
            if tuple(w.shape) != tuple(conv.weight.shape):
                raise ValueError(f"{path}: convolution {k} has weights {tuple(w.shape)}, the "
                                 f"{config!r} network {tuple(conv.weight.shape)}")
            conv.weight.copy_(torch.from_numpy(np.array(w)))
            bias = torch.from_numpy(np.array(b)) if b is not None else torch.zeros(w.shape[0])
            if bn is None:
                conv.bias.copy_(bias)
                continue
            # Identity for now (eval: (u - 0) / sqrt(1 - eps + eps) + b); statistics below.
            bn.weight.fill_(1.0)
            bn.bias.copy_(bias)
            bn.running_mean.zero_()
            bn.running_var.fill_(1.0 - bn.eps)
        stats = {}

        def hook(conv):
            def collect(_module, _inputs, out):
                s = stats.setdefault(conv, [0.0, 0.0, 0])
                s[0] = s[0] + out.double().sum((0, 2, 3))
                s[1] = s[1] + (out.double() ** 2).sum((0, 2, 3))
                s[2] += out.shape[0] * out.shape[2] * out.shape[3]
            return collect

        handles = [conv.register_forward_hook(hook(conv)) for conv, bn in pairs if bn is not None]
        for i in range(0, len(calibration), 8):
            model(calibration[i:i + 8])
        for h in handles:
            h.remove()
        for conv, bn in pairs:
            if bn is None:
                continue
            total, squares, n = stats[conv]
            mean = total / n
            var = (squares / n - mean ** 2).clamp_min(0)
            bn.running_mean.copy_(mean.float())
            bn.running_var.copy_(var.float())
            bn.weight.copy_(torch.sqrt(var + bn.eps).float())
            bn.bias.add_(mean.float())
    return model


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("onnx", help="exported handle network (learn/export_handle.py)")
    ap.add_argument("out", help="checkpoint to write (train_handle.py --init reads it)")
    ap.add_argument("--calibrate", action="append", required=True,
                    help="dataset folder of frames like the training frames (repeatable)")
    ap.add_argument("--count", type=int, default=64, help="calibration frames")
    ap.add_argument("--model", default="small", choices=sorted(H.CONFIGS))
    ap.add_argument("--in-channels", type=int, default=4, choices=[3, 4])
    ap.add_argument("--size", type=int, default=448)
    ap.add_argument("--tolerance", type=float, default=1e-3)
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    from learn.handle_data import HandleSamples

    samples = HandleSamples(args.calibrate, size=args.size)
    if len(samples) == 0:
        print(f"import_handle: no frames in {args.calibrate}", file=sys.stderr)
        return 2
    picks = np.linspace(0, len(samples) - 1, min(args.count, len(samples))).astype(int)
    x = np.stack([H.to_input(samples[int(i)]["color"], samples[int(i)]["depth"],
                             args.in_channels) for i in picks])
    calibration = torch.from_numpy(x)
    try:
        model = import_onnx(args.onnx, args.model, args.in_channels, calibration)
    except ValueError as e:
        print(f"import_handle: {e}", file=sys.stderr)
        return 2
    checked = list(x[:8])
    worst = X.check(model, args.onnx, checked)
    print(f"import_handle: {len(conv_bn_pairs(model))} convolutions; OpenCV vs imported (eval), "
          f"largest difference {worst:.2e} on {len(checked)} frames", file=sys.stderr)
    if not worst <= args.tolerance:
        print(f"import_handle: difference above --tolerance {args.tolerance}", file=sys.stderr)
        return 1
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    save_atomic({"model": model.state_dict(), "epoch": 0, "imported_from": args.onnx,
                 **checkpoint_meta(args.model, args.size, args.in_channels)}, args.out)
    print(f"import_handle: wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
