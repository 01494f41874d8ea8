"""render() and render_frame() give exactly the frame the PNG renderer
(`skyisle render`) writes for the same replay frame / scenario still."""
import numpy as np
import pytest

import skyisle
from conftest import run_cli, scenario_path, seed_action_spaces

W, H = 320, 180


def test_render_equals_png_renderer_frame(tmp_path):
    rep = tmp_path / "battle.skyrep"
    env = skyisle.parallel_env(scenario_path("5v5_rectangle.json"), blue="rule", max_steps=400,
                               render_mode="rgb_array", render_size=(W, H), replay_path=str(rep))
    seed_action_spaces(env, 3)
    env.reset(seed=21)
    frames = {0: env.render()}
    for step in range(1, 41):
        env.step({a: env.action_space(a).sample() for a in env.agents})
        if step in (12, 40):
            frames[step] = env.render()
    env.close()  # finishes the recording (episode cut short)
    for step, img in frames.items():
        assert img.shape == (H, W, 3) and img.dtype == np.uint8
        out = tmp_path / f"png{step}"
        run_cli("render", rep, "--out", out, "--from", step, "--to", step, "--size", f"{W}x{H}")
        png = skyisle.read_png(out / f"frame_{step:06d}.png")
        assert np.array_equal(img, png), f"frame {step}: {np.count_nonzero(img != png)} bytes differ"
        assert np.array_equal(skyisle.render_frame(skyisle.Replay(rep), step, W, H), png)
    assert not np.array_equal(frames[0], frames[40])


def test_render_after_episode_end_equals_last_png(tmp_path):
    rep = tmp_path / "short.skyrep"
    env = skyisle.parallel_env(scenario_path("5v5_rectangle.json"), blue="rule", max_steps=25,
                               render_mode="rgb_array", render_size=(W, H), replay_path=str(rep))
    env.reset(seed=2)
    while env.agents:
        env.step({a: env.action_space(a).sample() for a in env.agents})
    img = env.render()
    out = tmp_path / "png"
    run_cli("render", rep, "--out", out, "--from", 25, "--to", 25, "--size", f"{W}x{H}")
    assert np.array_equal(img, skyisle.read_png(out / "frame_000025.png"))


def test_render_frame_of_a_scenario_equals_cli_still(tmp_path):
    path = scenario_path("7v7_ellipse.json")
    out = tmp_path / "still.png"
    run_cli("render", path, "--out", out, "--size", f"{W}x{H}", "--seed", 5)
    assert np.array_equal(skyisle.render_frame(path, width=W, height=H, seed=5), skyisle.read_png(out))


def test_render_bad_input():
    with pytest.raises(ValueError, match="size"):
        skyisle.render_frame(scenario_path("5v5_rectangle.json"), width=4, height=4)
    with pytest.raises(ValueError, match="missing.png"):
        skyisle.read_png("missing.png")
