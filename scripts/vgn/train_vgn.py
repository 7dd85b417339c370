#!/usr/bin/env python3
"""Trains VGN's ConvNet on the scenes actpermoma-vgn-data wrote; writes weights the C++ side loads.

Usage:
  train_vgn.py --data DIR [--data DIR ...] --out OUT [--epochs 20] [--seed 0] [--scenes-per-batch 4]
               [--lr 1e-3] [--threads 2] [--max-scenes N] [--val-every 20] [--init W.vgnw]

VGN's recipe (scripts/train_vgn.py, vgn/dataset.py of ethz-asl/vgn), with two changes that follow
from the data: a scene's grid is run through the network once and the loss is read at all of its
grasps (VGN runs one grid per grasp; ours store 120 grasps per grid, so this is 120x less compute
for the same gradient), and the classes are balanced by weights (positives and negatives each half
of the loss) instead of dropping negatives.
  loss per grasp = w_label * (BCE(quality, label) + label * (rot + 0.01 * width))
  rot   = min over the two symmetric targets q, q * Rz(pi) of 1 - |<q_pred, q_target>|
  width = (width_pred - width_label)^2, in voxels
Augmentation as VGN's: a rotation about the workspace's vertical axis by a multiple of 90 degrees
and a vertical shift (VGN moves a grasp to a random height; ours shifts the whole grid by
--z-shift-min..--z-shift-max voxels, so the table plane also drops out of the grid at times, which
is how the planner's grid sees it: its origin is 1 cm above the table).
Validation: every --val-every-th scene of each directory, never trained on.

Resumable: OUT/checkpoint.pt after every epoch (net, optimizer, random states, curves); the same
command continues from it (a checkpoint made with other arguments is refused). Outputs in OUT:
curves.csv and curves.svg (loss and accuracy per epoch), vgn_state_dict.pth (VGN's format, the
epoch with the lowest validation loss), actpermoma_vgn.vgnw (that state dict converted for C++),
train_config.json (arguments, data directories with their manifests' seed and commit, scene
and grasp counts, versions, the chosen epoch).
"""
import argparse
import csv
import hashlib
import json
import os
import sys
import time

import numpy as np
import torch
import torch.nn.functional as F

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from convert_weights import convert, decode  # noqa: E402
from fast_vgn_net import fast_forward  # noqa: E402
from vgn_net import ConvNet  # noqa: E402

RESOLUTION = 40
CENTRE = RESOLUTION / 2.0  # the workspace's centre in VGN's position units (index * voxel)


# ---------------------------------------------------------------- data

class Scene:
    """One shard: the grid and its grasps in VGN's units (positions and widths in voxels)."""

    def __init__(self, path, voxel_m):
        with np.load(path) as d:
            self.grid = np.ascontiguousarray(d["grid"][0], dtype=np.float32)
            self.pos = d["pos_voxel"].astype(np.float64)
            wxyz = d["quat_wxyz"].astype(np.float64)
            self.quat = np.concatenate([wxyz[:, 1:], wxyz[:, :1]], axis=1)  # x, y, z, w
            self.width = d["width_m"].astype(np.float64) / voxel_m
            self.label = d["label"].astype(np.float64)


def load_directory(path, max_scenes):
    with open(os.path.join(path, "manifest.json")) as f:
        manifest = json.load(f)
    size_m = manifest["config"]["workspace_size_m"]
    voxel_m = size_m / manifest["config"]["grid_resolution"]
    names = sorted(n for n in os.listdir(os.path.join(path, "scenes")) if n.endswith(".npz"))
    if max_scenes:
        names = names[:max_scenes]
    scenes = [Scene(os.path.join(path, "scenes", n), voxel_m) for n in names]
    info = {"dir": os.path.abspath(path), "seed": manifest.get("seed"),
            "commit": manifest.get("commit"), "kind": manifest.get("kind"),
            "scenes": len(scenes), "first": names[0] if names else None,
            "last": names[-1] if names else None, "voxel_m": voxel_m}
    return scenes, info


def split(scenes_per_dir, val_every):
    train, val = [], []
    for scenes in scenes_per_dir:
        for k, s in enumerate(scenes):
            (val if k % val_every == val_every - 1 else train).append(s)
    return train, val


# ---------------------------------------------------------------- augmentation

def quat_mul(a, b):
    """Hamilton product of (x, y, z, w) quaternions, row-wise."""
    ax, ay, az, aw = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    bx, by, bz, bw = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return np.stack([aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw,
                     aw * bw - ax * bx - ay * by - az * bz], axis=-1)


def rotate_quarter_turns(grid, pos, quat, turns):
    """The scene turned by turns x 90 degrees about the vertical through the workspace's centre.
    np.rot90 maps voxel (i, j) to (39 - j, i): the voxel centres (i + 0.5) turned +90 degrees
    about 20, so positions (index units, VGN's index x voxel) turn about 20 alike."""
    for _ in range(turns):
        grid = np.rot90(grid, 1, axes=(0, 1))
        pos = np.stack([2 * CENTRE - pos[:, 1], pos[:, 0], pos[:, 2]], axis=1)
    half = turns * np.pi / 4.0
    r = np.array([0.0, 0.0, np.sin(half), np.cos(half)])
    quat = quat_mul(np.broadcast_to(r, quat.shape), quat)
    return np.ascontiguousarray(grid), pos, quat


def shift_up(grid, pos, voxels):
    """The grid's content moved voxels up (negative: down), zeros (unobserved) let in."""
    out = np.zeros_like(grid)
    if voxels >= 0:
        out[:, :, voxels:] = grid[:, :, :RESOLUTION - voxels]
    else:
        out[:, :, :voxels] = grid[:, :, -voxels:]
    pos = pos.copy()
    pos[:, 2] += voxels
    return out, pos


def sample(scene, rng, args, augment):
    grid, pos, quat = scene.grid, scene.pos, scene.quat
    if augment:
        grid, pos, quat = rotate_quarter_turns(grid, pos, quat, int(rng.integers(4)))
        grid, pos = shift_up(grid, pos, int(rng.integers(args.z_shift_min, args.z_shift_max + 1)))
    index = np.rint(pos).astype(np.int64)
    keep = np.all((index >= 0) & (index < RESOLUTION), axis=1)
    return grid, index[keep], quat[keep], scene.width[keep], scene.label[keep]


def make_batch(scenes, rng, args, augment):
    grids, parts = [], []
    for b, scene in enumerate(scenes):
        grid, index, quat, width, label = sample(scene, rng, args, augment)
        grids.append(grid)
        parts.append((np.full(len(label), b), index, quat, width, label))
    cat = [np.concatenate([p[i] for p in parts]) for i in range(5)]
    x = torch.from_numpy(np.stack(grids)[:, None])
    batch, index = torch.from_numpy(cat[0]), torch.from_numpy(cat[1])
    quat = torch.from_numpy(cat[2]).float()
    flipped = torch.from_numpy(quat_mul(cat[2], np.array([0.0, 0.0, 1.0, 0.0]))).float()
    return x, batch, index, quat, flipped, torch.from_numpy(cat[3]).float(), \
        torch.from_numpy(cat[4]).float()


# ---------------------------------------------------------------- loss

def losses(net, batch_tensors, positive_weight, negative_weight):
    x, batch, index, quat, flipped, width, label = batch_tensors
    quality, rotation, width_pred = fast_forward(net, x)  # = net(x), 3.6x fewer MACs
    i, j, k = index[:, 0], index[:, 1], index[:, 2]
    q = quality[batch, 0, i, j, k].clamp(1e-7, 1 - 1e-7)
    r = rotation[batch, :, i, j, k]
    w = width_pred[batch, 0, i, j, k]
    bce = F.binary_cross_entropy(q, label, reduction="none")
    rot = torch.min(1 - (r * quat).sum(1).abs(), 1 - (r * flipped).sum(1).abs())
    per_grasp = bce + label * (rot + 0.01 * (w - width) ** 2)
    weights = label * positive_weight + (1 - label) * negative_weight
    loss = (weights * per_grasp).sum() / len(label)
    return loss, q.detach(), label, rot.detach(), (w - width).detach().abs()


def class_weights(scenes):
    labels = np.concatenate([s.label for s in scenes])
    p = labels.mean()
    return 0.5 / p, 0.5 / (1 - p), int(labels.sum()), len(labels)


# ---------------------------------------------------------------- epochs

def run_epoch(net, scenes, rng, args, weights, optimizer=None):
    training = optimizer is not None
    net.train(training)
    order = rng.permutation(len(scenes)) if training else np.arange(len(scenes))
    total, count = 0.0, 0
    stats = {"tp": 0, "fp": 0, "tn": 0, "fn": 0, "rot": 0.0, "width": 0.0, "pos": 0}
    for start in range(0, len(order), args.scenes_per_batch):
        chosen = [scenes[n] for n in order[start:start + args.scenes_per_batch]]
        tensors = make_batch(chosen, rng, args, augment=training and args.augment)
        with torch.set_grad_enabled(training):
            loss, q, label, rot, width_err = losses(net, tensors, *weights)
        if training:
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
        total += loss.item() * len(label)
        count += len(label)
        predicted = q > 0.5
        positive = label > 0.5
        stats["tp"] += int((predicted & positive).sum())
        stats["fp"] += int((predicted & ~positive).sum())
        stats["tn"] += int((~predicted & ~positive).sum())
        stats["fn"] += int((~predicted & positive).sum())
        stats["rot"] += float(rot[positive].sum())
        stats["width"] += float(width_err[positive].sum())
        stats["pos"] += int(positive.sum())
    pos, neg = max(stats["tp"] + stats["fn"], 1), max(stats["tn"] + stats["fp"], 1)
    return {"loss": total / max(count, 1),
            "balanced_accuracy": 0.5 * (stats["tp"] / pos + stats["tn"] / neg),
            "precision": stats["tp"] / max(stats["tp"] + stats["fp"], 1),
            "recall": stats["tp"] / pos,
            "rot_loss_pos": stats["rot"] / pos,
            "width_abs_err_vox_pos": stats["width"] / pos}


# ---------------------------------------------------------------- outputs

CURVE_FIELDS = ["epoch", "seconds", "train_loss", "val_loss", "train_balanced_accuracy",
                "val_balanced_accuracy", "val_precision", "val_recall", "val_rot_loss_pos",
                "val_width_abs_err_vox_pos"]


def write_curves(out, rows):
    with open(os.path.join(out, "curves.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CURVE_FIELDS)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{r[k]:.6g}" if isinstance(r[k], float) else r[k])
                        for k in CURVE_FIELDS})
    with open(os.path.join(out, "curves.svg"), "w") as f:
        f.write(curves_svg(rows))


def curves_svg(rows):
    """Two panels, loss and balanced accuracy against the epoch, train and validation."""
    width, height, pad = 360, 220, 40
    panels = [("loss", "train_loss", "val_loss"),
              ("balanced accuracy", "train_balanced_accuracy", "val_balanced_accuracy")]
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{2 * width}" height="{height}" '
             'font-family="sans-serif" font-size="11">']
    epochs = [r["epoch"] for r in rows]
    for p, (title, train_key, val_key) in enumerate(panels):
        x0 = p * width
        values = [r[k] for r in rows for k in (train_key, val_key)]
        lo, hi = min(values), max(values)
        hi = hi if hi > lo else lo + 1.0
        e_hi = max(max(epochs), 2)

        def xy(e, v):
            return (x0 + pad + (e - 1) / (e_hi - 1) * (width - 2 * pad),
                    height - pad - (v - lo) / (hi - lo) * (height - 2 * pad))
        parts.append(f'<text x="{x0 + width / 2}" y="16" text-anchor="middle">{title}</text>')
        parts.append(f'<rect x="{x0 + pad}" y="{pad}" width="{width - 2 * pad}" '
                     f'height="{height - 2 * pad}" fill="none" stroke="#999"/>')
        parts.append(f'<text x="{x0 + pad - 4}" y="{pad + 4}" text-anchor="end">{hi:.3g}</text>')
        parts.append(f'<text x="{x0 + pad - 4}" y="{height - pad}" text-anchor="end">{lo:.3g}</text>')
        parts.append(f'<text x="{x0 + width / 2}" y="{height - 8}" text-anchor="middle">epoch '
                     f'1..{e_hi}</text>')
        for key, colour in ((train_key, "#1f77b4"), (val_key, "#d62728")):
            pts = " ".join(f"{a:.1f},{b:.1f}" for a, b in (xy(r["epoch"], r[key]) for r in rows))
            parts.append(f'<polyline points="{pts}" fill="none" stroke="{colour}" stroke-width="2"/>')
        parts.append(f'<text x="{x0 + width - pad}" y="{pad - 6}" text-anchor="end">'
                     '<tspan fill="#1f77b4">train</tspan> <tspan fill="#d62728">validation</tspan>'
                     '</text>')
    parts.append("</svg>\n")
    return "\n".join(parts)


def save_atomic(obj, path):
    torch.save(obj, path + ".tmp")
    os.replace(path + ".tmp", path)


# ---------------------------------------------------------------- main

def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--data", action="append", required=True, help="actpermoma-vgn-data directory")
    p.add_argument("--out", required=True)
    p.add_argument("--epochs", type=int, default=20)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--scenes-per-batch", type=int, default=4)
    p.add_argument("--lr", type=float, default=1e-3)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--max-scenes", type=int, default=0, help="per directory; 0 = all")
    p.add_argument("--val-every", type=int, default=20)
    p.add_argument("--z-shift-min", type=int, default=-9)
    p.add_argument("--z-shift-max", type=int, default=6)
    p.add_argument("--no-augment", dest="augment", action="store_false")
    p.add_argument("--init", default="", help="start from these weights (.vgnw): fine-tuning")
    args = p.parse_args(argv)
    for name in ("epochs", "scenes_per_batch", "threads", "val_every"):
        if getattr(args, name) < 1:
            p.error(f"--{name.replace('_', '-')} must be at least 1")
    if not (-RESOLUTION < args.z_shift_min <= args.z_shift_max < RESOLUTION):
        p.error("--z-shift-min..--z-shift-max must be an ordered range inside (-40, 40)")
    if not args.lr > 0:
        p.error("--lr must be positive")
    return args


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def identity(args):
    """What a checkpoint must match to be resumed (not --epochs: a run can be extended)."""
    d = dict(vars(args))
    d.pop("epochs")
    d["data"] = [os.path.abspath(x) for x in d["data"]]
    return d


def main(argv=None):
    args = parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    torch.set_num_threads(args.threads)
    torch.manual_seed(args.seed)
    torch.use_deterministic_algorithms(True)

    loaded = [load_directory(d, args.max_scenes) for d in args.data]
    train, val = split([s for s, _ in loaded], args.val_every)
    weights = class_weights(train)
    print(f"train: {len(train)} scenes, {weights[3]} grasps, {weights[2]} positive; "
          f"validation: {len(val)} scenes", flush=True)

    net = ConvNet()
    if args.init:
        net.load_state_dict(decode(args.init))
    optimizer = torch.optim.Adam(net.parameters(), lr=args.lr)
    rng = np.random.default_rng(args.seed)
    rows, best = [], None
    checkpoint_path = os.path.join(args.out, "checkpoint.pt")
    if os.path.exists(checkpoint_path):
        ck = torch.load(checkpoint_path)
        if ck["identity"] != identity(args):
            raise SystemExit(f"{checkpoint_path} was made with other arguments: {ck['identity']}")
        net.load_state_dict(ck["net"])
        optimizer.load_state_dict(ck["optimizer"])
        rng.bit_generator.state = ck["rng"]
        torch.set_rng_state(ck["torch_rng"])
        rows, best = ck["rows"], ck["best"]
        print(f"resumed after epoch {len(rows)}", flush=True)

    for epoch in range(len(rows) + 1, args.epochs + 1):
        t0 = time.time()
        tr = run_epoch(net, train, rng, args, weights[:2], optimizer)
        va = run_epoch(net, val, np.random.default_rng(0), args, weights[:2])
        row = {"epoch": epoch, "seconds": time.time() - t0, "train_loss": tr["loss"],
               "val_loss": va["loss"], "train_balanced_accuracy": tr["balanced_accuracy"],
               "val_balanced_accuracy": va["balanced_accuracy"], "val_precision": va["precision"],
               "val_recall": va["recall"], "val_rot_loss_pos": va["rot_loss_pos"],
               "val_width_abs_err_vox_pos": va["width_abs_err_vox_pos"]}
        rows.append(row)
        print(" ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}"
                       for k, v in row.items()), flush=True)
        if best is None or row["val_loss"] < best["val_loss"]:
            best = {"epoch": epoch, "val_loss": row["val_loss"]}  # its weights: vgn_state_dict.pth
            save_atomic(net.state_dict(), os.path.join(args.out, "vgn_state_dict.pth"))
        write_curves(args.out, rows)
        save_atomic({"identity": identity(args), "net": net.state_dict(),
                     "optimizer": optimizer.state_dict(), "rng": rng.bit_generator.state,
                     "torch_rng": torch.get_rng_state(), "rows": rows, "best": best},
                    checkpoint_path)

    state_path = os.path.join(args.out, "vgn_state_dict.pth")
    convert(state_path, os.path.join(args.out, "actpermoma_vgn.vgnw"))
    config = {"command": " ".join([os.path.basename(sys.argv[0])] + (argv or sys.argv[1:])),
              "arguments": vars(args), "data": [info for _, info in loaded],
              "train": {"scenes": len(train), "grasps": weights[3], "positive": weights[2],
                        "positive_weight": weights[0], "negative_weight": weights[1]},
              "validation_scenes": len(val), "chosen_epoch": best["epoch"],
              "chosen_val_loss": best["val_loss"], "epochs_run": len(rows),
              "init": {"path": args.init, "sha256": sha256(args.init)} if args.init else None,
              "torch": torch.__version__, "numpy": np.__version__}
    with open(os.path.join(args.out, "train_config.json"), "w") as f:
        json.dump(config, f, indent=2)
    print(f"wrote {args.out}/actpermoma_vgn.vgnw (epoch {best['epoch']}, "
          f"validation loss {best['val_loss']:.4f})")


if __name__ == "__main__":
    main()
