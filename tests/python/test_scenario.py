"""skyisle.load_scenario / validate: problems as (path, message), ValueError naming file and field."""
import glob
import os

import pytest

import skyisle
from conftest import data_path, scenario_path


def test_load_and_overrides():
    s = skyisle.load_scenario(scenario_path("7v7_rectangle.json"))
    assert s.team_size(0) == 7 and s.name == "7v7_rectangle"
    t = s.with_overrides(max_steps=50, teams__red__size=3)
    assert t.data["max_steps"] == 50 and t.team_size(0) == 3 and s.data["max_steps"] != 50
    assert skyisle.load_scenario(s.data).json == s.json
    assert skyisle.load_scenario(s.json).json == s.json


def test_validate_lists_problems_of_bad_files():
    assert skyisle.validate(scenario_path("5v5_rectangle.json")) == []
    bad = sorted(glob.glob(data_path("bad", "*.json")))
    assert bad
    for path in bad:
        problems = skyisle.validate(path)
        assert problems, path
        assert all(isinstance(p, tuple) and len(p) == 2 for p in problems)
        with pytest.raises(ValueError) as e:
            skyisle.load_scenario(path)
        assert os.path.basename(path) in str(e.value)


def test_problem_paths_name_the_field():
    problems = skyisle.validate(data_path("bad", "hit_probability_above_one.json"))
    assert any("hit_probability" in p for p, _ in problems)


def test_save_round_trip(tmp_path):
    s = skyisle.load_scenario(scenario_path("5v5_triangle.json"))
    s.save(tmp_path / "copy.json")
    assert skyisle.load_scenario(str(tmp_path / "copy.json")).json == s.json
