"""tetherplan: dual-arm regrasp planning of tethered tools hanging from a tool balancer.

Load a scene (or build one with ``WorldBuilder``), plan, read the certified plan's arrays::

    import tetherplan
    scene = tetherplan.Scene.load("assets/scenes/paper.toml")
    plan = scene.plan(mode="constrained", planner="RRTConnect", seed=1)
    assert plan.certified
    q = plan.segments[0].waypoints   # numpy array, (waypoints, joints)
    later = scene.plan(start=plan.segments[-1].waypoints[-1])   # from where the arms stopped

Planning releases the GIL: Python threads plan in parallel. Errors are ``tetherplan.Error``
(and its subclasses ``SceneError``, ``PlannerError``, ``NoPlanError``, ``CancelledError``)
with the library's messages.
"""

from ._native import (
    CancelledError,
    CancelToken,
    Error,
    Failure,
    NoPlanError,
    Plan,
    PlannerError,
    PlanTimeoutError,
    Scene,
    SceneError,
    Segment,
    WorldBuilder,
    planner_parameters,
    planners,
    pose,
)

__all__ = [
    "CancelledError",
    "CancelToken",
    "Error",
    "Failure",
    "NoPlanError",
    "Plan",
    "PlannerError",
    "PlanTimeoutError",
    "Scene",
    "SceneError",
    "Segment",
    "WorldBuilder",
    "planner_parameters",
    "planners",
    "pose",
]
