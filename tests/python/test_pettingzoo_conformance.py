"""PettingZoo conformance of skyisle.parallel_env, point by point what PettingZoo's own
test tools check — parallel_api_test, parallel_seed_test and
api_test(parallel_to_aec(env)) (pettingzoo/test/{parallel_test,seed_test,api_test}.py) —
written out so it runs without PettingZoo (not Debian-packaged), stricter where
PettingZoo only warns. When ``pettingzoo`` is importable the real tools run too."""
import re
import warnings
from collections import defaultdict

import numpy as np
import pytest

import skyisle
from conftest import scenario_path
from skyisle.parallel_env import ParallelEnvBase
from pettingzoo_mirror import AecFromParallel, data_equivalence


def make(**kw):
    kw.setdefault("max_steps", 120)
    return skyisle.parallel_env(scenario_path("5v5_rectangle.json"), **kw)


def constructors():
    # Red against the scripted blue, and every UAV of both teams from Python.
    return [lambda: make(blue="rule"), lambda: make(blue=None, max_steps=80)]


ids = ["blue_rule", "blue_python"]


# -- the base class and its attributes -------------------------------------------
def test_base_class_attributes():
    env = make()
    assert env.unwrapped is env
    assert isinstance(env, ParallelEnvBase)
    assert env.metadata["name"] == "skyisle_v0" and str(env) == "skyisle_v0"
    assert env.possible_agents and env.max_num_agents == len(env.possible_agents)
    assert env.num_agents == 0 and env.agents == []
    env.reset(seed=1)
    assert env.num_agents == len(env.agents) == len(env.possible_agents)
    for a in env.possible_agents:
        assert env.observation_spaces[a] is env.observation_space(a)
        assert env.action_spaces[a] is env.action_space(a)
    assert env.state().shape == env.state_space.shape
    assert env.render_mode is None
    env.close()


def test_is_a_pettingzoo_parallel_env_when_installed():
    pz = pytest.importorskip("pettingzoo")
    assert isinstance(make(), pz.ParallelEnv)


def test_unknown_reset_options_are_ignored_with_a_warning(tmp_path):
    env = make()
    with pytest.warns(UserWarning, match="ignoring unknown 'options'"):
        obs, infos = env.reset(seed=0, options={"options": 1})
    assert set(obs) == set(env.agents)
    ref, _ = make().reset(seed=0)
    assert all(np.array_equal(obs[a], ref[a]) for a in obs)  # the option changed nothing
    # A known option still works beside an unknown one.
    path = tmp_path / "ep.skyrep"
    with pytest.warns(UserWarning, match="'colour'"):
        env.reset(seed=0, options={"replay_path": str(path), "colour": "red"})
    env.step({a: env.action_space(a).sample() for a in env.agents})
    env.close()
    assert path.exists()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        env.reset(seed=0, options={})
        env.reset(seed=0, options=None)


# -- parallel_api_test ---------------------------------------------------------------
@pytest.mark.parametrize("ctor", constructors(), ids=ids)
def test_parallel_api_test_points(ctor):
    par_env = ctor()
    num_cycles = 1000
    par_env.max_cycles = num_cycles  # the test sets it; a plain attribute must be settable
    assert hasattr(par_env, "possible_agents")
    assert par_env.unwrapped is par_env  # not a wrapper
    with pytest.warns(UserWarning):
        obs, _ = par_env.reset(seed=0, options={"options": 1})
    for agent in par_env.agents:
        assert par_env.observation_space(agent).contains(obs[agent])
    for _ in range(2):  # MAX_RESETS
        obs, infos = par_env.reset()
        assert isinstance(obs, dict) and isinstance(infos, dict)
        assert set(par_env.agents) <= set(obs) and set(par_env.agents) <= set(infos)
        for agent in par_env.agents:
            assert par_env.observation_space(agent).contains(obs[agent])
        terminated = dict.fromkeys(par_env.agents, False)
        truncated = dict.fromkeys(par_env.agents, False)
        live_agents = set(par_env.agents)
        has_finished = set()
        for _ in range(num_cycles):
            actions = {a: par_env.action_space(a).sample() for a in par_env.agents
                       if not terminated.get(a, False) or not truncated.get(a, False)}
            obs, rew, terminated, truncated, info = par_env.step(actions)
            for agent in par_env.agents:
                assert agent not in has_finished, "agent cannot be revived once dead"
                live_agents.add(agent)
            for d in (obs, rew, terminated, truncated, info):
                assert isinstance(d, dict)
                assert set(d) == live_agents  # PettingZoo warns; we require it
            assert set(par_env.agents) <= set(par_env.possible_agents)
            has_finished |= {a for a in live_agents if terminated[a] or truncated[a]}
            if not par_env.agents:
                assert has_finished == set(par_env.possible_agents)
            for agent in par_env.agents:
                assert par_env.observation_space(agent).contains(obs[agent])
                assert par_env.observation_space(agent) is par_env.observation_space(agent)
                assert par_env.action_space(agent) is par_env.action_space(agent)
            live_agents -= {a for a in live_agents if terminated[a] or truncated[a]}
            assert set(par_env.agents) == live_agents
            if not live_agents:
                break
        assert not live_agents, "the episode did not end within max_steps"


# -- parallel_seed_test ------------------------------------------------------------
def _seed_spaces(env):
    for i, agent in enumerate(env.agents):
        env.action_space(agent).seed(42 + i)
        env.observation_space(agent).seed(42 + i)


@pytest.mark.parametrize("ctor", constructors(), ids=ids)
def test_parallel_seed_test_points(ctor):
    env1, env2 = ctor(), ctor()
    env1.reset(seed=42), env2.reset(seed=42)
    _seed_spaces(env1), _seed_spaces(env2)
    env1.reset(seed=42), env2.reset(seed=42)
    for env in (env1, env2):
        for i, agent in enumerate(env.agents):
            env.action_space(agent).seed(42 + i)
    steps = 0
    while env1.agents:
        actions1 = {a: env1.action_space(a).sample() for a in env1.agents}
        actions2 = {a: env2.action_space(a).sample() for a in env2.agents}
        assert data_equivalence(actions1, actions2), "Incorrect action seeding"
        out1, out2 = env1.step(actions1), env2.step(actions2)
        steps += 1
        for what, x, y in zip(("observations", "rewards", "terminations", "truncations", "infos"), out1, out2):
            assert data_equivalence(x, y), f"step {steps}: incorrect {what}"
        assert env1.agents == env2.agents
    assert steps > 1 and env2.agents == []  # the whole episode, not just its first step
    env1.close(), env2.close()
    # And a different seed gives a different trajectory.
    env3 = ctor()
    o42, _ = env3.reset(seed=42)
    o43, _ = env3.reset(seed=43)
    assert not all(np.array_equal(o42[a], o43[a]) for a in o42)


# -- api_test(parallel_to_aec(env)) --------------------------------------------------
def _check_observation(observation, may_be_zeros=False):
    """api_test's test_observation; all zeros (a warning there) is allowed only for a
    destroyed UAV, whose observation sim/world/observation.cpp leaves all zeros."""
    assert isinstance(observation, np.ndarray)
    assert np.all(np.isfinite(observation)), "observation contains inf or NaN"
    assert observation.shape not in ((0,), (1,)) and len(observation.shape) <= 3
    assert np.can_cast(observation.dtype, np.float64)
    if not may_be_zeros:
        assert not np.array_equal(observation, np.zeros(observation.shape)), "observation all zeros"


def _check_spaces(env):
    for agent in env.agents:
        obs_space, act_space = env.observation_space(agent), env.action_space(agent)
        assert obs_space is env.observation_space(agent) and act_space is env.action_space(agent)
        assert re.match("[a-z]+_[0-9]+", agent)
        assert np.all(obs_space.low <= obs_space.high) and np.all(np.isfinite(obs_space.low))
        assert obs_space.low.shape == obs_space.shape == obs_space.high.shape
        assert np.any(obs_space.low != obs_space.high)
        cont = act_space["continuous"]
        assert cont.low.shape == cont.shape == cont.high.shape and np.all(cont.low < cont.high)


def _play_test(env, num_cycles):
    env.reset()
    live_agents = set(env.agents)
    has_finished, generated = set(), set()
    accumulated = defaultdict(int)
    for agent in env.agent_iter(env.num_agents * num_cycles):
        generated.add(agent)
        assert agent not in has_finished, "agents cannot resurrect"
        assert isinstance(env.infos[agent], dict)
        prev_obs, reward, terminated, truncated, info = env.last()
        action = None if (terminated or truncated) else env.action_space(agent).sample()
        live_agents.add(agent)
        assert live_agents <= set(env.agents), "environment must delete agents as the game continues"
        if terminated or truncated:
            live_agents.remove(agent)
            has_finished.add(agent)
        assert accumulated[agent] == reward, "reward returned by last is not the accumulated reward"
        accumulated[agent] = 0
        assert env.step(action) is None, "step() must not return anything"
        for a, rew in env.rewards.items():
            accumulated[a] += rew
        assert env.num_agents == len(env.agents)
        for d in (env.rewards, env.terminations, env.truncations, env.infos):
            assert set(d) == set(env.agents)
        assert set(env.agents) <= set(env.possible_agents)
        if not env.agents:
            break
        assert env.observation_space(agent).contains(prev_obs), "out of bounds observation"
        assert env.observation_space(agent).dtype == prev_obs.dtype
        _check_observation(prev_obs, may_be_zeros=terminated)
    if not env.agents:
        assert has_finished == generated, "not all agents finished, some were skipped over"
    env.reset()
    for agent in env.agent_iter(env.num_agents * 2):
        obs, reward, terminated, truncated, info = env.last()
        assert isinstance(terminated, bool) and isinstance(truncated, bool)
        assert terminated == env.terminations[agent] and truncated == env.truncations[agent]
        assert info == env.infos[agent]
        float(env.rewards[agent])
        assert env.step(None if (terminated or truncated) else env.action_space(agent).sample()) is None


@pytest.mark.parametrize("ctor", constructors(), ids=ids)
def test_api_test_points_on_parallel_to_aec(ctor):
    env = AecFromParallel(ctor())
    assert hasattr(env, "possible_agents")
    with pytest.warns(UserWarning):
        env.reset(seed=0, options={"options": 1})
    env.reset()
    assert not any(env.terminations.values()) and not any(env.truncations.values())
    assert isinstance(env.num_agents, int) and env.num_agents > 0
    env.reset()
    observation_0, *_ = env.last()
    _check_observation(observation_0)
    assert env.last(observe=False)[0] is None
    _check_spaces(env)
    _play_test(env, num_cycles=200)
    for d in (env.rewards, env.terminations, env.truncations, env.infos):
        assert isinstance(d, dict) and len(d) == len(env.agents)
    for agent in env.agents:
        assert isinstance(env.terminations[agent], bool) and isinstance(env.truncations[agent], bool)
        float(env.rewards[agent])
    # The wrapper's unwrapped is the env itself, which is no wrapper.
    assert env.unwrapped is env.env and env.env.unwrapped is env.env
    # render() overridden, so close() must be too.
    assert type(env.env).render is not ParallelEnvBase.render and type(env.env).close is not ParallelEnvBase.close


def test_termination_removes_agents_through_the_aec_view():
    # Red flies straight, never attacks; the rule-based blue destroys some of it.
    env = AecFromParallel(make(blue="rule", max_steps=3000))
    env.reset(seed=4)
    idle = {"continuous": np.zeros(2, np.float32), "radar": 1}
    removed_early = False
    for agent in env.agent_iter():
        obs, rew, term, trunc, info = env.last()
        if term and not info["alive"] and "episode" not in info:
            removed_early = True
        act = None
        if not (term or trunc):
            act = dict(idle, jammer=0, attack=0) if env.env.unit_type(agent) == "fighter" else dict(idle)
        env.step(act)
        if term or trunc:
            assert agent not in env.agents
    assert removed_early and env.agents == []


# -- the real tools, when PettingZoo is installed --------------------------------------
@pytest.mark.parametrize("ctor", constructors(), ids=ids)
def test_real_pettingzoo_tools_when_installed(ctor):
    pz_test = pytest.importorskip("pettingzoo.test")
    from pettingzoo.utils.conversions import parallel_to_aec
    pz_test.parallel_api_test(ctor(), num_cycles=1000)
    pz_test.parallel_seed_test(ctor, num_cycles=500)
    pz_test.api_test(parallel_to_aec(ctor()), num_cycles=200)
