#!/usr/bin/env python3
"""Converts a VGN state dict (PyTorch pickle, e.g. vgn_conv.pth) into the file the C++ side loads.

Usage: convert_weights.py IN.pth OUT.vgnw

The output uses the safetensors layout, a documented format simple enough to read without a
pickle or zip parser: an 8-byte little-endian header length H, H bytes of JSON
  {"__metadata__": {...}, "<key>": {"dtype": "F32", "shape": [...], "data_offsets": [b, e]}, ...}
(padded with spaces to a multiple of 8), then the tensors' raw little-endian float32 bytes, C
order, each at [b, e) counted from the end of the header. Every key and shape is checked against
VGN's ConvNet (vgn_net.py) before anything is written; a "module." prefix (a state dict saved
from DataParallel) is removed.
"""
import argparse
import json
import os
import struct
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from vgn_net import ConvNet  # noqa: E402


def load_state_dict(path):
    obj = torch.load(path, map_location="cpu")
    if isinstance(obj, torch.nn.Module):
        obj = obj.state_dict()
    if not isinstance(obj, dict):
        raise SystemExit(f"{path}: not a state dict (got {type(obj).__name__})")
    if obj and all(k.startswith("module.") for k in obj):
        obj = {k[len("module."):]: v for k, v in obj.items()}
    return obj


def check_against_convnet(state):
    expected = {k: tuple(v.shape) for k, v in ConvNet().state_dict().items()}
    missing = sorted(set(expected) - set(state))
    extra = sorted(set(state) - set(expected))
    if missing or extra:
        raise SystemExit(f"state dict does not match VGN's ConvNet: missing {missing}, extra {extra}")
    for key, shape in expected.items():
        if tuple(state[key].shape) != shape:
            raise SystemExit(f"{key}: shape {tuple(state[key].shape)}, expected {shape}")


def encode(state, metadata):
    header = {"__metadata__": metadata}
    blobs, offset = [], 0
    for key in sorted(state):
        data = np.ascontiguousarray(state[key].detach().cpu().numpy(), dtype="<f4").tobytes()
        header[key] = {"dtype": "F32", "shape": list(state[key].shape),
                       "data_offsets": [offset, offset + len(data)]}
        blobs.append(data)
        offset += len(data)
    text = json.dumps(header, separators=(",", ":")).encode("utf-8")
    text += b" " * (-len(text) % 8)
    return struct.pack("<Q", len(text)) + text + b"".join(blobs)


def decode(path):
    """The state dict a .vgnw holds (encode's inverse), checked against VGN's ConvNet."""
    with open(path, "rb") as f:
        blob = f.read()
    if len(blob) < 8:
        raise SystemExit(f"{path}: shorter than its header length")
    (length,) = struct.unpack("<Q", blob[:8])
    if 8 + length > len(blob):
        raise SystemExit(f"{path}: header length {length} beyond the file's {len(blob)} bytes")
    header = json.loads(blob[8:8 + length].decode("utf-8"))
    data = blob[8 + length:]
    state = {}
    for key, entry in header.items():
        if key == "__metadata__":
            continue
        begin, end = entry["data_offsets"]
        if entry.get("dtype") != "F32" or not 0 <= begin <= end <= len(data):
            raise SystemExit(f"{path}: {key}: bad dtype or data offsets")
        array = np.frombuffer(data[begin:end], dtype="<f4").reshape(entry["shape"])
        state[key] = torch.from_numpy(array.copy())
    check_against_convnet(state)
    return state


def convert(in_path, out_path):
    state = load_state_dict(in_path)
    check_against_convnet(state)
    metadata = {"format": "vgn-convnet", "source": os.path.basename(in_path)}
    with open(out_path, "wb") as f:
        f.write(encode(state, metadata))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("state_dict", help="VGN state dict (.pth)")
    parser.add_argument("output", help="converted weights (.vgnw)")
    args = parser.parse_args()
    convert(args.state_dict, args.output)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
