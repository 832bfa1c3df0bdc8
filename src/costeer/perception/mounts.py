"""Where the sensors sit on a robot, as data: a head with a depth camera and a spinning LIDAR.

The DRC's Atlas carried a MultiSense SL head (stereo camera + a Hokuyo LIDAR spinning about
the head's forward axis) and chest cameras. The wheelchair gets the same pair on a mast over
the user's left shoulder, looking down at the table, and a lower "chest" camera on the
wheelchair's front. Mount poses are in the robot instance's frame (origin on the floor below
the seat, +X ahead, +Z up: docs/conventions.md).

Sensor frames follow the optical convention: +Z along the view, +X right, +Y down in the image.
A LIDAR's frame has +X along its spin axis (forward).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from costeer.geometry import Pose

__all__ = ["DEFAULT_SENSORS", "CameraSpec", "LidarSpec", "SensorSet", "look_at"]


@dataclass(frozen=True)
class CameraSpec:
    """A depth + colour camera with a pinhole model and a depth noise model."""

    name: str
    T_robot_sensor: Pose
    """Optical frame in the robot instance's frame (+Z forward, +Y down)."""
    width: int = 640
    height: int = 480
    fovy_rad: float = np.radians(58.0)
    """Vertical field of view [rad]."""
    range_m: tuple[float, float] = (0.2, 4.0)
    """Depth readings outside are dropped (no return)."""
    noise_sd_m: tuple[float, float] = (0.001, 0.0025)
    """Depth noise standard deviation ``a + b z^2`` [m] (structured light grows with z^2)."""
    dropout: float = 0.02
    """Fraction of pixels with no depth return."""


@dataclass(frozen=True)
class LidarSpec:
    """A planar scanner spinning about its +X axis (a Hokuyo UTM-30LX on a MultiSense SL)."""

    name: str
    T_robot_sensor: Pose
    rays: int = 1081
    fov_rad: float = np.radians(270.0)
    """Angular span of one scan in its plane, centred on +X [rad]."""
    scan_rate_hz: float = 40.0
    spin_rate_rad_s: float = np.pi / 2
    """Rotation of the scan plane about +X: a half turn (full coverage) in 2 s."""
    range_m: tuple[float, float] = (0.1, 30.0)
    noise_sd_m: float = 0.01
    """Range noise standard deviation [m] (the UTM-30LX's is 10-30 mm)."""
    dropout: float = 0.01


@dataclass(frozen=True)
class SensorSet:
    """The sensors of one robot."""

    cameras: tuple[CameraSpec, ...]
    lidars: tuple[LidarSpec, ...]

    def camera(self, name: str) -> CameraSpec:
        from costeer.errors import InputError, format_choices

        for c in self.cameras:
            if c.name == name:
                return c
        names = [c.name for c in self.cameras]
        raise InputError(f"unknown camera {name!r}; {format_choices(name, names, 'cameras')}")


def look_at(eye_m: tuple[float, float, float], target_m: tuple[float, float, float],
            *, x_axis_forward: bool = False) -> Pose:
    """A sensor frame at ``eye`` looking at ``target`` with the image upright (+Y down).

    ``x_axis_forward`` gives a LIDAR frame instead (+X to the target, +Z up-ish).
    """
    eye, target = np.asarray(eye_m, float), np.asarray(target_m, float)
    forward = (target - eye) / np.linalg.norm(target - eye)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    down = np.cross(forward, right)
    if x_axis_forward:
        R = np.column_stack([forward, -right, -down])
    else:
        R = np.column_stack([right, down, forward])
    return Pose(R, eye)


_HEAD_EYE = (-0.15, 0.30, 1.70)
_HEAD_TARGET = (0.78, -0.15, 0.72)

DEFAULT_SENSORS = SensorSet(
    cameras=(
        CameraSpec("head", look_at(_HEAD_EYE, _HEAD_TARGET)),
        CameraSpec("chest", look_at((0.30, 0.10, 0.75), (0.80, -0.10, 0.80)),
                   fovy_rad=np.radians(70.0)),
    ),
    lidars=(LidarSpec("head_lidar", look_at(_HEAD_EYE, _HEAD_TARGET, x_axis_forward=True)),),
)
"""The wheelchair's sensor head (mast over the user's left shoulder) and chest camera."""
