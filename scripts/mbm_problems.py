#!/usr/bin/env python3
"""Converts VAMP's Panda MotionBenchMaker problems into the PROBLEMS.json of `tetherplan bench mbm`.

VAMP (github KavrakiLab/vamp) ships the MotionBenchMaker problems of the Panda as
`resources/panda/problems.tar.bz2`: per set (`table_pick_panda/`, `box_panda/`, ...) a MoveIt
planning scene `sceneNNNN.yaml` and a motion plan request `requestNNNN.yaml` per problem. This
reads them the way VAMP's own `resources/problem_tar_to_pkl_json.py` does (the start from the
request's start state, one goal from its joint constraints, each collision object's first
primitive placed at the object's pose times the primitive's pose) and writes the same JSON
layout as that script, without its `valid` flag (tetherplan and VAMP each decide validity with
their own robot model):

    {"robot": "panda", "joints": ["panda_joint1", ..., "panda_joint7"],
     "problems": {"table_pick": [{"problem": "table_pick", "index": 1,
                                  "start": [7 values], "goals": [[7 values]],
                                  "sphere": [{"name", "position", "radius"}],
                                  "cylinder": [{"name", "position", "orientation_quat_xyzw",
                                                "orientation_euler_xyz", "radius", "length"}],
                                  "box": [{"name", "position", "orientation_quat_xyzw",
                                           "orientation_euler_xyz", "half_extents"}]}, ...]}}

Metres and radians; quaternions x, y, z, w; Euler angles static x, y, z (URDF's roll, pitch,
yaw); a cylinder's axis is its local z, `length` its full length (MoveIt's order of dimensions
is height, radius). The problem data is not committed: make it from a fetched copy of VAMP.

    python3 scripts/mbm_problems.py --vamp-git /path/to/vamp/.git -o target/mbm/problems.json
    python3 scripts/mbm_problems.py --tarball problems.tar.bz2 -o target/mbm/problems.json

Needs PyYAML (Debian's python3-yaml, or PyPI's pyyaml).
"""

import argparse
import io
import json
import math
import re
import subprocess
import sys
import tarfile
from pathlib import Path

import yaml

JOINTS = [f"panda_joint{i}" for i in range(1, 8)]
TARBALL = "resources/panda/problems.tar.bz2"


def quat_mul(a, b):
    """The product of quaternions a and b (x, y, z, w)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return [
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    ]


def quat_normalized(q):
    """q scaled to unit length, with w >= 0 (one of the two quaternions of the rotation;
    VAMP's own converter sometimes gives the other, and builds its obstacles from the Euler
    angles, which are the same either way)."""
    n = math.sqrt(sum(c * c for c in q))
    if n == 0.0:
        raise ValueError("a zero quaternion")
    q = [c / n for c in q]
    return q if q[3] >= 0.0 else [-c for c in q]


def rotate(q, v):
    """Vector v rotated by unit quaternion q."""
    x, y, z, w = q
    vx, vy, vz = v
    # v + 2 w (u × v) + 2 u × (u × v), u = (x, y, z)
    cx, cy, cz = y * vz - z * vy, z * vx - x * vz, x * vy - y * vx
    ddx, ddy, ddz = y * cz - z * cy, z * cx - x * cz, x * cy - y * cx
    return [vx + 2 * (w * cx + ddx), vy + 2 * (w * cy + ddy), vz + 2 * (w * cz + ddz)]


def euler_sxyz(q):
    """Static-axes x, y, z Euler angles (roll, pitch, yaw) of unit quaternion q."""
    x, y, z, w = q
    m00 = 1 - 2 * (y * y + z * z)
    m10 = 2 * (x * y + z * w)
    m20 = 2 * (x * z - y * w)
    m21 = 2 * (y * z + x * w)
    m22 = 1 - 2 * (x * x + y * y)
    cy = math.hypot(m00, m10)
    if cy > 1e-9:
        return [math.atan2(m21, m22), math.atan2(-m20, cy), math.atan2(m10, m00)]
    m11 = 1 - 2 * (x * x + z * z)
    m12 = 2 * (y * z - x * w)
    return [math.atan2(-m12, m11), math.atan2(-m20, cy), 0.0]


def pose_of(entry, where):
    """(position, quaternion) of a YAML pose `entry` ({position, orientation})."""
    try:
        position = [float(v) for v in entry["position"]]
        orientation = quat_normalized([float(v) for v in entry["orientation"]])
    except (KeyError, TypeError, ValueError) as e:
        raise ValueError(f"{where}: not a pose ({e})") from e
    if len(position) != 3 or len(orientation) != 4:
        raise ValueError(f"{where}: a pose has 3 position and 4 orientation values")
    return position, orientation


def scene_objects(data, where):
    """The sphere, cylinder and box lists of a MoveIt planning scene."""
    objects = {"sphere": [], "cylinder": [], "box": []}
    for i, co in enumerate(data["world"]["collision_objects"]):
        at = f"{where}: world.collision_objects[{i}]"
        base = pose_of(co["pose"], at + ".pose") if "pose" in co else ([0.0] * 3, [0, 0, 0, 1.0])
        primitive = co["primitives"][0]
        local = pose_of(co["primitive_poses"][0], at + ".primitive_poses[0]")
        position = [b + r for b, r in zip(base[0], rotate(base[1], local[0]))]
        orientation = quat_normalized(quat_mul(base[1], local[1]))
        dims = [float(d) for d in primitive["dimensions"]]
        kind = primitive["type"]
        obj = {"name": co["id"]}
        if kind == "sphere":
            obj["radius"] = dims[0]
        elif kind == "cylinder":
            obj.update(length=dims[0], radius=dims[1])
        elif kind == "box":
            obj["half_extents"] = [d / 2 for d in dims]
        else:
            raise ValueError(f"{at}.primitives[0].type: unknown primitive `{kind}`")
        obj.update(
            position=position,
            orientation_euler_xyz=euler_sxyz(orientation),
            orientation_quat_xyzw=orientation,
        )
        objects[kind].append(obj)
    return objects


def request_query(data, where):
    """The start and goals of a MoveIt motion plan request, in JOINTS order."""
    js = data["start_state"]["joint_state"]
    constraints = data["goal_constraints"][0]["joint_constraints"]
    goal = {c["joint_name"]: float(c["position"]) for c in constraints}
    try:
        start = [float(js["position"][js["name"].index(j)]) for j in JOINTS]
        goal = [goal[j] for j in JOINTS]
    except (ValueError, KeyError) as e:
        raise ValueError(f"{where}: a Panda joint is missing ({e})") from e
    return {"start": start, "goals": [goal]}


def read_tarball(args):
    """The tarball's bytes, from a file or VAMP's git directory."""
    if args.tarball:
        return args.tarball.read_bytes()
    return subprocess.run(
        ["git", "--git-dir", str(args.vamp_git), "show", f"{args.rev}:{TARBALL}"],
        check=True, capture_output=True).stdout


def convert(blob):
    """The problems dictionary of the tarball `blob`."""
    if blob.startswith(b"version https://git-lfs"):
        raise SystemExit("the tarball is a Git LFS pointer, not the data: fetch the LFS object "
                         "or take the file from a VAMP release instead")
    scenes, requests = {}, {}
    with tarfile.open(fileobj=io.BytesIO(blob), mode="r:bz2") as tar:
        for member in tar.getmembers():
            if not member.isfile():
                continue
            parts = member.name.split("/")
            match = re.fullmatch(r"(scene|request)(\d+)\.yaml", parts[-1])
            if len(parts) != 3 or not match:
                raise ValueError(f"{member.name}: not a problem file")
            name = parts[1].removesuffix("_panda")
            index = int(match.group(2))
            data = yaml.safe_load(tar.extractfile(member).read())
            kind = match.group(1)
            into = scenes if kind == "scene" else requests
            read = scene_objects if kind == "scene" else request_query
            into.setdefault(name, {})[index] = read(data, member.name)
    problems = {}
    for name in sorted(scenes):
        if sorted(scenes[name]) != sorted(requests.get(name, {})):
            raise ValueError(f"set {name}: scenes and requests have different indices")
        problems[name] = [
            {"problem": name, "index": i, **requests[name][i], **scenes[name][i]}
            for i in sorted(scenes[name])
        ]
    return {"robot": "panda", "joints": JOINTS, "problems": problems}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--vamp-git", type=Path, help="a git directory of VAMP")
    source.add_argument("--tarball", type=Path, help="problems.tar.bz2 itself")
    parser.add_argument("--rev", default="HEAD", help="the revision of --vamp-git")
    parser.add_argument("-o", "--out", type=Path, required=True, help="PROBLEMS.json to write")
    args = parser.parse_args()
    data = convert(read_tarball(args))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(data))
    counts = ", ".join(f"{k} {len(v)}" for k, v in data["problems"].items())
    print(f"{args.out}: {counts}", file=sys.stderr)


if __name__ == "__main__":
    main()
