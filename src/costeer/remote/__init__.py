"""The split deployment: the robot-side process and a minimal operator side over LCM."""

from costeer.remote.bus import Bus, now_us
from costeer.remote.guard import GuardedRobot, Shutdown
from costeer.remote.robot_side import RobotSideConfig, serve_robot
from costeer.remote.station_side import StationReport, StationRun, run_station

__all__ = [
    "Bus",
    "GuardedRobot",
    "RobotSideConfig",
    "Shutdown",
    "StationReport",
    "StationRun",
    "now_us",
    "run_station",
    "serve_robot",
]
