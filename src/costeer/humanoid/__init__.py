"""The humanoid: the G1 model and its terrains, footstep planning, walking in MuJoCo.

``footsteps`` is pure (numpy, daqp); ``scene`` and ``walking`` use MuJoCo, imported lazily.
"""

from costeer.humanoid.g1 import G1, HumanoidSpec, PreparedHumanoid, prepare_g1, prepare_humanoid
from costeer.humanoid.terrain import TERRAINS, Patch, Terrain, terrain

__all__ = ["G1", "TERRAINS", "HumanoidSpec", "Patch", "PreparedHumanoid", "Terrain",
           "prepare_g1", "prepare_humanoid", "terrain"]
