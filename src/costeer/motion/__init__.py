"""The optimization-based IK and trajectory engine (DRC paper, section 4).

Motion requirements are a list of constraints from the library (:mod:`.constraints`); SNOPT
turns them into one configuration (:func:`solve_ik`) or a smooth knot trajectory
(:func:`solve_trajectory`). :func:`solve_relaxed` widens pose constraints step by step until a
solution exists (Figure 9); :func:`explain_infeasible` names the constraints in conflict.
Planner classes (:mod:`.planners`) build canonical requests; :mod:`.feasibility` checks a
whole SCT before it runs.

Drake is imported only when a model is built or a problem is solved; this package is never
imported by the pure core (world, cat, symbolic, sct, geometry).
"""

from costeer.motion.constraints import (
    CHECK_SLACK,
    ComPositionConstraint,
    Constraint,
    FrameDistanceConstraint,
    GazeConstraint,
    JointLimits,
    LinearJointEquality,
    MinimumDistanceConstraint,
    OrientationConstraint,
    PoseConstraint,
    PositionConstraint,
    QuasiStaticBalance,
)
from costeer.motion.explain import Conflict, explain_infeasible
from costeer.motion.frames import WORLD_FRAME, LinkFrame, as_link_frame
from costeer.motion.ik import IkProblem, IkResult, build_ik, solve_ik
from costeer.motion.model import ROBOT_FRAME, KinematicModel, Obstacle
from costeer.motion.program import SolverOptions
from costeer.motion.relaxation import (
    Relaxation,
    RelaxationSchedule,
    RelaxedResult,
    solve_relaxed,
)
from costeer.motion.trajectory import (
    TrajectoryOptions,
    TrajectoryProblem,
    TrajectoryResult,
    build_trajectory,
    solve_trajectory,
)

__all__ = [
    "CHECK_SLACK",
    "ROBOT_FRAME",
    "WORLD_FRAME",
    "ComPositionConstraint",
    "Conflict",
    "Constraint",
    "FrameDistanceConstraint",
    "GazeConstraint",
    "IkProblem",
    "IkResult",
    "JointLimits",
    "KinematicModel",
    "LinearJointEquality",
    "LinkFrame",
    "MinimumDistanceConstraint",
    "Obstacle",
    "OrientationConstraint",
    "PoseConstraint",
    "PositionConstraint",
    "QuasiStaticBalance",
    "Relaxation",
    "RelaxationSchedule",
    "RelaxedResult",
    "SolverOptions",
    "TrajectoryOptions",
    "TrajectoryProblem",
    "TrajectoryResult",
    "as_link_frame",
    "build_ik",
    "build_trajectory",
    "explain_infeasible",
    "solve_ik",
    "solve_relaxed",
    "solve_trajectory",
]
