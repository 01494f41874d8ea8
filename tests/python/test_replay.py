"""skyisle.Replay reads back exactly what `skyisle replay export` writes; replays
saved from Python verify and carry the actions sent."""
import json

import numpy as np
import pytest

import skyisle
from conftest import data_path, run_cli, scenario_path, seed_action_spaces

F32 = np.float32


def export(path):
    return json.loads(run_cli("replay", "export", path).stdout)


def assert_equal_to_export(rep, j):
    h = j["header"]
    assert rep.header["seed"] == h["seed"] and rep.header["team_size"] == tuple(h["team_size"])
    assert rep.header["red_policy"] == h["red_policy"] and rep.header["blue_policy"] == h["blue_policy"]
    assert rep.header["format_version"] == h["format_version"]
    assert rep.header["scenario"] == h["scenario"]
    assert rep.terminated == j["terminated"] and rep.truncated == j["truncated"]
    assert rep.metrics == j["metrics"]
    frames = j["frames"]
    assert rep.num_frames == len(frames)
    ev = 0
    for f, fj in enumerate(frames):
        assert rep.step[f] == fj["step"]
        for i, u in enumerate(fj["uavs"]):
            assert ["red", "blue"][rep.uavs["team"][f, i]] == u["team"]
            assert ["fighter", "recon"][rep.uavs["type"][f, i]] == u["type"]
            assert bool(rep.uavs["alive"][f, i]) == u["alive"]
            for k in ("x", "y", "heading", "roll", "speed", "hp", "radar_range"):
                assert rep.uavs[k][f, i] == F32(u[k]), (f, i, k)
            for k in ("missiles", "cooldown", "radar", "jammer", "death_step"):
                assert rep.uavs[k][f, i] == u[k], (f, i, k)
        for team in ("red", "blue"):
            for e, t in enumerate(fj["tracks"][team]):
                for k in ("x", "y", "heading", "passive_bearing"):
                    assert rep.tracks[team][k][f, e] == F32(t[k])
                for k in ("seen", "radar", "last_seen_step", "passive", "passive_unit"):
                    assert rep.tracks[team][k][f, e] == t[k]
        assert bool(rep.has_actions[f]) == bool(fj["actions"])
        for i, a in enumerate(fj["actions"]):
            got = rep.actions[f, i]
            assert got["roll_rate"] == F32(a["roll_rate"]) and got["thrust"] == F32(a["thrust"])
            assert (got["radar"], got["jammer"], got["attack"]) == (a["radar"], a["jammer"], a["attack"])
        assert bool(rep.has_rewards[f]) == bool(fj["rewards"])
        if fj["rewards"]:
            assert np.array_equal(rep.rewards[f], np.array(fj["rewards"], dtype=F32))
        for e in fj["events"]:
            assert rep.events["frame"][ev] == f and rep.events["type"][ev] == e["type"]
            assert ["red", "blue"][rep.events["team"][ev]] == e["team"]
            assert rep.events["unit"][ev] == e["unit"] and rep.events["target"][ev] == e["target"]
            assert rep.events["value"][ev] == F32(e["value"])
            ev += 1
        c = fj["capture"]
        assert rep.capture["holder"][f, 0] == c["holder"] and rep.capture["progress"][f, 0] == F32(c["progress"])
        assert bool(rep.capture["contested"][f, 0]) == c["contested"]
        assert rep.capture["captured_by"][f, 0] == c["captured_by"]
    assert ev == len(rep.events["frame"])


def test_shipped_replay_equals_export():
    path = data_path("replays", "mid_battle_7v7.skyrep")
    rep = skyisle.Replay(path)
    assert_equal_to_export(rep, export(path))
    assert rep.to_json() == run_cli("replay", "export", path).stdout


def test_replay_saved_from_python(tmp_path):
    path = tmp_path / "ep{episode}.skyrep"
    env = skyisle.parallel_env(scenario_path("5v5_rectangle.json"), blue="rule", max_steps=80,
                               replay_path=str(path))
    seed_action_spaces(env, 1)
    env.reset(seed=6)
    sent = []
    while env.agents:
        acts = {a: env.action_space(a).sample() for a in env.agents}
        sent.append(acts)
        env.step(acts)
    rep = skyisle.Replay(tmp_path / "ep0.skyrep")
    assert rep.verify()
    assert rep.header["red_policy"] == "python" and rep.header["blue_policy"] == "rule"
    assert rep.num_frames == len(sent) + 1 and (rep.truncated or rep.terminated)
    for f, acts in enumerate(sent):
        for a, act in acts.items():
            unit = int(a.split("_")[1])
            got = rep.actions[f, unit]
            assert got["roll_rate"] == F32(act["continuous"][0]) and got["radar"] == act["radar"]
    assert_equal_to_export(rep, export(tmp_path / "ep0.skyrep"))
    run_cli("replay", "verify", tmp_path / "ep0.skyrep")


def test_bad_replays_raise_value_error(tmp_path):
    with pytest.raises(ValueError, match="nothing.skyrep"):
        skyisle.Replay(tmp_path / "nothing.skyrep")
    src = open(data_path("replays", "mid_battle_7v7.skyrep"), "rb").read()
    cut = tmp_path / "cut.skyrep"
    cut.write_bytes(src[: len(src) // 2])
    with pytest.raises(ValueError, match="cut.skyrep"):
        skyisle.Replay(cut)
    flipped = bytearray(src)
    flipped[len(src) // 3] ^= 0xFF
    bad = tmp_path / "flipped.skyrep"
    bad.write_bytes(bytes(flipped))
    with pytest.raises(ValueError, match="flipped.skyrep"):
        skyisle.Replay(bad)


def test_column_names_and_dtypes():
    # The columns are the rows of sim/recording/recording_fields.cpp; their names and numpy
    # types are what scripts index, so they are pinned here.
    assert skyisle.Recording is skyisle.Replay
    rep = skyisle.Recording(data_path("replays", "mid_battle_7v7.skyrep"))
    u = {"x": "f4", "y": "f4", "heading": "f4", "roll": "f4", "speed": "f4", "hp": "f4", "type": "u1",
         "team": "u1", "alive": "b1", "missiles": "i2", "cooldown": "i2", "radar": "i2", "jammer": "i2",
         "radar_range": "f4", "death_step": "i2"}
    assert [(k, v.dtype.str[1:], v.shape) for k, v in rep.uavs.items()] == \
        [(k, t, (rep.num_frames, 14)) for k, t in u.items()]
    t = {"seen": "b1", "x": "f4", "y": "f4", "heading": "f4", "radar": "i2", "last_seen_step": "i2",
         "passive": "b1", "passive_bearing": "f4", "passive_unit": "i2"}
    for team in ("red", "blue"):
        assert [(k, v.dtype.str[1:], v.shape) for k, v in rep.tracks[team].items()] == \
            [(k, d, (rep.num_frames, 7)) for k, d in t.items()]
    assert list(rep.events) == ["frame", "type", "team", "unit", "target", "value"]
    assert isinstance(rep.events["type"], list) and all(isinstance(x, str) for x in rep.events["type"])
    assert [rep.events[k].dtype.str[1:] for k in ("frame", "team", "unit", "target", "value")] == \
        ["i4", "u1", "i2", "i2", "f4"]
    assert [(k, v.dtype.str[1:], v.shape) for k, v in rep.capture.items()] == \
        [("holder", "i1", (rep.num_frames, 1)), ("progress", "f4", (rep.num_frames, 1)),
         ("contested", "b1", (rep.num_frames, 1)), ("captured_by", "i1", (rep.num_frames, 1))]
