"""A batch of random tasks through Ray, checked against the serial run of the same seeds.

Each task draws, from its own seed, a goal pose in front of the robot (position in a box,
tilted up to 30°, any yaw) and the planner's seed; the dual-arm regrasp planner plans it from
the scene's start. The scene is shipped to the workers by pickling (`ray.put`): it carries
the contents of its files, so a worker on another machine, without the repository, rebuilds
it; `--built` ships a scene made by `WorldBuilder` instead of loaded from a file. Ray spreads
the tasks over `--workers` actors, each holding the scene and planning the tasks it is given,
on the local machine by default or on the cluster at `--address`. Every task's outcome,
including every kind of error, comes back as plain data; then the same seeds run one after
the other in this process, and every task's result must be identical.

    pip install tetherplan ray
    python examples/python/ray_batch.py [--address auto] [--workers 2] [--tasks 16] [--built]

Identical holds because every motion is seeded from its task and gives up on the planner's
iteration limit (`max_iterations` in the scene), not on wall-clock time: the tasks run with a
time limit (`--time-limit`, 30 s per motion) far above what those iterations take, so that
the machine's load cannot end a search early. Exits 0 when the runs agree, 1 when they do
not, 2 when Ray is not installed.
"""

from __future__ import annotations

import argparse
import hashlib
import math
import sys
from pathlib import Path
from typing import Union

import numpy as np
import numpy.typing as npt

import tetherplan

ROOT = Path(__file__).resolve().parents[2]
DEG = math.pi / 180.0

Result = dict[str, Union[str, int, float, bool, list[str]]]


def random_task(seed: int) -> tuple[npt.NDArray[np.float64], int]:
    """The goal pose (4×4) and planner seed of task `seed`."""
    rng = np.random.default_rng(seed)
    xyz = [rng.uniform(0.30, 0.50), rng.uniform(-0.20, 0.20), rng.uniform(1.28, 1.45)]
    tilt = math.radians(30.0)
    rpy = [rng.uniform(-tilt, tilt), rng.uniform(-tilt, tilt), rng.uniform(-math.pi, math.pi)]
    return tetherplan.pose(xyz, rpy), int(rng.integers(1, 2**31))


def run_task(scene: tetherplan.Scene, seed: int, time_limit_s: float) -> Result:
    """Plans task `seed`; what it gave, as plain data: the plan's digest, or the error."""
    goal, planner_seed = random_task(seed)
    try:
        plan = scene.plan(goal=goal, seed=planner_seed, time_limit_s=time_limit_s)
    except tetherplan.NoPlanError as error:
        return {"seed": seed, "outcome": "NoPlanError", "why": str(error)}
    except tetherplan.Error as error:  # SceneError, PlannerError, CancelledError, PlanTimeoutError
        return {"seed": seed, "outcome": type(error).__name__, "why": str(error)}
    except ValueError as error:  # a malformed argument
        return {"seed": seed, "outcome": "ValueError", "why": str(error)}
    digest = hashlib.sha256()
    for segment in plan.segments:
        digest.update(segment.name.encode())
        digest.update(np.ascontiguousarray(segment.waypoints).tobytes())
    return {
        "seed": seed,
        "outcome": "planned",
        "certified": plan.certified,
        "segments": [s.name for s in plan.segments],
        "max_theta_deg": plan.max_theta_deg,
        "waypoints_sha256": digest.hexdigest(),
    }


class Planner:
    """A Ray actor (made by `ray.remote(Planner)`): the scene, unpickled once, and the tasks
    it is given."""

    def __init__(self, scene: tetherplan.Scene, time_limit_s: float) -> None:
        self.scene = scene
        self.time_limit_s = time_limit_s

    def run(self, seed: int) -> Result:
        return run_task(self.scene, seed, self.time_limit_s)


def built_scene() -> tetherplan.Scene:
    """The paper scene's world made by `WorldBuilder` (no scene file)."""
    return (
        tetherplan.WorldBuilder()
        .urdf_file(ROOT / "assets" / "robots" / "ur3_dual.urdf")
        .group("left_arm", base_link="left_base_link", tip_link="left_tcp", ik="ur",
               home_deg=[15.0, -60.0, -120.0, -180.0, -120.0, 0.0])
        .group("right_arm", base_link="right_base_link", tip_link="right_tcp", ik="ur",
               home_deg=[-15.0, -120.0, 120.0, 0.0, 120.0, 180.0])
        .tool("screwdriver", mass_kg=0.3, center_of_mass=[0.0, 0.0, -0.03], connection_point=[0.0, 0.0, 0.075],
              shapes=[{"type": "cylinder", "radius": 0.016, "length": 0.15},
                      {"type": "cylinder", "radius": 0.004, "length": 0.10,
                       "pose": tetherplan.pose([0.0, 0.0, -0.125], [0.0, 0.0, 0.0])}],
              start=tetherplan.pose([0.38, 0.0, 1.32], [0.0, 0.0, 0.0]))
        .balancer(anchor=[0.38, 0.0, 1.85])
        .build(tetherplan.pose([0.42, 0.12, 1.36], [0.0, 0.0, 0.0]),
               grasps={"front": tetherplan.pose([0.0, 0.0, 0.0], [90 * DEG, 0.0, 90 * DEG]),
                       "front_low": tetherplan.pose([0.0, 0.0, -0.04], [90 * DEG, 0.0, 90 * DEG]),
                       "from_left": tetherplan.pose([0.0, 0.0, 0.0], [90 * DEG, 0.0, 0.0]),
                       "from_right": tetherplan.pose([0.0, 0.0, 0.0], [-90 * DEG, 0.0, 0.0])},
               sampled_grasps=0)
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--address", help="a Ray cluster to join (\"auto\", or host:port); default: start Ray here")
    parser.add_argument("--workers", type=int, default=0, help="actors (default: one per CPU Ray reports)")
    parser.add_argument("--tasks", type=int, default=16)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--scene", type=Path, default=ROOT / "assets" / "scenes" / "paper.toml")
    parser.add_argument("--built", action="store_true", help="ship a WorldBuilder scene instead of --scene")
    parser.add_argument("--time-limit", type=float, default=30.0, help="seconds per motion (default: 30)")
    args = parser.parse_args()

    try:
        import ray  # type: ignore[import-not-found, unused-ignore]
        from ray.util import ActorPool  # type: ignore[import-not-found, unused-ignore]
    except ModuleNotFoundError as missing:
        print(
            f"ray_batch.py needs Ray, which is not installed here ({missing}): pip install ray",
            file=sys.stderr,
        )
        return 2

    try:
        scene = built_scene() if args.built else tetherplan.Scene.load(args.scene)
    except tetherplan.Error as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    seeds = [args.seed + i for i in range(args.tasks)]

    ray.init(address=args.address)
    try:
        workers = args.workers or max(1, int(ray.available_resources().get("CPU", 1)))
        shipped = ray.put(scene)  # the scene's pickle, once, to every actor
        remote_planner = ray.remote(num_cpus=1)(Planner)
        pool = ActorPool([remote_planner.remote(shipped, args.time_limit) for _ in range(workers)])
        distributed: list[Result] = list(pool.map(lambda actor, seed: actor.run.remote(seed), seeds))
    finally:
        ray.shutdown()
    serial = [run_task(scene, s, args.time_limit) for s in seeds]

    outcomes: dict[str, int] = {}
    for r in distributed:
        kind = f"{r['outcome']} ({r['cause']})" if "cause" in r else str(r["outcome"])
        outcomes[kind] = outcomes.get(kind, 0) + 1
    certified = sum(1 for r in distributed if r.get("certified") is True)
    differ = [a["seed"] for a, b in zip(distributed, serial) if a != b]
    print(f"scene: {scene!r}, workers: {workers}, tasks: {len(seeds)}")
    print("outcomes: " + ", ".join(f"{k} {v}" for k, v in sorted(outcomes.items())) + f"; certified: {certified}")
    print(f"identical to the serial run: {'yes' if not differ else 'no, seeds ' + ', '.join(map(str, differ))}")
    return 0 if not differ else 1


if __name__ == "__main__":
    sys.exit(main())
