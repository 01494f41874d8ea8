"""Batched environments (PufferLib style) with Gymnasium's vector interface.

``VecEnv`` subclasses ``gymnasium.vector.VectorEnv`` when Gymnasium can be
imported, otherwise a base class with the same attributes
(https://gymnasium.farama.org/api/vector/):

* ``reset(*, seed=None, options=None) -> (obs, infos)``,
* ``step(actions) -> (obs, rewards, terminations, truncations, infos)``,
* ``num_envs``, ``single_observation_space`` / ``observation_space``,
  ``single_action_space`` / ``action_space``, ``metadata["autoreset_mode"]``,
  ``render_mode``, ``closed``, ``close()``, ``unwrapped``, ``np_random``.

Every UAV of both teams is controlled from Python (self-play layout, as in
``skyisle bench sim``). The arrays are allocated once and written in place by the
C++ env (no copies; the GIL is released while the C++ thread pool steps), so
``step()`` returns the same arrays every call — copy what you keep:

* ``observations`` float32 (num_envs, obs_stride): slot s at columns
  ``obs_offset(s) : obs_offset(s) + obs_size(s)`` (``obs(s)`` is that view;
  ``groups`` gathers them per unit type, see skyisle/unit_groups.py),
* ``rewards`` float32 (num_envs, num_uavs), ``terminated`` / ``truncated`` bool (num_envs,),
* ``actions`` ACTION_DTYPE (num_envs, num_uavs): fields roll_rate, thrust (float32,
  [-1, 1]), radar, jammer, attack (int16); write into it, then ``step()``. ``step``
  also takes such an array, or a dict of heads as ``action_space.sample()`` gives.

Autoreset: same-step (``AutoresetMode.SAME_STEP``). The step that ends an episode
returns that step's rewards and flags and, in ``observations``, the next
episode's first observation; the ended episode's last observation is in
``infos["final_obs"]`` (rows of the envs in ``infos["_final_obs"]``), its return
per UAV, length and wall time in ``infos["episode"]`` = {"r", "l", "t"} (mask
``"_episode"``), its outcome in ``infos["final_info"]`` (winner, end_reason,
per-team metrics; mask ``"_final_info"``). ``infos`` is ``{}`` when no env ended.
Env k's episodes are seeded from mix_seed(seed, k) (``reset(seed=S)`` re-seeds).

Asynchronous stepping (EnvPool's ``send`` / ``recv``): ``send(actions, env_ids)``
starts a step of some envs and returns at once; ``recv()`` returns the envs that
finished, so the policy for some envs runs while the others step, and nobody waits
for the slowest env (``recv_ids`` is the copy-free form). Each env flies what
``step`` would fly with the same actions. One Python thread drives a VecEnv.
"""
from __future__ import annotations

import enum
import time
import warnings

import numpy as np

from . import _core
from .scenario import load_scenario
from .spaces import Box, Dict, MultiDiscrete
from .unit_groups import UnitGroups

try:  # pragma: no cover - depends on the machine
    from gymnasium.vector import AutoresetMode
    from gymnasium.vector import VectorEnv as _VectorEnvBase
except ImportError:  # Debian packages neither gymnasium nor pettingzoo
    _VectorEnvBase = None

    class AutoresetMode(enum.Enum):
        """gymnasium.vector.AutoresetMode's names and values."""
        NEXT_STEP = "NextStep"
        SAME_STEP = "SameStep"
        DISABLED = "Disabled"

ACTION_DTYPE = _core.ACTION_DTYPE
USING_GYMNASIUM = _VectorEnvBase is not None


class _FallbackVectorEnv:
    """The attributes and defaults of ``gymnasium.vector.VectorEnv`` for machines
    without Gymnasium (gymnasium/vector/vector_env.py)."""

    metadata = {}
    spec = None
    render_mode = None
    closed = False
    observation_space = None
    action_space = None
    single_observation_space = None
    single_action_space = None
    num_envs = 0
    _np_random = None
    _np_random_seed = None

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self._np_random = np.random.default_rng(seed)
            self._np_random_seed = seed

    def step(self, actions):
        raise NotImplementedError

    def render(self):
        raise NotImplementedError(f"{type(self).__name__} render is not implemented.")

    def close(self, **kwargs):
        if self.closed:
            return
        self.close_extras(**kwargs)
        self.closed = True

    def close_extras(self, **kwargs):
        pass

    @property
    def np_random(self):
        if self._np_random is None:
            seed = int(np.random.SeedSequence().entropy % (2**31))
            self._np_random, self._np_random_seed = np.random.default_rng(seed), seed
        return self._np_random

    @np_random.setter
    def np_random(self, value):
        self._np_random, self._np_random_seed = value, -1

    @property
    def np_random_seed(self):
        if self._np_random_seed is None:
            self.np_random  # noqa: B018 - initialises both
        return self._np_random_seed

    @property
    def unwrapped(self):
        return self

    def __del__(self):
        if not getattr(self, "closed", True):
            self.close()

    def __repr__(self):
        return f"{type(self).__name__}(num_envs={self.num_envs})"


VectorEnvBase = _FallbackVectorEnv if _VectorEnvBase is None else _VectorEnvBase


class VecEnv(VectorEnvBase):
    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": []}

    def __init__(self, scenario, num_envs=1, seed=0, threads=0, max_steps=None, spin_us=None, **overrides):
        """``spin_us``: microseconds the pool's idle workers wait, spinning, for the next
        step before they sleep (default 2000: longer than a small policy's Python between
        two steps; bounded, so an idle env does not hold a core)."""
        if max_steps is not None:
            overrides["max_steps"] = int(max_steps)
        self.scenario = load_scenario(scenario, **overrides)
        extra = {} if spin_us is None else {"spin_us": int(spin_us)}
        self._core = _core.VecEnvCore(self.scenario.json, self.scenario.source, int(num_envs), int(seed),
                                      int(threads), **extra)
        self._core_step = self._core.fast_step()  # core.step without the dispatcher: step() is the hot path
        # send() is the C++ builtin itself (same signature and checks as the method
        # below, which documents it): no Python frame on the asynchronous hot path.
        self.send = self._core.fast_send()
        self._core_recv = self._core.fast_recv()
        self.ready_ids = self._core.ready_ids
        self.base_seed = int(seed)
        self.num_envs = self._core.num_envs
        self.num_uavs = self._core.num_uavs
        self.obs_stride = self._core.obs_stride
        self.threads = self._core.threads
        self.render_mode = None
        self.closed = False
        self.observations = self._core.observations
        self.rewards = self._core.rewards
        self.terminated = self._core.terminated
        self.truncated = self._core.truncated
        self.actions = self._core.actions
        self.slots = [self._core.slot_info(s) for s in range(self.num_uavs)]
        n_red = self._core.team_size(0)
        self.agents = [f"red_{s}" if s < n_red else f"blue_{s - n_red}" for s in range(self.num_uavs)]
        # Exclusive bounds of each discrete head per slot (1 where the head has no choice: 0 only).
        self._radar_n = np.array([s["radar_choices"] for s in self.slots], dtype=np.int64)
        self._jammer_n = np.array([max(s["jammer_choices"], 1) for s in self.slots], dtype=np.int64)
        self._attack_n = np.array([max(s["attack_choices"], 1) for s in self.slots], dtype=np.int64)
        U = self.num_uavs
        self.single_observation_space = Box(-1.0, 1.0, shape=(self.obs_stride,), dtype=np.float32)
        self.observation_space = Box(-1.0, 1.0, shape=(self.num_envs, self.obs_stride), dtype=np.float32)
        self.single_action_space = Dict({"continuous": Box(-1.0, 1.0, shape=(U, 2), dtype=np.float32),
                                         "radar": MultiDiscrete(self._radar_n),
                                         "jammer": MultiDiscrete(self._jammer_n),
                                         "attack": MultiDiscrete(self._attack_n)})
        E = self.num_envs
        self.action_space = Dict({"continuous": Box(-1.0, 1.0, shape=(E, U, 2), dtype=np.float32),
                                  "radar": MultiDiscrete(np.tile(self._radar_n, (E, 1))),
                                  "jammer": MultiDiscrete(np.tile(self._jammer_n, (E, 1))),
                                  "attack": MultiDiscrete(np.tile(self._attack_n, (E, 1)))})
        self.groups = UnitGroups(self)
        self._episode_start = np.full(E, time.perf_counter())

    # -- layout ------------------------------------------------------------------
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

    # -- Gymnasium vector API ------------------------------------------------------
    def reset(self, *, seed=None, options=None):
        """Restarts every env at episode 0. ``seed``: None keeps the seeds; an int S
        re-seeds env k's episodes from mix_seed(S, k); a list of ``num_envs`` ints
        (Gymnasium's per-env form) seeds env k's episodes from its own entry, a None
        entry keeping that env's seed. Seeds are integers in [0, 2**64). Options
        are not used (a warning names any given)."""
        if seed is not None:
            seed = self._check_seed(seed)
        if options:
            warnings.warn(f"VecEnv.reset: ignoring unknown options {', '.join(map(repr, options))}", stacklevel=2)
        # VectorEnv's own np_random (action_space sampling) takes an int seed only.
        super().reset(seed=seed if isinstance(seed, int) else None)
        if isinstance(seed, int):
            self.base_seed = seed
        self._core.reset(seed)
        self._episode_start[:] = time.perf_counter()
        return self.observations, {}

    def _check_seed(self, seed):
        def one(s, what):
            if isinstance(s, (bool, np.bool_)) or not isinstance(s, (int, np.integer)) or not 0 <= int(s) < 2**64:
                raise ValueError(f"reset: {what} must be an int in [0, 2**64) (env k is seeded from "
                                 f"mix_seed(seed, k)), a list of one per env, or None; got {s!r}")
            return int(s)
        if isinstance(seed, (list, tuple, np.ndarray)):
            if len(seed) != self.num_envs:
                raise ValueError(f"reset: seed list has {len(seed)} entries for {self.num_envs} envs "
                                 f"(one seed or None per env)")
            return [None if s is None else one(s, f"seed[{k}]") for k, s in enumerate(seed)]
        return one(seed, "seed")

    def step(self, actions=None):
        """Steps every env with ``actions``: None (``self.actions``), a C-contiguous
        (num_envs, num_uavs) ACTION_DTYPE array read in place, or a dict of heads
        (``continuous`` (E, U, 2), ``radar`` / ``jammer`` / ``attack`` (E, U))."""
        if actions.__class__ is dict:
            actions = self._write_head_dict(actions)
        if self._core_step(actions):
            return self.observations, self.rewards, self.terminated, self.truncated, self._end_infos()
        return self.observations, self.rewards, self.terminated, self.truncated, {}

    def step_many(self, n, policy):
        """``n`` steps in one call: before each, ``policy(observations)`` returns the
        actions as ``step`` takes them (None: ``self.actions``, which it may fill).
        Returns the number of episodes that ended; ``infos`` are not built."""
        def call(obs):
            a = policy(obs)
            return self._write_head_dict(a) if isinstance(a, dict) else a
        return self._core.step_many(int(n), call)

    # -- asynchronous stepping (EnvPool's send / recv) ------------------------------
    def send(self, actions=None, env_ids=None):
        """Starts one step of the envs ``env_ids`` (an int, a sequence or an integer
        array; default all) and returns at once: the pool's workers step them while
        Python works on other envs. ``actions``: None (those envs' rows of
        ``self.actions``) or a C-contiguous (len(env_ids), num_uavs) ACTION_DTYPE
        array ((num_uavs,) for one int id), copied before ``send`` returns. An env
        may be sent again only after ``recv`` returned it; ``step`` refuses while
        any env is in flight and ``reset`` waits for them and drops them."""
        self._core.send(env_ids, actions)

    def recv(self, min_envs=1, max_envs=None):
        """Waits until at least ``min_envs`` sent envs have finished their step
        (fewer if fewer are in flight) and returns ``(obs, rewards, terminations,
        truncations, infos)`` for up to ``max_envs`` of them (default any number),
        rows in the order ``infos["env_id"]`` gives (the order they finished).
        Each env flies the same trajectory as with ``step`` and the same actions;
        which envs come back together depends on timing. Auto-reset as in
        ``step`` (same-step); ``infos`` holds ``env_id`` always and, for the
        returned envs that ended an episode, the keys ``step`` gives, per row."""
        ids = self.recv_ids(min_envs, max_envs).copy()
        infos = {"env_id": ids}
        if self._core.recv_ended:
            infos.update(self._end_infos(ids))
        return (self.observations[ids], self.rewards[ids], self.terminated[ids], self.truncated[ids], infos)

    def recv_ids(self, min_envs=1, max_envs=None):
        """``recv`` without copies: returns the ids of the envs it returned, as a
        view of ``ready_ids`` (valid until the next ``recv``); their rows of
        ``observations``, ``rewards``, ``terminated``, ``truncated`` are current
        until they are sent again, other rows may be being written."""
        n = self._core_recv(min_envs, 0 if max_envs is None else max_envs)
        return self.ready_ids[:n]

    @property
    def in_flight(self):
        """How many envs were sent and not yet returned by ``recv``."""
        return self._core.in_flight

    def step_grouped(self, actions=None):
        """``step`` with actions per unit group ({group: {head: array}}; default the
        arrays of ``groups.action_arrays()``), see skyisle/unit_groups.py."""
        self.groups.write_actions(actions)
        return self.step()

    def close_extras(self, **kwargs):
        pass

    # -- helpers -----------------------------------------------------------------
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

    def _write_head_dict(self, actions):
        unknown = set(actions) - {"continuous", "radar", "jammer", "attack"}
        if unknown:
            raise ValueError(f"actions: unknown head(s) {sorted(unknown)} (heads: continuous, radar, jammer, attack)")
        out = self.actions
        cont = np.asarray(actions.get("continuous", 0.0), dtype=np.float32)
        cont = np.broadcast_to(cont, out.shape + (2,))
        out["roll_rate"], out["thrust"] = cont[..., 0], cont[..., 1]
        for h in ("radar", "jammer", "attack"):
            out[h] = actions.get(h, 0)
        return None

    def _end_infos(self, ids=None):
        """Gymnasium's same-step infos for the envs whose episode just ended: one
        row per env, or (``ids``, from ``recv``) one row per id."""
        rows = np.arange(self.num_envs) if ids is None else ids
        n = len(rows)
        mask = self.terminated[rows] | self.truncated[rows]
        ended = np.flatnonzero(mask)  # positions in rows
        envs = rows[ended]
        now = time.perf_counter()
        final_obs = np.zeros((n, self.obs_stride), dtype=np.float32)
        final_obs[ended] = self._core.final_observations[envs]
        r = np.zeros((n, self.num_uavs), dtype=np.float32)
        r[ended] = self._core.episode_returns[envs]
        length = np.zeros(n, dtype=np.int32)
        length[ended] = self._core.episode_lengths[envs]
        t = np.zeros(n, dtype=np.float64)
        t[ended] = np.round(now - self._episode_start[envs], 6)
        self._episode_start[envs] = now
        winner = np.full(n, None, dtype=object)
        end_reason = np.full(n, None, dtype=object)
        red = np.full(n, None, dtype=object)
        blue = np.full(n, None, dtype=object)
        for i, k in zip(ended, envs):
            red[i], blue[i] = self.last_metrics(k, 0), self.last_metrics(k, 1)
            end_reason[i] = red[i]["end_reason"]
            winner[i] = ("red" if red[i]["outcome"] == "win" else "blue" if blue[i]["outcome"] == "win" else "draw")
        return {"final_obs": final_obs, "_final_obs": mask.copy(),
                "final_info": {"winner": winner, "_winner": mask.copy(), "end_reason": end_reason,
                               "_end_reason": mask.copy(), "red": red, "_red": mask.copy(),
                               "blue": blue, "_blue": mask.copy()},
                "_final_info": mask.copy(),
                "episode": {"r": r, "l": length, "t": t},
                "_episode": mask.copy()}
