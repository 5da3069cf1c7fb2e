"""The plan in time (velocities, `Plan.sample`, `Plan.trajectory`), the independent checker's
failure as an object, and pickling: plans by their JSON, segments, every exception class."""

import json
import pickle
from pathlib import Path

import numpy as np
import pytest

import tetherplan

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "assets" / "scenes" / "paper.toml"
CHECKS = {"joint_limits", "continuity", "collision", "theta", "cable_before_grasp", "cable_after_grasp"}


@pytest.fixture(scope="module")
def scene():
    return tetherplan.Scene.load(PAPER)


@pytest.fixture(scope="module")
def plan(scene):
    return scene.plan()


def test_segment_velocities_are_the_timed_waypoints_velocities(plan):
    joints = len(plan.joint_names)
    for segment in plan.segments:
        v = segment.velocities
        assert v.dtype == np.float64 and v.shape == (segment.waypoints.shape[0], joints)
        assert np.all(np.isfinite(v))
    # The robot starts and ends at rest.
    np.testing.assert_allclose(plan.segments[0].velocities[0], 0.0, atol=1e-12)
    np.testing.assert_allclose(plan.segments[-1].velocities[-1], 0.0, atol=1e-12)


def test_segment_path_is_the_certified_polyline_the_samples_run_from_end_to_end(plan):
    joints = len(plan.joint_names)
    for segment in plan.segments:
        path, blends = segment.path, segment.blends
        assert path.dtype == np.float64 and path.shape[1] == joints and path.shape[0] >= 2
        assert blends.shape == (path.shape[0],) and (blends >= 0.0).all()
        assert blends[0] == 0.0 and blends[-1] == 0.0
        np.testing.assert_allclose(segment.waypoints[0], path[0], atol=1e-9)
        np.testing.assert_allclose(segment.waypoints[-1], path[-1], atol=1e-9)


def test_sample_meets_every_waypoint_and_its_velocity(plan):
    for segment in plan.segments:
        for t, q, v in zip(segment.times, segment.waypoints, segment.velocities):
            q_t, v_t = plan.sample(float(t))
            assert q_t.shape == v_t.shape == (len(plan.joint_names),)
            np.testing.assert_allclose(q_t, q, atol=1e-9)
            np.testing.assert_allclose(v_t, v, atol=1e-9)
    # Clamped to the plan's span.
    np.testing.assert_allclose(plan.sample(-1.0)[0], plan.segments[0].waypoints[0], atol=1e-12)
    np.testing.assert_allclose(plan.sample(plan.duration + 5.0)[0], plan.segments[-1].waypoints[-1], atol=1e-12)
    with pytest.raises(ValueError, match="^t: NaN is not a finite time"):
        plan.sample(float("nan"))


def test_trajectory_arrays_are_consistent_with_sample_and_each_other(plan):
    period = 0.002
    tr = plan.trajectory(period)
    assert set(tr) == {"time", "position", "velocity", "acceleration", "segment"}
    t = tr["time"]
    n, joints = t.shape[0], len(plan.joint_names)
    assert n == int(np.ceil(plan.duration / period)) + 1
    for key in ("position", "velocity", "acceleration"):
        assert tr[key].shape == (n, joints) and tr[key].dtype == np.float64
    assert tr["segment"].shape == (n,) and tr["segment"].dtype == np.int64
    assert t[0] == 0.0 and t[-1] == pytest.approx(plan.duration)
    np.testing.assert_allclose(np.diff(t)[:-1], period, rtol=1e-9)
    for i in range(0, n, 97):
        q, v = plan.sample(float(t[i]))
        np.testing.assert_array_equal(tr["position"][i], q)
        np.testing.assert_array_equal(tr["velocity"][i], v)
    # Velocity is the derivative of position, acceleration that of velocity (to the
    # trapezoidal rule's error at this period).
    mid_v = 0.5 * (tr["velocity"][1:-1] + tr["velocity"][:-2])
    np.testing.assert_allclose(np.diff(tr["position"][:-1], axis=0) / period, mid_v, atol=2e-3)
    dv = np.diff(tr["velocity"][:-1], axis=0) / period
    a = tr["acceleration"][:-2]
    agree = np.all(np.abs(dv - a) < 1e-3 + 1e-2 * np.abs(a), axis=1)
    # Where the acceleration switches within a period the two differ; elsewhere they agree.
    assert agree.mean() > 0.9, f"acceleration agrees with the velocity's slope at {agree.mean():.0%} of samples"


def test_trajectory_segment_index_follows_the_segments_times(plan):
    tr = plan.trajectory(0.01)
    seg = tr["segment"]
    assert np.all(np.diff(seg) >= 0)
    assert set(seg.tolist()) == set(range(len(plan.segments)))
    starts = np.array([s.times[0] for s in plan.segments])
    for t, k in zip(tr["time"], seg):
        assert starts[k] <= t and (k + 1 == len(starts) or t < starts[k + 1])
    # A sample exactly at a boundary belongs to the later segment.
    boundary = float(plan.segments[1].times[0])
    at = plan.trajectory(boundary)
    assert at["time"][1] == boundary and at["segment"][1] == 1


@pytest.mark.parametrize("period", [0.0, -0.1, float("nan"), float("inf"), 1e-9])
def test_a_bad_period_is_a_value_error(plan, period):
    with pytest.raises(ValueError, match="^period_s: "):
        plan.trajectory(period)


def test_a_plan_pickles_by_its_json_and_reads_back_exactly(plan):
    again = pickle.loads(pickle.dumps(plan))
    assert isinstance(again, tetherplan.Plan)
    assert again.to_json() == plan.to_json()
    for a, b in zip(plan.segments, again.segments):
        np.testing.assert_array_equal(a.waypoints, b.waypoints)
        np.testing.assert_array_equal(a.velocities, b.velocities)
    assert tetherplan.Plan.from_json(plan.to_json()).to_json() == plan.to_json()
    with pytest.raises(ValueError, match="^text: not a plan's JSON: "):
        tetherplan.Plan.from_json('{"segments": 3}')


def test_events_read_as_the_plan_json_holds_them(plan):
    # The paper's gripper has fixed fingers: no events. A plan with one reads it back.
    assert plan.events == []
    data = json.loads(plan.to_json())
    event = {
        "segment": 1,
        "time": 1.25,
        "duration_s": 0.31,
        "arm": "left_arm",
        "kind": "close",
        "width_m": 0.021,
        "joints": ["left_finger_joint"],
        "values": [0.0105],
    }
    data["events"] = [event]
    again = tetherplan.Plan.from_json(json.dumps(data))
    assert again.events == [event]
    assert pickle.loads(pickle.dumps(again)).events == [event]
    # Format 3's events had no duration (the fingers jumped): read as 0.
    del event["duration_s"]
    data["events"] = [event]
    assert tetherplan.Plan.from_json(json.dumps(data)).events == [{**event, "duration_s": 0.0}]


def test_a_segment_pickles_with_its_plan(plan):
    segment = plan.segments[2]
    again = pickle.loads(pickle.dumps(segment))
    assert again.name == segment.name and again.kind == segment.kind
    np.testing.assert_array_equal(again.waypoints, segment.waypoints)
    assert plan[-1].name == plan.segments[-1].name
    with pytest.raises(IndexError):
        plan[len(plan)]


def test_an_uncertified_plan_says_where_and_which_check_failed(scene):
    # Unconstrained, a goal rolled 80° bends the cable past the threshold while carrying.
    goal = tetherplan.pose([0.42, 0.12, 1.36], [1.4, 0.0, 0.0])
    plan = scene.plan(arm="left_arm", mode="unconstrained", goal=goal)
    assert not plan.certified
    failure = plan.failure
    assert isinstance(failure, tetherplan.Failure)
    assert failure.check in CHECKS
    assert 0 <= failure.segment < len(plan.segments)
    segment = plan.segments[failure.segment]
    assert not segment.certified and segment.failure == failure
    assert 0.0 <= failure.waypoint <= segment.waypoints.shape[0] - 1
    assert failure.detail and failure.detail in str(failure)
    assert str(failure).startswith(f"{failure.check} in segment {failure.segment} at waypoint ")
    assert all(s.failure is None for s in plan.segments[: failure.segment])
    # Through the JSON too.
    assert pickle.loads(pickle.dumps(plan)).failure == failure


@pytest.mark.parametrize(
    "cls",
    [tetherplan.Error, tetherplan.SceneError, tetherplan.PlannerError, tetherplan.NoPlanError,
     tetherplan.CancelledError, tetherplan.PlanTimeoutError],
)
def test_every_exception_class_round_trips_through_pickle(cls):
    again = pickle.loads(pickle.dumps(cls("the message")))
    assert type(again) is cls and str(again) == "the message"
    assert cls.__module__ == "tetherplan" and getattr(tetherplan, cls.__name__) is cls


def test_no_plan_cause_is_the_librarys_enum():
    causes = list(tetherplan.NoPlanCause)
    assert len(causes) == 10 and tetherplan.NoPlanCause.MOTION_NOT_FOUND == "motion_not_found"
    assert all(isinstance(c, str) and c.value == c.name.lower() == str(c) for c in causes)
    assert pickle.loads(pickle.dumps(tetherplan.NoPlanCause.NO_ROUTE)) is tetherplan.NoPlanCause.NO_ROUTE


def test_a_raised_no_plan_error_keeps_its_cause_through_pickle(scene):
    with pytest.raises(tetherplan.NoPlanError) as raised:
        scene.plan_pose("left_arm", tetherplan.pose([3.0, 0.0, 1.2], [0.0, 0.0, 0.0]))
    assert raised.value.cause is tetherplan.NoPlanCause.NO_IK_AT_GOAL
    again = pickle.loads(pickle.dumps(raised.value))
    assert type(again) is tetherplan.NoPlanError and again.cause is tetherplan.NoPlanCause.NO_IK_AT_GOAL


def test_a_raised_library_error_round_trips_through_pickle(scene):
    with pytest.raises(tetherplan.PlannerError) as raised:
        scene.plan(planner="NoSuchPlanner")
    again = pickle.loads(pickle.dumps(raised.value))
    assert type(again) is tetherplan.PlannerError and str(again) == str(raised.value)
