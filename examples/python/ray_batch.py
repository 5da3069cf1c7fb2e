"""A batch of random tasks through Ray, checked against the serial run of the same seeds.

Each task draws, from its own seed, a goal pose in front of the robot (position in a box,
tilted up to 30°, any yaw) and the planner's seed; the dual-arm regrasp planner plans it from
the scene's start. Ray spreads the tasks over its workers (here the local machine:
`ray.init()`; on a cluster, `ray.init(address="auto")`): one actor per CPU loads the scene
once and plans the tasks it is given. Then the same seeds run one after the other in this process, and every task's result
(certified or not, the segments, a digest of every waypoint) must be identical.

    pip install ./python ray
    python examples/python/ray_batch.py [--tasks 16] [--seed 1] [--scene SCENE.toml]

Identical holds because every motion is seeded from its task and gives up on the planner's
iteration limit (`max_iterations` in the scene), not on wall-clock time: the tasks run with a
time limit (`--time-limit`, 30 s per motion) far above what those iterations take, so that
the machine's load cannot end a search early (with the scene's 1 s, a loaded machine did:
one task of eight differed).
"""

import argparse
import hashlib
import math
import sys
from pathlib import Path

import numpy as np
import ray
from ray.util import ActorPool

import tetherplan

ROOT = Path(__file__).resolve().parents[2]


def random_task(seed: int):
    """The goal pose (4×4) and planner seed of task `seed`."""
    rng = np.random.default_rng(seed)
    xyz = [rng.uniform(0.30, 0.50), rng.uniform(-0.20, 0.20), rng.uniform(1.28, 1.45)]
    tilt = math.radians(30.0)
    rpy = [rng.uniform(-tilt, tilt), rng.uniform(-tilt, tilt), rng.uniform(-math.pi, math.pi)]
    return tetherplan.pose(xyz, rpy), int(rng.integers(1, 2**31))


def run_task(scene: tetherplan.Scene, seed: int, time_limit_s: float) -> dict:
    """Plans task `seed`; what it gave, as plain data (a Plan does not leave its process)."""
    goal, planner_seed = random_task(seed)
    try:
        plan = scene.plan(goal=goal, seed=planner_seed, time_limit_s=time_limit_s)
    except tetherplan.NoPlanError as error:
        return {"seed": seed, "planned": False, "why": str(error)}
    digest = hashlib.sha256()
    for segment in plan.segments:
        digest.update(segment.name.encode())
        digest.update(np.ascontiguousarray(segment.waypoints).tobytes())
    return {
        "seed": seed,
        "planned": True,
        "certified": plan.certified,
        "segments": [s.name for s in plan.segments],
        "max_theta_deg": plan.max_theta_deg,
        "waypoints_sha256": digest.hexdigest(),
    }


@ray.remote
class Planner:
    """A Ray actor: the scene, loaded once, and the tasks it is given."""

    def __init__(self, scene_path: str, time_limit_s: float):
        self.scene = tetherplan.Scene.load(scene_path)
        self.time_limit_s = time_limit_s

    def run(self, seed: int) -> dict:
        return run_task(self.scene, seed, self.time_limit_s)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tasks", type=int, default=16)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--scene", type=Path, default=ROOT / "assets" / "scenes" / "paper.toml")
    parser.add_argument("--time-limit", type=float, default=30.0, help="seconds per motion (default: 30)")
    args = parser.parse_args()
    scene_path = str(args.scene.resolve())
    seeds = [args.seed + i for i in range(args.tasks)]

    ray.init()
    cpus = max(1, int(ray.available_resources().get("CPU", 1)))
    actors = [Planner.remote(scene_path, args.time_limit) for _ in range(cpus)]
    pool = ActorPool(actors)
    distributed = list(pool.map(lambda actor, seed: actor.run.remote(seed), seeds))
    ray.shutdown()
    scene = tetherplan.Scene.load(scene_path)
    serial = [run_task(scene, s, args.time_limit) for s in seeds]

    planned = sum(r["planned"] for r in distributed)
    certified = sum(r.get("certified", False) for r in distributed)
    differ = [a["seed"] for a, b in zip(distributed, serial) if a != b]
    print(f"tasks: {len(seeds)}, planned: {planned}, certified: {certified}")
    print(f"identical to the serial run: {'yes' if not differ else 'no, seeds ' + ', '.join(map(str, differ))}")
    return 0 if not differ else 1


if __name__ == "__main__":
    sys.exit(main())
