"""Plans the paper's scene (the dual-arm UR3 and the screwdriver hanging from a tool
balancer) from Python and prints each segment with its numpy arrays.

    python examples/python/plan_paper.py [SCENE.toml] [--out plan.json]

Needs the bindings: pip install ./python
"""

import argparse
import sys
from pathlib import Path

import numpy as np

import tetherplan

ROOT = Path(__file__).resolve().parents[2]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene", nargs="?", default=ROOT / "assets" / "scenes" / "paper.toml", type=Path)
    parser.add_argument("--out", type=Path, help="write the plan's JSON (the CLI's plan.json format) here")
    args = parser.parse_args()

    try:
        scene = tetherplan.Scene.load(args.scene)
        plan = scene.plan(mode="constrained", planner="RRTConnect", seed=1)
    except tetherplan.Error as error:
        print(f"error: {error}", file=sys.stderr)
        return 2

    print(f"{plan!r}, planned in {plan.planning_time_s:.3f} s")
    print(f"  #  {'segment':40} {'waypoints':>9} {'time s':>7} {'max θ °':>8} {'peak |τ| N·m':>13}  certified")
    for i, segment in enumerate(plan.segments):
        q = segment.waypoints  # (waypoints, joints), rad, columns in plan.joint_names order
        duration = segment.times[-1] - segment.times[0]
        torque = np.abs(segment.torques).max() if segment.torques.size else 0.0
        print(
            f"  {i}  {segment.name:40} {q.shape[0]:>9} {duration:>7.2f} {segment.theta_deg.max():>8.1f}"
            f" {torque:>13.3f}  {'yes' if segment.certified else f'no: {segment.failure}'}"
        )
    print(f"certified: {'yes' if plan.certified else f'no: {plan.failure}'} (max θ {plan.max_theta_deg:.1f}°"
          f" of {scene.threshold_deg:.0f}°)")
    if args.out:
        args.out.write_text(plan.to_json())
        print(f"plan written to {args.out}")
    return 0 if plan.certified else 1


if __name__ == "__main__":
    sys.exit(main())
