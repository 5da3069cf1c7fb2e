"""The scene builder in Python, and planning from a start configuration other than home."""

from pathlib import Path

import numpy as np
import pytest

import tetherplan

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "assets" / "scenes" / "paper.toml"
URDF = ROOT / "assets" / "robots" / "ur3_dual.urdf"
DEG = np.pi / 180.0


def paper_builder():
    """The paper scene's world (assets/scenes/paper.toml), part by part."""
    return (
        tetherplan.WorldBuilder()
        .urdf_file(URDF)
        .group("left_arm", base_link="left_base_link", tip_link="left_tcp", ik="ur",
               home_deg=[15.0, -60.0, -120.0, -180.0, -120.0, 0.0])
        .group("right_arm", base_link="right_base_link", tip_link="right_tcp", ik="ur",
               home_deg=[-15.0, -120.0, 120.0, 0.0, 120.0, 180.0], max_acceleration_deg_s2=180.0)
        .tool(
            "screwdriver",
            mass_kg=0.3,
            center_of_mass=[0.0, 0.0, -0.03],
            connection_point=[0.0, 0.0, 0.075],
            shapes=[
                {"type": "cylinder", "radius": 0.016, "length": 0.15},
                {"type": "cylinder", "radius": 0.004, "length": 0.10,
                 "pose": tetherplan.pose([0.0, 0.0, -0.125], [0.0, 0.0, 0.0])},
            ],
            start=tetherplan.pose([0.38, 0.0, 1.32], [0.0, 0.0, 0.0]),
        )
        .balancer(anchor=[0.38, 0.0, 1.85], threshold_deg=95.0, tension_n=3.0)
    )


PAPER_GRASPS = {
    "front": tetherplan.pose([0.0, 0.0, 0.0], [90 * DEG, 0.0, 90 * DEG]),
    "front_low": tetherplan.pose([0.0, 0.0, -0.04], [90 * DEG, 0.0, 90 * DEG]),
    "from_left": tetherplan.pose([0.0, 0.0, 0.0], [90 * DEG, 0.0, 0.0]),
    "from_right": tetherplan.pose([0.0, 0.0, 0.0], [-90 * DEG, 0.0, 0.0]),
}
GOAL = tetherplan.pose([0.42, 0.12, 1.36], [0.0, 0.0, 0.0])


@pytest.fixture(scope="module")
def loaded():
    return tetherplan.Scene.load(PAPER)


@pytest.fixture(scope="module")
def built():
    return paper_builder().build(GOAL, grasps=PAPER_GRASPS, sampled_grasps=0)


def test_a_built_scene_is_the_loaded_one_and_plans_certified(loaded, built):
    assert built.arms == loaded.arms == ["left_arm", "right_arm"]
    assert built.joint_names == loaded.joint_names
    np.testing.assert_allclose(built.home, loaded.home, atol=1e-12)
    np.testing.assert_allclose(built.tool_start, loaded.tool_start, atol=1e-12)
    np.testing.assert_allclose(built.goal, loaded.goal, atol=1e-12)
    assert built.grasps == list(PAPER_GRASPS)
    assert built.threshold_deg == pytest.approx(95.0)
    assert "built" in repr(built)
    plan = built.plan()
    assert plan.certified, plan.failure
    assert plan.constrained
    assert len(plan.segments) >= 4 and all(s.certified for s in plan.segments)
    np.testing.assert_allclose(plan.segments[0].waypoints[0], built.home, atol=1e-12)
    np.testing.assert_allclose(plan.segments[-1].tool["pose"], GOAL, atol=1e-9)


def test_the_builder_takes_urdf_text_obstacles_sampled_grasps_and_task_options(built):
    box = {"type": "box", "size": [0.1, 0.1, 0.1],
           "pose": tetherplan.pose([0.9, 0.8, 1.2], [0.0, 0.0, 0.0])}
    scene = (
        paper_builder()
        .urdf(URDF.read_text(), base_dir=URDF.parent)
        .obstacle("far_box", box)
        .planning_margin(0.0)
        .build(GOAL, grasps=PAPER_GRASPS, sampled_grasps=5, mode="unconstrained", approach_distance=0.05)
    )
    # The given grasps first, then the sampled ones.
    assert scene.grasps[:4] == list(PAPER_GRASPS) and len(scene.grasps) == 9
    plan = scene.plan(arm="left_arm")
    assert not plan.constrained
    assert {s.arm for s in plan.segments} == {"left_arm"}
    # The builder is left as it was: building again gives the same scene.
    builder = paper_builder()
    assert builder.build(GOAL, grasps=PAPER_GRASPS, sampled_grasps=0).grasps == built.grasps
    assert builder.build(GOAL, sampled_grasps=0).grasps == []


def test_builder_errors_name_the_field_with_the_core_message():
    with pytest.raises(tetherplan.SceneError, match=r"^field `tool`: no tool$"):
        tetherplan.WorldBuilder().urdf_file(URDF).build(GOAL)
    with pytest.raises(tetherplan.SceneError, match=r"^field `balancer.tension_n`: "):
        paper_builder().balancer(anchor=[0.38, 0.0, 1.85], tension_n=-1.0).build(GOAL)
    with pytest.raises(tetherplan.SceneError, match=r"^field `robot.groups\[2\].name`: duplicate name `left_arm`$"):
        paper_builder().group("left_arm", base_link="left_base_link", tip_link="left_tcp", ik="ur",
                              home_deg=[0.0] * 6).build(GOAL)
    with pytest.raises(tetherplan.SceneError, match=r"field `robot.groups\[2\]`: .*unknown variant `urr`"):
        paper_builder().group("third", base_link="a", tip_link="b", ik="urr", home_deg=[0.0])
    with pytest.raises(tetherplan.SceneError,
                       match=r"^field `tool.shapes\[0\]`: unknown field `radus`, expected one of"):
        paper_builder().tool("t", mass_kg=0.3, connection_point=[0, 0, 0.075],
                             shapes=[{"type": "cylinder", "radus": 0.01, "length": 0.1}],
                             start=np.eye(4))
    with pytest.raises(tetherplan.SceneError, match="field `balancer.reference`: unknown variant `up`"):
        paper_builder().balancer(anchor=[0.0, 0.0, 2.0], reference="up")
    with pytest.raises(tetherplan.SceneError, match=r"no_such.urdf"):
        paper_builder().urdf_file(ROOT / "no_such.urdf").build(GOAL)
    with pytest.raises(ValueError, match="tool.start: not a rigid transform"):
        paper_builder().tool("t", mass_kg=0.3, connection_point=[0, 0, 0.075],
                             shapes=[{"type": "sphere", "radius": 0.01}], start=2 * np.eye(4))
    with pytest.raises(ValueError, match="mode: `sideways`"):
        paper_builder().build(GOAL, mode="sideways")
    # The task's values are checked when it is planned.
    too_far = paper_builder().build(GOAL, grasps=PAPER_GRASPS, sampled_grasps=0, approach_distance=5.0)
    with pytest.raises(tetherplan.SceneError, match=r"^field `task.approach_distance`: "):
        too_far.plan()


def _first_waypoint(plan):
    return plan.segments[0].waypoints[0]


def _joints_of(scene, arm):
    """The columns of `arm`'s joints in a full configuration."""
    prefix = arm.split("_")[0] + "_"
    columns = [i for i, name in enumerate(scene.joint_names) if name.startswith(prefix)]
    assert len(columns) == 6
    return columns


def test_a_plan_from_a_start_off_home_is_certified_and_starts_there(loaded):
    right = _joints_of(loaded, "right_arm")
    start = loaded.home.copy()
    start[right] += np.array([0.05, -0.05, 0.05, 0.0, 0.05, -0.05])
    plan = loaded.plan(start=start)
    assert plan.certified, plan.failure
    np.testing.assert_array_equal(_first_waypoint(plan), start)
    # The same start, given per arm.
    by_arm = loaded.plan(start={"right_arm": start[right]})
    assert by_arm.certified
    np.testing.assert_array_equal(_first_waypoint(by_arm), start)


def test_a_plan_from_where_a_previous_plan_stopped_and_back_home(loaded):
    first = loaded.plan()
    assert first.certified
    stopped = first.segments[-1].waypoints[-1]
    assert np.abs(stopped - loaded.home).max() > 0.1, "the first plan must leave home"
    again = loaded.plan(start=stopped, end=loaded.home)
    assert again.certified, again.failure
    np.testing.assert_array_equal(_first_waypoint(again), stopped)
    np.testing.assert_allclose(again.segments[-1].waypoints[-1], loaded.home, atol=1e-9)


def test_a_bad_start_raises_naming_the_problem(loaded):
    home = loaded.home
    with pytest.raises(ValueError, match=r"^start: the start configuration has 3 values, the robot has 12 joints$"):
        loaded.plan(start=[0.0, 0.0, 0.0])
    far = home.copy()
    far[loaded.joint_names.index("left_shoulder_pan_joint")] = 10.0
    with pytest.raises(ValueError, match=r"the start configuration puts joint `left_shoulder_pan_joint` at 10, outside \[-6.28"):
        loaded.plan(start=far)
    nan = home.copy()
    nan[loaded.joint_names.index("right_elbow_joint")] = np.nan
    with pytest.raises(ValueError, match=r"the start configuration puts joint `right_elbow_joint` at NaN, not a finite number"):
        loaded.plan(start=nan)
    with pytest.raises(ValueError, match=r"^start: expected a full robot configuration .* 1-D array"):
        loaded.plan(start=home.reshape(2, 6))
    with pytest.raises(ValueError, match=r"^start: `third_arm` is not an arm of the scene"):
        loaded.plan(start={"third_arm": [0.0] * 6})
    with pytest.raises(ValueError, match=r"^start\['left_arm'\]: 5 values, the arm has 6 joints$"):
        loaded.plan(start={"left_arm": [0.0] * 5})
    with pytest.raises(ValueError, match=r"^end: the end configuration puts joint `left_shoulder_pan_joint` at 10"):
        loaded.plan(end=far)
    # The single-arm planner checks them the same way.
    with pytest.raises(ValueError, match=r"^end: the end configuration puts joint `left_shoulder_pan_joint` at 10"):
        loaded.plan(arm="left_arm", end=far)
