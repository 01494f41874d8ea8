"""A random policy over 1,000 steps, in the parallel env (reset when every agent
has left) and in the batched VecEnv (autoreset)."""
import numpy as np

import skyisle
from conftest import scenario_path, seed_action_spaces


def test_parallel_env_random_policy_1000_steps():
    env = skyisle.parallel_env(scenario_path("5v5_rectangle.json"), blue="rule", max_steps=150)
    seed_action_spaces(env, 0)
    obs, _ = env.reset(seed=42)
    episodes, total, steps_seen = 0, 0.0, 0
    for step in range(1000):
        if not env.agents:
            episodes += 1
            obs, _ = env.reset()
        obs, rew, term, trunc, infos = env.step({a: env.action_space(a).sample() for a in env.agents})
        for a, o in obs.items():
            assert env.observation_space(a).contains(o)
        total += sum(rew.values())
        steps_seen += 1
    assert steps_seen == 1000
    assert episodes >= 6  # 150-step missions: at least 1000 // 150 ended
    assert np.isfinite(total)


def test_vec_env_random_policy_1000_steps():
    env = skyisle.VecEnv(scenario_path("5v5_rectangle.json"), num_envs=4, seed=1, threads=2, max_steps=120)
    rng = np.random.default_rng(0)
    env.reset()
    ended = 0
    ret = np.zeros(env.num_envs)
    episodes = 0
    for _ in range(1000):
        env.random_actions(rng)
        obs, rew, term, trunc, infos = env.step()
        assert np.all(np.abs(obs) <= 1.0)
        ret += rew.sum(axis=1)
        ended += int(np.count_nonzero(term | trunc))
        if infos:
            assert np.array_equal(infos["_episode"], term | trunc)
            assert np.all(np.abs(infos["final_obs"][infos["_final_obs"]]) <= 1.0)
            episodes += int(np.count_nonzero(infos["_episode"]))
        else:
            assert not (term | trunc).any()
    assert ended >= 4 * (1000 // 120) and episodes == ended
    assert np.all(np.isfinite(ret))
    m = env.last_metrics(0, 0)
    assert m["length"] >= 1 and m["end_reason"] in ("elimination", "capture", "time_limit")
