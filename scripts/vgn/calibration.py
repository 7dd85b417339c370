#!/usr/bin/env python3
"""What the network's quality means on held-out labelled grasps: predicted quality in bins against
the measured success rate of the grasps in each bin, split into side and top grasps.

Usage:
  calibration.py --data DIR [--data DIR ...] NAME=WEIGHTS.vgnw [NAME=WEIGHTS.vgnw ...]
                 [--val-every 20] [--bins 0,0.5,0.8,0.9,0.95,1] [--threads 2]

The scenes are train_vgn.py's validation split of each DIR (every --val-every-th scene, never
trained on), each grid run through the network once, unaugmented; a grasp's predicted quality
is the network's at its voxel (VGN's quality is per voxel: "some grasp here succeeds"), its
label the simulator's (any of the trials at that pose succeeded). A side grasp approaches at most
45 degrees below horizontal. Training balances the classes (train_vgn.py), so a well-ranked
network's quality is not the success probability: the table shows how far apart they are. Prints
Markdown.
"""
import argparse
import math
import os
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from convert_weights import decode  # noqa: E402
from fast_vgn_net import fast_forward  # noqa: E402
from train_vgn import RESOLUTION, load_directory  # noqa: E402
from vgn_net import ConvNet  # noqa: E402


def predictions(net, scenes):
    """(quality, label, side) per grasp of the scenes, concatenated."""
    q_all, label_all, side_all = [], [], []
    with torch.no_grad():
        for scene in scenes:
            index = np.rint(scene.pos).astype(np.int64)
            keep = np.all((index >= 0) & (index < RESOLUTION), axis=1)
            index = index[keep]
            quality, _, _ = fast_forward(net, torch.from_numpy(scene.grid[None, None]))
            q = quality[0, 0].numpy()[index[:, 0], index[:, 1], index[:, 2]]
            x, y = scene.quat[keep, 0], scene.quat[keep, 1]  # x, y, z, w
            approach_z = 1.0 - 2.0 * (x * x + y * y)
            q_all.append(q)
            label_all.append(scene.label[keep])
            side_all.append(approach_z > -math.sin(math.radians(45.0)))
    return np.concatenate(q_all), np.concatenate(label_all), np.concatenate(side_all)


def cell(labels):
    n = len(labels)
    return f"{100.0 * labels.mean():.1f} ({int(labels.sum())}/{n})" if n else "-"


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("weights", nargs="+", help="NAME=WEIGHTS.vgnw")
    p.add_argument("--data", action="append", required=True)
    p.add_argument("--val-every", type=int, default=20)
    p.add_argument("--bins", default="0,0.5,0.8,0.9,0.95,1")
    p.add_argument("--threads", type=int, default=2)
    a = p.parse_args()
    torch.set_num_threads(a.threads)
    edges = [float(b) for b in a.bins.split(",")]
    scenes = []
    for d in a.data:
        loaded, _ = load_directory(d, 0)
        scenes += [s for k, s in enumerate(loaded) if k % a.val_every == a.val_every - 1]
    print(f"held-out scenes: {len(scenes)} (every {a.val_every}th of {', '.join(a.data)})\n")
    print("| weights | predicted quality | grasps | mean predicted | success % (all) | side % | "
          "top % |")
    print("|---|---|---|---|---|---|---|")
    for item in a.weights:
        if "=" not in item:
            p.error(f"{item}: expected NAME=WEIGHTS.vgnw")
        name, path = item.split("=", 1)
        net = ConvNet()
        net.load_state_dict(decode(path))
        net.eval()
        q, label, side = predictions(net, scenes)
        for lo, hi in zip(edges[:-1], edges[1:]):
            m = (q >= lo) & ((q < hi) if hi < 1.0 else (q <= 1.0))
            if not m.any():
                continue
            print(f"| {name} | [{lo:.2f}, {hi:.2f}) | {int(m.sum())} | {q[m].mean():.3f} | "
                  f"{cell(label[m])} | {cell(label[m & side])} | {cell(label[m & ~side])} |")


if __name__ == "__main__":
    main()
