"""The arm-level calls on Scene, as mplib's planner has them: plan_qpos, plan_pose, ik, fk,
is_valid and arm_joint_indices; and the single-arm task planner from a start and to an end
other than home."""

from pathlib import Path

import numpy as np
import pytest

import tetherplan

ROOT = Path(__file__).resolve().parents[2]
DEG = np.pi / 180.0


@pytest.fixture(scope="module")
def scene():
    return tetherplan.Scene.load(ROOT / "assets" / "scenes" / "paper.toml")


@pytest.fixture(scope="module")
def left(scene):
    return np.array(scene.arm_joint_indices("left_arm"))


@pytest.fixture(scope="module")
def start(scene, left):
    """A start other than home: the left arm turned a little at every joint."""
    q = scene.home.copy()
    q[left] += np.array([10, 5, -5, 5, 5, 5]) * DEG
    return q


GOAL_OFFSET = np.array([-20, 10, 10, -10, 10, 20]) * DEG


def test_arm_joint_indices_partition_the_joint_names(scene):
    indices = {arm: scene.arm_joint_indices(arm) for arm in scene.arms}
    every = sorted(i for arm in indices.values() for i in arm)
    assert every == list(range(len(scene.joint_names)))
    for arm, arm_indices in indices.items():
        side = arm.split("_")[0]
        assert all(scene.joint_names[i].startswith(side) for i in arm_indices)
    with pytest.raises(ValueError, match="^arm: `third_arm` is not an arm of the scene"):
        scene.arm_joint_indices("third_arm")


def test_fk_and_ik_agree(scene, left, start):
    for q_arm in (scene.home[left], start[left]):
        pose = scene.fk("left_arm", q_arm)
        assert pose.shape == (4, 4) and pose.dtype == np.float64
        solutions = scene.ik("left_arm", pose, reference=q_arm)
        assert solutions, "the arm's own pose has IK solutions"
        np.testing.assert_allclose(solutions[0], q_arm, atol=1e-9)
        distances = [np.linalg.norm(s - q_arm) for s in solutions]
        assert distances == sorted(distances)
        for s in solutions:
            assert s.shape == (6,)
            np.testing.assert_allclose(scene.fk("left_arm", s), pose, atol=1e-9)
            assert scene.is_valid({"left_arm": s}) == (True, None)
    # Nearest to the arm's home by default.
    pose = scene.fk("left_arm", scene.home[left])
    np.testing.assert_allclose(scene.ik("left_arm", pose)[0], scene.home[left], atol=1e-9)
    # Out of reach: none.
    assert scene.ik("left_arm", tetherplan.pose([3.0, 0.0, 1.2], [0.0, 0.0, 0.0])) == []


def test_is_valid_says_why_not(scene, left):
    assert scene.is_valid(scene.home) == (True, None)
    rng = np.random.default_rng(5)
    lower, upper = -np.pi, np.pi
    refused = None
    for _ in range(500):
        q = scene.home.copy()
        q[left] = scene.home[left] + rng.uniform(-1.0, 1.0, 6)
        try:
            valid, why = scene.is_valid(q)
        except ValueError:
            continue  # outside the joint limits
        if not valid:
            refused = why
            break
    assert refused, "some random configurations of the left arm collide"
    assert isinstance(refused, str)
    with pytest.raises(ValueError, match="^q: "):
        scene.is_valid(np.zeros(3))
    with pytest.raises(ValueError, match="holder"):
        scene.is_valid(scene.home, tool="front")
    with pytest.raises(ValueError, match="^tool: no grasp `nope`"):
        scene.is_valid(scene.home, tool="nope", holder="left_arm")
    assert lower < upper


def test_plan_qpos_from_a_non_home_start(scene, left, start):
    goal = scene.home[left] + GOAL_OFFSET
    plan = scene.plan_qpos("left_arm", goal, start=start)
    assert plan.certified and len(plan) == 1
    segment = plan.segments[0]
    assert segment.kind == "transit" and segment.arm == "left_arm" and not segment.gripper_closed
    q = segment.waypoints
    np.testing.assert_array_equal(q[0], start)
    np.testing.assert_allclose(q[-1][left], goal, atol=1e-12)
    others = np.setdiff1d(np.arange(len(scene.joint_names)), left)
    np.testing.assert_array_equal(q[:, others], np.broadcast_to(start[others], (q.shape[0], others.size)))
    tr = plan.trajectory(0.01)
    np.testing.assert_allclose(tr["position"][-1], q[-1], atol=1e-12)


def test_plan_pose_ends_at_the_pose(scene, left, start):
    target = scene.fk("left_arm", scene.home[left] + GOAL_OFFSET)
    plan = scene.plan_pose("left_arm", target, start=start)
    assert plan.certified
    end = plan.segments[-1].waypoints[-1]
    np.testing.assert_allclose(scene.fk("left_arm", end[left]), target, atol=1e-9)
    with pytest.raises(tetherplan.NoPlanError, match="no valid IK solution") as raised:
        scene.plan_pose("left_arm", tetherplan.pose([3.0, 0.0, 1.2], [0.0, 0.0, 0.0]), start=start)
    assert raised.value.cause is tetherplan.NoPlanCause.NO_IK_AT_GOAL


def test_plan_qpos_with_the_tool_in_hand(scene, left, start):
    goal = scene.home[left] + GOAL_OFFSET
    plan = scene.plan_qpos("left_arm", goal, start=start, tool="front")
    assert plan.certified
    segment = plan.segments[0]
    assert segment.kind == "transfer" and segment.gripper_closed
    assert segment.tool["state"] == "held" and segment.tool["arm"] == "left_arm"
    assert segment.torques.shape == (segment.waypoints.shape[0], 6)
    assert 0.0 < plan.max_theta_deg <= scene.threshold_deg
    # Valid where it started, the tool in that hand.
    assert scene.is_valid(start, tool="front", holder="left_arm") == (True, None)


def _rotation(axis, degrees):
    c, s = np.cos(degrees * DEG), np.sin(degrees * DEG)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    r = np.eye(4)
    r[i, i], r[i, j], r[j, i], r[j, j] = c, -s, s, c
    return r


def test_without_a_tool_the_arm_goes_where_the_resting_tool_is(scene, left):
    # The TCP at the resting tool's frame, in a few orientations: without the tool (and its
    # cable) the arm may go there, to configurations that hit the tool where it rests.
    orientations = [_rotation(axis, d) for axis in range(3) for d in (0, 90, 180, 270)]
    blocked = 0
    for turn in orientations:
        try:
            plan = scene.plan_pose("left_arm", scene.tool_start @ turn, tool=None)
        except tetherplan.NoPlanError:
            continue
        assert plan.certified
        segment = plan.segments[0]
        assert segment.tool == {"state": "absent"}
        assert np.all(segment.theta_deg == 0.0)
        end = segment.waypoints[-1]
        assert scene.is_valid(end, tool=None) == (True, None)
        valid, why = scene.is_valid(end)
        if not valid:
            assert "tool" in why or "cable" in why, why
            blocked += 1
    assert blocked > 0, "no plan without the tool ends where the resting tool is in the way"


def test_arm_level_argument_errors(scene, left, start):
    with pytest.raises(ValueError, match="^goal_q: the goal has 3 values, left_arm has 6 joints"):
        scene.plan_qpos("left_arm", [0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="^goal_q: .*outside its limits"):
        scene.plan_qpos("left_arm", scene.home[left] + 10.0)
    with pytest.raises(ValueError, match="^start: "):
        scene.plan_qpos("left_arm", scene.home[left], start=np.zeros(5))
    with pytest.raises(ValueError, match="^tool: no grasp `nope`"):
        scene.plan_qpos("left_arm", scene.home[left], tool="nope")
    with pytest.raises(ValueError, match="^tcp_pose: a pose is a 4×4"):
        scene.plan_pose("left_arm", np.eye(3))
    with pytest.raises(ValueError, match="^arm: "):
        scene.fk("third_arm", np.zeros(6))
    with pytest.raises(ValueError, match="^q_arm: "):
        scene.fk("left_arm", np.zeros(2))
    with pytest.raises(ValueError, match="^holder: there is no tool"):
        scene.is_valid(scene.home, tool=None, holder="left_arm")


def test_an_invalid_goal_is_no_plan_saying_why(scene, left):
    rng = np.random.default_rng(11)
    for _ in range(500):
        goal = scene.home[left] + rng.uniform(-1.0, 1.0, 6)
        try:
            valid, why = scene.is_valid({"left_arm": goal})
        except ValueError:
            continue
        if not valid:
            break
    else:
        pytest.fail("no invalid goal found")
    with pytest.raises(tetherplan.NoPlanError, match="the goal is invalid: " + why.split(" ")[0]) as raised:
        scene.plan_qpos("left_arm", goal)
    assert raised.value.cause is tetherplan.NoPlanCause.NO_IK_AT_GOAL


def test_the_single_arm_planner_starts_and_ends_anywhere(scene, left, start):
    end = scene.home.copy()
    end[left] += GOAL_OFFSET
    plan = scene.plan(arm="left_arm", start=start, end=end)
    assert plan.certified
    assert {s.arm for s in plan.segments} == {"left_arm"}
    np.testing.assert_array_equal(plan.segments[0].waypoints[0], start)
    np.testing.assert_allclose(plan.segments[-1].waypoints[-1], end, atol=1e-12)
    assert plan.segments[-1].name == "left_arm return to the end"
    assert plan.segments[-1].tool["state"] == "resting"
