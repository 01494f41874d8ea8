"""Trained policies (checkpoint, ``skyisle policy export`` file or run folder).

``Policy(path).act(observations, agent)`` gives per observation row what
``skyisle policy act PATH --agent red/K`` prints: ``raw`` actor outputs,
``roll_rate`` and ``thrust`` (tanh), and per discrete head ``choice`` (argmax) and
``probabilities`` (softmax). ``actions(obs_dict)`` turns env observations into the
deterministic env actions of the parallel env (agents of the policy's side).
"""
from __future__ import annotations

import os

import numpy as np

from . import _core


def _unit(agent, side):
    if isinstance(agent, (int, np.integer)):
        return int(agent)
    text = str(agent)
    for sep in ("/", "_"):
        if sep in text:
            s, _, k = text.partition(sep)
            if s != side:
                raise ValueError(f"agent {text!r}: this policy flies the {side} side")
            try:
                return int(k)
            except ValueError:
                break
    raise ValueError(f"agent: expected a unit index, '{side}/K' or '{side}_K', got {agent!r}")


class Policy:
    def __init__(self, checkpoint, side="red"):
        path = os.fspath(checkpoint)
        if not os.path.exists(path):
            raise ValueError(f"{path}: checkpoint not found")
        self.side = side
        self._core = _core.PolicyCore(path, side)
        self.path = self._core.path
        self.num_agents = self._core.num_agents
        # Residual actors (docs/training.md "Residual on the expert"): the expert
        # whose action vector ends every observation row; "" for plain actors.
        self.expert = self._core.expert

    def obs_dim(self, agent):
        return self._core.obs_dim(_unit(agent, self.side))

    def unit_type(self, agent):
        return self._core.type(_unit(agent, self.side))

    def act(self, observations, agent=0):
        """observations: (obs_dim,) or (B, obs_dim). Arrays with a leading batch axis."""
        return self._core.act(_unit(agent, self.side), np.asarray(observations, dtype=np.float32))

    def actions(self, observations):
        """{agent: obs} -> {agent: env action dict} for this side's agents (tanh, argmax)."""
        if self.expert:
            raise ValueError(
                f"{self.path}: residual actors on the {self.expert} expert need its actions at the end of "
                "every observation, which the env does not provide; fly this policy as "
                "parallel_env(..., blue=CHECKPOINT) or with `skyisle simulate --red CHECKPOINT`")
        out = {}
        for agent, obs in observations.items():
            if not str(agent).startswith(self.side + "_"):
                continue
            r = self.act(obs, agent)
            a = {"continuous": np.array([r["roll_rate"][0], r["thrust"][0]], dtype=np.float32)}
            for head in ("radar", "jammer", "attack"):
                if head in r:
                    a[head] = int(r[head]["choice"][0])
            out[agent] = a
        return out
