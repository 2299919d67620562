"""Trains the door / handle detector on CPU, with checkpoints and resume.

  OMP_WAIT_POLICY=PASSIVE /usr/bin/python3 -m learn.train --out runs/real \
      --train ../shared/data/doordetect-train --dev ../shared/data/doordetect-dev

Every epoch writes `OUT/last.pt` (model, EMA, optimiser, random states; written to a temporary
file and renamed, so an interrupted run never leaves a half-written checkpoint) and appends a
line to `OUT/history.csv`; the EMA weights with the best dev mAP@0.5 go to `OUT/best.pt`.
Running the same command again resumes from `OUT/last.pt`. `--synth DIR` mixes a synthetic
set (learn/synth.py) into each batch at `--synth-fraction` until `--synth-stop` of the epochs,
then trains on the real photos alone (fine-tuning).
"""

from __future__ import annotations

import argparse
import copy
import csv
import json
import math
import os
import sys
import time

import numpy as np
import torch

from learn import data as D
from learn import evaluate as E
from learn import loss as L
from learn import model as M


def log(message: str):
    print(time.strftime("%H:%M:%S ") + message, file=sys.stderr, flush=True)


class Ema:
    """Exponential moving average of the weights (BatchNorm statistics included)."""

    def __init__(self, model, decay=0.999, ramp=300):
        self.model = copy.deepcopy(model).eval()
        self.decay, self.ramp, self.updates = decay, ramp, 0
        for p in self.model.parameters():
            p.requires_grad_(False)

    @torch.no_grad()
    def update(self, model):
        self.updates += 1
        d = self.decay * (1 - math.exp(-self.updates / self.ramp))
        current = model.state_dict()
        for name, value in self.model.state_dict().items():
            if value.dtype.is_floating_point:
                value.mul_(d).add_(current[name].detach(), alpha=1 - d)
            else:
                value.copy_(current[name])


def parameter_groups(model, weight_decay):
    decay, no_decay = [], []
    for module in model.modules():
        for name, p in module.named_parameters(recurse=False):
            if isinstance(module, torch.nn.BatchNorm2d) or name == "bias":
                no_decay.append(p)
            else:
                decay.append(p)
    return [{"params": decay, "weight_decay": weight_decay},
            {"params": no_decay, "weight_decay": 0.0}]


def history_fields():
    names = [c.replace(" ", "_") for c in D.CLASSES]
    return (["epoch", "seconds", "images_per_s", "loss", "box", "cls", "dev_map50"] +
            [f"ap_{n}" for n in names] + [f"f1_{n}" for n in names])


def save_atomic(obj, path):
    tmp = path + ".tmp"
    torch.save(obj, tmp)
    os.replace(tmp, path)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True, help="run folder (checkpoints, history.csv)")
    ap.add_argument("--train", action="append", required=True, help="photo folder (repeatable)")
    ap.add_argument("--dev", help="photo folder for model selection (never trained on)")
    ap.add_argument("--synth", action="append", default=[], help="synthetic photo folder")
    ap.add_argument("--synth-fraction", type=float, default=0.5)
    ap.add_argument("--synth-stop", type=float, default=0.75,
                    help="fraction of the epochs after which synthetic images are dropped")
    ap.add_argument("--model", default="small")
    ap.add_argument("--size", type=int, default=384, help="training input, px (multiple of 32)")
    ap.add_argument("--epochs", type=int, default=100)
    ap.add_argument("--batch", type=int, default=32)
    ap.add_argument("--lr", type=float, default=2e-3)
    ap.add_argument("--weight-decay", type=float, default=5e-4)
    ap.add_argument("--warmup", type=float, default=3, help="epochs of linear warm-up")
    ap.add_argument("--mosaic", type=float, default=0.5)
    ap.add_argument("--no-mosaic-last", type=int, default=5,
                    help="last epochs without mosaic (closer to test images)")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--eval-every", type=int, default=5)
    ap.add_argument("--limit", type=int, help="read at most this many images per folder (tests)")
    ap.add_argument("--iterations", type=int, help="stop after this many iterations (tests)")
    args = ap.parse_args(argv)
    if args.size % 32:
        ap.error("--size must be a multiple of 32")

    torch.set_num_threads(args.threads)
    torch.manual_seed(args.seed)
    D.seed_everything(args.seed)
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "args.json"), "w") as f:
        json.dump(vars(args), f, indent=1)

    train = [s for root in args.train for s in D.load_folder(root, limit=args.limit, progress=log)]
    synth = [s for root in args.synth for s in D.load_folder(root, limit=args.limit, progress=log)]
    dev = D.load_folder(args.dev, limit=args.limit, progress=log) if args.dev else []
    log(f"{len(train)} training photos, {len(synth)} synthetic, {len(dev)} dev")
    real_set = D.TrainSet(train, args.size, args.seed, args.mosaic, weights=D.repeat_factors(train))
    synth_set = D.TrainSet(synth, args.size, args.seed + 1, args.mosaic) if synth else None
    iterations_per_epoch = max(1, len(real_set) // args.batch)

    model = M.build(args.model, len(D.CLASSES))
    ema = Ema(model)
    optimiser = torch.optim.AdamW(parameter_groups(model, args.weight_decay), lr=args.lr,
                                  betas=(0.9, 0.999))
    points, strides = M.anchor_points(args.size, args.size)
    start_epoch, best_map = 0, -1.0
    last_path = os.path.join(args.out, "last.pt")
    if os.path.exists(last_path):
        state = torch.load(last_path)
        model.load_state_dict(state["model"])
        ema.model.load_state_dict(state["ema"])
        ema.updates = state["ema_updates"]
        optimiser.load_state_dict(state["optimiser"])
        start_epoch, best_map = state["epoch"], state["best_map"]
        real_set.rng.bit_generator.state = state["real_rng"]
        if synth_set and state.get("synth_rng"):
            synth_set.rng.bit_generator.state = state["synth_rng"]
        torch.set_rng_state(state["torch_rng"])
        log(f"resumed from {last_path} after epoch {start_epoch}")
    total_iterations = args.epochs * iterations_per_epoch
    history_path = os.path.join(args.out, "history.csv")
    done = start_epoch * iterations_per_epoch

    for epoch in range(start_epoch, args.epochs):
        model.train()
        started = time.time()
        real_set.mosaic = 0.0 if epoch >= args.epochs - args.no_mosaic_last else args.mosaic
        use_synth = synth_set is not None and epoch < args.synth_stop * args.epochs
        sums = {"loss": 0.0, "box": 0.0, "cls": 0.0}
        for it in range(iterations_per_epoch):
            progress = done / total_iterations
            warm = min(1.0, (done + 1) / max(1, args.warmup * iterations_per_epoch))
            lr = args.lr * warm * (0.05 + 0.95 * 0.5 * (1 + math.cos(math.pi * progress)))
            for group in optimiser.param_groups:
                group["lr"] = lr
            n_synth = int(round(args.batch * args.synth_fraction)) if use_synth else 0
            images, targets = real_set.batch(args.batch - n_synth)
            if n_synth:
                more, more_targets = synth_set.batch(n_synth)
                images = np.concatenate([images, more])
                targets = targets + more_targets
            x = torch.from_numpy(images).float() / 255
            distances, logits = model(x)
            loss, parts = L.detection_loss(distances, logits, points, strides, targets,
                                           len(D.CLASSES))
            if not torch.isfinite(loss):
                raise RuntimeError(f"loss is {float(loss)} at epoch {epoch + 1} iteration {it}")
            optimiser.zero_grad(set_to_none=True)
            loss.backward()
            torch.nn.utils.clip_grad_norm_(model.parameters(), 10.0)
            optimiser.step()
            ema.update(model)
            done += 1
            sums["loss"] += float(loss)
            sums["box"] += parts["box"]
            sums["cls"] += parts["cls"]
            if (it + 1) % 10 == 0:
                log(f"epoch {epoch + 1}/{args.epochs} iteration {it + 1}/{iterations_per_epoch} "
                    f"loss {float(loss):.3f} (box {parts['box']:.3f} cls {parts['cls']:.3f}) "
                    f"lr {lr:.2e}")
            if args.iterations and done >= args.iterations:
                break
        seconds = time.time() - started
        row = {"epoch": epoch + 1, "seconds": round(seconds, 1),
               "images_per_s": round(iterations_per_epoch * args.batch / seconds, 1),
               **{k: round(v / iterations_per_epoch, 4) for k, v in sums.items()}}
        last_epoch = epoch + 1 == args.epochs or (args.iterations and done >= args.iterations)
        if dev and ((epoch + 1) % args.eval_every == 0 or last_epoch):
            predictions = E.predict(ema.model, dev, args.size)
            s = E.score(dev, predictions)
            row["dev_map50"] = round(s["map"], 4)
            for name, a, f in zip(D.CLASSES, s["ap"], s["f1"]):
                row[f"ap_{name.replace(' ', '_')}"] = round(a, 4)
                row[f"f1_{name.replace(' ', '_')}"] = round(f, 4)
            log(f"epoch {epoch + 1}: dev mAP@0.5 {s['map']:.3f}, AP " +
                ", ".join(f"{n} {a:.3f}" for n, a in zip(D.CLASSES, s["ap"])))
            if s["map"] > best_map:
                best_map = s["map"]
                save_atomic({"model": ema.model.state_dict(), "config": args.model,
                             "size": args.size, "epoch": epoch + 1, "dev": s},
                            os.path.join(args.out, "best.pt"))
        new_file = not os.path.exists(history_path)
        with open(history_path, "a", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=history_fields(), restval="")
            if new_file:
                writer.writeheader()
            writer.writerow(row)
        save_atomic({"model": model.state_dict(), "ema": ema.model.state_dict(),
                     "ema_updates": ema.updates, "optimiser": optimiser.state_dict(),
                     "epoch": epoch + 1, "best_map": best_map, "config": args.model,
                     "size": args.size, "real_rng": real_set.rng.bit_generator.state,
                     "synth_rng": synth_set.rng.bit_generator.state if synth_set else None,
                     "torch_rng": torch.get_rng_state()}, last_path)
        log(f"epoch {epoch + 1} done in {seconds:.0f} s ({row['images_per_s']} images/s)")
        if args.iterations and done >= args.iterations:
            break
    save_atomic({"model": ema.model.state_dict(), "config": args.model, "size": args.size,
                 "epoch": args.epochs}, os.path.join(args.out, "final.pt"))
    log(f"finished; best dev mAP@0.5 {best_map:.3f}")


if __name__ == "__main__":
    main()
