"""Template lookup: which template models an instance, and the world seen through templates.

Templates are found by class name, in ``objects/`` next to the world file first (a user's own
objects), then in the shipped ``library/objects/``; one file per class. An instance uses the
template of its class or of its nearest ancestor. Every non-robot instance with a ``pose`` is
a physical object and needs one; an instance without a pose is symbolic only (a planning
token such as a key in a puzzle) and needs none; robots are described by their robot model.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, replace
from functools import lru_cache
from pathlib import Path
from types import MappingProxyType

from costeer.errors import SourceLocation, WorldError, format_choices
from costeer.objects.load import load_template
from costeer.objects.model import ObjectModel, Template
from costeer.objects.resolve import resolve
from costeer.resources import library_dir
from costeer.world import FrameSpec, Instance, World

__all__ = ["TemplateLibrary", "library_for", "needs_template", "object_models",
           "with_templates"]


@dataclass(frozen=True)
class TemplateLibrary:
    """Templates by class name, and the folders they came from (for messages)."""

    templates: Mapping[str, Template]
    folders: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "templates", MappingProxyType(dict(self.templates)))

    @classmethod
    def from_folders(cls, folders: Iterable[str | Path]) -> TemplateLibrary:
        """Every ``*.yaml`` of the folders; an earlier folder's class wins over a later's."""
        found: dict[str, Template] = {}
        used = []
        for folder in folders:
            folder = Path(folder)
            if not folder.is_dir():
                continue
            used.append(str(folder))
            for template in _load_folder(str(folder.resolve()), _stamp(folder)):
                found.setdefault(template.class_name, template)
        return cls(found, tuple(used))

    def template_for(self, world: World, class_name: str) -> Template | None:
        """The template of ``class_name`` or its nearest ancestor (None: there is none)."""
        for ancestor in world.ancestors(class_name):
            if ancestor in self.templates:
                return self.templates[ancestor]
        return None

    def missing(self, world: World, instance: Instance) -> WorldError:
        where = _instance_location(world, instance.name)
        chain = world.ancestors(instance.class_name)
        return WorldError(
            f"instance {instance.name!r} of class {instance.class_name!r}: no object template "
            f"for it or its ancestors ({', '.join(chain)}); "
            f"{format_choices(instance.class_name, self.templates, 'templates')} "
            f"(in {', '.join(self.folders) or 'no template folder'}; "
            "see docs/object-templates.md)", where)


def _stamp(folder: Path) -> tuple[tuple[str, float], ...]:
    return tuple(sorted((p.name, p.stat().st_mtime) for p in folder.glob("*.yaml")))


@lru_cache(maxsize=32)
def _load_folder(folder: str, stamp: tuple[tuple[str, float], ...]) -> tuple[Template, ...]:
    """The folder's templates (cached while no file changes); two files for a class: error."""
    out: dict[str, Template] = {}
    for name, _mtime in stamp:
        template = load_template(Path(folder) / name)
        if template.class_name in out:
            raise WorldError(f"two templates for class {template.class_name!r}: "
                             f"{out[template.class_name].source} and {template.source}",
                             SourceLocation.of(template.source))
        out[template.class_name] = template
    return tuple(out.values())


def library_for(world: World) -> TemplateLibrary:
    """The templates a world sees: ``objects/`` beside its file, then the shipped ones."""
    folders = []
    source = Path(world.source)
    if world.source not in ("<memory>", "<string>") and source.parent.is_dir():
        folders.append(source.parent / "objects")
    folders.append(library_dir() / "objects")
    return TemplateLibrary.from_folders(folders)


def needs_template(instance: Instance) -> bool:
    """True for a physical object: not a robot, and placed (has a pose)."""
    return not instance.is_robot and instance.pose is not None


def object_models(world: World, library: TemplateLibrary | None = None
                  ) -> dict[str, ObjectModel]:
    """The resolved model of every non-robot instance that has a template, by instance.

    An instance that needs a template (:func:`needs_template`) and has none is an error
    naming it, its place in the world file and the valid templates.
    """
    library = library or library_for(world)
    out: dict[str, ObjectModel] = {}
    for inst in world.instances.values():
        if inst.is_robot:
            continue
        template = library.template_for(world, inst.class_name)
        if template is None:
            if needs_template(inst):
                raise library.missing(world, inst)
            continue
        out[inst.name] = resolve(template, inst, world.source)
    return out


def with_templates(world: World, library: TemplateLibrary | None = None) -> World:
    """The world with each object's template frames and parameter defaults filled in.

    The world file's own frames and properties win; the result is what CATs and the motion
    check see (``micro.frames.button_contact`` exists even when the world file omits it).
    Raises the missing-template error of :func:`object_models`.
    """
    models = object_models(world, library)
    instances = dict(world.instances)
    for name, model in models.items():
        inst = instances[name]
        frames = {f: FrameSpec(f, pose) for f, pose in model.frames.items()}
        frames.update(inst.frames)
        props = {p: model.params[p] for p in model.template.parameters}
        props.update(inst.properties)
        instances[name] = replace(inst, frames=frames, properties=props)
    return replace(world, instances=instances)


def _instance_location(world: World, name: str) -> SourceLocation | None:
    """Where the instance is written in the world file (read again, on this error path)."""
    from costeer.objects.yamlpos import Located, parse_yaml

    path = Path(world.source)
    if not path.is_file():
        return None
    try:
        node = parse_yaml(path.read_text(encoding="utf-8"), world.source)
        inst = node.get("instances").get(name)  # type: ignore[union-attr]
    except (Located, AttributeError, OSError):
        return SourceLocation.of(world.source)
    if inst is None or inst.key_where is None:
        return SourceLocation.of(world.source)
    return SourceLocation(world.source, inst.key_where.line, 0)
