"""What PettingZoo's test tools rely on, rebuilt for machines without PettingZoo
(neither it nor Gymnasium is Debian-packaged), from PettingZoo's source:

* ``AecFromParallel``: pettingzoo.utils.conversions.parallel_to_aec_wrapper with
  the AECEnv base behaviour it uses (agent_iter, last, _was_dead_step,
  _deads_step_first, agent_selector) — so ``api_test(parallel_to_aec(env))``'s
  checks can run on it;
* ``data_equivalence``: gymnasium.utils.env_checker.data_equivalence, which
  parallel_seed_test compares trajectories with.
"""
import copy

import numpy as np


def data_equivalence(a, b):
    """Same type and value, recursively; arrays must match in dtype, shape and bytes."""
    if type(a) is not type(b):
        return False
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(data_equivalence(a[k], b[k]) for k in a)
    if isinstance(a, (tuple, list)):
        return len(a) == len(b) and all(data_equivalence(x, y) for x, y in zip(a, b))
    if isinstance(a, np.ndarray):
        if a.shape != b.shape or a.dtype != b.dtype:
            return False
        if a.dtype == object:
            return all(data_equivalence(x, y) for x, y in zip(a.ravel(), b.ravel()))
        return bool(np.array_equal(a, b, equal_nan=True))
    return bool(a == b)


class _AgentSelector:
    """pettingzoo.utils.agent_selector: cycles through a list of agents."""

    def __init__(self, order):
        self.agent_order = list(order)
        self._current = 0
        self.selected_agent = None

    def reset(self):
        self._current = 0
        return self.next()

    def next(self):
        self._current = (self._current + 1) % len(self.agent_order)
        self.selected_agent = self.agent_order[self._current - 1]
        return self.selected_agent

    def is_last(self):
        return self.selected_agent == self.agent_order[-1]

    def is_first(self):
        return self.selected_agent == self.agent_order[0]


class AecFromParallel:
    """parallel_to_aec_wrapper: agents act one at a time; the parallel env steps
    once the last live agent has given its action."""

    def __init__(self, parallel_env):
        self.env = parallel_env
        self.metadata = {**parallel_env.metadata, "is_parallelizable": True}
        self.render_mode = parallel_env.render_mode
        self.possible_agents = parallel_env.possible_agents
        self.state_space = getattr(parallel_env, "state_space", None)

    @property
    def unwrapped(self):
        return self.env.unwrapped

    @property
    def num_agents(self):
        return len(self.agents)

    def observation_space(self, agent):
        return self.env.observation_space(agent)

    def action_space(self, agent):
        return self.env.action_space(agent)

    def reset(self, seed=None, options=None):
        self._observations, self.infos = self.env.reset(seed=seed, options=options)
        self.agents = self.env.agents[:]
        self._actions = {a: None for a in self.agents}
        self._selector = _AgentSelector(self.agents)
        self.agent_selection = self._selector.reset()
        self._skip_agent_selection = None
        self.terminations = {a: False for a in self.agents}
        self.truncations = {a: False for a in self.agents}
        self.rewards = {a: 0 for a in self.agents}
        assert set(self.infos) == set(self.agents), "reset infos must be keyed by every agent"
        self._cumulative_rewards = {a: 0 for a in self.agents}

    def observe(self, agent):
        return self._observations[agent]

    def state(self):
        return self.env.state()

    def agent_iter(self, max_iter=2**63):
        while self.agents and max_iter > 0:
            max_iter -= 1
            yield self.agent_selection

    def last(self, observe=True):
        a = self.agent_selection
        return (self.observe(a) if observe else None, self._cumulative_rewards[a], self.terminations[a],
                self.truncations[a], self.infos[a])

    def step(self, action):
        a = self.agent_selection
        if self.terminations[a] or self.truncations[a]:
            del self._actions[a]
            assert action is None, "when an agent is dead, the only valid action is None"
            self._was_dead_step()
            return
        self._actions[a] = action
        if self._selector.is_last():
            obs, rew, term, trunc, infos = self.env.step(self._actions)
            self._observations = copy.copy(obs)
            self.terminations, self.truncations = copy.copy(term), copy.copy(trunc)
            self.infos, self.rewards = copy.copy(infos), copy.copy(rew)
            self._cumulative_rewards = copy.copy(rew)
            live = set(self.env.agents)
            self.agents = self.env.agents + [x for x in sorted(self._observations, key=str) if x not in live]
            if self.env.agents:
                self._selector = _AgentSelector(self.env.agents)
                self.agent_selection = self._selector.reset()
            self._deads_step_first()
        else:
            if self._selector.is_first():
                self.rewards = {x: 0 for x in self.rewards}
            self.agent_selection = self._selector.next()

    def _deads_step_first(self):
        dead = [x for x in self.agents if self.terminations[x] or self.truncations[x]]
        if dead:
            self._skip_agent_selection = self.agent_selection
            self.agent_selection = dead[0]

    def _was_dead_step(self):
        a = self.agent_selection
        for d in (self.terminations, self.truncations, self.rewards, self._cumulative_rewards, self.infos):
            del d[a]
        self.agents.remove(a)
        dead = [x for x in self.agents if self.terminations[x] or self.truncations[x]]
        if dead:
            if self._skip_agent_selection is None:
                self._skip_agent_selection = self.agent_selection
            self.agent_selection = dead[0]
        else:
            if self._skip_agent_selection is not None:
                self.agent_selection = self._skip_agent_selection
            self._skip_agent_selection = None
        self.rewards = {x: 0 for x in self.rewards}

    def render(self):
        return self.env.render()

    def close(self):
        self.env.close()
