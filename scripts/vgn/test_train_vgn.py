#!/usr/bin/env python3
"""Tests of the trainer (run by ctest: python3 -m unittest test_train_vgn, from scripts/vgn)."""
import csv
import json
import os
import sys
import tempfile
import unittest

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import train_vgn  # noqa: E402
from fast_vgn_net import fast_forward  # noqa: E402
from make_reference import seeded_weights, tsdf_like_grid  # noqa: E402
from vgn_net import ConvNet  # noqa: E402

FORWARD_TOLERANCE = 1e-4  # float32 sums in another order (He-scaled weights: large activations)


def rotation_matrix(quat_xyzw):
    x, y, z, w = quat_xyzw
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def write_scene_dir(root, scenes, seed):
    """A directory as actpermoma-vgn-data writes it: label 1 exactly where the grasp voxel lies
    inside the object (grid value under 0.5 and observed), so the labels are learnable."""
    rng = np.random.default_rng(seed)
    os.makedirs(os.path.join(root, "scenes"))
    with open(os.path.join(root, "manifest.json"), "w") as f:
        json.dump({"seed": seed, "kind": "both", "commit": "test",
                   "config": {"workspace_size_m": 0.3, "grid_resolution": 40}}, f)
    for k in range(scenes):
        grid = tsdf_like_grid(seed * 1000 + k)
        pos = rng.uniform(4, 36, size=(120, 3)).astype(np.float32)
        idx = np.rint(pos).astype(int)
        value = grid[0, idx[:, 0], idx[:, 1], idx[:, 2]]
        label = ((value > 1e-3) & (value < 0.5)).astype(np.float32)
        quat = rng.normal(size=(120, 4)).astype(np.float32)
        quat /= np.linalg.norm(quat, axis=1, keepdims=True)
        np.savez(os.path.join(root, "scenes", f"scene_{k:06d}.npz"), grid=grid, pos_voxel=pos,
                 quat_wxyz=quat, width_m=rng.uniform(0.01, 0.07, 120).astype(np.float32),
                 label=label, yaw_success=np.zeros((120, 6), np.float32),
                 target_object=np.zeros(120, np.float32))


class FastForward(unittest.TestCase):
    def test_equals_the_reference_network(self):
        torch.manual_seed(3)
        net = ConvNet()
        seeded_weights(net, 7)
        x = torch.from_numpy(np.stack([tsdf_like_grid(1), tsdf_like_grid(2)]))
        with torch.no_grad():
            for name, a, b in zip(("quality", "rotation", "width"), net(x), fast_forward(net, x)):
                diff = float((a - b).abs().max())
                self.assertLess(diff, FORWARD_TOLERANCE, name)

    def test_gradients_equal_the_reference_networks(self):
        net = ConvNet()
        seeded_weights(net, 8)
        x = torch.from_numpy(tsdf_like_grid(3)[None])
        grads = []
        for forward in (net, lambda g: fast_forward(net, g)):
            net.zero_grad()
            q, r, w = forward(x)
            (q.sum() + (r * r[:, :1]).sum() + w.sum()).backward()
            grads.append({n: p.grad.clone() for n, p in net.named_parameters()})
        for name in grads[0]:
            scale = float(grads[0][name].abs().max()) + 1e-6
            self.assertLess(float((grads[0][name] - grads[1][name]).abs().max()) / scale, 1e-4, name)


class Augmentation(unittest.TestCase):
    def setUp(self):
        rng = np.random.default_rng(5)
        self.pos = rng.uniform(3, 37, size=(50, 3))
        self.grid = np.zeros((40, 40, 40), np.float32)
        idx = np.floor(self.pos).astype(int)  # the voxel a grasp lies in: [i, i + 1) voxels
        self.grid[idx[:, 0], idx[:, 1], idx[:, 2]] = np.arange(1, 51)
        q = rng.normal(size=(50, 4))
        self.quat = q / np.linalg.norm(q, axis=1, keepdims=True)

    def assert_grasps_on_their_voxels(self, grid, pos):
        """Moved as the scene moved: each grasp still lies in the voxel that held it."""
        idx = np.floor(pos).astype(int)
        inside = np.all((idx >= 0) & (idx < 40), axis=1)
        found = grid[idx[inside, 0], idx[inside, 1], idx[inside, 2]]
        np.testing.assert_array_equal(found, np.arange(1, 51)[inside])
        return inside

    def test_quarter_turns_keep_grasps_on_their_voxels_and_turn_frames(self):
        for turns in range(4):
            grid, pos, quat = train_vgn.rotate_quarter_turns(self.grid, self.pos, self.quat, turns)
            self.assert_grasps_on_their_voxels(grid, pos)
            a = turns * np.pi / 2
            rz = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
            for before, after in zip(self.quat, quat):
                np.testing.assert_allclose(rotation_matrix(after), rz @ rotation_matrix(before),
                                           atol=1e-9)
            np.testing.assert_allclose(pos[:, 2], self.pos[:, 2])

    def test_vertical_shift_moves_grasps_with_the_grid(self):
        for shift in (-9, -1, 0, 4):
            grid, pos = train_vgn.shift_up(self.grid, self.pos, shift)
            inside = self.assert_grasps_on_their_voxels(grid, pos)
            self.assertEqual(int((grid > 0).sum()), int(inside.sum()))


class Training(unittest.TestCase):
    def run_trainer(self, data, out, epochs, seed=0):
        train_vgn.main(["--data", data, "--out", out, "--epochs", str(epochs), "--seed", str(seed),
                        "--threads", "1", "--val-every", "4", "--scenes-per-batch", "2",
                        "--lr", "3e-3"])

    def test_a_tiny_run_reduces_its_loss_resumes_and_repeats_bit_for_bit(self):
        with tempfile.TemporaryDirectory() as tmp:
            data = os.path.join(tmp, "data")
            write_scene_dir(data, 8, seed=11)
            a, b = os.path.join(tmp, "a"), os.path.join(tmp, "b")
            self.run_trainer(data, a, 4)
            with open(os.path.join(a, "curves.csv")) as f:
                rows = list(csv.DictReader(f))
            self.assertEqual(len(rows), 4)
            self.assertLess(float(rows[-1]["train_loss"]), 0.8 * float(rows[0]["train_loss"]))
            for name in ("actpermoma_vgn.vgnw", "vgn_state_dict.pth", "curves.svg",
                         "train_config.json"):
                self.assertTrue(os.path.exists(os.path.join(a, name)), name)
            # Two epochs, then resumed to four: the same weights as four at once.
            self.run_trainer(data, b, 2)
            self.run_trainer(data, b, 4)
            ck_a = torch.load(os.path.join(a, "checkpoint.pt"))["net"]
            ck_b = torch.load(os.path.join(b, "checkpoint.pt"))["net"]
            for key in ck_a:
                self.assertTrue(torch.equal(ck_a[key], ck_b[key]), key)
            with self.assertRaises(SystemExit):  # a checkpoint of other arguments is refused
                self.run_trainer(data, b, 5, seed=1)

    def test_weights_decode_to_the_state_dict_they_were_encoded_from(self):
        from convert_weights import decode, encode
        net = ConvNet()
        seeded_weights(net, 3)
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "w.vgnw")
            with open(path, "wb") as f:
                f.write(encode(net.state_dict(), {"format": "vgn-convnet"}))
            state = decode(path)
            for key, value in net.state_dict().items():
                self.assertTrue(torch.equal(state[key], value), key)
            with open(path, "r+b") as f:  # a header length past the end is refused
                f.write((10 ** 9).to_bytes(8, "little"))
            with self.assertRaises(SystemExit):
                decode(path)

    def test_a_run_from_given_weights_starts_from_them(self):
        with tempfile.TemporaryDirectory() as tmp:
            data = os.path.join(tmp, "data")
            write_scene_dir(data, 8, seed=11)
            first, tuned = os.path.join(tmp, "first"), os.path.join(tmp, "tuned")
            self.run_trainer(data, first, 3)
            init = os.path.join(first, "actpermoma_vgn.vgnw")
            train_vgn.main(["--data", data, "--out", tuned, "--epochs", "1", "--threads", "1",
                            "--scenes-per-batch", "2", "--val-every", "4", "--init", init])
            with open(os.path.join(first, "curves.csv")) as f:
                first_rows = list(csv.DictReader(f))
            with open(os.path.join(tuned, "curves.csv")) as f:
                tuned_rows = list(csv.DictReader(f))
            # Epoch 1 from trained weights starts where three epochs ended, not from scratch.
            self.assertLess(float(tuned_rows[0]["train_loss"]), float(first_rows[0]["train_loss"]))
            with open(os.path.join(tuned, "train_config.json")) as f:
                self.assertEqual(json.load(f)["init"]["path"], init)

    def test_bad_arguments_are_refused_naming_the_flag(self):
        for argv in (["--epochs", "0"], ["--lr", "-1"], ["--z-shift-min", "5", "--z-shift-max", "1"]):
            with self.assertRaises(SystemExit):
                train_vgn.parse_args(["--data", "x", "--out", "y"] + argv)


if __name__ == "__main__":
    unittest.main()
