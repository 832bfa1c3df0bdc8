"""The object class models of the simulation, by class name.

Models are code (one file per class, parameterised by instance properties), not MJCF
templates: a model computes its geometry from properties (a spring sized from a force), which
a template cannot. An instance uses the model of its class or of its nearest ancestor.
"""

from __future__ import annotations

from costeer.errors import WorldError, format_choices
from costeer.sim.objects.base import BuiltObject, ObjectModel, properties
from costeer.sim.objects.bottle import BottleModel
from costeer.sim.objects.microwave import MicrowaveModel
from costeer.sim.objects.mug import MugModel
from costeer.sim.objects.table import TableModel
from costeer.world import World

__all__ = ["MODELS", "BuiltObject", "ObjectModel", "model_for", "properties"]

MODELS: dict[str, ObjectModel] = {
    "_table": TableModel(),
    "_microwave": MicrowaveModel(),
    "_mug": MugModel(),
    "_bottle": BottleModel(),
}
"""Class name -> model. Subclasses inherit their ancestor's model."""


def model_for(world: World, class_name: str) -> tuple[str, ObjectModel]:
    """The model (and the class it is registered for) that simulates ``class_name``."""
    for ancestor in world.ancestors(class_name):
        if ancestor in MODELS:
            return ancestor, MODELS[ancestor]
    raise WorldError(
        f"class {class_name!r} has no simulation model and inherits from none; "
        f"{format_choices(class_name, MODELS, 'models')}"
    )
