"""Trains the handle heat-map network (learn/handle_net.py) on CPU, with checkpoints and resume.

  OMP_WAIT_POLICY=PASSIVE /usr/bin/python3 -m learn.train_handle --out runs/handle \
      --data /work/data-handles/train --val /work/data-handles/val --threads 2

Data: `lintel sim` dataset folders read by learn/handle_data.py (`HandleSamples`: colour,
registered depth, the 5 x H x W target). Every epoch writes `OUT/last.pt` (model, EMA,
optimiser, every random state; written to a temporary file and renamed) and a line of
`OUT/history.csv`; the EMA weights with the lowest validation loss (training loss without
`--val`) go to `OUT/best.pt`, the last EMA weights to `OUT/final.pt`. The same command again
resumes from `OUT/last.pt`.

Loss (the paper's MSE, with two departures, docs/learn.md): channel 0 is a per-pixel squared
error weighted 1 + `--pos-weight` x target (a handle centre is a few pixels of 12,544, so plain
MSE first learns "no handle anywhere"); channels 1-4 are a squared error only where the target
quaternion is written, and sign-invariant (q and -q are one rotation), weighted `--quat-weight`.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import sys
import time

import numpy as np
import torch

from learn import handle_net as H
from learn.train import Ema, log, parameter_groups, save_atomic  # the detector's, shared

HISTORY = ["epoch", "seconds", "images_per_s", "loss", "heat", "quat", "lr", "val_loss",
           "val_heat", "val_quat", "val_found", "val_peak_px"]


def handle_loss(pred, target, pos_weight=50.0, quat_weight=1.0):
    """pred, target: [B, 5, h, w] at the output's resolution. Returns (loss, parts)."""
    heat_p, heat_t = pred[:, :1], target[:, :1]
    weight = 1 + pos_weight * heat_t
    heat = (weight * (heat_p - heat_t) ** 2).sum() / weight.sum()
    q_p, q_t = pred[:, 1:], target[:, 1:]
    written = (q_t.abs().sum(1) > 0).float()
    plus = ((q_p - q_t) ** 2).sum(1)
    minus = ((q_p + q_t) ** 2).sum(1)
    quat = (torch.minimum(plus, minus) * written).sum() / (4 * written.sum().clamp_min(1.0))
    loss = heat + quat_weight * quat
    return loss, {"heat": float(heat), "quat": float(quat)}


def augment(color, depth, rng):
    """Colour jitter and pixel noise on the BGR image; noise, dropouts and a hole on the depth.
    No flips or crops: a mirror image needs a mirrored handle frame (a convention of
    learn/handle_data.py) and a crop would change the centre blob's scale."""
    img = color.astype(np.float32)
    img = img * rng.uniform(0.7, 1.3) + rng.uniform(-25, 25)  # contrast / brightness
    grey = img.mean(2, keepdims=True)
    img = grey + (img - grey) * rng.uniform(0.6, 1.4)  # saturation
    img = img * rng.uniform(0.9, 1.1, size=3)  # white balance
    img += rng.normal(0, rng.uniform(0, 6), size=img.shape)
    color = np.clip(img, 0, 255).astype(np.uint8)
    d = depth.astype(np.float32).copy()
    valid = d > 0
    d[valid] *= 1 + rng.normal(0, 0.01, size=int(valid.sum()))  # ~1 % range noise
    d[rng.random(d.shape) < rng.uniform(0, 0.05)] = 0  # pixel dropouts
    if rng.random() < 0.3:  # a missing patch (specular metal, out of range)
        h, w = d.shape
        ph, pw = int(rng.integers(h // 16, h // 4)), int(rng.integers(w // 16, w // 4))
        y, x = int(rng.integers(0, h - ph)), int(rng.integers(0, w - pw))
        d[y:y + ph, x:x + pw] = 0
    return color, d


def make_batch(samples, indices, in_channels, rng=None):
    xs, ts = [], []
    for i in indices:
        s = samples[int(i)]
        color, depth = s["color"], s["depth"]
        if rng is not None:
            color, depth = augment(color, depth, rng)
        xs.append(H.to_input(color, depth, in_channels))
        ts.append(np.asarray(s["target"], np.float32))
    x = torch.from_numpy(np.stack(xs))
    t = H.downsample_target(torch.from_numpy(np.stack(ts)))
    return x, t


@torch.no_grad()
def evaluate(model, samples, in_channels, batch, pos_weight, quat_weight):
    """Mean loss over `samples`; among samples with a handle, the fraction whose peak is
    >= 0.5 and the mean distance (input px) of the predicted peak from the target's."""
    model.eval()
    sums, n, found, distances = {"loss": 0.0, "heat": 0.0, "quat": 0.0}, 0, 0, []
    for start in range(0, len(samples), batch):
        idx = range(start, min(len(samples), start + batch))
        x, t = make_batch(samples, idx, in_channels)
        pred = model(x)
        loss, parts = handle_loss(pred, t, pos_weight, quat_weight)
        sums["loss"] += float(loss) * len(idx)
        sums["heat"] += parts["heat"] * len(idx)
        sums["quat"] += parts["quat"] * len(idx)
        n += len(idx)
        for b in range(len(idx)):
            if float(t[b, 0].max()) < 0.5:
                continue
            w = t.shape[-1]
            p_at, t_at = int(pred[b, 0].argmax()), int(t[b, 0].argmax())
            if float(pred[b, 0].max()) >= 0.5:
                found += 1
            dy, dx = (p_at // w - t_at // w), (p_at % w - t_at % w)
            distances.append(math.hypot(dx, dy) * H.OUTPUT_STRIDE)
    out = {k: v / max(1, n) for k, v in sums.items()}
    out["found"] = found / len(distances) if distances else float("nan")
    out["peak_px"] = float(np.mean(distances)) if distances else float("nan")
    return out


def checkpoint_meta(config: str, size: int, in_channels: int) -> dict:
    """What every handle-network checkpoint records beside its weights (export_handle.py and
    import_handle.py read it)."""
    return {"config": config, "size": size, "in_channels": in_channels,
            "depth_max_m": H.DEPTH_MAX_M, "output_stride": H.OUTPUT_STRIDE}


def train(args, samples, val=None):
    """Trains on `samples` (a sequence of learn/handle_data.py sample dicts) into args.out."""
    torch.set_num_threads(args.threads)
    torch.manual_seed(args.seed)
    rng = np.random.default_rng(args.seed)
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "args.json"), "w") as f:
        json.dump(vars(args), f, indent=1)
    if len(samples) == 0:
        raise SystemExit("no training samples")
    iterations_per_epoch = max(1, len(samples) // args.batch)
    model = H.build(args.model, args.in_channels)
    ema = Ema(model, ramp=200) if args.ema else None
    optimiser = torch.optim.AdamW(parameter_groups(model, args.weight_decay), lr=args.lr)
    start_epoch, best = 0, math.inf
    last_path = os.path.join(args.out, "last.pt")
    if args.init and not os.path.exists(last_path):
        # Stage 2: another run's weights (final.pt: its EMA), a fresh optimiser and schedule.
        model.load_state_dict(torch.load(args.init)["model"])
        if ema:
            ema.model.load_state_dict(model.state_dict())
        log(f"initialised from {args.init}")
    if os.path.exists(last_path):
        state = torch.load(last_path)
        model.load_state_dict(state["model"])
        if ema and state.get("ema"):
            ema.model.load_state_dict(state["ema"])
            ema.updates = state["ema_updates"]
        optimiser.load_state_dict(state["optimiser"])
        start_epoch, best = state["epoch"], state["best"]
        rng.bit_generator.state = state["rng"]
        torch.set_rng_state(state["torch_rng"])
        log(f"resumed from {last_path} after epoch {start_epoch}")
    total = args.epochs * iterations_per_epoch
    done = start_epoch * iterations_per_epoch
    history_path = os.path.join(args.out, "history.csv")
    meta = checkpoint_meta(args.model, args.size, args.in_channels)
    log(f"{len(samples)} training samples, {len(val) if val else 0} validation; "
        f"{args.model}: {H.parameter_count(model) / 1e6:.2f} M parameters, "
        f"{iterations_per_epoch} iterations of {args.batch} per epoch")
    for epoch in range(start_epoch, args.epochs):
        model.train()
        started = time.time()
        sums, count = {"loss": 0.0, "heat": 0.0, "quat": 0.0}, 0
        lr = args.lr
        for it in range(iterations_per_epoch):
            warm = min(1.0, (done + 1) / max(1, args.warmup * iterations_per_epoch))
            lr = args.lr * warm * (0.02 + 0.98 * 0.5 * (1 + math.cos(math.pi * done / total)))
            for group in optimiser.param_groups:
                group["lr"] = lr
            x, t = make_batch(samples, rng.integers(0, len(samples), args.batch),
                              args.in_channels, rng)
            loss, parts = handle_loss(model(x), t, args.pos_weight, args.quat_weight)
            if not torch.isfinite(loss):
                raise RuntimeError(f"loss is {float(loss)} at epoch {epoch + 1} iteration {it}")
            optimiser.zero_grad(set_to_none=True)
            loss.backward()
            torch.nn.utils.clip_grad_norm_(model.parameters(), 10.0)
            optimiser.step()
            if ema:
                ema.update(model)
            done += 1
            count += 1
            sums["loss"] += float(loss)
            sums["heat"] += parts["heat"]
            sums["quat"] += parts["quat"]
            if (it + 1) % 10 == 0:
                log(f"epoch {epoch + 1}/{args.epochs} iteration {it + 1}/{iterations_per_epoch} "
                    f"loss {float(loss):.4f} (heat {parts['heat']:.4f} quat {parts['quat']:.4f}) "
                    f"lr {lr:.2e}")
            if args.iterations and done >= args.iterations:
                break
        seconds = time.time() - started
        row = {"epoch": epoch + 1, "seconds": round(seconds, 1),
               "images_per_s": round(count * args.batch / seconds, 2), "lr": f"{lr:.3e}",
               **{k: round(v / count, 5) for k, v in sums.items()}}
        kept = ema.model if ema else model
        score = row["loss"]
        if val:
            v = evaluate(kept, val, args.in_channels, args.batch, args.pos_weight,
                         args.quat_weight)
            row.update({"val_loss": round(v["loss"], 5), "val_heat": round(v["heat"], 5),
                        "val_quat": round(v["quat"], 5), "val_found": round(v["found"], 3),
                        "val_peak_px": round(v["peak_px"], 2)})
            score = v["loss"]
            log(f"epoch {epoch + 1}: validation loss {v['loss']:.4f}, handles found "
                f"{v['found']:.2f}, peak error {v['peak_px']:.1f} px")
        if score < best:
            best = score
            save_atomic({"model": kept.state_dict(), "epoch": epoch + 1, "score": score, **meta},
                        os.path.join(args.out, "best.pt"))
        new_file = not os.path.exists(history_path)
        with open(history_path, "a", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=HISTORY, restval="", lineterminator="\n")
            if new_file:
                writer.writeheader()
            writer.writerow(row)
        save_atomic({"model": model.state_dict(), "ema": ema.model.state_dict() if ema else None,
                     "ema_updates": ema.updates if ema else 0,
                     "optimiser": optimiser.state_dict(), "epoch": epoch + 1, "best": best,
                     "rng": rng.bit_generator.state, "torch_rng": torch.get_rng_state(), **meta},
                    last_path)
        log(f"epoch {epoch + 1} done in {seconds:.0f} s ({row['images_per_s']} images/s), "
            f"loss {row['loss']:.4f}")
        if args.iterations and done >= args.iterations:
            break
    kept = ema.model if ema else model
    save_atomic({"model": kept.state_dict(), "epoch": epoch + 1 if args.epochs else 0, **meta},
                os.path.join(args.out, "final.pt"))
    log(f"finished; best {'validation' if val else 'training'} loss {best:.4f}")
    return kept


def parser():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True, help="run folder (checkpoints, history.csv)")
    ap.add_argument("--data", action="append", default=[],
                    help="lintel sim dataset folder (learn/handle_data.py; repeatable)")
    ap.add_argument("--val", action="append", default=[], help="validation dataset folder")
    ap.add_argument("--model", default="small", choices=sorted(H.CONFIGS))
    ap.add_argument("--in-channels", type=int, default=4, choices=[3, 4],
                    help="4: RGB + depth (detect.handle_heatmap input_channels rgbd)")
    ap.add_argument("--size", type=int, default=448, help="input, px (multiple of 32)")
    ap.add_argument("--init", help="start from this checkpoint's weights (e.g. a first run's "
                    "final.pt) with a new optimiser and schedule; ignored when resuming")
    ap.add_argument("--epochs", type=int, default=30)
    ap.add_argument("--batch", type=int, default=16)
    ap.add_argument("--lr", type=float, default=3e-3)
    ap.add_argument("--weight-decay", type=float, default=1e-4)
    ap.add_argument("--warmup", type=float, default=1, help="epochs of linear warm-up")
    ap.add_argument("--pos-weight", type=float, default=50.0,
                    help="extra weight of the centre blob in channel 0's MSE (0: the paper)")
    ap.add_argument("--quat-weight", type=float, default=1.0)
    ap.add_argument("--no-ema", dest="ema", action="store_false")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--limit", type=int, help="use at most this many samples (tests)")
    ap.add_argument("--iterations", type=int, help="stop after this many iterations (tests)")
    return ap


class _Limited:
    def __init__(self, samples, limit):
        self.samples, self.n = samples, min(len(samples), limit or len(samples))

    def __len__(self):
        return self.n

    def __getitem__(self, i):
        if not 0 <= i < self.n:
            raise IndexError(i)
        return self.samples[i]


def main(argv=None):
    ap = parser()
    args = ap.parse_args(argv)
    if args.size % 32:
        ap.error("--size must be a multiple of 32")
    if not args.data:
        ap.error("give at least one --data folder")
    from learn import handle_data  # the sample reader (lintel sim datasets)
    samples = _Limited(handle_data.HandleSamples(args.data, size=args.size), args.limit)
    val = _Limited(handle_data.HandleSamples(args.val, size=args.size), args.limit) \
        if args.val else None
    train(args, samples, val)
    return 0


if __name__ == "__main__":
    sys.exit(main())
