"""tetherplan: dual-arm regrasp planning of tethered tools hanging from a tool balancer.

Load a scene, plan, read the certified plan's arrays::

    import tetherplan
    scene = tetherplan.Scene.load("assets/scenes/paper.toml")
    plan = scene.plan(mode="constrained", planner="RRTConnect", seed=1)
    assert plan.certified
    q = plan.segments[0].waypoints   # numpy array, (waypoints, joints)

Planning releases the GIL: Python threads plan in parallel. Errors are ``tetherplan.Error``
(and its subclasses ``SceneError``, ``PlannerError``, ``NoPlanError``, ``CancelledError``)
with the library's messages.
"""

from ._native import (
    CancelledError,
    Error,
    NoPlanError,
    Plan,
    PlannerError,
    Scene,
    SceneError,
    Segment,
    planner_parameters,
    planners,
    pose,
)

__all__ = [
    "CancelledError",
    "Error",
    "NoPlanError",
    "Plan",
    "PlannerError",
    "Scene",
    "SceneError",
    "Segment",
    "planner_parameters",
    "planners",
    "pose",
]
