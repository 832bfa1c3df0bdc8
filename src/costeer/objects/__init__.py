"""Object templates as data (the DRC paper's OTDF): load, look up by class, resolve.

A template (``library/objects/<name>.yaml``, format in ``docs/object-templates.md``) describes
an object class once; compilers turn it into the MuJoCo scene (:mod:`costeer.sim`) and into
the motion engine's collision shapes (:func:`shapes_at`). Pure: no simulator imports.
"""

from costeer.objects.expr import Expr, ExprError
from costeer.objects.library import (
    TemplateLibrary,
    library_for,
    needs_template,
    object_models,
    with_templates,
)
from costeer.objects.load import load_template, parse_template
from costeer.objects.model import (
    Detent,
    FactRule,
    Frame,
    Joint,
    Latch,
    Link,
    ObjectModel,
    Parameter,
    Placement,
    Region,
    Shape,
    StartState,
    Support,
    Template,
)
from costeer.objects.resolve import parameters_of, resolve
from costeer.objects.shapes import PlacedShape, link_poses, shapes_at
from costeer.objects.state import (
    ObjectState,
    initial_state,
    object_facts,
    resting_on,
    rests_on,
)

__all__ = [
    "Detent",
    "Expr",
    "ExprError",
    "FactRule",
    "Frame",
    "Joint",
    "Latch",
    "Link",
    "ObjectModel",
    "ObjectState",
    "Parameter",
    "PlacedShape",
    "Placement",
    "Region",
    "Shape",
    "StartState",
    "Support",
    "Template",
    "TemplateLibrary",
    "initial_state",
    "library_for",
    "link_poses",
    "load_template",
    "needs_template",
    "object_facts",
    "object_models",
    "parameters_of",
    "parse_template",
    "resolve",
    "resting_on",
    "rests_on",
    "shapes_at",
    "with_templates",
]
