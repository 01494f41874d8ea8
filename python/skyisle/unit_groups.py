"""A VecEnv's UAVs grouped by unit type, for learners that share parameters.

A policy shared by every fighter (and another by every recon UAV) wants one
batched forward pass per type: ``observations()`` gathers each group's
observations into a ``(num_envs, units_of_type, obs_len)`` float32 array, and
``write_actions()`` scatters the matching action arrays (``continuous``
``(num_envs, units, 2)``, ``radar`` / ``jammer`` / ``attack`` ``(num_envs, units)``)
into the env's ACTION_DTYPE array. The arrays are allocated once and rewritten
in place on every call (no allocation per step).

Groups are named by type (``"fighter"``, ``"recon"``) when every UAV of that type,
red or blue, has the same observation length (both teams the same size);
otherwise by team and type (``"red_fighter"``, ``"blue_recon"``).
"""
from __future__ import annotations

import numpy as np

from .spaces import Box, Dict, MultiDiscrete

HEADS = ("radar", "jammer", "attack")


class UnitGroup:
    """One group: its slots (indices into the env's UAV axis), agents and spaces."""

    def __init__(self, name, slots, venv):
        self.name = name
        self.slots = np.asarray(slots, dtype=np.int64)
        self.agents = [venv.agents[s] for s in self.slots]
        info = [venv.slots[s] for s in self.slots]
        self.obs_size = info[0]["obs_size"]
        self.obs_names = list(info[0]["obs_names"])
        # Absolute observation columns, (units, obs_len).
        self.obs_columns = np.array([np.arange(i["obs_offset"], i["obs_offset"] + i["obs_size"]) for i in info],
                                    dtype=np.int64)
        self.choices = {h: np.array([max(i[f"{h}_choices"], 1) for i in info], dtype=np.int64) for h in HEADS}
        # Heads that carry a choice for this group (recon UAVs have no jammer or attack).
        self.heads = [h for h in HEADS if any(i[f"{h}_choices"] > 0 for i in info)]
        n, E = len(self.slots), venv.num_envs
        self.observation_space = Box(-1.0, 1.0, shape=(n, self.obs_size), dtype=np.float32)
        self.action_space = Dict({"continuous": Box(-1.0, 1.0, shape=(n, 2), dtype=np.float32),
                                  **{h: MultiDiscrete(self.choices[h]) for h in self.heads}})
        self.obs = np.zeros((E, n, self.obs_size), dtype=np.float32)
        self.actions = {"continuous": np.zeros((E, n, 2), dtype=np.float32),
                        **{h: np.zeros((E, n), dtype=np.int64) for h in self.heads}}

    def __len__(self):
        return len(self.slots)

    def __repr__(self):
        return f"UnitGroup({self.name!r}, {len(self)} units, obs {self.obs_size})"


class UnitGroups:
    """The groups of ``venv`` (a skyisle.VecEnv), by name, in slot order of their first UAV."""

    def __init__(self, venv):
        self._venv = venv
        by_type = {}
        for s, info in enumerate(venv.slots):
            by_type.setdefault(info["type"], []).append(s)
        keys = {}
        for utype, slots in by_type.items():
            sizes = {venv.slots[s]["obs_size"] for s in slots}
            if len(sizes) == 1:
                keys[utype] = slots
            else:
                for s in slots:
                    keys.setdefault(f"{venv.agents[s].split('_')[0]}_{utype}", []).append(s)
        ordered = sorted(keys.items(), key=lambda kv: kv[1][0])
        self.groups = {name: UnitGroup(name, slots, venv) for name, slots in ordered}

    def __getitem__(self, name):
        return self.groups[name]

    def __iter__(self):
        return iter(self.groups)

    def __len__(self):
        return len(self.groups)

    def keys(self):
        return self.groups.keys()

    def items(self):
        return self.groups.items()

    def observations(self):
        """{group: (num_envs, units, obs_len) float32}, gathered from the env's current
        observations into arrays reused on every call."""
        src = self._venv.observations
        for g in self.groups.values():
            np.take(src, g.obs_columns, axis=1, out=g.obs)
        return {name: g.obs for name, g in self.groups.items()}

    def action_arrays(self):
        """{group: {head: array}}: the reused arrays a policy may fill in place."""
        return {name: g.actions for name, g in self.groups.items()}

    def write_actions(self, actions=None, out=None):
        """Scatters {group: {head: array}} (default: ``action_arrays()``) into ``out``
        (default: the env's ``actions``); a head left out is written as 0."""
        out = self._venv.actions if out is None else out
        actions = self.action_arrays() if actions is None else actions
        unknown = set(actions) - set(self.groups)
        if unknown:
            raise ValueError(f"grouped actions: unknown group(s) {sorted(unknown)} (groups: {', '.join(self.groups)})")
        for name, acts in actions.items():
            g = self.groups[name]
            extra = set(acts) - {"continuous", *g.heads}
            if extra:
                raise ValueError(f"grouped actions[{name!r}]: unknown head(s) {sorted(extra)} "
                                 f"(heads: continuous, {', '.join(g.heads)})")
            cont = np.asarray(acts.get("continuous", 0.0), dtype=np.float32)
            cont = np.broadcast_to(cont, (out.shape[0], len(g), 2))
            out["roll_rate"][:, g.slots] = cont[..., 0]
            out["thrust"][:, g.slots] = cont[..., 1]
            for h in HEADS:
                out[h][:, g.slots] = acts.get(h, 0)
        return out
