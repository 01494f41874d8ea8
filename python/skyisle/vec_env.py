"""Batched environments (PufferLib style): ``num_envs`` battles stepped in one call.

Every UAV of both teams is controlled from Python (self-play layout, as in
``skyisle bench sim``). The arrays are allocated once and written in place by the
C++ env (no copies; the GIL is released while the C++ thread pool steps):

* ``observations`` float32 (num_envs, obs_stride): slot s at columns
  ``obs_offset(s) : obs_offset(s) + obs_size(s)`` (``obs(s)`` is that view),
* ``rewards`` float32 (num_envs, num_uavs), ``terminated`` / ``truncated`` bool (num_envs,),
* ``actions`` ACTION_DTYPE (num_envs, num_uavs): fields roll_rate, thrust (float32,
  [-1, 1]), radar, jammer, attack (int16); write into it, then ``step()``.

An env whose episode ends writes its final rewards and flags, then resets itself
and writes the new episode's first observation (autoreset); ``last_metrics(k)``
has the finished episode's metrics. Env k's arena is seeded from mix_seed(seed, k).
"""
from __future__ import annotations

import numpy as np

from . import _core
from .scenario import load_scenario

ACTION_DTYPE = _core.ACTION_DTYPE


class VecEnv:
    def __init__(self, scenario, num_envs=1, seed=0, threads=0, max_steps=None, **overrides):
        if max_steps is not None:
            overrides["max_steps"] = int(max_steps)
        self.scenario = load_scenario(scenario, **overrides)
        self._core = _core.VecEnvCore(self.scenario.json, self.scenario.source, int(num_envs), int(seed),
                                      int(threads))
        self.num_envs = self._core.num_envs
        self.num_uavs = self._core.num_uavs
        self.obs_stride = self._core.obs_stride
        self.threads = self._core.threads
        self.observations = self._core.observations
        self.rewards = self._core.rewards
        self.terminated = self._core.terminated
        self.truncated = self._core.truncated
        self.actions = self._core.actions
        self.slots = [self._core.slot_info(s) for s in range(self.num_uavs)]
        n_red = self._core.team_size(0)
        self.agents = [f"red_{s}" if s < n_red else f"blue_{s - n_red}" for s in range(self.num_uavs)]
        # Upper bounds (exclusive) of each discrete head per slot, for random actions.
        self._radar_n = np.array([s["radar_choices"] for s in self.slots], dtype=np.int64)
        self._jammer_n = np.array([max(s["jammer_choices"], 1) for s in self.slots], dtype=np.int64)
        self._attack_n = np.array([max(s["attack_choices"], 1) for s in self.slots], dtype=np.int64)

    def obs_offset(self, slot):
        return self.slots[slot]["obs_offset"]

    def obs_size(self, slot):
        return self.slots[slot]["obs_size"]

    def obs(self, slot):
        """View (no copy) of slot's observations: (num_envs, obs_size(slot))."""
        o = self.obs_offset(slot)
        return self.observations[:, o:o + self.obs_size(slot)]

    def observation_names(self, slot):
        return list(self.slots[slot]["obs_names"])

    def reset(self):
        self._core.reset()
        return self.observations

    def step(self, actions=None):
        """Steps every env with ``self.actions`` (or a C-contiguous (num_envs, num_uavs)
        ACTION_DTYPE array read in place); returns the (same) output arrays."""
        self._core.step(actions)
        return self.observations, self.rewards, self.terminated, self.truncated

    def random_actions(self, rng, out=None):
        """Uniformly random valid actions (every head) into ``out`` (default ``self.actions``)."""
        out = self.actions if out is None else out
        shape = out.shape
        out["roll_rate"] = rng.uniform(-1.0, 1.0, size=shape)
        out["thrust"] = rng.uniform(-1.0, 1.0, size=shape)
        out["radar"] = rng.integers(0, self._radar_n, size=shape)
        out["jammer"] = rng.integers(0, self._jammer_n, size=shape)
        out["attack"] = rng.integers(0, self._attack_n, size=shape)
        return out

    def last_metrics(self, env, team=0):
        return self._core.last_metrics(int(env), int(team))

    def close(self):
        pass
