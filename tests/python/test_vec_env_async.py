"""skyisle.VecEnv's asynchronous stepping (send / recv, EnvPool style): each env flies
what step() flies with the same actions, whichever order envs come back in; the
infos of an ended episode are those of step(), per returned row; bad calls are
refused with the env id named and change nothing."""
import numpy as np
import pytest

import skyisle
from conftest import scenario_path


def make(**kw):
    return skyisle.VecEnv(scenario_path("5v5_rectangle.json"), max_steps=30, **kw)


def frame(env, k, i):
    """Env k's actions at its own step i: a function of (k, i) only."""
    a = np.zeros(env.num_uavs, dtype=skyisle.ACTION_DTYPE)
    return env.random_actions(np.random.default_rng(1000 * k + i), a)


def frames(env, pairs):
    """(len(pairs), U) ACTION_DTYPE rows for (env k, step i) pairs (np.stack would drop the dtype's padding)."""
    out = np.zeros((len(pairs), env.num_uavs), dtype=skyisle.ACTION_DTYPE)
    for j, (k, i) in enumerate(pairs):
        out[j] = frame(env, k, i)
    return out


def traces_by_step(E, steps):
    env = make(num_envs=E, seed=5, threads=1)
    env.reset()
    out = [[] for _ in range(E)]
    for i in range(steps):
        acts = frames(env, [(k, i) for k in range(E)])
        obs, rew, term, trunc, infos = env.step(acts)
        for k in range(E):
            ep = (infos["episode"]["r"][k].copy(), int(infos["episode"]["l"][k]),
                  infos["final_obs"][k].copy(), infos["final_info"]["winner"][k]) if infos and infos["_episode"][k] else None
            out[k].append((obs[k].copy(), rew[k].copy(), bool(term[k]), bool(trunc[k]), ep))
    return out


@pytest.mark.parametrize("threads", [1, 2])
def test_send_recv_flies_the_trajectories_of_step(threads):
    E, steps = 3, 70  # two auto-resets per env (max_steps 30)
    ref = traces_by_step(E, steps)
    env = make(num_envs=E, seed=5, threads=threads)
    env.reset()
    got = [[] for _ in range(E)]
    count = [0] * E
    env.send(frames(env, [(k, 0) for k in range(E)]))  # all envs
    while env.in_flight:
        obs, rew, term, trunc, infos = env.recv(max_envs=2)
        ids = infos["env_id"]
        assert 1 <= len(ids) <= 2 and obs.shape == (len(ids), env.obs_stride)
        again = []
        for j, k in enumerate(ids):
            ep = None
            if "_episode" in infos and infos["_episode"][j]:
                ep = (infos["episode"]["r"][j], int(infos["episode"]["l"][j]), infos["final_obs"][j],
                      infos["final_info"]["winner"][j])
            got[k].append((obs[j], rew[j], bool(term[j]), bool(trunc[j]), ep))
            count[k] += 1
            if count[k] < steps:
                again.append(k)
        if again:
            env.send(frames(env, [(k, count[k]) for k in again]), np.array(again))
    episodes = 0
    for k in range(E):
        assert len(got[k]) == steps
        for i, (a, b) in enumerate(zip(got[k], ref[k])):
            assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1]), (k, i)
            assert a[2:4] == b[2:4], (k, i)
            assert (a[4] is None) == (b[4] is None), (k, i)
            if a[4] is not None:
                episodes += 1
                assert np.array_equal(a[4][0], b[4][0]) and a[4][1] == b[4][1] == 30
                assert np.array_equal(a[4][2], b[4][2]) and a[4][3] == b[4][3]
    assert episodes == 2 * E


def test_bad_sends_are_refused_and_change_nothing():
    env = make(num_envs=3, seed=1, threads=2)
    env.reset()
    row = np.zeros(env.num_uavs, dtype=skyisle.ACTION_DTYPE)
    with pytest.raises(IndexError, match="env id 3 outside 0..2"):
        env.send(np.zeros((2, env.num_uavs), dtype=skyisle.ACTION_DTYPE), [0, 3])
    with pytest.raises(IndexError, match="env id -1"):
        env.send(row, -1)
    assert env.in_flight == 0
    env.send(row, 1)
    with pytest.raises(RuntimeError, match="env 1 was sent and not received"):
        env.send(row, 1)
    with pytest.raises(RuntimeError, match="1 envs sent and not received"):
        env.step()
    with pytest.raises(ValueError, match="expected 20 actions, got 10"):
        env.send(row, [0, 2])
    with pytest.raises(ValueError, match="given twice"):
        env.send(None, [0, 0])
    assert env.in_flight == 1
    assert list(env.recv_ids(3)) == [1]  # asks for 3, one is in flight
    assert len(env.recv_ids()) == 0
    env.send(None, [0, 2])
    env.reset()  # waits for both and drops them
    assert env.in_flight == 0
    obs, *_ = env.step()  # synchronous again
    assert obs.shape == (3, env.obs_stride)
