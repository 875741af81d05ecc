"""A stable-baselines3 ``VecEnv`` over the native vector env (``pip install stable-baselines3``).

    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize
    from colregs_gym.adapters.sb3 import ColregsVecEnv

    venv = VecNormalize(VecMonitor(ColregsVecEnv("colregs_gym/Encounter-v2", num_envs=16, seed=0)))
    PPO("MlpPolicy", venv).learn(100_000)

It follows SB3's conventions: episodes reset inside the ending step, the final observation is in
``infos[i]["terminal_observation"]``, ``infos[i]["TimeLimit.truncated"]`` marks truncation, and the
episode's COLREGs report is in ``infos[i]["colregs"]``. Rewards are float32.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.running_mean_std import RunningMeanStd
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvIndices

from .. import _core
from .._pickling import RebuiltFromArgs
from ..registration import ENV_IDS
from ..vector import ColregsVectorEnv

__all__ = ["ColregsVecEnv", "FixedRunningMeanStd"]

#: Per-env methods that ``env_method`` can call (name -> what it returns).
_ENV_METHODS = ("scenario", "history", "colregs_report", "render")


class ColregsVecEnv(RebuiltFromArgs, VecEnv):
    """``num_envs`` environments of a registered id (or a config) stepped in Rust, for SB3.

    Args:
        env_id: a registered id (its default kwargs apply, overridden by ``config``).
        num_envs: number of environments.
        seed: env ``i`` is seeded ``seed + i`` at the first reset (None: drawn from entropy).
        render_mode: ``None`` or ``"rgb_array"``.
        colregs_info: put each finished episode's COLREGs report in ``infos[i]["colregs"]`` (default
            True, from the online encounter tracker; False is a little faster).
        term_infos: put each env's named reward terms in ``infos[i]["rewards"]`` every step (default
            True; False builds no per-env dicts but for the envs whose episode ends, and is faster:
            ``train.py`` uses it).
        **config: the env config (see :class:`colregs_gym.ColregsEnv`).

    ``get_attr``/``set_attr`` see the attributes of the shared env (``config``, ``spec``,
    ``observation_space``, ...) and any attribute set with ``set_attr`` on one env;
    ``env_method`` calls per-env tools: ``scenario``, ``history``, ``colregs_report``, ``render``.
    ``pickle`` and ``copy.deepcopy`` rebuild it from these arguments (un-reset, seeded as given).
    """

    def __init__(
        self,
        env_id: str = "colregs_gym/Encounter-v2",
        num_envs: int = 8,
        seed: int | None = None,
        render_mode: str | None = None,
        colregs_info: bool | None = None,
        term_infos: bool = True,
        **config: Any,
    ):
        self._remember_args(env_id=env_id, num_envs=num_envs, seed=seed, render_mode=render_mode,
                            colregs_info=colregs_info, term_infos=term_infos, **config)
        if env_id not in ENV_IDS:
            raise _core.unknown_name("env id", str(env_id), ", ".join(ENV_IDS))
        kwargs = dict(ENV_IDS[env_id])
        kwargs.update(config)
        self.env_id = env_id
        self.render_mode = render_mode
        self._venv = ColregsVectorEnv(
            num_envs=num_envs,
            autoreset_mode=AutoresetMode.SAME_STEP,
            copy=False,
            render_mode=render_mode,
            colregs_info=colregs_info,
            **kwargs,
        )
        self._single = self._venv.template_env
        self._single.spec = gym.spec(env_id)
        self._attrs: list[dict[str, Any]] = [{} for _ in range(num_envs)]
        self._actions: np.ndarray | None = None
        self._term_infos = bool(term_infos)
        self._discrete = isinstance(self._venv.single_action_space, gym.spaces.Discrete)
        super().__init__(num_envs, self._venv.single_observation_space, self._venv.single_action_space)
        if seed is not None:
            self.seed(seed)

    @property
    def core(self) -> _core.BatchCore:
        return self._venv.core

    # -- stepping ------------------------------------------------------------------------------
    def reset(self):
        seeds = list(self._seeds)
        case = None
        opts = [o for o in self._options if o]
        if opts:
            case = opts[0].get("case")
        if all(s is None for s in seeds):
            obs, _ = self._venv.reset(options={"case": case} if case is not None else None)
        else:
            obs, _ = self._venv.reset(seed=seeds, options={"case": case} if case is not None else None)
        self._reset_seeds()
        self._reset_options()
        return obs.copy()

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = actions

    def step_wait(self):
        venv = self._venv
        actions = self._actions
        if self._discrete:
            actions = np.asarray(actions).reshape(self.num_envs).astype(np.int64)
        # The vector env's step without its Gymnasium infos: SB3 wants one dict per env.
        n_ended = venv.step_native(actions)
        b = venv.buffers
        terminated, truncated = b.terminated, b.truncated
        dones = terminated | truncated
        names = b.term_names
        if self._term_infos:
            # The (N, terms) buffer holds every env's terms of this step, the ending step's for an env
            # that ended and was reset (SAME_STEP); one tolist() beats indexing per env and term.
            out_infos: list[dict[str, Any]] = [{"rewards": dict(zip(names, row, strict=True))} for row in b.terms.tolist()]
        else:
            out_infos = [{} for _ in range(self.num_envs)]
        if n_ended:
            final_obs = venv.core.final_observations()
            for i in np.flatnonzero(dones).tolist():
                info = out_infos[i]
                if not self._term_infos:  # an ending step's terms are always given
                    info["rewards"] = dict(zip(names, b.terms[i].tolist(), strict=True))
                info["terminal_observation"] = final_obs[i].copy()
                info["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
                if venv.colregs_info:
                    info["colregs"] = venv.core.score(i, True)
                info["collision"] = bool(b.collision[i])
                info["goal"] = bool(b.goal[i])
                info["grounding"] = bool(b.grounding[i])
        return b.obs.copy(), b.rewards.astype(np.float32), dones, out_infos

    def close(self) -> None:
        self._venv.close()

    # -- attributes ----------------------------------------------------------------------------
    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        out = []
        for i in self._get_indices(indices):
            if attr_name in self._attrs[i]:
                out.append(self._attrs[i][attr_name])
            elif attr_name == "render_mode":
                out.append(self.render_mode)
            else:
                out.append(getattr(self._single, attr_name))
        return out

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        for i in self._get_indices(indices):
            self._attrs[i][attr_name] = value

    def env_method(self, method_name: str, *method_args, indices: VecEnvIndices = None, **method_kwargs) -> list[Any]:
        if method_name not in _ENV_METHODS:
            raise _core.unknown_name("env method", str(method_name), ", ".join(_ENV_METHODS))
        core = self._venv.core
        out: list[Any] = []
        for i in self._get_indices(indices):
            if method_name == "scenario":
                from ..scenarios import Scenario

                out.append(Scenario._from_core(core.scenario(i)))
            elif method_name == "history":
                out.append(core.history(i))
            elif method_name == "colregs_report":
                if not self._single._reportable:
                    raise _core.invalid_value(
                        "record_tracks",
                        "False with classifier 'thesis'",
                        "True, or the classifier 'two_angle', to score the episode",
                    )
                out.append(core.score(i))
            else:
                out.append(core.render(i, None))
        return out

    def env_is_wrapped(self, wrapper_class: type, indices: VecEnvIndices = None) -> list[bool]:
        return [False for _ in self._get_indices(indices)]

    def get_images(self) -> Sequence[np.ndarray | None]:
        if self.render_mode != "rgb_array":
            return [None] * self.num_envs
        return list(self._venv.render())


class FixedRunningMeanStd(RunningMeanStd):
    """Observation statistics that do not move, for a ``VecNormalize``
    (``venv.obs_rms = FixedRunningMeanStd(mean, var, count)``): a policy cloned on observations
    normalised with a data set's statistics (``training/train.py``'s ``[pretrain]``) keeps seeing
    them normalised the same way while RL fine-tunes it; a running update would shift every input
    of the cloned actor, frozen or not."""

    def __init__(self, mean: np.ndarray, var: np.ndarray, count: float):
        super().__init__(shape=np.shape(mean))
        self.mean = np.asarray(mean, dtype=np.float64).copy()
        self.var = np.asarray(var, dtype=np.float64).copy()
        self.count = float(count)

    def update(self, arr: np.ndarray) -> None:
        """Ignores the batch: the statistics are fixed."""

    def combine(self, other: RunningMeanStd) -> None:
        """Ignores the other statistics: the statistics are fixed."""

    def copy(self) -> FixedRunningMeanStd:
        return FixedRunningMeanStd(self.mean, self.var, self.count)
