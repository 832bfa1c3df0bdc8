"""Shared helpers of the cupboard and drawer integration tests: load a kitchen world, record
the simulation's object states after every physics step, run a world end to end."""

from __future__ import annotations

from typing import Any

from costeer.pipeline import load_inputs
from costeer.resources import default_cats, library_dir
from costeer.sim.simulation import Simulation


def inputs(name: str) -> tuple[Any, Any]:
    """(world, CAT library) of ``library/kitchen/<name>.yaml``."""
    return load_inputs(library_dir() / "kitchen" / f"{name}.yaml", default_cats())[:2]


def record_objects(monkeypatch: Any) -> list[dict[str, Any]]:
    """Object states (:meth:`Simulation.object_states`) after every physics step."""
    rows: list[dict[str, Any]] = []
    step = Simulation.step

    def sim_step(self: Simulation, duration_s: float) -> None:
        step(self, duration_s)
        rows.append(self.object_states())

    monkeypatch.setattr(Simulation, "step", sim_step)
    return rows
