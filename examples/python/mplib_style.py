"""Arm-level planning as an mplib user writes it: load the paper scene, plan one arm from a
start that is not home to a joint goal and then to a TCP pose, check where it ended with
forward kinematics, and read the timed trajectory's time, position and velocity arrays.

    python examples/python/mplib_style.py [SCENE.toml] [--arm left_arm] [--period 0.01]

mplib's `Planner.plan_qpos(goal_qposes, current_qpos)` and `plan_pose(goal_pose,
current_qpos)` become `Scene.plan_qpos(arm, goal_q, start=current_qpos)` and
`Scene.plan_pose(arm, tcp_pose, start=current_qpos)`; `current_qpos` is the whole robot's
configuration (`scene.joint_names` order), `scene.arm_joint_indices(arm)` picks the arm's
joints out of it (mplib's `move_group_joint_indices`). Exits 0 when every check passes, 1
when one fails, 2 on a tetherplan error.
"""

import argparse
import sys
from pathlib import Path

import numpy as np
import numpy.typing as npt

import tetherplan

ROOT = Path(__file__).resolve().parents[2]
DEG = np.pi / 180.0


def check(ok: bool, what: str) -> bool:
    """Prints `what` with its verdict; returns `ok`."""
    print(f"  [{'ok' if ok else 'FAIL'}] {what}")
    return ok


def follow(plan: tetherplan.Plan, period_s: float) -> dict[str, npt.NDArray[np.float64]]:
    """mplib's result dict of `plan`: time (n,), position and velocity (n, joints)."""
    trajectory = plan.trajectory(period_s)
    return {"time": trajectory["time"], "position": trajectory["position"], "velocity": trajectory["velocity"]}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene", nargs="?", type=Path, default=ROOT / "assets" / "scenes" / "paper.toml")
    parser.add_argument("--arm", default="left_arm")
    parser.add_argument("--period", type=float, default=0.01, help="trajectory sample period (s)")
    args = parser.parse_args()

    try:
        scene = tetherplan.Scene.load(args.scene)
        arm = args.arm
        joints = scene.arm_joint_indices(arm)
        # The robot now: home, the arm turned a little at every joint (not home).
        current = scene.home.copy()
        current[joints] += np.array([10.0, 5.0, -5.0, 5.0, 5.0, 5.0]) * DEG
        valid, why = scene.is_valid(current)
        if not valid:
            print(f"the start is not valid: {why}", file=sys.stderr)
            return 1
        goal_q = scene.home[joints] + np.array([-20.0, 10.0, 10.0, -10.0, 10.0, 20.0]) * DEG
        to_joints = scene.plan_qpos(arm, goal_q, start=current)
        # The TCP pose of another configuration, and the arm planned to it.
        target = scene.fk(arm, scene.home[joints] + np.array([15.0, -10.0, 5.0, 0.0, -10.0, 30.0]) * DEG)
        to_pose = scene.plan_pose(arm, target, start=current)
    except tetherplan.Error as error:
        print(f"error: {type(error).__name__}: {error}", file=sys.stderr)
        return 2

    print(f"tetherplan {scene!r}, numpy {np.__version__}, Python {sys.version.split()[0]}")
    ok = True
    for name, plan in (("plan_qpos", to_joints), ("plan_pose", to_pose)):
        result = follow(plan, args.period)
        t, position, velocity = result["time"], result["position"], result["velocity"]
        end = position[-1]
        print(f"{name}: {plan!r}; {t.shape[0]} samples over {t[-1]:.3f} s")
        ok &= check(plan.certified, "certified by the independent checker")
        ok &= check(bool(np.allclose(position[0], current, atol=1e-12)), "starts at the current configuration")
        ok &= check(bool(np.allclose(velocity[[0, -1]], 0.0, atol=1e-9)), "starts and ends at rest")
        ok &= check(bool(np.all(np.diff(t) > 0.0)), "time increases")
        ok &= check(position.shape == velocity.shape == (t.shape[0], len(scene.joint_names)), "(n, joints) arrays")
        if name == "plan_qpos":
            ok &= check(bool(np.allclose(end[joints], goal_q, atol=1e-9)), "ends at the joint goal")
            ok &= check(bool(np.allclose(scene.fk(arm, end[joints]), scene.fk(arm, goal_q), atol=1e-9)), "fk(end) is fk(goal)")
        else:
            reached = scene.fk(arm, end[joints])
            error_m = float(np.linalg.norm(reached[:3, 3] - target[:3, 3]))
            ok &= check(bool(np.allclose(reached, target, atol=1e-9)), f"fk(end) is the TCP pose ({error_m:.1e} m off)")
    print("all checks passed" if ok else "a check failed")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
