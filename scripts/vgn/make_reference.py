#!/usr/bin/env python3
"""Makes the reference the C++ forward pass is checked against: seeded random weights in VGN's
ConvNet, a seeded grid shaped like a real TSDF grid, and torch's own outputs on it.

Usage: make_reference.py OUT_DIR [--seed N]

Writes to OUT_DIR: weights.pth (a state dict in VGN's format), weights.vgnw (converted),
grid.npy (1, 40, 40, 40), and torch's outputs quality.npy (1, 40, 40, 40),
rotation.npy (4, 40, 40, 40), width.npy (1, 40, 40, 40), all float32.
With SciPy, also VGN's post-processing (detection.py's process() and select(), SciPy's filters)
on that grid and quality, with the widths spread over VGN's range (width * 6 + 5, so the width
test keeps some voxels and drops others) and a threshold at the 99th percentile of the processed
quality (random weights never reach 0.9): pp_width.npy, pp_threshold.npy (1,),
pp_quality.npy (40, 40, 40, after process()) and pp_grasps.npy (N, 3) voxel indices in C order.
"""
import argparse
import os
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from convert_weights import convert  # noqa: E402
from vgn_net import ConvNet  # noqa: E402

RESOLUTION = 40


def seeded_weights(net, seed):
    # He-normal weights keep activations of order one through all nine layers (PyTorch's default
    # init shrinks them, so deep-layer bugs would hide under the tolerance); biases uniform +-0.1.
    gen = torch.Generator().manual_seed(seed)
    with torch.no_grad():
        for name, p in net.named_parameters():
            if name.endswith(".weight"):
                fan_in = p.shape[1] * p.shape[2] * p.shape[3] * p.shape[4]
                p.copy_(torch.randn(p.shape, generator=gen) * (2.0 / fan_in) ** 0.5)
            else:
                p.copy_((torch.rand(p.shape, generator=gen) * 2 - 1) * 0.1)


def tsdf_like_grid(seed):
    """A table plane, a box and a sphere, seen from +x: truncated SDF (4 voxels), unobserved
    behind the surface band, then VGN's convention: (tsdf + 1) / 2, 0 where unobserved or
    |tsdf| >= 0.98 (Open3D's voxel point cloud keeps -0.98 <= tsdf < 0.98)."""
    rng = np.random.default_rng(seed)
    idx = np.arange(RESOLUTION, dtype=np.float64) + 0.5
    x, y, z = np.meshgrid(idx, idx, idx, indexing="ij")
    centre = rng.uniform(14, 26, size=3)
    sphere = np.sqrt((x - centre[0]) ** 2 + (y - centre[1]) ** 2 + (z - 14) ** 2) - rng.uniform(5, 8)
    half = rng.uniform(4, 7, size=3)
    q = np.abs(np.stack([x - 24, y - 12, z - 3 - half[2]])) - half[:, None, None, None]
    box = np.linalg.norm(np.maximum(q, 0), axis=0) + np.minimum(q.max(axis=0), 0)
    sdf = np.minimum(np.minimum(sphere, box), z - 3)
    tsdf = np.clip(sdf / 4.0 + rng.normal(0, 0.02, sdf.shape), -1, 1)
    observed = sdf > -4.0 + rng.uniform(0, 1.5, sdf.shape)  # ragged band behind the surface
    keep = observed & (tsdf >= -0.98) & (tsdf < 0.98)
    grid = np.where(keep, (tsdf + 1.0) * 0.5, 0.0)
    return grid.astype(np.float32)[None]


def vgn_postprocess(grid, quality, width, threshold):
    """VGN's process() then select(): Gaussian (sigma 1, nearest edges), the observed surface band
    (free space dilated twice, not into the inside), widths in [1.33, 9.33], threshold, NMS (4^3)."""
    from scipy import ndimage
    grid = grid.squeeze()
    q = ndimage.gaussian_filter(quality, sigma=1.0, mode="nearest")
    outside = grid > 0.5
    inside = np.logical_and(1e-3 < grid, grid < 0.5)
    band = ndimage.binary_dilation(outside, iterations=2, mask=np.logical_not(inside))
    q[~band] = 0.0
    q[np.logical_or(width < 1.33, width > 9.33)] = 0.0
    processed = q.copy()
    q[q < threshold] = 0.0
    peaks = np.where(q == ndimage.maximum_filter(q, size=4), q, 0.0)
    return processed, np.argwhere(peaks)


def save_postprocess_reference(out_dir, grid, quality, width):
    try:
        import scipy  # noqa: F401
    except ImportError:
        print("SciPy not installed: no post-processing reference")
        return
    pp_width = width * 6.0 + 5.0
    probe, _ = vgn_postprocess(grid, quality, pp_width, 1.0)
    threshold = float(np.percentile(probe[probe > 0], 99))
    processed, grasps = vgn_postprocess(grid, quality, pp_width, threshold)
    for name, array in {"pp_width": pp_width, "pp_threshold": np.array([threshold]),
                        "pp_quality": processed, "pp_grasps": grasps}.items():
        np.save(os.path.join(out_dir, name + ".npy"), np.ascontiguousarray(array, dtype="<f4"))
    print(f"post-processing: threshold {threshold:.4f}, {len(grasps)} grasps")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir")
    parser.add_argument("--seed", type=int, default=12)
    args = parser.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)
    torch.manual_seed(args.seed)
    net = ConvNet()
    seeded_weights(net, args.seed)
    net.eval()
    pth = os.path.join(args.out_dir, "weights.pth")
    torch.save(net.state_dict(), pth)
    convert(pth, os.path.join(args.out_dir, "weights.vgnw"))

    grid = tsdf_like_grid(args.seed)
    with torch.no_grad():
        quality, rotation, width = net(torch.from_numpy(grid)[None])
    outputs = {"grid": grid, "quality": quality[0].numpy(), "rotation": rotation[0].numpy(),
               "width": width[0].numpy()}
    for name, array in outputs.items():
        np.save(os.path.join(args.out_dir, name + ".npy"), np.ascontiguousarray(array, dtype="<f4"))
        print(f"{name}: shape {array.shape}, min {array.min():.4f}, max {array.max():.4f}, "
              f"std {array.std():.4f}")
    save_postprocess_reference(args.out_dir, grid, quality[0, 0].numpy(), width[0, 0].numpy())


if __name__ == "__main__":
    main()
