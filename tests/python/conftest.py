"""Shared fixtures of the Python suites (run by ctest: PYTHONPATH = BUILD/python,
SKYISLE_BIN = the skyisle executable, SKYISLE_SOURCE_DIR = the repository)."""
import json
import os
import subprocess

import numpy as np
import pytest

import skyisle

SOURCE_DIR = os.environ.get("SKYISLE_SOURCE_DIR",
                            os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))


def skyisle_bin():
    path = os.environ.get("SKYISLE_BIN")
    if not path:
        path = os.path.join(os.path.dirname(os.path.dirname(skyisle.__file__)), "..", "skyisle")
    assert os.path.exists(path), f"skyisle executable not found at {path}: set SKYISLE_BIN"
    return path


def run_cli(*args, check=True):
    """Runs `skyisle ARGS`; returns stdout."""
    p = subprocess.run([skyisle_bin(), *map(str, args)], capture_output=True, text=True, cwd=SOURCE_DIR)
    if check:
        assert p.returncode == 0, f"skyisle {' '.join(map(str, args))} failed ({p.returncode}):\n{p.stderr}"
    return p


def scenario_path(name):
    return os.path.join(SOURCE_DIR, "scenarios", name)


def data_path(*parts):
    return os.path.join(SOURCE_DIR, "tests", "data", *parts)


@pytest.fixture(scope="session")
def checkpoint(tmp_path_factory):
    """A real (briefly trained) 5 v 5 MADDPG run folder, made with `skyisle train`."""
    out = tmp_path_factory.mktemp("train") / "run"
    run_cli("train", scenario_path("5v5_rectangle.json"), "--recipe", "paper-table2", "--variant", "maddpg", "--blue", "rule",
            "--episodes", 1, "--max-steps", 40, "--seed", 3, "--threads", 1, "--out", out,
            "--set", "bc_episodes=0")
    ckpts = sorted((out / "checkpoints").glob("*.safetensors"))
    assert ckpts, f"skyisle train wrote no checkpoint into {out}"
    return str(ckpts[-1])


@pytest.fixture
def scenario5():
    return scenario_path("5v5_rectangle.json")


@pytest.fixture
def scenario7():
    return scenario_path("7v7_rectangle.json")


def sample_actions(env, spaces_seed=None):
    return {a: env.action_space(a).sample() for a in env.agents}


def seed_action_spaces(env, seed):
    for i, a in enumerate(env.possible_agents):
        env.action_space(a).seed(seed + i)
