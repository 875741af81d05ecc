"""A stable-baselines3 ``VecEnv`` of N multi-agent worlds x M agents, stepped in Rust: one shared policy
for every agent (``pip install stable-baselines3 pettingzoo``).

    from stable_baselines3 import PPO
    from colregs_gym.adapters.sb3_multi import MultiAgentVecEnv

    venv = MultiAgentVecEnv(num_worlds=16, seed=0, source={"type": "ring", "ships": 8})
    PPO("MlpPolicy", venv).learn(100_000)

Row ``w·M + k`` is agent slot ``k`` of world ``w``. "Black death" for finished agents: a row whose
agent has finished gets a zero observation and zero reward (done False) until its world resets, which
happens in the step its last agent finishes; rows that finished earlier are then reported done (with a
zero ``terminal_observation``, ``infos[i]["black_death"]``), so that no zero run crosses a world reset.
An agent's own end is done with its final observation in ``infos[i]["terminal_observation"]``,
``infos[i]["TimeLimit.truncated"]`` for truncation. Rewards are float32.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvIndices

from .. import _core
from .._pickling import RebuiltFromArgs

__all__ = ["MultiAgentVecEnv"]


class MultiAgentVecEnv(RebuiltFromArgs, VecEnv):
    """``num_worlds`` multi-agent worlds of the config's M agent slots: ``num_worlds · M`` rows.

    Args:
        num_worlds: number of worlds.
        seed: world ``w`` is seeded ``seed + w`` at the first reset (None: 0).
        term_infos: put each row's named reward terms in ``infos[i]["rewards"]`` (default False: the
            step then builds no per-row dicts but for the rows that end).
        **config: the multi-agent core config (see :func:`colregs_gym.adapters.pettingzoo.parallel_env`;
            ``drivers`` takes names only here: a saved model steers through the ParallelEnv).

    ``pickle`` and ``copy.deepcopy`` rebuild it from these arguments (un-reset, seeded as given).
    """

    def __init__(self, num_worlds: int = 8, seed: int | None = None, term_infos: bool = False, **config: Any):
        self._remember_args(num_worlds=num_worlds, seed=seed, term_infos=term_infos, **config)
        self.core = _core.MultiBatchCore(config, num_worlds)
        rows, d = self.core.rows, self.core.obs_dim
        self.slots = self.core.slots
        probe = _core.MultiCore(config)
        obs_space = gym.spaces.Box(low=probe.obs_low(), high=probe.obs_high(), dtype=np.float32)
        n = probe.n_discrete
        act_space: gym.spaces.Space = gym.spaces.Discrete(n) if n is not None else gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
        self._discrete = n is not None
        self._obs = np.zeros((rows, d), np.float32)
        self._rewards = np.zeros(rows, np.float64)
        self._terminated = np.zeros(rows, bool)
        self._truncated = np.zeros(rows, bool)
        self._terms = np.zeros((rows, _core.N_REWARD_TERMS), np.float64)
        self.core.bind(self._obs, self._rewards, self._terminated, self._truncated, self._terms)
        self._actions = np.zeros((rows, self.core.action_dim), np.float32)
        self._term_names = tuple(_core.reward_term_names())
        self._term_infos = term_infos
        self._seed = seed
        self._empty: list[dict[str, Any]] = [{} for _ in range(rows)]
        # Rows whose agent has finished while its world runs on (black death).
        self._dead = np.zeros(rows, bool)
        super().__init__(rows, obs_space, act_space)

    def reset(self):
        seed = self._seeds[0] if self._seeds and self._seeds[0] is not None else self._seed
        self.core.reset(0 if seed is None else int(seed))
        self._dead[:] = False
        self._reset_seeds()
        return self._obs.copy()

    def step_async(self, actions: np.ndarray) -> None:
        a = np.asarray(actions)
        if self._discrete:
            a = a.reshape(self.num_envs, 1)
        np.copyto(self._actions, a.reshape(self._actions.shape), casting="unsafe")

    def step_wait(self):
        self.core.step(self._actions)
        dones = self._terminated | self._truncated
        black = dones & self._dead
        self._dead |= dones
        self._dead[np.repeat(self.core.reset_mask(), self.slots)] = False
        if self._term_infos:
            infos: list[dict[str, Any]] = [{"rewards": dict(zip(self._term_names, r, strict=True))} for r in self._terms.tolist()]
        else:
            infos = [{} for _ in range(self.num_envs)] if dones.any() else list(self._empty)
        if dones.any():
            final = self.core.final_observations()
            for i in np.flatnonzero(dones).tolist():
                info = infos[i]
                info["terminal_observation"] = final[i]
                info["TimeLimit.truncated"] = bool(self._truncated[i] and not self._terminated[i])
                if black[i]:
                    info["black_death"] = True
        return self._obs.copy(), self._rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        pass

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        if attr_name == "render_mode":
            return [None for _ in self._get_indices(indices)]
        raise AttributeError(attr_name)

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        raise AttributeError(attr_name)

    def env_method(self, method_name: str, *method_args, indices: VecEnvIndices = None, **method_kwargs) -> list[Any]:
        raise _core.unknown_name("env method", str(method_name), "(none)")

    def env_is_wrapped(self, wrapper_class: type, indices: VecEnvIndices = None) -> list[bool]:
        return [False for _ in self._get_indices(indices)]

    def get_images(self) -> Sequence[np.ndarray | None]:
        return [None] * self.num_envs
