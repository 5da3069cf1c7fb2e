#!/usr/bin/env python3
"""Times, in mplib, the mesh UR3 query of tetherplan's `plan` bench.

The real UR3 of PyPI's `example-robot-data` (fetched by `scripts/fetch-robots.sh`), no
obstacles, from q0 = (0, -1.57, 1.57, -1.57, -1.57, 0) to q1 = (1.5, -1, 1, -1, -1.5, 0.5):
mplib's `Planner.plan_qpos` (OMPL RRTConnect, FCL collision checks on the convex meshes,
path simplification, then TOPP-RA time parameterization), `rrt_range` 0.5 as in the
tetherplan scene. Prints the median and quartiles of the wall time per plan over `--runs`
runs, after `--warmup` unmeasured ones.

Setup (mplib 0.2.1 ships wheels for CPython 3.10 and 3.11; it needs numpy < 2):

    python3 -m venv /tmp/mplib-venv
    /tmp/mplib-venv/bin/pip install mplib==0.2.1 'numpy<2'
    bash scripts/fetch-robots.sh
    /tmp/mplib-venv/bin/python benches/peers/mplib_ur3.py
"""

import argparse
import os
import statistics
import time
from pathlib import Path

import numpy as np
import mplib
from scipy.spatial import ConvexHull

Q0 = np.array([0.0, -1.57, 1.57, -1.57, -1.57, 0.0])
Q1 = np.array([1.5, -1.0, 1.0, -1.0, -1.5, 0.5])


def read_stl_vertices(path: Path) -> np.ndarray:
    """The vertices of a binary or ASCII STL file."""
    data = path.read_bytes()
    if data[:5] == b"solid" and b"facet" in data[:400]:
        rows = [line.split()[1:4] for line in data.decode().splitlines() if line.strip().startswith("vertex")]
        return np.array(rows, dtype=float)
    count = int.from_bytes(data[80:84], "little")
    records = np.frombuffer(data[84:84 + 50 * count], dtype=np.dtype([
        ("normal", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")]))
    return records["v"].reshape(-1, 3).astype(float)


def write_hull_stl(mesh: Path, out: Path) -> None:
    """Writes the convex hull of `mesh`'s vertices as an ASCII STL, outward facing."""
    points = np.unique(read_stl_vertices(mesh), axis=0)
    hull = ConvexHull(points)
    centre = points[hull.vertices].mean(axis=0)
    lines = ["solid hull"]
    for simplex in hull.simplices:
        a, b, c = points[simplex]
        normal = np.cross(b - a, c - a)
        if np.dot(normal, a - centre) < 0:
            b, c = c, b
            normal = -normal
        normal = normal / (np.linalg.norm(normal) or 1.0)
        lines.append(f"facet normal {normal[0]} {normal[1]} {normal[2]}\nouter loop")
        lines += [f"vertex {v[0]} {v[1]} {v[2]}" for v in (a, b, c)]
        lines.append("endloop\nendfacet")
    lines.append("endsolid hull\n")
    out.write_text("\n".join(lines))


def default_cache() -> Path:
    if "TETHERPLAN_ROBOTS" in os.environ:
        return Path(os.environ["TETHERPLAN_ROBOTS"])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.environ["HOME"], ".cache")
    return Path(base) / "tetherplan" / "robots"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", type=Path, default=default_cache(),
                        help="the folder scripts/fetch-robots.sh fills")
    parser.add_argument("--runs", type=int, default=50)
    parser.add_argument("--warmup", type=int, default=5)
    args = parser.parse_args()
    version = args.robots / "6.0.0"
    urdf = version / "example-robot-data/robots/ur_description/urdf/ur3_robot.urdf"
    if not urdf.is_file():
        raise SystemExit(f"{urdf} missing: run scripts/fetch-robots.sh")
    # With `use_convex`, mplib loads `NAME.stl.convex.stl` beside each collision mesh as an
    # FCL convex shape (tetherplan too uses each mesh's convex hull). Write each mesh's hull
    # (scipy's Qhull) under that name, in the cache.
    for mesh in (version / "example-robot-data/robots/ur_description/meshes/ur3/collision").glob("*.stl"):
        convex = mesh.with_name(mesh.name + ".convex.stl")
        if not mesh.name.endswith(".convex.stl") and not convex.exists():
            write_hull_stl(mesh, convex)
    # The URDF names its meshes package://example-robot-data/...; mplib resolves the
    # replaced name relative to the URDF's folder, four levels below the package's parent.
    planner = mplib.Planner(
        urdf=str(urdf),
        move_group="tool0",
        new_package_keyword="../../../../",
        use_convex=True,
    )
    times = []
    failures = 0
    for run in range(args.warmup + args.runs):
        start = time.perf_counter()
        result = planner.plan_qpos([Q1], Q0, time_step=0.01, rrt_range=0.5, planning_time=1.0)
        elapsed = time.perf_counter() - start
        if result["status"] != "Success":
            failures += 1
        if run >= args.warmup:
            times.append(elapsed)
    q = statistics.quantiles(times, n=4)
    print(f"mplib {mplib.__version__} UR3 q0 -> q1 (plan_qpos, RRTConnect range 0.5): "
          f"median {statistics.median(times) * 1e3:.2f} ms, quartiles {q[0] * 1e3:.2f}-{q[2] * 1e3:.2f} ms "
          f"over {args.runs} runs, {failures} not solved")


if __name__ == "__main__":
    main()
