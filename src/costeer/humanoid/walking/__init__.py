"""Walking in MuJoCo: ZMP preview control, swing paths, an inverse-dynamics QP controller."""

from costeer.humanoid.walking.gait import GaitOptions, GaitPlan, Phase, Reference, plan_gait
from costeer.humanoid.walking.lipm import ComPlan, zmp_preview
from costeer.humanoid.walking.replan import ReplanResult, walk_replanning
from costeer.humanoid.walking.swing import SwingPath
from costeer.humanoid.walking.walker import (
    PostureResult,
    Walker,
    WalkResult,
    move_to_posture,
    start_stance,
    walk,
)
from costeer.humanoid.walking.wbc import ControllerGains, WholeBodyController

__all__ = [
    "ComPlan",
    "ControllerGains",
    "GaitOptions",
    "GaitPlan",
    "Phase",
    "PostureResult",
    "Reference",
    "ReplanResult",
    "SwingPath",
    "WalkResult",
    "Walker",
    "WholeBodyController",
    "move_to_posture",
    "plan_gait",
    "start_stance",
    "walk",
    "walk_replanning",
    "zmp_preview",
]
