"""skyisle.Policy(checkpoint).act() gives exactly what `skyisle policy act` prints."""
import json
import os
import shutil

import numpy as np
import pytest

import skyisle
from conftest import SOURCE_DIR, run_cli, scenario_path


def observations_of_5v5(n_steps=30):
    env = skyisle.parallel_env(scenario_path("5v5_rectangle.json"), blue="rule", max_steps=500)
    rows = {a: [] for a in env.possible_agents}
    obs, _ = env.reset(seed=4)
    for _ in range(n_steps):
        for a, o in obs.items():
            rows[a].append(o)
        obs, *_ = env.step({a: env.action_space(a).sample() for a in env.agents})
    return {a: np.array(r, dtype=np.float32) for a, r in rows.items() if r}


@pytest.mark.parametrize("unit", [0, 4])  # a fighter and a recon
def test_act_equals_policy_act_cli(tmp_path, checkpoint, unit):
    policy = skyisle.Policy(checkpoint)
    assert policy.num_agents == 5
    obs = observations_of_5v5()[f"red_{unit}"][::5]
    obs_file = tmp_path / "obs.json"
    obs_file.write_text(json.dumps({"obs": obs.tolist()}))
    cli = json.loads(run_cli("policy", "act", checkpoint, "--agent", f"red/{unit}", "--obs", obs_file).stdout)
    # Rows read back from JSON are the same float32 values.
    got = policy.act(np.array([[np.float32(x) for x in row] for row in obs.tolist()]), agent=f"red/{unit}")
    assert len(cli) == len(obs)
    for r, row in enumerate(cli):
        assert np.array_equal(got["raw"][r], np.array(row["raw"], dtype=np.float32))
        assert got["roll_rate"][r] == np.float32(row["roll_rate"])
        assert got["thrust"][r] == np.float32(row["thrust"])
        heads = [h for h in ("radar", "jammer", "attack") if h in row]
        assert heads == [h for h in ("radar", "jammer", "attack") if h in got]
        for h in heads:
            assert got[h]["choice"][r] == row[h]["choice"]
            assert np.array_equal(got[h]["probabilities"][r], np.array(row[h]["probabilities"], dtype=np.float32))


def test_policy_flies_the_parallel_env(checkpoint):
    policy = skyisle.Policy(checkpoint)
    env = skyisle.parallel_env(scenario_path("5v5_rectangle.json"), blue="rule", max_steps=60)
    obs, _ = env.reset(seed=1)
    while env.agents:
        acts = policy.actions(obs)
        assert set(acts) == set(env.agents)
        for a, act in acts.items():
            assert env.action_space(a).contains(act)
        obs, *_ = env.step(acts)


def test_checkpoint_as_blue_side(checkpoint):
    env = skyisle.parallel_env(scenario_path("5v5_rectangle.json"), blue=checkpoint, max_steps=20)
    env.reset(seed=1)
    while env.agents:
        env.step({a: env.action_space(a).sample() for a in env.agents})


def test_shipped_residual_policy_flies_with_its_expert():
    shipped = os.path.join(SOURCE_DIR, "assets", "policies", "5v5_rectangle.safetensors")
    policy = skyisle.Policy(shipped)
    assert policy.expert == "rule-capture"
    env = skyisle.parallel_env(scenario_path("5v5_rectangle.json"), blue=shipped, max_steps=40)
    obs, _ = env.reset(seed=1)
    # Each row is the unit's observation followed by the expert's action vector.
    assert policy.obs_dim(0) > len(obs["red_0"])
    with pytest.raises(ValueError, match="rule-capture expert"):
        policy.actions(obs)
    while env.agents:  # as blue, it flies with its expert beside it
        obs, *_ = env.step({a: env.action_space(a).sample() for a in env.agents})


def test_bad_checkpoints_raise_value_error(tmp_path, checkpoint):
    with pytest.raises(ValueError, match="missing.safetensors"):
        skyisle.Policy(tmp_path / "missing.safetensors")
    cut = tmp_path / "cut.safetensors"
    with open(checkpoint, "rb") as f:
        cut.write_bytes(f.read()[:1000])
    with pytest.raises(ValueError, match="cut.safetensors"):
        skyisle.Policy(cut)
    policy = skyisle.Policy(checkpoint)
    with pytest.raises(ValueError, match="observes"):
        policy.act(np.zeros(5, np.float32), agent=0)
    with pytest.raises(ValueError, match="does not exist"):
        policy.act(np.zeros(5, np.float32), agent=9)
    with pytest.raises(ValueError, match="agent"):
        policy.act(np.zeros(5, np.float32), agent="blue/1")
