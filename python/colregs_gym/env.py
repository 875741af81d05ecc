"""The Gymnasium environment over the Rust core."""

from __future__ import annotations

import importlib.util
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from . import _core
from .scenarios import Scenario, check_target_counts

if TYPE_CHECKING:
    import pygame  # optional (render_mode="human"), imported when first shown

__all__ = ["ColregsEnv", "UnknownArgumentError", "build_config", "observation_table", "reward_table", "reset_case"]

DEFAULTS = _core.env_config_defaults()
#: Keyword arguments that are not part of the core config.
_PY_KWARGS = ("render_mode", "render_config")


class UnknownArgumentError(_core.ParseError, TypeError):
    """An unknown keyword argument of the env: a :class:`colregs_gym.ParseError` (a ``ValueError``, as
    every config error) that is also the ``TypeError`` Python raises for an unexpected keyword
    argument, in its words, so that a wrapper which probes the constructor works: TorchRL's
    ``GymEnv(id)`` passes ``frameskip`` and drops it on that ``TypeError``."""


def _check_keywords(config: dict[str, Any]) -> None:
    unknown = sorted(set(config) - set(DEFAULTS))
    if unknown:
        raise UnknownArgumentError(
            f"ColregsEnv.__init__() got an unexpected keyword argument {unknown[0]!r} (allowed: render_mode, "
            f"render_config and the env config's keys, {', '.join(DEFAULTS)})")


def build_config(kwargs: dict[str, Any]) -> dict[str, Any]:
    """The core config dict for constructor keyword arguments (the core rejects unknown keys and
    wrong types, naming the field)."""
    cfg = dict(kwargs)
    src = cfg.get("source")
    if isinstance(src, dict) and src.get("type") == "fixed" and isinstance(src.get("scenario"), Scenario):
        cfg["source"] = dict(src, scenario=src["scenario"].data)
    if isinstance(src, dict) and src.get("type") == "list" and isinstance(src.get("scenarios"), list | tuple):
        cfg["source"] = dict(src, scenarios=[sc.data if isinstance(sc, Scenario) else sc for sc in src["scenarios"]])
    if isinstance(src, Mapping) and src.get("type") == "random":
        check_target_counts(src, "source.")
    return cfg


def reset_case(options: dict | None) -> int | None:
    """The forced case of ``reset(options=...)``: ``{"case": n}`` (an Imazu case 1-22 or a thesis
    situation 1-5, checked by the core) or None; any other key is refused."""
    if not options:
        return None
    unknown = set(options) - {"case"}
    if unknown:
        raise _core.invalid_value("options", f"unknown key(s) {sorted(unknown)}", "'case'")
    case = options.get("case")
    if case is None:
        return None
    if isinstance(case, bool) or not isinstance(case, (int, np.integer)):
        raise _core.invalid_value("options.case", repr(case), "an integer")
    case = int(case)
    if not 1 <= case < 2**32:
        raise _core.invalid_value("options.case", str(case), "1..=22 for imazu, 1..=5 for thesis")
    return case


def observation_table(config: dict[str, Any] | None = None) -> str:
    """The observation table (index, name, description, bounds), from the Rust constants."""
    rows = ["| index | name | description | low | high |", "|---|---|---|---|---|"]
    feats = _core.obs_features(config)
    shown = 0
    for i, (name, desc, lo, hi) in enumerate(feats):
        if name.startswith("target") and not name.startswith("target0."):
            continue  # every slot repeats slot 0's layout
        rows.append(f"| {i} | `{name}` | {desc} | {lo:g} | {hi:g} |")
        shown += 1
    return "\n".join(rows)


def reward_table() -> str:
    """The reward terms with their default weights."""
    w = DEFAULTS["reward"]["weights"]
    rows = ["| term | default weight |", "|---|---|"]
    rows += [f"| `{name}` | {w[name]:g} |" for name in _core.reward_term_names()]
    return "\n".join(rows)


_F32_MAX = float(np.finfo(np.float32).max)


def _as_box_actions(action: Any, shape: tuple, name: str) -> np.ndarray:
    """Continuous actions as a contiguous float32 array of ``shape``. Numbers only (strings and
    booleans are refused); a finite value beyond float32's range stays finite (the core clips to
    [-1, 1]); NaN and infinities are left for the core to refuse, naming the index."""
    try:
        a = np.asarray(action)
    except (TypeError, ValueError):
        a = None
    if a is None or a.dtype.kind not in "iuf":
        raise _core.invalid_value(name, repr(action), f"numbers in [-1, 1], shape {shape}")
    if a.shape != shape:
        raise _core.invalid_value(name, f"shape {a.shape}", f"shape {shape}, numbers in [-1, 1]")
    if a.dtype == np.float32:
        return np.ascontiguousarray(a)
    if a.dtype.kind != "f" or a.dtype.itemsize <= 4 or not np.abs(a).max() > _F32_MAX:
        return np.ascontiguousarray(a, dtype=np.float32)
    with np.errstate(over="ignore"):
        b = np.array(a, dtype=np.float32, order="C")
    over = np.isinf(b) & np.isfinite(a)
    b[over] = np.copysign(_F32_MAX, a[over])
    return b


class ColregsEnv(gym.Env):
    """Ships meeting at sea under the COLREGs: steer the own ship to its goal without collision.

    ## Description
    A Viknes 830 autonomous surface vessel (8.5 m, 3-DOF Fossen model, RK4 at 0.1 s) follows a
    path of waypoints by LOS guidance while target ships cross, meet or overtake it. The agent
    adjusts the LOS course and the speed; the low-level speed and heading controllers of the
    thesis turn that into forces. Episodes come from randomised encounters, the 22 Imazu problems,
    or the thesis's Chapter 6 situations (see ``docs/scenarios.md``).

    ## Action Space
    ``Box(-1, 1, (2,), float32)``: ``a[0]`` a course offset from the LOS course, ``a[0] ·
    action.max_course_offset_deg`` (default ±90°, positive to starboard); ``a[1]`` a speed command,
    piecewise linear from ``action.min_speed_mps`` (a = −1, default 0 m/s) through the cruise speed
    (a = 0) to ``action.max_speed_mps`` (a = +1, default the vessel's top speed, 9.67 m/s). The zero
    action is pure path following at cruise speed. Values outside the box are clipped; NaN or
    infinite values raise ``colregs_gym.InvalidValueError``. With ``action={"kind": "discrete"}``:
    ``Discrete(course_cells · speed_cells)`` (default 13 × 5), cell ``k`` = course index ``k mod
    course_cells``, speed index ``k // course_cells``; the zero cell is the middle one (32). The
    action is held for ``decision_steps`` simulation steps (default 5, i.e. 0.5 s). With
    ``residual={"base": "sbmpc:improved", ...}`` the same action corrects the base planner's set-point
    instead (``a[0] · residual.max_course_offset_deg`` on its course, default ±30°, or with
    ``residual.course = "scale"`` the fraction ``1 + a[0]`` of the planner's own alteration from the
    LOS course; its speed times ``1 + a[1] · residual.max_speed_factor``, default 0.5), and the zero
    action is that planner (``docs/environment.md``, residual actions). With ``residual.mode =
    "preference"`` the action leaves the planner's set-point alone and scales the weights of its cost
    for its next decisions instead (SB-MPC: ``a[0]`` its course weights by a factor in
    ``residual.course_preference``, default [1/4, 16], ``a[1]`` its slow-down weight in
    ``residual.speed_preference``, default [1/4, 4]; factor 1 at 0).

    ## Observation Space
    ``Box(low, high, (12 + 19·K + S + 4·D + 2·K·Q,), float32)`` with K = ``observation.max_targets``
    (default 4) target slots, ranked by collision risk, S = ``observation.sectors`` range-finder
    sectors (default 0), D = 1 with ``observation={"disturbances": True}`` (default off): the
    scenario's current and wind in the own body frame, ``current_x``, ``current_y`` (/ 2 m/s),
    ``wind_x``, ``wind_y`` (/ 20 m/s), and Q = 1 with ``observation={"track_quality": True}``
    (default off): per slot ``target{k}.track_age`` (time since the track's last update / 60 s) and
    ``target{k}.track_position_std`` (√ trace of its position covariance / 120 m), last. Every value
    is clipped into its bounds; empty slots are zero; never NaN. When the own ship senses
    (``sensors``), the slots hold its confirmed tracks: a ship without one is absent.

    {observation_table}

    Every target slot ``target{k}.*`` repeats the layout of ``target0``; sector ``i`` is the
    normalised distance to the nearest hull in the i-th wedge clockwise from the bow.

    ## Rewards
    A weighted sum of named terms (``reward={"weights": {...}}``); ``info["rewards"]`` carries each
    weighted term every step, and they sum to the reward.

    {reward_table}

    ``progress``: path progress at up to cruise speed; ``cross_track``: −|e|/100 m; ``risk``: −max
    collision risk; ``colregs``: role-aware penalty (port turns in head-on and give-way crossings,
    crossing ahead of a stand-on vessel, manoeuvring as stand-on vessel before close quarters);
    ``rule8``: −1 per small heading reversal (2°-30°); ``collision``: −1 at first hull contact;
    ``goal``: +1 at the last waypoint; ``time``: −1 over the episode.

    ## Starting State
    The own ship at the start of the drawn scenario's path at its cruise speed; targets placed by
    the scenario source (random: back-computed from a drawn TCPA and DCPA so the encounter happens).

    ## Episode End
    Terminated on hull contact with a target or on reaching the last waypoint; truncated when the
    scenario's duration runs out (the core's own limit: no extra ``TimeLimit``). The final step's
    ``info["colregs"]`` holds the episode's COLREGs compliance report, from the encounter tracker that
    has seen every simulation step (with or without ``record_tracks``).

    ## Arguments
    ``gymnasium.make("colregs_gym/Encounter-v2", **config)`` with any of ``source``,
    ``decision_steps``, ``action``, ``observation``, ``risk``, ``reward``, ``classifier``,
    ``record_tracks``, ``sensors`` (what the own ship senses of the targets: ``"perfect"``, ``"ais"``,
    ``"radar"``, ``"ais+radar"`` or a dict; read by a scripted pilot on the own ship, not yet by the
    observation) (see ``colregs_gym._core.env_config_defaults()``), plus ``render_mode``
    (``"rgb_array"`` or ``"human"``) and ``render_config`` (width, height, view); ``scoring`` holds
    the COLREGs scoring constants that the reward's encounter tracker and the report both use. Unknown keys or bad values raise a ``ValueError`` subclass naming
    the field. ``reset(options={"case": n})`` forces an Imazu case (1-22) or a thesis situation (1-5).

    ## Version History
    * v2, later additions that change nothing by default: ``sensors`` (AIS, radar and a tracker for
      the own ship's pilot and the observation, which then holds the tracks; a scenario's
      ``sensors`` and its targets' ``ais``; ``observation.track_quality``; the
      ``colregs_gym/SensedEncounter-v2`` id); disturbances (a scenario's
      ``environment`` current and wind, ``source={"type": "random", "current_speed_mps": ...}``,
      ``los.compensation``; docs/environment.md) and the ``observation.disturbances`` features;
      ``residual`` (the action corrects a base planner's set-point; its ``course`` mode ``"scale"``;
      its ``mode`` ``"preference"``: the action sets the planner's cost preferences) and the
      ``observation.base_setpoint`` features.
    * v2: a task that rewards seamanship (docs/results.md): the ``goal`` term pays for *arriving*
      (inside the acceptance radius, fading over ``reward.goal_fade_m``), not for passing the last
      waypoint's normal (down to −1 far off); the ``cross_track`` term (weight 0.1) applies in
      full once the route is due (no target engaged and closing) and at
      ``reward.cross_track_in_encounter`` (0.25) before; the ``colregs`` course and speed penalties
      end at the CPA (the scorer's window); new terms ``rules`` (each pair's scorer score, paid
      when its window closes), ``action_rate``, ``overspeed`` and ``rudder``; the applied course
      offset is rate-limited (``action.max_offset_rate_deg_s`` 5); a ``route_due`` own-ship
      observation feature.
    * v1: one encounter tracker for the reward, the observation and the report: a role freezes at
      the scoring reference's detection (``scoring`` config) and is released when past and clear;
      manoeuvres are measured on the course over ground since detection; the ``rule8`` term fires on
      the Rule 8(b) wiggles the scorer counts (with hysteresis); the reward's copies of the scoring
      thresholds are gone from ``reward``; the record holds every simulation step
      (``record_every``); a ``setpoint`` action kind for scripted pilots.
    * v0: initial release.
    """

    #: "human" is offered when pygame is installed (``pip install 'colregs-gym[human]'``).
    metadata = {
        "render_modes": ["rgb_array"] + (["human"] if importlib.util.find_spec("pygame") else []),
        "render_fps": 10,
    }

    def __init__(
        self,
        render_mode: str | None = None,
        render_config: dict | None = None,
        scoring: dict | None = None,
        **config: Any,
    ):
        self._setup(render_mode, render_config, scoring, config)

    def _setup(
        self, render_mode: str | None, render_config: dict | None, scoring: dict | None, config: dict[str, Any]
    ) -> None:
        """The constructor's body; :meth:`__setstate__` runs it too, to rebuild an unpickled env."""
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise _core.invalid_value(
                "render_mode",
                repr(render_mode),
                "None, " + ", ".join(repr(m) for m in self.metadata["render_modes"])
                + "; 'human' needs pygame: pip install 'colregs-gym[human]'",
            )
        if scoring:
            # The rules of the road are part of the core config: the reward's encounter tracker and the
            # final COLREGs report read the same constants.
            config = dict(config, scoring=scoring)
        _check_keywords(config)
        self._core = _core.GymCore(build_config(config))
        cfg = self._core.config()
        self._tracks = bool(cfg["record_tracks"])
        # The report comes from the online encounter tracker (no tracks needed) with the reference's
        # classifier; with the thesis classifier it is scored from the record.
        self._reportable = self._tracks or cfg["classifier"] == "two_angle"
        self._render_user = dict(render_config or {})
        self._render: dict[str, Any] | None = None
        if render_config:
            self._render = _core.validate_render_config(self._render_user)
        self.render_mode = render_mode
        low, high = self._core.obs_low(), self._core.obs_high()
        self.observation_space = spaces.Box(low=low, high=high, dtype=np.float32)
        n = self._core.n_discrete
        self._discrete = n is not None
        self._setpoint = self._core.action_kind == "setpoint"
        if n is not None:
            self.action_space = spaces.Discrete(n)
        elif self._setpoint:
            # The pilot's course [rad] and speed [m/s] set-point, exactly (float64).
            sp_low, sp_high = self._core.action_bounds()
            self.action_space = spaces.Box(low=np.array(sp_low), high=np.array(sp_high), dtype=np.float64)
        else:
            self.action_space = spaces.Box(low=-1.0, high=1.0, shape=(2,), dtype=np.float32)
        self._term_names = tuple(_core.reward_term_names())
        # One frame per decision step plays back in real time (the presets' dt is 0.1 s).
        decision_s = cfg["decision_steps"] * self._core.scenario()["dt_s"]
        self.metadata = {**type(self).metadata, "render_fps": 1.0 / decision_s}
        self._seeded = False
        self._needs_reset = True
        self._window: pygame.Surface | None = None
        self._clock: pygame.time.Clock | None = None

    # -- config ------------------------------------------------------------------------------
    @property
    def config(self) -> dict:
        """The complete core config (every default filled in; a copy)."""
        return self._core.config()

    @property
    def core(self) -> _core.GymCore:
        """The Rust env (for baselines and tools)."""
        return self._core

    # -- Gymnasium API -------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        if seed is not None:
            if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
                raise _core.invalid_value("seed", repr(seed), "an integer >= 0")
            seed = int(seed)
        super().reset(seed=seed)
        case = reset_case(options)
        if seed is not None:
            core_seed = seed % 2**64
        elif not self._seeded:
            core_seed = int(self.np_random.integers(0, 2**63))
        else:
            core_seed = None
        obs = self._core.reset(core_seed, case)
        self._seeded = True
        self._needs_reset = False
        if self.render_mode == "human":
            self.render()
        return obs, self._info(final=False)

    def _as_core_action(self, action: Any) -> np.ndarray:
        """The action as the core takes it: float32 for the learning action spaces, float64 for the
        set-point kind (the core widens float32 exactly)."""
        if isinstance(self.action_space, spaces.Discrete):
            n = int(self.action_space.n)
            a = np.asarray(action)
            if a.shape not in ((), (1,)) or not np.issubdtype(a.dtype, np.integer):
                raise _core.invalid_value("action", repr(action), f"an integer in [0, {n})")
            k = int(a.reshape(()))
            if not 0 <= k < n:
                raise _core.invalid_value("action", str(k), f"an integer in [0, {n})")
            return np.array([k], dtype=np.float32)
        if self._setpoint:
            sp: np.ndarray | None
            try:
                sp = np.asarray(action, dtype=np.float64)
            except (TypeError, ValueError):
                sp = None
            if sp is None or sp.shape != (2,):
                raise _core.invalid_value("action", repr(action), "[course rad, speed m/s], shape (2,)")
            return np.ascontiguousarray(sp)
        return _as_box_actions(action, (2,), "action")

    def step(self, action: Any):
        if self._needs_reset:
            raise gym.error.ResetNeeded("Cannot call env.step() before calling env.reset() or after the episode ended")
        a = self._as_core_action(action)
        try:
            obs, reward, terminated, truncated, terms, collision, goal, grounding = self._core.step(a)
        except ValueError:
            # A state that stopped being finite (the integration diverged) ends the episode with an
            # error naming the ship; a bad action leaves it running.
            self._needs_reset = not self._core.running
            raise
        info = self._info(
            final=terminated or truncated, terms=terms, collision=collision, goal=goal, grounding=grounding
        )
        if terminated or truncated:
            self._needs_reset = True
        if self.render_mode == "human":
            self.render()
        return obs, float(reward), bool(terminated), bool(truncated), info

    def _info(
        self,
        final: bool,
        terms: dict | None = None,
        collision: bool = False,
        goal: bool = False,
        grounding: bool = False,
    ) -> dict:
        info: dict[str, Any] = {
            "rewards": terms if terms is not None else dict.fromkeys(self._term_names, 0.0),
            "collision": bool(collision),
            "goal": bool(goal),
            "grounding": bool(grounding),
        }
        if final and self._reportable:
            info["colregs"] = self._core.score()
        return info

    # -- rendering -----------------------------------------------------------------------------
    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode='rgb_array' to make()")
            return None
        frame = self._core.render(self._render)
        if self.render_mode == "rgb_array":
            return frame
        self._show(frame)
        return None

    def _show(self, frame: np.ndarray) -> None:
        try:
            import pygame
        except ImportError as e:
            raise gym.error.DependencyNotInstalled(
                "render_mode='human' needs pygame: pip install 'colregs-gym[human]'"
            ) from e
        if self._window is None:
            pygame.init()
            pygame.display.init()
            self._window = pygame.display.set_mode((frame.shape[1], frame.shape[0]))
            pygame.display.set_caption("colregs-gym")
            self._clock = pygame.time.Clock()
        assert self._window is not None and self._clock is not None  # created together, just above
        surf = pygame.surfarray.make_surface(np.transpose(frame, (1, 0, 2)))
        self._window.blit(surf, (0, 0))
        pygame.event.pump()
        pygame.display.flip()
        self._clock.tick(self.metadata["render_fps"])

    def close(self):
        if self._window is not None:
            import pygame

            pygame.display.quit()
            pygame.quit()
            self._window = None

    # -- tools ---------------------------------------------------------------------------------
    @property
    def scenario(self) -> Scenario:
        """The scenario of the current episode."""
        return Scenario._from_core(self._core.scenario())

    def history(self) -> dict:
        """The current episode's record, as :func:`colregs_gym.simulate` records it (one sample per
        simulation step, or every ``record_every`` steps): ``t``, ``own`` (n, 6), ``targets`` (k, n, 6),
        ``tau`` (n, 3), ``setpoint`` (n, 2), ``cross_track``, ``progress``, ``effort_s`` (the control
        effort ``∫ (|Fx|/Fx_max + |Fy|/Fy_max) dt`` over every simulation step so far [s]),
        ``contact``, ``collision``, ``outcome``, and the decision steps' ``actions`` (m, 2)."""
        return self._core.history()

    def colregs_report(self) -> dict:
        """The COLREGs report of the episode so far (from the online encounter tracker; with
        ``classifier="thesis"`` it needs ``record_tracks``, the default)."""
        if not self._reportable:
            raise _core.invalid_value(
                "record_tracks",
                "False with classifier 'thesis'",
                "True, or the classifier 'two_angle', to score the episode",
            )
        return self._core.score()

    # -- pickling ------------------------------------------------------------------------------
    def __getstate__(self):
        return {
            "snapshot": self._core.snapshot_json(),
            "render_mode": self.render_mode,
            "render_user": self._render_user,
            "np_random": self._np_random,
            "np_random_seed": self._np_random_seed,
            "spec": self.spec,
            "seeded": self._seeded,
            "needs_reset": self._needs_reset,
            "config": self._core.config(),
        }

    def __setstate__(self, state):
        self._setup(state["render_mode"], state["render_user"] or None, None, state["config"])
        self._core = _core.GymCore.restore(state["snapshot"])
        self._np_random = state["np_random"]
        self._np_random_seed = state.get("np_random_seed")
        self.spec = state.get("spec")
        self._seeded = state["seeded"]
        self._needs_reset = state["needs_reset"]


if ColregsEnv.__doc__ is not None:  # None under python -OO
    ColregsEnv.__doc__ = ColregsEnv.__doc__.replace(
        "{observation_table}", observation_table().replace("\n", "\n    ")
    ).replace("{reward_table}", reward_table().replace("\n", "\n    "))
