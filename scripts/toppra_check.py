#!/usr/bin/env python3
"""Compares a plan's timing with PyPI `toppra` (issue 18's reference), outside the tests.

For every segment of a plan JSON written by `tetherplan plan --out` (format 2), it times the
segment's certified path with toppra as mplib does: a cubic `toppra.SplineInterpolator`
through the path's waypoints, the path parameter proportional to joint-space arc length,
clamped ends, the joints' velocity limits from the URDF and the scene's acceleration limits
(`max_acceleration_deg_s2` of the groups that move each joint), 400 gridpoints and
`ParametrizeConstAccel`. It prints each segment's duration, tetherplan's against toppra's,
their ratio, and the whole plan's, and exits with 1 when a segment is above `--segment-ratio`
(default 1.1) or the plan above `--plan-ratio` (default 1.05).

    python3 -m venv /tmp/toppra-venv && /tmp/toppra-venv/bin/pip install toppra==0.6.10
    tetherplan plan assets/scenes/paper.toml --out /tmp/plan.json
    /tmp/toppra-venv/bin/python scripts/toppra_check.py /tmp/plan.json assets/scenes/paper.toml
"""

import argparse
import json
import math
import sys
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import toppra
import toppra.algorithm
import toppra.constraint

GRIDPOINTS = 400


def joint_limits(scene_path, joint_names):
    """Velocity (URDF) and acceleration (the scene's groups) limits of each named joint."""
    scene = tomllib.loads(Path(scene_path).read_text())
    urdf = Path(scene_path).parent / scene["robot"]["urdf"]
    root = ET.parse(urdf).getroot()
    parent_joint = {}
    velocity = {}
    for joint in root.findall("joint"):
        name = joint.get("name")
        parent_joint[joint.find("child").get("link")] = (name, joint.find("parent").get("link"))
        limit = joint.find("limit")
        if limit is not None and limit.get("velocity") is not None:
            velocity[name] = float(limit.get("velocity"))
    acceleration = {}
    for group in scene["robot"]["groups"]:
        limit = math.radians(group.get("max_acceleration_deg_s2", 180.0))
        link = group["tip_link"]
        while link != group["base_link"] and link in parent_joint:
            name, link = parent_joint[link]
            acceleration[name] = min(acceleration.get(name, math.inf), limit)
    missing = [n for n in joint_names if n not in velocity]
    if missing:
        sys.exit(f"no URDF velocity limit for {missing}")
    return (
        np.array([velocity[n] for n in joint_names]),
        np.array([acceleration.get(n, 1e6) for n in joint_names]),
    )


def toppra_duration(path, vmax, amax):
    """toppra's duration (s) of the spline through `path` (rest to rest), or 0 for no motion."""
    q = np.array(path, dtype=float)
    # Distinct waypoints only: the spline needs a strictly increasing parameter.
    keep = [0]
    for k in range(1, len(q)):
        if np.linalg.norm(q[k] - q[keep[-1]]) > 1e-12:
            keep.append(k)
    q = q[keep]
    if len(q) < 2:
        return 0.0
    ss = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(q, axis=0), axis=1))])
    spline = toppra.SplineInterpolator(ss, q, bc_type="clamped")
    constraints = [
        toppra.constraint.JointVelocityConstraint(np.stack([-vmax, vmax], axis=1)),
        toppra.constraint.JointAccelerationConstraint(np.stack([-amax, amax], axis=1)),
    ]
    instance = toppra.algorithm.TOPPRA(
        constraints,
        spline,
        gridpoints=np.linspace(0.0, ss[-1], GRIDPOINTS),
        parametrizer="ParametrizeConstAccel",
    )
    trajectory = instance.compute_trajectory(0.0, 0.0)
    if trajectory is None:
        sys.exit("toppra found no parameterization")
    return float(trajectory.duration)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("plan", help="plan JSON (format 2)")
    parser.add_argument("scene", help="the scene file the plan was made in")
    parser.add_argument("--segment-ratio", type=float, default=1.1)
    parser.add_argument("--plan-ratio", type=float, default=1.05)
    args = parser.parse_args()
    plan = json.loads(Path(args.plan).read_text())
    if plan.get("format", 1) < 2:
        sys.exit("a plan of format 2 is needed (one that stores each segment's path)")
    vmax, amax = joint_limits(args.scene, plan["joint_names"])
    ours_total = theirs_total = 0.0
    worst = 0.0
    print(f"{'segment':<45} {'tetherplan s':>12} {'toppra s':>9} {'ratio':>6}")
    for segment in plan["segments"]:
        ours = segment["duration_s"]
        theirs = toppra_duration(segment["path"], vmax, amax)
        ratio = ours / theirs if theirs > 0 else (1.0 if ours == 0 else math.inf)
        worst = max(worst, ratio)
        ours_total += ours
        theirs_total += theirs
        print(f"{segment['name']:<45} {ours:>12.3f} {theirs:>9.3f} {ratio:>6.3f}")
    plan_ratio = ours_total / theirs_total if theirs_total > 0 else 1.0
    print(f"{'whole plan':<45} {ours_total:>12.3f} {theirs_total:>9.3f} {plan_ratio:>6.3f}")
    print(f"worst segment ratio {worst:.3f} (limit {args.segment_ratio}), plan ratio "
          f"{plan_ratio:.3f} (limit {args.plan_ratio})")
    if worst > args.segment_ratio or plan_ratio > args.plan_ratio:
        sys.exit(1)


if __name__ == "__main__":
    main()
