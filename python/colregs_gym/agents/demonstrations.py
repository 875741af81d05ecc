"""Demonstrations from a scripted expert, for a warm start of a learned policy (behaviour cloning,
DAgger).

    from colregs_gym.agents.demonstrations import Demonstrator, collect

    expert = Demonstrator("sbmpc:improved", route_gate=True)
    data = collect({"source": {"type": "random"}}, expert, n_episodes=100, seed=10_000_000)
    data["obs"].shape, data["actions"].shape      # (N, obs_dim), (N, 2): one row per decision step

The expert is asked for its action at every decision step through the env
(:meth:`colregs_gym.baselines.Baseline.__call__`: its set-point mapped to the env's continuous
action, the course offset relative to the LOS course, clipped to the box), so its own state (SB-MPC's
held behaviour and encounter roles) follows the episode, as :class:`colregs_gym.agents.shield.Shielded` does.
With ``route_gate`` the label is the path-following action ``[0, 0]`` (LOS at cruise speed) whenever
the env's ``route_due`` observation feature is set (no target engaged and closing: the encounter is
past, the route is to be regained), and the expert's otherwise.

:func:`collect` rolls episodes out from one seed of the env's scenario stream: the first episode is
reset with ``seed``, the next ones continue that stream, as a training env does (each random
encounter is drawn with a 64-bit generator seed from the stream, named ``random/<seed>``). With a ``policy``
(DAgger, Ross et al. 2011) each step's action is the expert's with probability ``beta`` and the
policy's otherwise (drawn from a generator seeded with ``seed``); the label is always the expert's,
in the state the mixture visited. The same arguments give the same data, bit for bit.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from .. import _core
from ..baselines import Baseline, baseline
from ..env import ColregsEnv

__all__ = ["Demonstrator", "collect", "Cloner", "clone", "PATH_FOLLOWING"]

#: The continuous action of pure LOS path following at cruise speed.
PATH_FOLLOWING = np.zeros(2, dtype=np.float32)


class Demonstrator:
    """A scripted expert as a labeller ``(obs, env) -> action`` in the env's continuous action space.

    Args:
        expert: a baseline name (:func:`colregs_gym.policy_names`), default ``sbmpc:improved``.
        route_gate: while the env's ``route_due`` feature is set, path following (``[0, 0]``)
            instead of the expert's action. Default True.
        params: the expert's parameter overrides (as :func:`colregs_gym.baselines.baseline` takes
            them, e.g. ``{"course_offsets_deg": [-45, -30, ..., 45]}`` for SB-MPC).
    """

    def __init__(self, expert: str = "sbmpc:improved", route_gate: bool = True, params: Mapping[str, Any] | None = None):
        self.expert_name = str(expert)
        self.params = dict(params or {})
        baseline(self.expert_name, **self.params)  # refuses an unknown name or parameter by name
        self.route_gate = bool(route_gate)
        self._expert: Baseline | None = None
        self._route_idx: int | None = None
        self._env_id: int | None = None
        #: Decision steps labelled so far by the expert / by the route gate (path following).
        self.expert_steps = 0
        self.gate_steps = 0

    def start_episode(self) -> None:
        """A fresh expert for a new episode (its state must not carry over)."""
        self._expert = baseline(self.expert_name, **self.params)

    def _route_due(self, obs: np.ndarray, env: Any) -> bool:
        u = getattr(env, "unwrapped", env)
        if self._route_idx is None or self._env_id != id(u):
            names = list(u.core.obs_names())
            if "route_due" not in names:
                raise _core.invalid_value(
                    "observation", "without the route_due feature", "an env config whose observation has route_due"
                )
            self._route_idx = names.index("route_due")
            self._env_id = id(u)
        return bool(obs[self._route_idx] > 0.5)

    def __call__(self, obs: np.ndarray, env: Any) -> np.ndarray:
        """The expert's label for this decision step (float32, shape (2,))."""
        u = getattr(env, "unwrapped", env)
        if u.core.action_kind != "continuous":
            raise _core.invalid_value("action.kind", repr(u.core.action_kind), "'continuous' for demonstrations")
        if self._expert is None:
            self.start_episode()
        assert self._expert is not None
        a = np.asarray(self._expert(env), dtype=np.float32)  # every step: the expert's state follows
        if self.route_gate and self._route_due(obs, env):
            self.gate_steps += 1
            return PATH_FOLLOWING.copy()
        self.expert_steps += 1
        return a

    def __repr__(self) -> str:
        extra = f", params={self.params!r}" if self.params else ""
        return f"Demonstrator({self.expert_name!r}, route_gate={self.route_gate}{extra})"


def _check_count(field: str, value: Any, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or int(value) < low:
        raise _core.invalid_value(field, repr(value), f"an integer >= {low}")
    return int(value)


def collect(
    env_config: Mapping[str, Any],
    expert: Demonstrator,
    n_episodes: int,
    seed: int,
    *,
    policy: Callable[[np.ndarray], Any] | None = None,
    beta: float = 1.0,
) -> dict[str, Any]:
    """Rolls out ``n_episodes`` episodes of the env ``env_config`` from scenario-stream seed ``seed``
    and labels every decision step with ``expert``.

    Args:
        env_config: the env config (:class:`colregs_gym.ColregsEnv` keyword arguments; the continuous
            action kind).
        expert: the labeller.
        n_episodes: how many episodes (>= 1).
        seed: the reset seed of the first episode (the next ones continue its stream) and of the
            mixture's draws.
        policy: the learner ``obs -> action`` for DAgger; None: the expert acts (behaviour cloning).
        beta: with a policy, the probability that a step's action is the expert's, in [0, 1].

    Returns a dict: ``obs`` (N, obs_dim) float32, ``actions`` (N, 2) float32 (the expert's labels),
    ``episode`` (N,) int64 (the episode index of each row), ``expert_acted`` (N,) bool (whether the
    expert's action was applied), per episode ``collision`` and ``goal`` (bool arrays of length
    ``n_episodes``, the env's ending flags), ``scenarios`` (the episodes' scenario names, e.g.
    ``random/<generator seed>``), and ``expert_share`` (float: the share of rows the expert labelled, not the
    route gate).
    """
    n_episodes = _check_count("n_episodes", n_episodes, 1)
    seed = _check_count("seed", seed, 0)
    b = float(beta)
    if not (math.isfinite(b) and 0.0 <= b <= 1.0):
        raise _core.invalid_value("beta", repr(beta), "a number in [0, 1]")
    env = ColregsEnv(**dict(env_config))
    if env.core.action_kind != "continuous":
        raise _core.invalid_value("action.kind", repr(env.core.action_kind), "'continuous' for demonstrations")
    rng = np.random.default_rng(seed)
    obs_rows: list[np.ndarray] = []
    act_rows: list[np.ndarray] = []
    ep_rows: list[int] = []
    acted: list[bool] = []
    collision = np.zeros(n_episodes, dtype=bool)
    goal = np.zeros(n_episodes, dtype=bool)
    names: list[str] = []
    e0, g0 = expert.expert_steps, expert.gate_steps
    for k in range(n_episodes):
        obs, _ = env.reset(seed=seed) if k == 0 else env.reset()
        expert.start_episode()
        names.append(str(env.core.scenario()["name"]))
        while True:
            label = expert(obs, env)
            use_expert = policy is None or (b > 0.0 and rng.random() < b)
            action = label if use_expert else np.asarray(policy(obs), dtype=np.float32).reshape(2)  # type: ignore[misc]
            obs_rows.append(obs.astype(np.float32, copy=True))
            act_rows.append(label)
            ep_rows.append(k)
            acted.append(bool(use_expert))
            obs, _, terminated, truncated, info = env.step(action)
            if terminated or truncated:
                collision[k] = bool(info["collision"])
                goal[k] = bool(info["goal"])
                break
    labelled = (expert.expert_steps - e0) + (expert.gate_steps - g0)
    return {
        "obs": np.stack(obs_rows).astype(np.float32),
        "actions": np.stack(act_rows).astype(np.float32),
        "episode": np.asarray(ep_rows, dtype=np.int64),
        "expert_acted": np.asarray(acted, dtype=bool),
        "collision": collision,
        "goal": goal,
        "scenarios": names,
        "expert_share": (expert.expert_steps - e0) / labelled if labelled else 0.0,
    }


class Cloner:
    """Behaviour cloning of an SB3 actor-critic ``policy`` (a Gaussian policy such as PPO's
    ``MlpPolicy``): least squares between its mean action and the labels ``actions`` for the
    (already normalised) ``obs``, with Adam over the actor's parameters only (the critic and the
    log-std are left as they are). Batches are drawn with a numpy generator seeded with ``seed``;
    nothing is drawn from torch's generators, and they are left as they are. :meth:`epoch` passes
    over the data once; :meth:`steps` takes a given number of batches (a BC term interleaved with RL
    updates)."""

    def __init__(self, policy: Any, obs: np.ndarray, actions: np.ndarray, *, lr: float, batch_size: int, seed: int):
        import torch

        self.batch_size = _check_count("batch_size", batch_size, 1)
        seed = _check_count("seed", seed, 0)
        if len(obs) != len(actions) or len(obs) == 0:
            raise _core.invalid_value("actions", f"{len(actions)} rows for {len(obs)} observations",
                                      "one label per observation, at least one")
        self._torch = torch
        self.policy = policy
        self.rng = np.random.default_rng(seed)
        actor = [p for name, p in policy.named_parameters()
                 if name.startswith(("mlp_extractor.policy_net", "action_net", "pi_features_extractor"))
                 or (name.startswith("features_extractor") and policy.share_features_extractor)]
        self.opt = torch.optim.Adam(actor, lr=float(lr))
        self.x = torch.as_tensor(obs, dtype=torch.float32)
        self.y = torch.as_tensor(np.clip(actions, -1.0, 1.0), dtype=torch.float32)

    def _batch(self, idx: np.ndarray) -> float:
        i = self._torch.as_tensor(idx)
        mean = self.policy.get_distribution(self.x[i]).distribution.mean
        loss = self._torch.mean((mean - self.y[i]) ** 2)
        self.opt.zero_grad()
        loss.backward()
        self.opt.step()
        return float(loss.detach())

    def epoch(self) -> float:
        """One pass over the data in a shuffled order; the epoch's mean squared error."""
        order = self.rng.permutation(len(self.x))
        self.policy.set_training_mode(True)
        total = 0.0
        for i in range(0, len(order), self.batch_size):
            idx = order[i:i + self.batch_size]
            total += self._batch(idx) * len(idx)
        self.policy.set_training_mode(False)
        return total / len(order)

    def steps(self, n: int) -> float:
        """``n`` batches drawn at random; their mean squared error (0 for ``n`` = 0)."""
        if n <= 0:
            return 0.0
        self.policy.set_training_mode(True)
        losses = [self._batch(self.rng.integers(0, len(self.x), self.batch_size)) for _ in range(n)]
        self.policy.set_training_mode(False)
        return float(np.mean(losses))


def clone(policy: Any, obs: np.ndarray, actions: np.ndarray, *, epochs: int, lr: float, batch_size: int,
          seed: int) -> list[float]:
    """Behaviour cloning for ``epochs`` passes (:class:`Cloner`); the mean squared error of each
    epoch."""
    epochs = _check_count("epochs", epochs, 1)
    c = Cloner(policy, obs, actions, lr=lr, batch_size=batch_size, seed=seed)
    return [c.epoch() for _ in range(epochs)]
