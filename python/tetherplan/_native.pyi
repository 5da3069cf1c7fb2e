"""Type stubs of tetherplan's extension module (the package ``tetherplan`` re-exports it).

Units: metres, radians (configurations), seconds, newton-metres; angles given in degrees say
so in their names (``*_deg``). Poses are 4×4 homogeneous matrices in the scene's world frame.
"""

from collections.abc import Mapping, Sequence
from enum import Enum
from os import PathLike
from typing import Literal, TypedDict, Union, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "CancelToken",
    "CancelledError",
    "Error",
    "Failure",
    "NoPlanCause",
    "NoPlanError",
    "Plan",
    "PlanTimeoutError",
    "PlannerError",
    "Scene",
    "SceneError",
    "Segment",
    "WorldBuilder",
    "planner_parameters",
    "planners",
    "pose",
]

_FloatArray = npt.NDArray[np.float64]
"""A float64 numpy array."""

_PoseLike = npt.ArrayLike
"""Anything numpy turns into a 4×4 homogeneous matrix."""

_Configuration = Union[npt.ArrayLike, Mapping[str, npt.ArrayLike]]
"""A full robot configuration (rad, `joint_names` order), or a dict from arm names to their
joint values (the other arms at home)."""

_ParamValue = Union[str, int, float, bool]
"""An OMPL parameter's value."""

_Shape = Mapping[str, object]
"""A shape as a scene file writes it: "type" ("box", "cylinder", "sphere", "capsule" or
"mesh"), the kind's own keys and an optional "pose" (4×4)."""

_Mode = Literal["constrained", "unconstrained"]

class _Trajectory(TypedDict):
    """`Plan.trajectory`'s arrays, n samples."""

    time: _FloatArray
    position: _FloatArray
    velocity: _FloatArray
    acceleration: _FloatArray
    segment: npt.NDArray[np.int64]

class _GripEvent(TypedDict):
    """One of `Plan.events`: a gripper closing on the tool or opening."""

    segment: int
    time: float
    duration_s: float
    arm: str
    kind: Literal["close", "open"]
    width_m: float
    joints: list[str]
    values: list[float]

class Error(Exception):
    """Any error of tetherplan; the message is the library's."""

class SceneError(Error):
    """A scene, robot, mesh or planner-configuration file (or a value in it) is invalid."""

class PlannerError(Error):
    """An unknown planner or parameter, a malformed query, or an OMPL failure."""

class NoPlanCause(str, Enum):
    """Why planning found no plan: the library's kinds of failure (`tetherplan::error::
    NoPlanCause`). A `str` enum: each value is the cause's name as the plan JSON spells it
    (`NoPlanCause.MOTION_NOT_FOUND == "motion_not_found"`), and `str()` gives it."""

    def __new__(cls, value: str) -> NoPlanCause:
        """The member whose value is `value` (a cause's name, as the plan JSON spells it)."""

    NO_GRASPS = "no_grasps"
    """The task has no grasps to try."""
    THETA_AT_GOAL = "theta_at_goal"
    """θ at the goal pose is above the threshold (constrained): no grasp can help."""
    NO_IK_AT_START = "no_ik_at_start"
    """No arm has a valid IK branch with a straight approach at the start for any grasp."""
    NO_IK_AT_GOAL = "no_ik_at_goal"
    """No arm can hold the tool at the goal (or reach a pose goal) with a valid IK branch."""
    INVALID_START = "invalid_start"
    """A state before a motion is already invalid (in collision, or θ past the threshold)."""
    JOINT_WALL = "joint_wall"
    """A turn that no state can pass separates the start from every goal branch."""
    MOTION_NOT_FOUND = "motion_not_found"
    """The sampling planner found no motion within its budget."""
    REFUSED = "refused"
    """The independent certifier refused a planned motion."""
    NO_ROUTE = "no_route"
    """The regrasp graph has no route left from the start to the goal."""
    MOTION_BUDGET = "motion_budget"
    """Motion planning failed as many times as the regrasp planner allows."""

class NoPlanError(Error):
    """Planning ran and found no plan; the message says which motion failed and why."""

    cause: NoPlanCause
    """The kind of failure (every `NoPlanError` tetherplan raises has one)."""

class CancelledError(Error):
    """Planning was cancelled through a `CancelToken`, or stopped at its time limit."""

class PlanTimeoutError(CancelledError):
    """Planning stopped at the whole call's time limit `timeout_s`."""

@final
class CancelToken:
    """A flag that stops the plans given it, from any thread."""

    def __new__(cls) -> CancelToken: ...
    def cancel(self) -> None:
        """Cancels every plan given this token, now and later; safe from any thread."""
    @property
    def cancelled(self) -> bool:
        """Whether `cancel()` was called (a token is never reset)."""

@final
class Failure:
    """The independent checker's first failed check."""

    @property
    def check(self) -> str:
        """"joint_limits", "continuity", "collision", "theta", "cable_before_grasp" or
        "cable_after_grasp"."""
    @property
    def segment(self) -> int:
        """Index of the failed segment in `Plan.segments`."""
    @property
    def waypoint(self) -> float:
        """Where along the segment, in rows of `Segment.path` (fractional between two)."""
    @property
    def detail(self) -> str:
        """What touched what, or the value out of range."""
    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...

@final
class Segment:
    """One motion of one arm in a plan."""

    @property
    def name(self) -> str:
        """Readable name, for example "left_arm transfer"."""
    @property
    def kind(self) -> Literal["transit", "approach", "transfer", "retreat", "close", "open"]:
        """What the segment does ("close", "open": the arm stands still while its fingers move)."""
    @property
    def arm(self) -> str:
        """The arm (planning group) that moves."""
    @property
    def gripper_closed(self) -> bool:
        """Whether the moving arm's gripper is closed."""
    @property
    def tool(self) -> dict[str, object]:
        """{"state": "resting", "pose": 4×4} or {"state": "held", "arm": str, "grasp": 4×4}."""
    @property
    def path(self) -> _FloatArray:
        """(M, joints) the certified polyline's full configurations (rad); `Failure.waypoint`
        counts in its rows; 0 rows in plans of format 1."""
    @property
    def blends(self) -> _FloatArray:
        """(M,) the blend length (rad) at each row of `path`; 0 where the curve stops."""
    @property
    def waypoints(self) -> _FloatArray:
        """(N, joints) samples of the timed curve: full configurations (rad)."""
    @property
    def times(self) -> _FloatArray:
        """(N,) s from the start of the plan."""
    @property
    def velocities(self) -> _FloatArray:
        """(N, joints) rad/s."""
    @property
    def theta_deg(self) -> _FloatArray:
        """(N,) the cable's angle θ (degrees)."""
    @property
    def torques(self) -> _FloatArray:
        """(N, arm joints) N·m on the holding arm; (N, 0) while the tool rests."""
    @property
    def certified(self) -> bool:
        """True when the independent checker certified this segment."""
    @property
    def failure(self) -> Failure | None:
        """This segment's failed check; None when certified."""
    @property
    def max_theta_deg(self) -> float:
        """Largest θ (degrees) met while the tool moved in this segment; 0 when it did not."""
    def __reduce__(self) -> tuple[object, tuple[Plan, int]]: ...

@final
class Plan:
    """A plan: its segments in execution order and the independent checker's verdict."""

    @property
    def certified(self) -> bool:
        """True only when the independent checker certified every segment."""
    @property
    def constrained(self) -> bool:
        """Whether the tether constraints (θ, the cable as an obstacle) applied while planning."""
    @property
    def joint_names(self) -> list[str]:
        """The robot's joint names: the column order of every (N, joints) array."""
    @property
    def segments(self) -> list[Segment]:
        """The segments, in execution order."""
    @property
    def failure(self) -> Failure | None:
        """The first failed check of the whole plan; None when certified."""
    @property
    def planning_time_s(self) -> float:
        """Wall-clock planning time (s), certification included."""
    @property
    def repairs(self) -> list[str]:
        """What failed before this plan was found, in order."""
    @property
    def events(self) -> list[_GripEvent]:
        """The grippers' close and open events in order (empty for fixed fingers)."""
    @property
    def duration(self) -> float:
        """Total duration (s) of the timed plan."""
    @property
    def max_theta_deg(self) -> float:
        """Largest θ (degrees) over the segments in which the tool moves."""
    def to_json(self) -> str:
        """The plan as the CLI's `plan.json` holds it."""
    @staticmethod
    def from_json(text: str) -> Plan:
        """The plan of a JSON text as `to_json` writes it; `ValueError` naming what is wrong."""
    def sample(self, t: float) -> tuple[_FloatArray, _FloatArray]:
        """(q, qdot) at `t` s from the start (clamped to [0, `duration`]): two (joints,)
        arrays, rad and rad/s, in `joint_names` order."""
    def trajectory(self, period_s: float) -> _Trajectory:
        """The plan sampled every `period_s` s (the last sample at `duration`): "time" (n,) s;
        "position" (n, joints) rad, "velocity" rad/s, "acceleration" rad/s²; "segment" (n,)
        int64, the segment of each sample (at a boundary, the later one)."""
    def __reduce__(self) -> tuple[object, tuple[str]]: ...
    def __len__(self) -> int: ...
    def __getitem__(self, key: int, /) -> Segment: ...

@final
class Scene:
    """A scene: robot, arms, tool, balancer and cable, obstacles, task and planner settings."""

    @staticmethod
    def load(path: str | PathLike[str]) -> Scene:
        """Reads, validates and builds the scene file (TOML) at `path`; `SceneError` naming
        the file and field when it is invalid."""
    @property
    def arms(self) -> list[str]:
        """The arms (planning group names)."""
    @property
    def joint_names(self) -> list[str]:
        """The robot's movable joints: the order of every full configuration."""
    @property
    def home(self) -> _FloatArray:
        """(joints,) rad."""
    @property
    def tool_start(self) -> _FloatArray:
        """The tool's pose (4×4, world) at the start, hanging from the balancer."""
    @property
    def goal(self) -> _FloatArray:
        """The tool's goal pose (4×4, world) of the scene's task."""
    @property
    def grasps(self) -> list[str]:
        """The task's candidate grasps (names), in the order they are tried."""
    @property
    def threshold_deg(self) -> float:
        """The cable's bending threshold θ (degrees)."""
    def plan(
        self,
        *,
        arm: str | None = None,
        mode: _Mode | None = None,
        planner: str | None = None,
        params: Mapping[str, _ParamValue] | None = None,
        seed: int | None = None,
        time_limit_s: float | None = None,
        max_iterations: int | None = None,
        simplify: bool | None = None,
        straight_first: bool | None = None,
        start: _Configuration | None = None,
        end: _Configuration | None = None,
        goal: _PoseLike | None = None,
        cancel: CancelToken | None = None,
        timeout_s: float | None = None,
    ) -> Plan:
        """Plans the scene's task (each argument defaults to the scene's value): by default
        the dual-arm regrasp planner, `arm` one arm alone. `start` and `end` are full
        configurations (rad; default home, and no end move); `goal` the tool's goal pose
        (4×4, world); `time_limit_s` per motion, `timeout_s` for the whole call (s). The GIL
        is released. Raises `NoPlanError`, `PlannerError`, `CancelledError`
        (`PlanTimeoutError`), or `ValueError` for a malformed argument."""
    def arm_joint_indices(self, arm: str) -> list[int]:
        """The indices in `joint_names` of arm `arm`'s joints, base to tip."""
    def fk(self, arm: str, q_arm: npt.ArrayLike) -> _FloatArray:
        """The TCP's 4×4 world pose at the arm's joint values (rad)."""
    def ik(
        self, arm: str, tcp_pose: _PoseLike, reference: npt.ArrayLike | None = None
    ) -> list[_FloatArray]:
        """Valid IK solutions, (arm joints,) rad each, nearest to `reference` first."""
    def is_valid(
        self,
        q: _Configuration,
        tool: str | None = "resting",
        holder: str | None = None,
        *,
        mode: _Mode | None = None,
    ) -> tuple[bool, str | None]:
        """Whether the full configuration `q` (rad, (joints,)) is valid as the planner's
        checker sees it: `(True, None)` or `(False, reason)`. `tool` is "resting", a grasp
        name, the tool held by `holder` (an arm), or None (no tool and no cable)."""
    def plan_qpos(
        self,
        arm: str,
        goal_q: npt.ArrayLike,
        *,
        start: _Configuration | None = None,
        tool: str | None = "resting",
        mode: _Mode | None = None,
        planner: str | None = None,
        params: Mapping[str, _ParamValue] | None = None,
        seed: int | None = None,
        time_limit_s: float | None = None,
        cancel: CancelToken | None = None,
        timeout_s: float | None = None,
    ) -> Plan:
        """Plans arm `arm` from `start` (the whole robot's configuration, rad, (joints,);
        default home) to its joint values `goal_q` (rad, (arm joints,)): a certified plan of
        one segment. `tool` is "resting" (at `tool_start`), a grasp name held by `arm`, or
        None (no tool and no cable).
        Raises `NoPlanError` (invalid start or goal, no motion) or `ValueError`."""
    def plan_pose(
        self,
        arm: str,
        tcp_pose: _PoseLike,
        *,
        start: _Configuration | None = None,
        tool: str | None = "resting",
        mode: _Mode | None = None,
        planner: str | None = None,
        params: Mapping[str, _ParamValue] | None = None,
        seed: int | None = None,
        time_limit_s: float | None = None,
        cancel: CancelToken | None = None,
        timeout_s: float | None = None,
    ) -> Plan:
        """Plans arm `arm` from `start` to TCP pose `tcp_pose` (4×4, world), to whichever
        valid IK solution the planner reaches; as `plan_qpos`, and `NoPlanError` also when
        no IK solution is valid there."""
    def __reduce__(self) -> tuple[object, tuple[str, dict[str, bytes], str]]: ...

@final
class WorldBuilder:
    """Builds a scene from its parts; every method but `build` returns the builder."""

    def __new__(cls) -> WorldBuilder: ...
    def urdf_file(self, path: str | PathLike[str]) -> WorldBuilder:
        """The robot from the URDF file at `path` (mesh files relative to its folder)."""
    def urdf(self, text: str, base_dir: str | PathLike[str] | None = None) -> WorldBuilder:
        """The robot from URDF text, mesh files relative to `base_dir` (default: the working
        directory)."""
    def srdf_file(self, path: str | PathLike[str]) -> WorldBuilder:
        """Link pairs never checked against each other, from the SRDF file at `path`."""
    def srdf(self, text: str) -> WorldBuilder:
        """As `srdf_file`, from SRDF text."""
    def group(
        self,
        name: str,
        *,
        base_link: str,
        tip_link: str,
        ik: Literal["ur", "numeric"],
        home_deg: Sequence[float],
        max_acceleration_deg_s2: float | None = None,
    ) -> WorldBuilder:
        """Adds an arm: the chain `base_link` to `tip_link` (the TCP), its IK solver, its home
        (degrees, one per joint) and acceleration limit (°/s², default 180)."""
    def tool(
        self,
        name: str,
        *,
        mass_kg: float,
        connection_point: Sequence[float],
        shapes: Sequence[_Shape],
        start: _PoseLike,
        center_of_mass: Sequence[float] | None = None,
    ) -> WorldBuilder:
        """The tethered tool: mass (kg), cable connection point and centre of mass (tool
        frame, m, 3 values), collision shapes (tool frame) and start pose (4×4, world)."""
    def balancer(
        self,
        *,
        anchor: Sequence[float],
        reference: Literal["world_z", "cable"] | None = None,
        threshold_deg: float | None = None,
        tension_n: float | None = None,
        cable_radius: float | None = None,
        grasp_clearance: float | None = None,
    ) -> WorldBuilder:
        """The tool balancer: its cable's exit point `anchor` (world, m); θ's reference and
        largest value (degrees), the cable's tension (N) and radius (m), the grasp
        clearance (m); each by default as the scene file's."""
    def obstacle(self, name: str, shape: _Shape) -> WorldBuilder:
        """Adds a static obstacle (a shape dict, its pose in the world)."""
    def planning_margin(self, margin: float) -> WorldBuilder:
        """How much (m) the planner's checker grows the scene and the cable (default 0.005)."""
    def build(
        self,
        goal: _PoseLike,
        *,
        grasps: Mapping[str, _PoseLike] | None = None,
        sampled_grasps: int | None = None,
        mode: _Mode | None = None,
        approach_distance: float | None = None,
    ) -> Scene:
        """The scene whose task brings the tool from its start to `goal` (4×4, world), with
        `grasps` (names to TCP poses in the tool frame, 4×4) then up to `sampled_grasps`
        sampled ones; `approach_distance` in m. `SceneError` for a missing or invalid part."""

def planners() -> list[str]:
    """The names of every OMPL planner tetherplan can run."""

def planner_parameters(name: str) -> list[str]:
    """The parameters of the OMPL planner `name`, as its ParamSet names them."""

def pose(xyz: Sequence[float], rpy: Sequence[float]) -> _FloatArray:
    """A 4×4 pose from a translation (m) and roll, pitch, yaw (rad)."""
