"""The native vector env: N environments stepped in parallel in Rust, with the GIL released.

Observations, rewards and flags are written into preallocated numpy buffers with no per-step
allocation in the core. Env ``i`` is seeded ``seed + i``; a vector env of N gives the same episodes as
N :class:`~colregs_gym.env.ColregsEnv` with those seeds.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any, NamedTuple, cast

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from . import _core
from ._pickling import RebuiltFromArgs
from .env import ColregsEnv, _as_box_actions, build_config, reset_case

__all__ = ["ColregsVectorEnv", "make_vec"]

_MODES = {
    AutoresetMode.NEXT_STEP: "next_step",
    AutoresetMode.SAME_STEP: "same_step",
}


class ColregsVectorEnv(RebuiltFromArgs, VectorEnv):
    """``num_envs`` :class:`~colregs_gym.env.ColregsEnv` stepped together in Rust.

    Args:
        num_envs: number of environments (1..65536).
        autoreset_mode: ``AutoresetMode.NEXT_STEP`` (default; the step after an episode ended resets
            that env, ignores its action and returns the first observation with reward 0) or
            ``AutoresetMode.SAME_STEP`` (reset within the ending step; the final observation is in
            ``infos["final_obs"]`` and the final info in ``infos["final_info"]``).
        copy: return copies of the buffers the core writes (default True); with False the same
            arrays are returned every step and overwritten by the next one (fastest): the
            observations, rewards, terminated and truncated flags, and the infos' reward terms and
            ``collision``/``goal``/``grounding`` flags (the infos of an ending step are fresh arrays
            but for those).
        render_mode: ``"rgb_array"`` renders env 0... N-1 as a tuple of frames.
        colregs_info: put every finished episode's COLREGs report in the infos (default True: the
            online encounter tracker has it, tracks or not; with ``classifier="thesis"`` it is scored
            from the tracks, so it then needs ``record_tracks``). ``record_tracks=False`` skips the
            per-simulation-step record, which training does not read (faster).
        record_tracks: keep each env's record (``call("history")``, the tracks drawn by ``render``).
            Default **False** here (the single env's default is True): an RL batch reads no record,
            and its COLREGs reports come from the encounter tracker either way; episodes, rewards
            and reports are the same with and without it (tested).
        **config: the env config, as for :class:`~colregs_gym.env.ColregsEnv`.

    Infos are dicts of arrays with boolean masks (``infos["_key"]``), laid out as Gymnasium's
    ``SyncVectorEnv`` lays out N ColregsEnv infos: ``rewards`` (a dict of the weighted terms, each with
    its own mask), ``collision`` and ``goal`` (always present) and, for the envs whose episode ended
    this step, ``colregs`` (an object array of report dicts). With SAME_STEP, the ending step's info
    (``rewards``, ``collision``, ``goal``, ``colregs``) is in ``infos["final_info"]`` and the top-level
    entries of those envs are the reset's (zero terms, false flags), as in ``SyncVectorEnv``.

    ``pickle`` and ``copy.deepcopy`` give a vector env rebuilt from these arguments, un-reset (the
    batch's state stays with the original): reset the copy before stepping it.
    """

    def __init__(
        self,
        num_envs: int = 1,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        copy: bool = True,
        render_mode: str | None = None,
        render_config: dict | None = None,
        scoring: dict | None = None,
        colregs_info: bool | None = None,
        **config: Any,
    ):
        self._remember_args(num_envs=num_envs, autoreset_mode=autoreset_mode, copy=copy, render_mode=render_mode,
                            render_config=render_config, scoring=scoring, colregs_info=colregs_info, **config)
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
            raise _core.invalid_value("num_envs", repr(num_envs), "an integer >= 1")
        if isinstance(autoreset_mode, str):
            try:
                autoreset_mode = AutoresetMode(autoreset_mode)
            except ValueError:
                raise _core.invalid_value("autoreset_mode", repr(autoreset_mode), "NextStep, SameStep") from None
        if autoreset_mode not in _MODES:
            raise _core.invalid_value("autoreset_mode", str(autoreset_mode), "NEXT_STEP, SAME_STEP")
        if render_mode not in (None, "rgb_array"):
            raise _core.invalid_value("render_mode", repr(render_mode), "None, 'rgb_array'")
        if scoring:
            config = dict(config, scoring=scoring)  # the rules of the reward's tracker and of the report
        # Training reads no record and the reports come from the encounter tracker: by default the
        # vector env keeps none (the single env does).
        config.setdefault("record_tracks", False)
        self._batch = _core.BatchCore(build_config(config), int(num_envs), _MODES[autoreset_mode])
        self._single = ColregsEnv(**config)  # spaces and docs; never stepped
        self.num_envs = int(num_envs)
        self.autoreset_mode = autoreset_mode
        self.metadata = {
            "autoreset_mode": autoreset_mode,
            "render_modes": ["rgb_array"],
            "render_fps": self._single.metadata["render_fps"],
        }
        self.render_mode = render_mode
        self._render = _core.validate_render_config(render_config) if render_config else None
        reportable = self._single._reportable
        if colregs_info and not reportable:
            raise _core.invalid_value(
                "colregs_info",
                "True with record_tracks=False and classifier 'thesis'",
                "False or None, record_tracks=True, or the classifier 'two_angle'",
            )
        self.colregs_info = reportable if colregs_info is None else bool(colregs_info)
        self.copy = bool(copy)
        self.single_observation_space = self._single.observation_space
        self.single_action_space = self._single.action_space
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._discrete = isinstance(self.single_action_space, spaces.Discrete)
        n, d = self.num_envs, self._batch.obs_dim
        self._term_names = tuple(_core.reward_term_names())
        self._term_masks = tuple(f"_{name}" for name in self._term_names)
        self._every = np.ones(n, dtype=bool)
        self._every.flags.writeable = False
        # The buffers the native step writes, bound once: obs, rewards, terms and, one array, the
        # step's flags (terminated, truncated, collision, goal, grounding), and the terms again by
        # column (one row per term), the layout of the infos. With copy=False a step returns views
        # of these (made once) and builds only the two info dicts; with copy=True it copies each
        # array once and returns views of the copies.
        self._obs = np.zeros((n, d), dtype=np.float32)
        self._rewards = np.zeros(n, dtype=np.float64)
        self._flags = np.zeros((5, n), dtype=bool)
        self._terminated = self._flags[0]
        self._truncated = self._flags[1]
        self._terms = np.zeros((n, len(self._term_names)), dtype=np.float64)
        self._columns = np.zeros((len(self._term_names), n), dtype=np.float64)
        self._batch.bind(self._obs, self._rewards, self._terminated, self._truncated, self._terms,
                         self._flags[2:], self._columns)
        self._actions = np.zeros((n, self._batch.action_dim), dtype=np.float32)
        self._flag_views = tuple(self._flags)
        self._buffers = StepBuffers(self._obs, self._rewards, self._terminated, self._truncated, self._terms,
                                    self._flags[2], self._flags[3], self._flags[4], self._term_names)
        self._column_views = tuple(self._columns)
        # The keys of infos["rewards"] (each term, then its mask) and the values of the bound views.
        self._reward_keys = tuple(k for pair in zip(self._term_names, self._term_masks, strict=True) for k in pair)
        self._reward_views = dict(self._reward_items(self._column_views))
        self._seeded = False
        self._reset_called = False

    @property
    def core(self) -> _core.BatchCore:
        return self._batch

    @property
    def config(self) -> dict:
        """The complete core config (every default filled in; a copy)."""
        return self._single.config

    @property
    def template_env(self) -> ColregsEnv:
        """The single env the spaces, metadata and attribute lookups come from (never stepped)."""
        return self._single

    @property
    def buffers(self) -> StepBuffers:
        """The buffers the native step writes into (views, overwritten by every step; copy to keep)."""
        return self._buffers

    def step_native(self, actions: Any) -> int:
        """The step without Gymnasium's infos, for adapters that build their own (SB3's): checks the
        actions, steps the core into :attr:`buffers`, and returns how many envs' episodes ended."""
        return self._step_core(actions)

    def reset(self, *, seed: int | Sequence[int | None] | None = None, options: dict | None = None):
        """Resets every env; ``seed`` an int (env i gets ``seed + i``) or a list of N seeds;
        ``options={"case": n}`` forces an Imazu case or thesis situation in every env."""
        case = reset_case(options)
        if isinstance(seed, (list, tuple, np.ndarray)):
            if len(seed) != self.num_envs:
                raise _core.invalid_value("seed", f"{len(seed)} seeds", f"one per env, {self.num_envs}")
            seeds = [_check_seed(s, f"seed[{i}]") for i, s in enumerate(seed)]
            for i, s in enumerate(seeds):
                self._batch.reset_env(i, None if s is None else s % 2**64, case)
            first = next((s for s in seeds if s is not None), None)
            self._np_random, self._np_random_seed = gym.utils.seeding.np_random(first)
        else:
            seed = _check_seed(seed, "seed")
            if seed is not None:
                self._np_random, self._np_random_seed = gym.utils.seeding.np_random(seed)
            core_seed = seed
            if core_seed is None and not self._seeded:
                core_seed = int(self.np_random.integers(0, 2**63))
            if case is None:
                self._batch.reset(None if core_seed is None else core_seed % 2**64)
            else:
                for i in range(self.num_envs):
                    s = None if core_seed is None else (core_seed + i) % 2**64
                    self._batch.reset_env(i, s, case)
        self._seeded = True
        self._reset_called = True
        self._flags[:] = False
        self._columns[:] = 0.0
        self._terms[:] = 0.0
        columns, flags = self._outputs()
        return (self._obs.copy() if self.copy else self._obs), self._step_infos(columns, flags)

    def step(self, actions: Any):
        n_ended = self._step_core(actions)
        columns, flags = self._outputs()
        infos = self._infos(columns, flags) if n_ended else self._step_infos(columns, flags)
        if self.copy:
            return self._obs.copy(), self._rewards.copy(), flags[0], flags[1], infos
        return self._obs, self._rewards, flags[0], flags[1], infos

    def _step_core(self, actions: Any) -> int:
        """Checks the actions and steps the core into the bound buffers; the number of envs whose
        episode ended."""
        if not self._reset_called:
            raise gym.error.ResetNeeded("Cannot call step() before reset() (a copied or unpickled vector env is "
                                        "rebuilt from its config, un-reset: reset it first)")
        space = self.single_action_space
        if isinstance(space, spaces.Discrete):
            a = np.asarray(actions)
            if a.shape != (self.num_envs,) or not np.issubdtype(a.dtype, np.integer):
                raise _core.invalid_value(
                    "actions", f"shape {a.shape}, dtype {a.dtype}", f"{self.num_envs} integers in [0, {space.n})"
                )
            if np.any((a < 0) | (a >= space.n)):
                raise _core.invalid_value("actions", str(a.tolist()), f"integers in [0, {space.n})")
            self._actions[:, 0] = a
            return self._batch.step(self._actions)
        # A contiguous float32 array of the right shape (validated): the core reads it as it is.
        return self._batch.step(_as_box_actions(actions, (self.num_envs, 2), "actions"))

    def _outputs(self) -> tuple[tuple[np.ndarray, ...], tuple[np.ndarray, ...]]:
        """The reward terms by column and the five flag rows of the last step: views of the bound
        buffers (copy=False) or of one copy of each (copy=True)."""
        if self.copy:
            return tuple(self._columns.copy()), tuple(self._flags.copy())
        return self._column_views, self._flag_views

    def _reward_items(self, columns: Sequence[np.ndarray]) -> Iterable[tuple[str, Any]]:
        """``infos["rewards"]``'s items: each term's column, then its all-true mask."""
        every = self._every
        return zip(self._reward_keys, [x for c in columns for x in (c, every)], strict=True)

    def _step_infos(self, columns: Sequence[np.ndarray], flags: Sequence[np.ndarray]) -> dict[str, Any]:
        """``rewards`` (with a mask per term), ``collision``, ``goal`` and ``grounding`` for every env, laid out as
        Gymnasium's ``SyncVectorEnv`` lays out the single envs' infos, from the terms by column and the
        flag rows (terminated, truncated, collision, goal, grounding). The all-true masks are one
        shared read-only array."""
        every = self._every
        rewards = dict(self._reward_views) if columns is self._column_views else dict(self._reward_items(columns))
        return {
            "rewards": rewards,
            "_rewards": every,
            "collision": flags[2],
            "_collision": every,
            "goal": flags[3],
            "_goal": every,
            "grounding": flags[4],
            "_grounding": every,
        }

    def _infos(self, columns: Sequence[np.ndarray], flags: Sequence[np.ndarray]) -> dict[str, Any]:
        """The infos of a step in which some episode ended (arguments as :meth:`_step_infos`'s)."""
        ended = flags[0] | flags[1]
        n = self.num_envs
        same_step = self.autoreset_mode == AutoresetMode.SAME_STEP
        reports = None
        if self.colregs_info:
            reports = np.full(n, None, dtype=object)
            for i in np.flatnonzero(ended):
                # SAME_STEP has already reset the env: its finished episode is the "last" one.
                reports[i] = self._batch.score(int(i), same_step)
        if not same_step:
            infos = self._step_infos(columns, flags)
            if reports is not None:
                infos["colregs"] = reports
                infos["_colregs"] = ended.copy()
            return infos
        # SAME_STEP, as SyncVectorEnv: the ending step's info goes to final_info, and the top-level
        # entries of the envs that were reset are those of the reset (zero terms, false flags).
        cols, flag_rows = self._columns, self._flags  # not yet overwritten; np.where makes new arrays
        final_info = self._step_infos(tuple(np.where(ended, cols, 0.0)), tuple(flag_rows & ended))
        for key in ("rewards", "collision", "goal", "grounding"):
            final_info[f"_{key}"] = ended.copy()
        for name in self._term_names:
            final_info["rewards"][f"_{name}"] = ended.copy()
        if reports is not None:
            final_info["colregs"] = reports
            final_info["_colregs"] = ended.copy()
        infos = self._step_infos(tuple(np.where(ended, 0.0, cols)), tuple(flag_rows & ~ended))
        infos["final_info"] = final_info
        infos["_final_info"] = ended.copy()
        final = self._batch.final_observations()
        fobs = np.full(n, None, dtype=object)
        for i in np.flatnonzero(ended):
            fobs[i] = final[i]
        infos["final_obs"] = fobs
        infos["_final_obs"] = ended.copy()
        return infos

    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode")
            return None
        return tuple(self._batch.render(i, self._render) for i in range(self.num_envs))

    def env_copy(self, i: int) -> _core.GymCore:
        """A standalone copy of env ``i``'s core."""
        return self._batch.env_copy(int(i))

    def close_extras(self, **kwargs: Any) -> None:
        self._single.close()


class StepBuffers(NamedTuple):
    """The native step's output buffers (:attr:`ColregsVectorEnv.buffers`), one row per env."""

    obs: np.ndarray
    rewards: np.ndarray
    terminated: np.ndarray
    truncated: np.ndarray
    #: ``(N, terms)``: each env's reward terms of the step (the ending step's for an env that ended).
    terms: np.ndarray
    collision: np.ndarray
    goal: np.ndarray
    grounding: np.ndarray
    #: The names of the terms' columns.
    term_names: tuple[str, ...]


def _check_seed(seed: Any, name: str) -> int | None:
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise _core.invalid_value(name, repr(seed), "an integer >= 0 or None")
    return int(seed)


def make_vec(env_id: str = "colregs_gym/Encounter-v2", num_envs: int = 1, **kwargs: Any) -> ColregsVectorEnv:
    """The native vector env of a registered id, e.g. ``make_vec("colregs_gym/Imazu-v2", 64)``;
    same as ``gymnasium.make_vec(env_id, num_envs, vectorization_mode="vector_entry_point", **kwargs)``."""
    env = gym.make_vec(env_id, num_envs=num_envs, vectorization_mode="vector_entry_point", **kwargs)
    # Every colregs_gym id's vector_entry_point is ColregsVectorEnv, and gymnasium applies no wrapper
    # in the vector_entry_point mode, so the env is the entry point's instance itself.
    return cast(ColregsVectorEnv, env)
