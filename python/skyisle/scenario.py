"""Scenarios from Python: files, JSON text, dicts; overrides by field name.

Field names are those of the scenario JSON (docs/scenario-reference.md); a nested
field is written with ``__`` in keyword overrides (``combat__damage=50``) or with
dots in a dict (``{"combat.damage": 50}``). Problems raise ``ValueError`` naming
the file and the field.
"""
from __future__ import annotations

import json
import os

from . import _core


class Scenario:
    """A validated scenario: ``source`` (file name), ``json`` (canonical text), ``data`` (dict)."""

    def __init__(self, canonical_json: str, source: str):
        self.json = canonical_json
        self.source = source
        self.data = json.loads(canonical_json)

    @property
    def name(self):
        return self.data.get("name", "")

    def team_size(self, team: int) -> int:
        return int(self.data["teams"]["red" if team == 0 else "blue"]["size"])

    def with_overrides(self, overrides=None, **kw) -> "Scenario":
        """A copy with fields replaced; raises ValueError for unknown or invalid fields."""
        items = dict(overrides or {})
        items.update({k.replace("__", "."): v for k, v in kw.items()})
        if not items:
            return self
        data = json.loads(self.json)
        for dotted, value in items.items():
            node = data
            parts = dotted.split(".")
            for i, part in enumerate(parts):
                key = int(part) if isinstance(node, list) and part.isdigit() else part
                last = i == len(parts) - 1
                if isinstance(node, dict):
                    if key not in node:
                        raise ValueError(f"{self.source}: override {dotted!r}: no field {'.'.join(parts[:i + 1])!r}"
                                         f" (fields here: {', '.join(sorted(node))})")
                elif isinstance(node, list):
                    if not isinstance(key, int) or key >= len(node):
                        raise ValueError(f"{self.source}: override {dotted!r}: {'.'.join(parts[:i])} has "
                                         f"{len(node)} entries")
                else:
                    raise ValueError(f"{self.source}: override {dotted!r}: {'.'.join(parts[:i])} is not an object")
                if last:
                    node[key] = value
                else:
                    node = node[key]
        return _parse(json.dumps(data), f"{self.source} (with overrides {', '.join(items)})")

    def save(self, path: str) -> None:
        _core.save_scenario_file(self.json, os.fspath(path))

    def __repr__(self):
        return f"Scenario({self.name!r} from {self.source}, {self.team_size(0)} v {self.team_size(1)})"


def _raise(source, problems):
    raise ValueError("\n".join(f"{source}: {p}: {m}" for p, m in problems) or f"{source}: invalid scenario")


def _parse(text: str, source: str) -> Scenario:
    canonical, problems = _core.parse_scenario(text, source)
    if canonical is None:
        _raise(source, problems)
    return Scenario(canonical, source)


def load_scenario(scenario, **overrides) -> Scenario:
    """Scenario from a path, a JSON string, a dict or a Scenario; ``overrides`` as above."""
    if isinstance(scenario, Scenario):
        s = scenario
    elif isinstance(scenario, dict):
        s = _parse(json.dumps(scenario), "<dict>")
    elif isinstance(scenario, (str, os.PathLike)):
        text = os.fspath(scenario)
        if text.lstrip().startswith("{"):
            s = _parse(text, "<string>")
        else:
            if not os.path.exists(text):
                raise ValueError(f"{text}: scenario file not found")
            canonical, problems = _core.load_scenario_file(text)
            if canonical is None:
                _raise(text, problems)
            s = Scenario(canonical, text)
    else:
        raise ValueError(f"scenario: expected a path, JSON text, dict or Scenario, got {type(scenario).__name__}")
    return s.with_overrides(**overrides) if overrides else s


def validate(scenario):
    """Problems of a scenario file / JSON text / dict as a list of (path, message); [] when valid."""
    if isinstance(scenario, Scenario):
        return []
    if isinstance(scenario, dict):
        return list(_core.parse_scenario(json.dumps(scenario), "<dict>")[1])
    text = os.fspath(scenario)
    if text.lstrip().startswith("{"):
        return list(_core.parse_scenario(text, "<string>")[1])
    if not os.path.exists(text):
        return [("", f"{text}: file not found")]
    return list(_core.load_scenario_file(text)[1])
