#!/usr/bin/env python3
"""Times PyTorch's CPU forward pass of VGN's ConvNet on one 40^3 grid (libtorch's convolutions,
oneDNN inside Debian's python3-torch), as written and folded (fast_vgn_net), for comparison with
the C++ forward (build/bench/bench_vgn). Usage: bench_torch_forward.py [--threads 1,2] [--runs 20]
Prints the median and the 10th/90th percentile of wall time per forward pass."""
import argparse
import os
import sys
import time

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fast_vgn_net import fast_forward  # noqa: E402
from make_reference import seeded_weights, tsdf_like_grid  # noqa: E402
from vgn_net import ConvNet  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--threads", default="1,2")
    p.add_argument("--runs", type=int, default=20)
    args = p.parse_args()
    net = ConvNet().eval()
    seeded_weights(net, 1)
    x = torch.from_numpy(tsdf_like_grid(1)[None])
    print(f"torch {torch.__version__}, {torch.backends.mkldnn.is_available() and 'oneDNN' or 'no oneDNN'}")
    for threads in (int(t) for t in args.threads.split(",")):
        torch.set_num_threads(threads)
        for name, forward in (("ConvNet", net), ("folded", lambda g: fast_forward(net, g))):
            with torch.no_grad():
                for _ in range(3):
                    forward(x)
                times = []
                for _ in range(args.runs):
                    t0 = time.perf_counter()
                    forward(x)
                    times.append((time.perf_counter() - t0) * 1e3)
            p10, p50, p90 = np.percentile(times, [10, 50, 90])
            print(f"{name:8s} threads={threads}: median {p50:.1f} ms (p10 {p10:.1f}, p90 {p90:.1f})")


if __name__ == "__main__":
    main()
