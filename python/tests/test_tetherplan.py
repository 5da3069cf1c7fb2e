"""The Python bindings: planning the paper scene, the plan's numpy arrays, errors as
exceptions with the library's messages, and planning from several threads at once."""

import json
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

import tetherplan

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "assets" / "scenes" / "paper.toml"


@pytest.fixture(scope="module")
def scene():
    return tetherplan.Scene.load(PAPER)


@pytest.fixture(scope="module")
def paper_plan(scene):
    return scene.plan()


def test_the_paper_scene_plans_certified(scene, paper_plan):
    assert paper_plan.certified
    assert paper_plan.failure is None
    assert paper_plan.constrained
    assert len(paper_plan.segments) >= 4
    assert all(s.certified for s in paper_plan.segments)
    assert 0.0 < paper_plan.max_theta_deg < scene.threshold_deg
    assert [s.kind for s in paper_plan.segments][:2] == ["transit", "approach"]


def test_waypoints_times_theta_and_torques_are_numpy_arrays(scene, paper_plan):
    joints = len(paper_plan.joint_names)
    assert joints == len(scene.joint_names) == scene.home.shape[0] == 12
    segments = paper_plan.segments
    np.testing.assert_allclose(segments[0].waypoints[0], scene.home, atol=1e-12)
    held = 0
    for previous, segment in zip([None] + segments[:-1], segments):
        q = segment.waypoints
        assert isinstance(q, np.ndarray) and q.dtype == np.float64
        n = q.shape[0]
        assert n >= 2 and q.shape == (n, joints)
        assert segment.times.shape == (n,) and segment.theta_deg.shape == (n,)
        assert np.all(np.diff(segment.times) >= 0.0)
        assert np.all(segment.theta_deg <= scene.threshold_deg)
        if previous is not None:
            np.testing.assert_allclose(q[0], previous.waypoints[-1], atol=1e-9)
            assert segment.times[0] >= previous.times[-1]
        if segment.tool["state"] == "held":
            held += 1
            assert segment.torques.shape == (n, 6)
            assert np.all(np.isfinite(segment.torques)) and np.abs(segment.torques).max() > 0.0
            assert segment.tool["grasp"].shape == (4, 4)
        else:
            assert segment.torques.shape == (n, 0)
            assert segment.tool["pose"].shape == (4, 4)
    assert held >= 1
    assert paper_plan.duration == pytest.approx(segments[-1].times[-1])


def test_the_plan_json_is_the_cli_format(paper_plan):
    data = json.loads(paper_plan.to_json())
    assert data["certified"] is True
    assert len(data["segments"]) == len(paper_plan.segments)
    np.testing.assert_array_equal(np.array(data["segments"][0]["waypoints"]), paper_plan.segments[0].waypoints)


def test_a_goal_pose_mode_planner_and_parameters_from_python(scene):
    goal = tetherplan.pose([0.42, 0.10, 1.36], [0.0, 0.0, 0.3])
    plan = scene.plan(arm="left_arm", mode="unconstrained", planner="RRTConnect", params={"range": 0.4}, seed=3)
    assert not plan.constrained
    assert {s.arm for s in plan.segments} == {"left_arm"}
    moved = scene.plan(goal=goal, planner="PRM", time_limit_s=2.0)
    assert moved.certified
    # The last segment is the retreat: the tool rests at the goal.
    np.testing.assert_allclose(moved.segments[-1].tool["pose"], goal, atol=1e-9)


def test_an_unknown_planner_raises_the_library_message(scene):
    with pytest.raises(tetherplan.PlannerError) as raised:
        scene.plan(planner="NoSuchPlanner")
    message = str(raised.value)
    assert message.startswith("unknown planner `NoSuchPlanner`; valid planners: ")
    assert "RRTConnect" in message and "PRM" in message
    assert isinstance(raised.value, tetherplan.Error)


def test_an_unknown_parameter_raises_the_library_message(scene):
    with pytest.raises(tetherplan.PlannerError, match=r"^planner `RRTConnect` has no parameter `no_such`"):
        scene.plan(params={"no_such": 1})


def test_a_bad_scene_file_raises_a_scene_error_naming_file_and_field(tmp_path):
    text = PAPER.read_text().replace("max_joint_step_deg = 0.5", "max_joint_step_deg = -0.5")
    assert "max_joint_step_deg = -0.5" in text
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    with pytest.raises(tetherplan.SceneError) as raised:
        tetherplan.Scene.load(bad)
    assert str(raised.value).startswith(f"scene {bad}: field `certify.max_joint_step_deg`: ")


def test_a_missing_scene_file_raises_with_its_path():
    with pytest.raises(tetherplan.SceneError, match="no_such_scene.toml"):
        tetherplan.Scene.load(ROOT / "no_such_scene.toml")


def test_malformed_arguments_are_value_errors(scene):
    with pytest.raises(ValueError, match="mode: `sideways`"):
        scene.plan(mode="sideways")
    with pytest.raises(ValueError, match="arm: `third_arm` is not an arm of the scene; its arms: left_arm, right_arm"):
        scene.plan(arm="third_arm")
    with pytest.raises(ValueError, match="goal: a pose is a 4×4 homogeneous matrix"):
        scene.plan(goal=np.eye(3))
    with pytest.raises(ValueError, match="goal: not a rigid transform"):
        scene.plan(goal=2.0 * np.eye(4))


def _waypoints(plan):
    return [s.waypoints for s in plan.segments]


def test_threads_plan_at_once_and_get_the_serial_plans(scene):
    # OMPL plans every free motion (no straight shortcut); each seed's plan is reproducible.
    seeds = [1, 2, 3, 4]
    serial = [_waypoints(scene.plan(seed=s, straight_first=False)) for s in seeds]
    with ThreadPoolExecutor(max_workers=len(seeds)) as pool:
        threaded = list(pool.map(lambda s: _waypoints(scene.plan(seed=s, straight_first=False)), seeds))
    for seed, a, b in zip(seeds, serial, threaded):
        assert len(a) == len(b), f"seed {seed}"
        for x, y in zip(a, b):
            np.testing.assert_array_equal(x, y, err_msg=f"seed {seed}")


def test_the_gil_is_released_while_planning(scene):
    # A Python thread that sleeps 1 ms at a time can only wake up and count while the
    # planning thread does not hold the GIL.
    ticks = 0
    done = threading.Event()

    def tick():
        nonlocal ticks
        while not done.is_set():
            ticks += 1
            time.sleep(0.001)

    ticker = threading.Thread(target=tick)
    ticker.start()
    try:
        before = ticks
        started = time.perf_counter()
        plan = scene.plan(straight_first=False)
        elapsed = time.perf_counter() - started
        during = ticks - before
    finally:
        done.set()
        ticker.join()
    assert plan.certified
    # Held GIL: at most a tick or two at the switch interval. Released: one per few ms.
    assert elapsed > 0.02, f"the plan took {elapsed:.3f} s: too short to tell"
    assert during >= 5, f"{during} ticks in {elapsed:.3f} s of planning"


def test_planners_and_their_parameters():
    names = tetherplan.planners()
    assert "RRTConnect" in names and "PRM" in names
    assert "range" in tetherplan.planner_parameters("RRTConnect")
    with pytest.raises(tetherplan.PlannerError, match="unknown planner `Nope`"):
        tetherplan.planner_parameters("Nope")
