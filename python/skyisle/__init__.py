"""skyisle from Python: multi-UAV island-capture battles (README "Python").

* ``parallel_env(scenario, blue="rule", ...)`` - PettingZoo Parallel API env
* ``VecEnv(scenario, num_envs, ...)`` - batched numpy env over the C++ thread pool
  (Gymnasium vector API, same-step autoreset; ``groups``: UAVs by unit type)
* ``load_scenario`` / ``validate`` - scenario files, JSON text, dicts, overrides
* ``Replay(path)`` - .skyrep replays as numpy arrays; ``verify()``
* ``Policy(checkpoint)`` - trained actors; ``act()`` as ``skyisle policy act``
* ``render_frame(...)`` - frames as ``skyisle render`` draws them
"""
from __future__ import annotations

from . import _core, spaces
from .parallel_env import ACTION_DTYPE, ParallelEnv, parallel_env
from .policy import Policy
from .replay import Recording, Replay
from .scenario import Scenario, load_scenario, validate
from .unit_groups import UnitGroups
from .vec_env import AutoresetMode, VecEnv

__version__ = _core.__version__


def render_frame(source, index=0, width=1280, height=720, seed=1, zoom=None):
    """H x W x 3 uint8 frame: a Replay (or replay path) at frame ``index``, or a
    scenario's initial state for ``seed`` (as ``skyisle render SCENARIO.json``)."""
    if isinstance(source, str) and source.endswith(".skyrep"):
        source = Replay(source)
    if isinstance(source, Replay):
        return source.render_frame(index, width, height, zoom)
    s = load_scenario(source)
    return _core.render_initial_state(s.json, s.source, int(seed), int(width), int(height),
                                      None if zoom is None else list(zoom))


def read_png(path):
    """A PNG file as H x W x 3 uint8 (render/png_writer.h)."""
    return _core.read_png(str(path))


def write_png(image, path):
    _core.write_png(image, str(path))


__all__ = ["ACTION_DTYPE", "AutoresetMode", "ParallelEnv", "Policy", "Recording", "Replay", "Scenario", "UnitGroups", "VecEnv",
           "load_scenario", "parallel_env", "read_png", "render_frame", "spaces", "validate", "write_png"]
