"""Active constraints of SCT states: closed sets of allowed poses with projection and distance.

One family per file: :class:`Cone`, :class:`Line`, :class:`Plane`, :class:`Box`,
:class:`Sphere` restrict the position of the actuated frame; :class:`OrientationLimit` bounds
the angle between one of its axes and a reference (a bottle's tilt).
"""

from costeer.geometry.constraints.base import Constraint, Unconstrained, axis_vector
from costeer.geometry.constraints.box import Box
from costeer.geometry.constraints.cone import Cone
from costeer.geometry.constraints.line import Line
from costeer.geometry.constraints.orientation import OrientationLimit
from costeer.geometry.constraints.plane import Plane
from costeer.geometry.constraints.sphere import Sphere

__all__ = [
    "Box",
    "Cone",
    "Constraint",
    "Line",
    "OrientationLimit",
    "Plane",
    "Sphere",
    "Unconstrained",
    "axis_vector",
]
