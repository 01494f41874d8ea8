"""skyisle.VecEnv: preallocated arrays written in place, autoreset, determinism."""
import numpy as np
import pytest

import skyisle
from conftest import scenario_path


def make(**kw):
    return skyisle.VecEnv(scenario_path("5v5_rectangle.json"), **kw)


def test_arrays_are_preallocated_and_written_in_place():
    env = make(num_envs=3, seed=2, threads=2)
    obs_before = env.observations
    ptr = env.observations.__array_interface__["data"][0]
    assert env.observations.shape == (3, env.obs_stride) and env.observations.dtype == np.float32
    assert env.rewards.shape == (3, 10) and env.terminated.dtype == np.bool_
    assert env.actions.shape == (3, 10) and env.actions.dtype == skyisle.ACTION_DTYPE
    assert env.actions.dtype.itemsize == 16
    o = env.reset()
    assert o is obs_before
    assert np.any(o != 0)
    out = env.step()
    assert out[0] is obs_before and out[1] is env.rewards
    assert env.observations.__array_interface__["data"][0] == ptr
    # Per-slot views share the buffer.
    v = env.obs(4)
    assert np.shares_memory(v, env.observations) and v.shape == (3, env.obs_size(4))
    assert sum(env.obs_size(s) for s in range(10)) == env.obs_stride
    assert len(env.observation_names(0)) == env.obs_size(0)


def test_actions_take_effect_and_external_buffer():
    a, b = make(num_envs=2, seed=5), make(num_envs=2, seed=5)
    a.reset(), b.reset()
    acts = np.zeros((2, 10), dtype=skyisle.ACTION_DTYPE)
    acts["thrust"] = 1.0
    acts["roll_rate"] = -1.0
    for _ in range(5):
        a.actions[...] = acts
        a.step()
        b.step(acts)
    assert np.array_equal(a.observations, b.observations)
    c = make(num_envs=2, seed=5)
    c.reset()
    for _ in range(5):
        c.step()  # zero actions
    assert not np.array_equal(a.observations, c.observations)
    with pytest.raises(ValueError, match="ACTION_DTYPE"):
        a.step(np.zeros((2, 10), dtype=np.float32))
    with pytest.raises(ValueError, match="expected 20 actions"):
        a.step(np.zeros((1, 10), dtype=skyisle.ACTION_DTYPE))


def test_autoreset_after_truncation():
    env = make(num_envs=2, seed=3, max_steps=10)
    env.reset()
    for i in range(10):
        env.step()
        if i < 9:
            assert not env.truncated.any()
    assert env.truncated.all() and not env.terminated.any()
    # Auto-reset wrote the next episode's first observation (own.alive = 1 everywhere).
    for s in range(env.num_uavs):
        assert np.all(env.obs(s)[:, 0] == 1.0)
    assert env.last_metrics(0)["length"] == 10
    env.step()
    assert not env.truncated.any()


def test_same_results_whatever_the_thread_count():
    rng1, rng2 = np.random.default_rng(9), np.random.default_rng(9)
    a, b = make(num_envs=4, seed=8, threads=1), make(num_envs=4, seed=8, threads=2)
    a.reset(), b.reset()
    for _ in range(50):
        a.random_actions(rng1)
        b.random_actions(rng2)
        a.step(), b.step()
        assert np.array_equal(a.observations, b.observations)
        assert np.array_equal(a.rewards, b.rewards)


def test_bad_arguments():
    with pytest.raises(ValueError, match="num_envs"):
        make(num_envs=0)
    with pytest.raises(ValueError, match="no field 'teams.red.sizee'"):
        make(num_envs=1, teams__red__sizee=3)
