"""PettingZoo Parallel API conformance, written from the PettingZoo documentation
(https://pettingzoo.farama.org/api/parallel/ and its parallel_api_test): agent
lists, the keys of every returned dict, observations inside their spaces, actions
sampled from the action spaces accepted, termination/truncation removing agents,
the same seed giving the same trajectory."""
import warnings

import numpy as np
import pytest

import skyisle
from conftest import sample_actions, scenario_path, seed_action_spaces


def make(**kw):
    kw.setdefault("max_steps", 200)
    return skyisle.parallel_env(scenario_path("5v5_rectangle.json"), **kw)


def test_agent_lists_and_spaces():
    env = make()
    assert env.possible_agents == [f"red_{i}" for i in range(5)]
    assert env.metadata["render_modes"] == ["rgb_array"]
    obs, infos = env.reset(seed=3)
    assert env.agents == env.possible_agents and env.agents is not env.possible_agents
    assert env.num_agents == 5 and env.max_num_agents == 5
    assert set(obs) == set(env.agents) == set(infos)
    for a in env.possible_agents:
        # The same space object on every call (PettingZoo: spaces are cached).
        assert env.observation_space(a) is env.observation_space(a)
        assert env.action_space(a) is env.action_space(a)
        space = env.observation_space(a)
        assert space.shape == obs[a].shape and obs[a].dtype == np.float32 == space.dtype
        assert space.contains(obs[a]), a
        act = env.action_space(a)
        assert act["continuous"].shape == (2,)
        assert act["radar"].n == 11  # K + 1 with the default 10 frequency points
        if env.unit_type(a) == "fighter":
            assert act["jammer"].n == 12 and act["attack"].n == 6  # K + 2, enemies + 1
        else:
            assert "jammer" not in act.keys() and "attack" not in act.keys()
    both = skyisle.parallel_env(scenario_path("5v5_rectangle.json"), blue=None)
    assert both.possible_agents == [f"red_{i}" for i in range(5)] + [f"blue_{i}" for i in range(5)]


def test_observation_names():
    env = make()
    env.reset(seed=1)
    names = env.observation_names("red_4")
    assert len(names) == env.observation_space("red_4").shape[0]
    assert "enemy[3].seen" in names and names[0] == "own.alive"


def test_step_dict_keys_and_spaces():
    env = make(blue="rule")
    seed_action_spaces(env, 10)
    obs, _ = env.reset(seed=5)
    steps = 0
    while env.agents:
        before = list(env.agents)
        actions = sample_actions(env)
        for a, act in actions.items():
            assert env.action_space(a).contains(act)
        obs, rew, term, trunc, infos = env.step(actions)
        steps += 1
        for d in (obs, rew, term, trunc, infos):
            assert set(d) == set(before)
        for a in before:
            assert env.observation_space(a).contains(obs[a]), (a, obs[a].min(), obs[a].max())
            assert isinstance(rew[a], float) and np.isfinite(rew[a])
            assert isinstance(term[a], bool) and isinstance(trunc[a], bool)
        assert env.agents == [a for a in before if not (term[a] or trunc[a])]
        assert set(env.agents) <= set(env.possible_agents)
        s = env.state()
        assert env.state_space.contains(s)
    assert steps <= 200
    with pytest.raises(ValueError, match="ended"):
        env.step({})


def test_truncation_removes_all_agents():
    env = make(max_steps=15, blue="idle")
    env.reset(seed=2)
    for i in range(15):
        assert env.agents
        obs, rew, term, trunc, infos = env.step({a: env.action_space(a).sample() for a in env.agents})
    assert env.agents == []
    assert all(trunc.values()) and not any(term.values())
    ep = next(iter(infos.values()))["episode"]
    assert ep["end_reason"] == "time_limit" and ep["length"] == 15


def test_termination_removes_destroyed_agents():
    # Red flies straight and never attacks; the rule-based blue hunts it down.
    env = make(max_steps=3000, blue="rule")
    env.reset(seed=4)
    idle = {"continuous": np.zeros(2, np.float32), "radar": 1, "jammer": 0, "attack": 0}
    gone = set()
    removed_by_death = False
    while env.agents:
        obs, rew, term, trunc, infos = env.step({a: dict(idle) if env.unit_type(a) == "fighter" else
                                                 {"continuous": np.zeros(2, np.float32), "radar": 1}
                                                 for a in env.agents})
        assert not (set(obs) & gone), "a removed agent came back"
        for a in term:
            if term[a] and not infos[a]["alive"] and "episode" not in infos[a]:
                removed_by_death = True
                assert a not in env.agents
        gone |= {a for a in term if term[a] or trunc[a]}
    assert removed_by_death, "no red UAV was destroyed (and removed) before the end"


def test_same_seed_same_trajectory_and_seed_matters():
    def trajectory(seed, n=60):
        env = make(blue="rule")
        seed_action_spaces(env, 99)
        obs, _ = env.reset(seed=seed)
        out = [np.concatenate([obs[a] for a in env.agents])]
        for _ in range(n):
            if not env.agents:
                break
            obs, rew, term, trunc, _ = env.step(sample_actions(env))
            out.append(np.concatenate([obs[a] for a in sorted(obs)] + [np.array(list(rew.values()), np.float32)]))
        return out

    a, b, c = trajectory(7), trajectory(7), trajectory(8)
    assert len(a) == len(b) and all(np.array_equal(x, y) for x, y in zip(a, b))
    assert not np.array_equal(a[0], c[0])


def test_reset_without_seed_continues_the_episode_sequence():
    env = make()
    o0, _ = env.reset(seed=11)
    o1, _ = env.reset()
    o0b, _ = env.reset(seed=11)
    assert np.array_equal(o0["red_0"], o0b["red_0"])
    assert not np.array_equal(o0["red_0"], o1["red_0"])


def test_render_none_warns_and_close():
    env = make()
    env.reset(seed=1)
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        assert env.render() is None
    assert w
    env.close()


def test_bad_actions_raise_value_error():
    env = make()
    env.reset(seed=1)
    with pytest.raises(ValueError, match="unknown agent 'red_9'"):
        env.step({"red_9": env.action_space("red_0").sample()})
    with pytest.raises(ValueError, match=r"red_0.*radar.*outside 0..10"):
        env.step({"red_0": {"continuous": np.zeros(2), "radar": 11}})
    with pytest.raises(ValueError, match=r"red_0.*continuous"):
        env.step({"red_0": {"continuous": np.array([2.0, 0.0])}})
    with pytest.raises(ValueError, match="unknown head"):
        env.step({"red_0": {"missile": 1}})
    with pytest.raises(ValueError, match="expected a dict"):
        env.step([1, 2])
    # The env is still usable after the errors.
    env.step({a: env.action_space(a).sample() for a in env.agents})


def test_bad_constructor_arguments_raise_value_error(tmp_path):
    with pytest.raises(ValueError, match="nope.json: scenario file not found"):
        skyisle.parallel_env("nope.json")
    with pytest.raises(ValueError, match="render_mode"):
        make(render_mode="human")
    with pytest.raises(ValueError, match="no field 'combat.dammage'"):
        make(combat__dammage=3)
    with pytest.raises(ValueError, match="hit_probability"):
        make(combat__hit_probability=2.0)
    with pytest.raises(ValueError, match="blue: .*no_such_policy"):
        make(blue="no_such_policy")
    bad = tmp_path / "broken.json"
    bad.write_text('{"format": "skyisle.scenario", "version": 1, "teams": {"red": {"size": 0}}}')
    with pytest.raises(ValueError, match=r"broken.json: .*teams.red.size"):
        skyisle.parallel_env(str(bad))


def test_pettingzoo_parallel_api_test_when_installed():
    pz = pytest.importorskip("pettingzoo.test")
    pz.parallel_api_test(make(max_steps=100), num_cycles=100)
