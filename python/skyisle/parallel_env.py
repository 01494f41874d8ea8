"""skyisle as a PettingZoo Parallel environment (https://pettingzoo.farama.org/api/parallel/).

One battle: the red team's UAVs are the agents ``red_0 .. red_{N-1}``; blue is a
scripted policy (``rule``, ``idle``, ``random``), a checkpoint / policy file / run
folder whose red actors fly blue, or ``None`` for Python-controlled agents
``blue_0 ..`` too. An agent leaves ``agents`` once terminated (destroyed, or the
battle ended by elimination or capture) or truncated (``max_steps``).

Observations are float32 vectors in [-1, 1] in the team's own frame (README
"Observations"; names per index: ``observation_names(agent)``). Actions are a
Dict of ``continuous`` Box(2) (roll-rate, thrust in [-1, 1]) and the Discrete
heads ``radar`` (0 off, 1..K), and for fighters ``jammer`` (0 off, 1..K spot,
K+1 barrage) and ``attack`` (0 none, 1..M enemy slot + 1); README "Actions".
"""
from __future__ import annotations

import os
import warnings

import numpy as np

from . import _core
from .scenario import load_scenario
from .spaces import Box, Dict, Discrete

try:  # pragma: no cover - depends on the machine
    from pettingzoo import ParallelEnv as _ParallelEnvBase
except ImportError:  # Debian packages neither pettingzoo nor gymnasium
    _ParallelEnvBase = None

ACTION_DTYPE = _core.ACTION_DTYPE

# Reset options this env reads; any other is ignored with a warning, as the
# PettingZoo API test passes arbitrary options (reset(seed=0, options={"options": 1})).
KNOWN_RESET_OPTIONS = ("replay_path",)


class _FallbackParallelEnv:
    """The attributes and defaults of ``pettingzoo.ParallelEnv`` (pettingzoo/utils/env.py)
    for machines without PettingZoo, so code written against it runs unchanged."""

    metadata = {}
    possible_agents = []
    agents = []
    render_mode = None

    def reset(self, seed=None, options=None):
        raise NotImplementedError

    def step(self, actions):
        raise NotImplementedError

    def render(self):
        raise NotImplementedError

    def close(self):
        pass

    def state(self):
        raise NotImplementedError(
            f"state() method has not been implemented in the environment {self.metadata.get('name', type(self).__name__)}.")

    def observation_space(self, agent):
        return self.observation_spaces[agent]

    def action_space(self, agent):
        return self.action_spaces[agent]

    @property
    def num_agents(self):
        return len(self.agents)

    @property
    def max_num_agents(self):
        return len(self.possible_agents)

    def __str__(self):
        return self.metadata.get("name", type(self).__name__)

    @property
    def unwrapped(self):
        return self


ParallelEnvBase = _FallbackParallelEnv if _ParallelEnvBase is None else _ParallelEnvBase
USING_PETTINGZOO = _ParallelEnvBase is not None


def _team_unit(agent):
    team, _, unit = agent.partition("_")
    return (0 if team == "red" else 1), int(unit)


class ParallelEnv(ParallelEnvBase):
    metadata = {"name": "skyisle_v0", "render_modes": ["rgb_array"], "is_parallelizable": True,
                "render_fps": 30}

    def __init__(self, scenario, blue="rule", max_steps=None, seed=None, render_mode=None,
                 render_size=(1280, 720), replay_path=None, **overrides):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode: expected None or 'rgb_array', got {render_mode!r}")
        if max_steps is not None:
            if int(max_steps) < 1:
                raise ValueError(f"max_steps: must be >= 1, got {max_steps}")
            overrides["max_steps"] = int(max_steps)
        self.scenario = load_scenario(scenario, **overrides)
        self.render_mode = render_mode
        self.render_size = (int(render_size[0]), int(render_size[1]))
        self.replay_path = None if replay_path is None else os.fspath(replay_path)
        self.blue = blue
        blue_arg = "" if blue is None else os.fspath(blue)
        self._battle = _core.Battle(self.scenario.json, self.scenario.source, blue_arg)
        n_red, n_blue = self._battle.team_size(0), self._battle.team_size(1)
        self.possible_agents = [f"red_{i}" for i in range(n_red)]
        if blue is None:
            self.possible_agents += [f"blue_{j}" for j in range(n_blue)]
        self._index = {a: i for i, a in enumerate(self.possible_agents)}
        self._layout = {a: self._battle.layout(*_team_unit(a)) for a in self.possible_agents}
        self._obs_spaces = {a: Box(-1.0, 1.0, shape=(l["obs_size"],), dtype=np.float32)
                            for a, l in self._layout.items()}
        self._act_spaces = {a: self._make_action_space(l) for a, l in self._layout.items()}
        # PettingZoo's dict attributes; observation_space(agent) returns these very objects.
        self.observation_spaces = self._obs_spaces
        self.action_spaces = self._act_spaces
        self.state_space = Box(-1.0, 1.0, shape=(self._battle.state_vector().shape[0],), dtype=np.float32)
        self._base_seed = 0 if seed is None else int(seed)
        self._episode = 0
        self._actions = np.zeros(self._battle.controlled, dtype=ACTION_DTYPE)
        self.agents = []
        self._done = True
        self._renderer_ready = False

    @staticmethod
    def _make_action_space(layout):
        heads = {"continuous": Box(-1.0, 1.0, shape=(2,), dtype=np.float32),
                 "radar": Discrete(layout["radar_choices"])}
        if layout["jammer_choices"] > 0:
            heads["jammer"] = Discrete(layout["jammer_choices"])
        if layout["attack_choices"] > 0:
            heads["attack"] = Discrete(layout["attack_choices"])
        return Dict(heads)

    # -- PettingZoo Parallel API -------------------------------------------
    def observation_space(self, agent):
        return self._obs_spaces[agent]

    def action_space(self, agent):
        return self._act_spaces[agent]

    # num_agents, max_num_agents, unwrapped and __str__ come from the base class.

    def observation_names(self, agent):
        """Name of every index of ``agent``'s observation (``enemy[3].seen``)."""
        return list(self._layout[agent]["obs_names"])

    def unit_type(self, agent):
        return self._layout[agent]["type"]

    def reset(self, seed=None, options=None):
        """Episode e after ``reset(seed=S)`` is arena seed mix_seed(S, e), as in ``skyisle simulate``."""
        if seed is not None:
            self._base_seed = int(seed)
            self._episode = 0
        options = dict(options or {})
        path = options.pop("replay_path", self.replay_path)
        if options:
            warnings.warn(f"reset options: ignoring unknown {', '.join(map(repr, options))} "
                          f"(known: {', '.join(map(repr, KNOWN_RESET_OPTIONS))})", stacklevel=2)
        path = "" if path is None else os.fspath(path).format(episode=self._episode)
        if path and os.path.dirname(path):
            try:
                os.makedirs(os.path.dirname(path), exist_ok=True)
            except OSError as e:
                raise ValueError(f"replay_path: {path}: cannot create its folder: {e.strerror}") from None
        self._battle.reset(self._base_seed, self._episode, path)
        self._episode += 1
        if self.render_mode == "rgb_array" and not self._renderer_ready:
            self._battle.ensure_renderer()
            self._renderer_ready = True
        self._done = False
        self.agents = list(self.possible_agents)
        obs = {a: self._battle.observe(*_team_unit(a)) for a in self.agents}
        infos = {a: {"type": self._layout[a]["type"]} for a in self.agents}
        return obs, infos

    def step(self, actions):
        if self._done or not self.agents:
            raise ValueError("step(): the episode has ended (or reset() was never called): call reset()")
        if not isinstance(actions, dict):
            raise ValueError(f"actions: expected a dict agent -> action, got {type(actions).__name__}")
        for agent in actions:
            if agent not in self._index:
                raise ValueError(f"actions: unknown agent {agent!r} (agents: {', '.join(self.possible_agents)})")
        buf = self._actions
        buf[:] = np.zeros((), dtype=ACTION_DTYPE)
        live = set(self.agents)
        for agent, act in actions.items():
            if agent in live:
                self._encode(agent, act, buf[self._index[agent]])
        self._battle.step(buf)
        rew = self._battle.rewards()
        alive = self._battle.alive()
        info = self._battle.info()
        n_red = self._battle.team_size(0)
        obs, rewards, terms, truncs, infos = {}, {}, {}, {}, {}
        for agent in self.agents:
            team, unit = _team_unit(agent)
            slot = unit if team == 0 else n_red + unit
            obs[agent] = self._battle.observe(team, unit)
            rewards[agent] = float(rew[slot])
            terms[agent] = bool(info["terminated"] or not alive[slot])
            truncs[agent] = bool(info["truncated"] and not terms[agent])
            infos[agent] = {"type": self._layout[agent]["type"], "alive": bool(alive[slot])}
        if info["terminated"] or info["truncated"]:
            self._done = True
            episode = {"winner": info["winner"], "end_reason": info["end_reason"], "length": info["step"],
                       "red": self._battle.metrics(0), "blue": self._battle.metrics(1)}
            for agent in infos:
                infos[agent]["episode"] = episode
        self.agents = [a for a in self.agents if not (terms[a] or truncs[a])]
        return obs, rewards, terms, truncs, infos

    def render(self):
        if self.render_mode is None:
            warnings.warn("render() called with render_mode=None; create the env with render_mode='rgb_array'")
            return None
        return self._battle.render(*self.render_size)

    def state(self):
        """Global state (world frame): per UAV alive, x/W, y/H, cos/sin heading, speed, roll, hp, team; capture."""
        return self._battle.state_vector()

    def close(self):
        self._battle.close_recording()

    # -- helpers ---------------------------------------------------------------
    def _encode(self, agent, act, out):
        lay = self._layout[agent]
        if isinstance(act, dict):
            unknown = set(act) - {"continuous", "radar", "jammer", "attack"}
            if unknown:
                raise ValueError(f"actions[{agent!r}]: unknown head(s) {sorted(unknown)}")
            cont = np.asarray(act.get("continuous", (0.0, 0.0)), dtype=np.float64).reshape(-1)
            heads = {k: act.get(k, 0) for k in ("radar", "jammer", "attack")}
        else:
            flat = np.asarray(act, dtype=np.float64).reshape(-1)
            if flat.shape[0] not in (2, 3, 5):
                raise ValueError(f"actions[{agent!r}]: expected a dict of heads or "
                                 f"[roll_rate, thrust, radar, jammer, attack], got {flat.shape[0]} values")
            cont = flat[:2]
            rest = list(flat[2:]) + [0, 0, 0]
            heads = {"radar": rest[0], "jammer": rest[1], "attack": rest[2]}
        if cont.shape != (2,) or not np.all(np.isfinite(cont)) or np.any(np.abs(cont) > 1.0):
            raise ValueError(f"actions[{agent!r}].continuous: expected 2 finite values in [-1, 1], got {cont.tolist()}")
        out["roll_rate"], out["thrust"] = cont[0], cont[1]
        for head in ("radar", "jammer", "attack"):
            n = lay[f"{head}_choices"]
            v = heads[head]
            try:
                iv = int(v)
            except (TypeError, ValueError):
                raise ValueError(f"actions[{agent!r}].{head}: expected an integer, got {v!r}") from None
            if iv != v or iv < 0 or (iv >= n and not (n == 0 and iv == 0)):
                raise ValueError(f"actions[{agent!r}].{head}: {v!r} outside 0..{max(n - 1, 0)}")
            out[head] = iv


def parallel_env(scenario, blue="rule", max_steps=None, seed=None, render_mode=None, **overrides):
    """PettingZoo-style constructor: see ParallelEnv."""
    return ParallelEnv(scenario, blue=blue, max_steps=max_steps, seed=seed, render_mode=render_mode, **overrides)
