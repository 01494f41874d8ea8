"""``.skyrep`` replays (sim/recording/recording.h; README "Replays") as numpy arrays.

``Replay(path)``: ``header`` (dict; ``header["scenario"]`` the embedded scenario as a
dict), ``num_frames``, ``step`` (frames,), ``uavs[field]`` (frames, uavs) for x, y,
heading, roll, speed, hp, type, team, alive, missiles, cooldown, radar, jammer,
radar_range, death_step; ``tracks["red"|"blue"][field]`` (frames, enemies);
``actions`` ACTION_DTYPE (frames, uavs): the actions that lead from frame f to
f + 1 (zeros on the last frame, ``has_actions`` False); ``rewards`` (frames, uavs)
received arriving at frame f; ``events`` flat columns (frame, type, team, unit,
target, value); ``capture[field]`` (frames, 1); ``metrics``, ``terminated``,
``truncated``. ``verify()`` re-simulates and raises ValueError on a mismatch.
"""
from __future__ import annotations

import json
import os

from . import _core


class Replay:
    def __init__(self, path):
        self.path = os.fspath(path)
        if not os.path.exists(self.path):
            raise ValueError(f"{self.path}: replay file not found")
        self._handle = _core.read_recording(self.path)
        a = self._handle.arrays()
        self.header = dict(a["header"])
        self.header["scenario"] = json.loads(self.header["scenario_json"])
        self.step = a["step"]
        self.uavs = a["uavs"]
        self.tracks = a["tracks"]
        self.actions = a["actions"]
        self.has_actions = a["has_actions"]
        self.rewards = a["rewards"]
        self.has_rewards = a["has_rewards"]
        self.events = a["events"]
        self.capture = a["capture"]
        self.metrics = a["metrics"]
        self.terminated = a["terminated"]
        self.truncated = a["truncated"]

    @property
    def num_frames(self):
        return int(self._handle.num_frames)

    def __len__(self):
        return self.num_frames

    def verify(self):
        """Re-simulates from the header's seed and the recorded actions; True, or ValueError."""
        mismatch = self._handle.verify()
        if mismatch:
            raise ValueError(f"{self.path}: re-simulation differs: {mismatch}")
        return True

    def to_json(self):
        """The text ``skyisle replay export --format json`` writes."""
        return self._handle.to_json()

    def to_csv(self):
        return self._handle.to_csv()

    def render_frame(self, index, width=1280, height=720, zoom=None):
        """Frame ``index`` as ``skyisle render`` draws it: H x W x 3 uint8."""
        return _core.render_replay_frame(self._handle, int(index), int(width), int(height),
                                         None if zoom is None else list(zoom))

    def __repr__(self):
        return f"Replay({self.path!r}, {self.num_frames} frames)"


# The C++ side calls the file a recording (sim/recording/recording.h); both names work.
Recording = Replay
