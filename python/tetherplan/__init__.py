"""tetherplan: dual-arm regrasp planning of tethered tools hanging from a tool balancer.

Load a scene (or build one with ``WorldBuilder``), plan, read the certified plan's arrays::

    import tetherplan
    scene = tetherplan.Scene.load("assets/scenes/paper.toml")
    plan = scene.plan(mode="constrained", planner="RRTConnect", seed=1)
    assert plan.certified
    q = plan.segments[0].waypoints   # numpy array, (waypoints, joints)
    traj = plan.trajectory(0.01)     # {"time", "position", "velocity", "acceleration", "segment"}
    later = scene.plan(start=plan.segments[-1].waypoints[-1])   # from where the arms stopped

Arm-level calls, as mplib's planner has them (``start`` is the whole robot's configuration,
a goal the arm's own joints)::

    left = scene.arm_joint_indices("left_arm")
    plan = scene.plan_qpos("left_arm", goal_q, start=q_now)
    plan = scene.plan_pose("left_arm", tcp_pose, start=q_now, tool="front")  # tool in hand
    solutions = scene.ik("left_arm", tcp_pose)
    valid, why = scene.is_valid(q_now)

Units: metres, radians, seconds, newton-metres; angles in degrees say so in their names
(``*_deg``). Poses are 4×4 homogeneous matrices in the scene's world frame; configurations
are float64 arrays.

Planning releases the GIL: Python threads plan in parallel; a ``CancelToken`` stops a plan
from another thread and ``timeout_s`` bounds a whole call. ``Plan``, ``Segment`` and
``Scene`` pickle (a scene with the contents of its files, so another machine rebuilds it).
Errors are ``tetherplan.Error`` and its subclasses ``SceneError``, ``PlannerError``,
``NoPlanError`` (its ``cause`` a ``NoPlanCause``, a string enum of the library's causes),
``CancelledError`` (and its ``PlanTimeoutError``), with the library's messages; a malformed
argument is a ``ValueError`` naming it.
"""

from ._native import (
    CancelledError,
    CancelToken,
    Error,
    Failure,
    NoPlanCause,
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
    "NoPlanCause",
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
