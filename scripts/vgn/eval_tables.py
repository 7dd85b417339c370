#!/usr/bin/env python3
"""Tables from actpermoma-vgn-eval records: success split into side and top grasps, and the
calibration of the detectors' quality (predicted quality bins against measured success).

Usage:
  eval_tables.py NAME=EVAL.json [NAME=EVAL.json ...] [--bins 0.5,0.6,0.7,0.8,0.9,1.0]

Each EVAL.json is one evaluation (its weights, views and scenes in its "config"); NAME labels its
rows. A side grasp approaches at most 45 degrees below horizontal (the reference's top-grasp
rule: the grasp frame's z axis, VGN's approach, has a world z component above -sin 45 deg); every
other grasp is a top grasp. Success is the physical criterion (the judge's outcome), "ref." the
reference criterion. Rates are over the scenes whose detector returned a grasp; the intervals
are Wilson's 95%. Prints Markdown.
"""
import argparse
import json
import math


def wilson(k, n, z=1.96):
    if n == 0:
        return float("nan"), float("nan")
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return c - h, c + h


def rate(k, n):
    if n == 0:
        return "-"
    lo, hi = wilson(k, n)
    return f"{100.0 * k / n:.1f} [{100 * lo:.0f}, {100 * hi:.0f}] ({k}/{n})"


def approach_z(quat_wxyz):
    """World z of the grasp frame's z axis (the approach) from a unit quaternion."""
    w, x, y, z = quat_wxyz
    return 1.0 - 2.0 * (x * x + y * y)


def is_side(record):
    return approach_z(record["top_grasp"]["quat_wxyz_W"]) > -math.sin(math.radians(45.0))


def split_rows(name, records):
    rows = []
    keys = sorted({(r["detector"], r["views"]) for r in records})
    for detector, views in keys:
        rs = [r for r in records if r["detector"] == detector and r["views"] == views]
        grasped = [r for r in rs if r["top_grasp"] is not None]
        side = [r for r in grasped if is_side(r)]
        top = [r for r in grasped if not is_side(r)]
        ok = lambda group: sum(r["outcome"] == "success" for r in group)  # noqa: E731
        ref = lambda group: sum(bool(r["reference_success"]) for r in group)  # noqa: E731
        rows.append(f"| {name} | {detector} | {views} | {len(rs)} | {len(grasped)} | "
                    f"{rate(ok(grasped), len(grasped))} | {rate(ok(side), len(side))} | "
                    f"{rate(ok(top), len(top))} | {rate(ref(grasped), len(grasped))} |")
    return rows


def calibration_rows(name, records, bins):
    rows = []
    for detector in sorted({r["detector"] for r in records}):
        for lo, hi in zip(bins[:-1], bins[1:]):
            group = [r for r in records if r["detector"] == detector and r["top_grasp"] is not None
                     and lo <= r["top_grasp"]["quality"] < (hi if hi < 1.0 else 1.0 + 1e-9)]
            if not group:
                continue
            ok = sum(r["outcome"] == "success" for r in group)
            ref = sum(bool(r["reference_success"]) for r in group)
            rows.append(f"| {name} | {detector} | [{lo:.2f}, {hi:.2f}) | {len(group)} | "
                        f"{rate(ok, len(group))} | {rate(ref, len(group))} |")
    return rows


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("evals", nargs="+", help="NAME=EVAL.json")
    p.add_argument("--bins", default="0.5,0.6,0.7,0.8,0.9,1.0")
    a = p.parse_args()
    bins = [float(b) for b in a.bins.split(",")]
    if len(bins) < 2 or bins != sorted(bins):
        p.error("--bins: at least two increasing edges")
    split, calibration = [], []
    for item in a.evals:
        if "=" not in item:
            p.error(f"{item}: expected NAME=EVAL.json")
        name, path = item.split("=", 1)
        with open(path) as f:
            doc = json.load(f)
        c = doc["config"]
        print(f"- {name}: {path}, commit {doc['commit']}, {c['scenes']} scenes ({c['kind']}, seed "
              f"{c['seed']}), views {c['data'].get('view_mode', 'vgn')}, q_th "
              f"{c['quality_threshold']}, weights sha256 {c['weights']['sha256'][:12]}")
        split += split_rows(name, doc["records"])
        calibration += calibration_rows(name, doc["records"], bins)
    print("\n| weights | detector | views | scenes | with grasp | success % | side % | top % | ref. % |")
    print("|---|---|---|---|---|---|---|---|---|")
    print("\n".join(split))
    print("\n| weights | detector | top quality | grasps | success % | ref. % |")
    print("|---|---|---|---|---|---|")
    print("\n".join(calibration))


if __name__ == "__main__":
    main()
