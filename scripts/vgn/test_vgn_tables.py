#!/usr/bin/env python3
"""Tests of the evaluation tables and the calibration (run by ctest from scripts/vgn)."""
import io
import json
import math
import os
import sys
import tempfile
import unittest
from contextlib import redirect_stdout

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import calibration  # noqa: E402
import eval_tables  # noqa: E402
from test_train_vgn import write_scene_dir  # noqa: E402
from vgn_net import ConvNet  # noqa: E402


def quat_about_y(angle):
    """w, x, y, z of a rotation by angle about y: the approach (z axis) tilts towards +x."""
    return [math.cos(angle / 2), 0.0, math.sin(angle / 2), 0.0]


def record(detector, views, outcome, approach_below_horizontal_deg, quality=0.9):
    # Rotating z = (0, 0, 1) about y by pi/2 + a gives an approach a degrees below horizontal.
    angle = math.pi / 2 + math.radians(approach_below_horizontal_deg)
    return {"detector": detector, "views": views, "outcome": outcome,
            "reference_success": outcome != "missed",
            "top_grasp": {"quat_wxyz_W": quat_about_y(angle), "quality": quality}}


class EvalTablesTest(unittest.TestCase):
    def test_side_and_top_split_at_45_degrees(self):
        self.assertTrue(eval_tables.is_side(record("vgn", 1, "success", 0.0)))
        self.assertTrue(eval_tables.is_side(record("vgn", 1, "success", 44.0)))
        self.assertFalse(eval_tables.is_side(record("vgn", 1, "success", 46.0)))
        self.assertFalse(eval_tables.is_side(record("vgn", 1, "success", 90.0)))

    def test_rows_count_successes_per_group(self):
        records = [record("vgn", 1, "success", 10), record("vgn", 1, "collided", 80),
                   record("vgn", 1, "success", 80), {"detector": "vgn", "views": 1,
                                                     "outcome": "no_grasp", "top_grasp": None,
                                                     "reference_success": False}]
        (row,) = eval_tables.split_rows("w", records)
        self.assertIn("| 4 | 3 |", row)
        self.assertIn("66.7", row)            # 2 of 3 with a grasp
        self.assertIn("(1/1)", row)           # the side grasp succeeded
        self.assertIn("(1/2)", row)           # one of two top grasps
        cal = eval_tables.calibration_rows("w", records, [0.5, 0.95, 1.0])
        self.assertEqual(len(cal), 1)
        self.assertIn("| 3 |", cal[0])

    def test_wilson_interval_brackets_the_rate(self):
        lo, hi = eval_tables.wilson(7, 10)
        self.assertLess(lo, 0.7)
        self.assertGreater(hi, 0.7)
        self.assertTrue(math.isnan(eval_tables.wilson(0, 0)[0]))


class CalibrationTest(unittest.TestCase):
    def test_predictions_read_the_networks_quality_at_each_grasp(self):
        with tempfile.TemporaryDirectory() as tmp:
            write_scene_dir(tmp, 2, seed=5)
            scenes, _ = calibration.load_directory(tmp, 0)
            net = ConvNet()
            net.eval()
            q, label, side = calibration.predictions(net, scenes)
            self.assertEqual(len(q), len(label))
            self.assertEqual(len(q), len(side))
            s = scenes[0]
            i, j, k = np.rint(s.pos[0]).astype(int)
            with torch.no_grad():
                expected = net(torch.from_numpy(s.grid[None, None]))[0][0, 0, i, j, k].item()
            self.assertAlmostEqual(float(q[0]), expected, places=4)

    def test_prints_a_row_per_non_empty_bin(self):
        with tempfile.TemporaryDirectory() as tmp:
            data = os.path.join(tmp, "data")
            write_scene_dir(data, 4, seed=5)
            from convert_weights import encode
            weights = os.path.join(tmp, "w.vgnw")
            with open(weights, "wb") as f:
                f.write(encode(ConvNet().state_dict(), {"format": "vgn-convnet"}))
            sys.argv = ["calibration.py", "--data", data, "--val-every", "2", "--threads", "1",
                        f"w={weights}"]
            out = io.StringIO()
            with redirect_stdout(out):
                calibration.main()
            text = out.getvalue()
            self.assertIn("held-out scenes: 2", text)
            self.assertIn("| w | [", text)


if __name__ == "__main__":
    unittest.main()
