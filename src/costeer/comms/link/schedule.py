"""Band schedules: named link settings and a timed list of them (the DRC swapped each minute)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from costeer.comms.link.params import LinkParams
from costeer.errors import InputError, SourceLocation, format_choices, read_source

__all__ = ["DRC_BANDS", "BandStep", "Schedule", "load_schedule", "parse_schedule"]

DRC_BANDS: dict[str, dict[str, float]] = {
    "1mbps-50ms": {"rate_bps": 1_000_000.0, "delay_s": 0.050},
    "100kbps-500ms": {"rate_bps": 100_000.0, "delay_s": 0.500},
}
"""The DRC Trials' two bands (one-way latency), swapped once a minute during the runs."""


@dataclass(frozen=True)
class BandStep:
    """Hold one band's settings for a time."""

    band: str
    for_s: float
    settings: dict[str, Any]


@dataclass(frozen=True)
class Schedule:
    """Steps applied in turn from the start of the link; ``repeat`` loops them."""

    steps: tuple[BandStep, ...]
    repeat: bool = False

    def at(self, t_s: float) -> BandStep | None:
        """The step in force ``t_s`` seconds after the start (None once a one-shot ends)."""
        period = sum(s.for_s for s in self.steps)
        if period <= 0:
            return None
        if self.repeat:
            t_s %= period
        for step in self.steps:
            if t_s < step.for_s:
                return step
            t_s -= step.for_s
        return None


def load_schedule(path: str | Path) -> Schedule:
    """Read a schedule file (YAML: ``bands``, ``schedule``, ``repeat``)."""
    path = Path(path)
    text = read_source(path, "schedule", form="YAML text")
    return parse_schedule(text, str(path))


def parse_schedule(text: str, source: str = "<string>") -> Schedule:
    """Validate schedule text; errors name the file, line and column of the bad entry."""
    from costeer.world.load import load_yaml

    data, marks = load_yaml(text, source)

    def fail(message: str, path: tuple[Any, ...]) -> InputError:
        return InputError(message, SourceLocation.of(source, *marks.get(path)))

    if not isinstance(data, dict):
        raise fail("a schedule is a mapping with keys bands, schedule, repeat", ())
    unknown = set(data) - {"bands", "schedule", "repeat"}
    if unknown:
        key = sorted(unknown)[0]
        raise fail(f"unknown key {key!r}; " + format_choices(key, ["bands", "schedule", "repeat"],
                                                               "keys"), (key, "__key__"))
    bands = dict(DRC_BANDS)
    for name, settings in (data.get("bands") or {}).items():
        if not isinstance(settings, dict):
            raise fail(f"band {name!r}: expected a mapping of link settings", ("bands", name))
        try:
            LinkParams().with_changes(settings, f"band {name!r}")
        except InputError as exc:
            raise fail(exc.message, ("bands", name)) from None
        bands[str(name)] = settings
    steps = []
    for i, entry in enumerate(data.get("schedule") or []):
        if not isinstance(entry, dict) or "band" not in entry or "for_s" not in entry:
            raise fail("a schedule step is {band: NAME, for_s: SECONDS}", ("schedule", i))
        band = str(entry["band"])
        if band not in bands:
            raise fail(f"unknown band {band!r}; " + format_choices(band, bands, "bands"),
                       ("schedule", i, "band"))
        steps.append(BandStep(band, float(entry["for_s"]), dict(bands[band])))
    if not steps:
        raise fail("the schedule has no steps", ("schedule",))
    return Schedule(tuple(steps), bool(data.get("repeat", False)))
