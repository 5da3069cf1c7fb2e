"""Stopping a plan from Python: a CancelToken cancelled from another thread, and the whole
call's time limit `timeout_s`."""

import os
import threading
import time
from pathlib import Path

import pytest

import tetherplan

ROOT = Path(__file__).resolve().parents[2]
SCALE = float(os.environ.get("TETHERPLAN_TEST_TIME_SCALE", "1"))
# A plan that would take far longer than the tests wait: every motion by OMPL with a tiny
# step, no iteration limit, 60 s per motion.
SLOW = {"params": {"range": 1e-4}, "time_limit_s": 60.0, "max_iterations": 0, "straight_first": False}


@pytest.fixture(scope="module")
def scene():
    return tetherplan.Scene.load(ROOT / "assets" / "scenes" / "paper.toml")


def test_a_token_cancelled_from_another_thread_stops_the_plan(scene):
    token = tetherplan.CancelToken()
    assert not token.cancelled
    timer = threading.Timer(0.3, token.cancel)
    started = time.perf_counter()
    timer.start()
    with pytest.raises(tetherplan.CancelledError, match="cancelled"):
        scene.plan(cancel=token, **SLOW)
    elapsed = time.perf_counter() - started
    timer.join()
    assert token.cancelled
    assert 0.3 <= elapsed < 0.3 + 5.0 * SCALE


def test_a_cancelled_token_stops_the_next_plan_at_once(scene):
    token = tetherplan.CancelToken()
    token.cancel()
    with pytest.raises(tetherplan.CancelledError):
        scene.plan(cancel=token)


def test_the_time_limit_raises_plan_timeout_and_leaves_the_token_alone(scene):
    token = tetherplan.CancelToken()
    started = time.perf_counter()
    with pytest.raises(tetherplan.PlanTimeoutError, match=r"^timeout_s: .* 0\.4 s") as raised:
        scene.plan(cancel=token, timeout_s=0.4, **SLOW)
    elapsed = time.perf_counter() - started
    assert isinstance(raised.value, tetherplan.CancelledError)
    assert 0.4 <= elapsed < 0.4 + 5.0 * SCALE
    # The token can still stop another plan; the time limit did not cancel it.
    assert not token.cancelled


def test_a_token_cancels_a_plan_with_a_time_limit_too(scene):
    token = tetherplan.CancelToken()
    timer = threading.Timer(0.2, token.cancel)
    timer.start()
    with pytest.raises(tetherplan.CancelledError) as raised:
        scene.plan(cancel=token, timeout_s=60.0, **SLOW)
    timer.join()
    assert type(raised.value) is tetherplan.CancelledError


def test_a_plan_within_its_time_limit_is_the_plan(scene):
    plan = scene.plan(timeout_s=60.0)
    assert plan.certified
    assert plan.to_json().count('"name"') == scene.plan().to_json().count('"name"')


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf")])
def test_a_bad_time_limit_is_a_value_error(scene, bad):
    with pytest.raises(ValueError, match="^timeout_s: "):
        scene.plan(timeout_s=bad)
