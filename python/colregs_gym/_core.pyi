"""Type stubs of ``colregs_gym._core``, the compiled PyO3 binding (``python/src``).

Kept in step with the module by ``tests/python/test_stubs.py``: every public name, every class's
methods and properties, and every parameter list. Documents (scenarios, configs, reports) cross as
plain dicts and lists (``json.loads``'s data model); a wrong type or an unknown key raises
:class:`ParseError` naming its path. Arrays are numpy arrays of the stated dtype. Only the pickling
snapshot (:meth:`GymCore.snapshot_json`) is text, an opaque blob.
"""

from collections.abc import Mapping, Sequence
from typing import Any, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "__version__",
    "ColregsError",
    "InvalidValueError",
    "ParseError",
    "UnknownNameError",
    "ColregsIOError",
    "invalid_value",
    "unknown_name",
    "io_error",
    "validate_scenario",
    "thesis_scenario",
    "thesis_names",
    "vessel_names",
    "nav_statuses",
    "vessel_model",
    "vessel_from_ais",
    "imazu_scenario",
    "coastal_scenario",
    "coastal_names",
    "random_scenario",
    "random_config_defaults",
    "situation_ranges",
    "simulate",
    "simulate_many",
    "simulate_traced",
    "policy_names",
    "cpa",
    "classify_encounter",
    "reversals",
    "PilotCore",
    "GymCore",
    "BatchCore",
    "MultiCore",
    "MultiBatchCore",
    "multi_config_defaults",
    "rule_values",
    "reward_term_names",
    "env_config_defaults",
    "obs_features",
    "validate_render_config",
    "validate_scoring",
    "N_REWARD_TERMS",
]

__version__: str

#: Number of reward terms (the length of :func:`reward_term_names`).
N_REWARD_TERMS: int

# -- errors (python/src/errors.rs) ----------------------------------------------------------------

class ColregsError(ValueError):
    """Bad input to colregs-gym."""

class InvalidValueError(ColregsError):
    """A field holds a value outside its allowed range."""

class ParseError(ColregsError):
    """A scenario or config document could not be parsed."""

class UnknownNameError(ColregsError):
    """An unknown policy, preset, suite or case name."""

class ColregsIOError(OSError):
    """A file could not be read or written."""

def invalid_value(field: str, value: str, allowed: str) -> InvalidValueError:
    """The :class:`InvalidValueError` for a bad argument checked on the Python side, worded by the core
    (``invalid value for `field`: value (allowed: ...)``): ``raise _core.invalid_value(...)``. ``value``
    is shown as given (pass ``repr(x)`` for a Python value)."""

def unknown_name(kind: str, name: str, known: str) -> UnknownNameError:
    """The :class:`UnknownNameError` for an unknown name checked on the Python side, worded by the core
    (``unknown kind `name` (known: ...)``): ``raise _core.unknown_name(...)``."""

def io_error(path: str, message: str) -> ColregsIOError:
    """The :class:`ColregsIOError` for a file the Python side cannot read or write, worded by the core
    (``i/o error on `path`: message``): ``raise _core.io_error(...)``."""

# -- scenarios and simulation (python/src/sim.rs) ------------------------------------------------

def validate_scenario(scenario: Mapping[str, Any]) -> dict[str, Any]:
    """Validates a scenario; returns it with every default filled in."""

def thesis_scenario(name: str) -> dict[str, Any]:
    """The thesis preset ``name`` as a scenario dict."""

def thesis_names() -> list[str]:
    """The names of the thesis presets."""

def vessel_names() -> list[str]:
    """The names of the built-in vessel models, the default first."""

def nav_statuses() -> list[str]:
    """The navigational statuses a target may have, the default first."""

def vessel_model(name: str) -> dict[str, Any]:
    """``{"params", "controller"}`` of the built-in model ``name``."""

def vessel_from_ais(
    ship_type: int, nav_status: int, length_m: float | None = None, beam_m: float | None = None
) -> dict[str, Any]:
    """``{"vessel", "status"}``: the scenario fields of an AIS target."""

def coastal_scenario(name: str) -> dict[str, Any]:
    """The coastal preset ``name`` as a scenario dict."""

def coastal_names() -> list[str]:
    """The names of the coastal presets."""

def imazu_scenario(case: int, own_speed: float = ..., meeting_time: float = ...) -> dict[str, Any]:
    """Imazu case ``case`` (1..=22) rescaled to ``own_speed`` [m/s] (default 8) and ``meeting_time``
    [s] (default 150)."""

def random_scenario(seed: int, config: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """A random encounter for ``seed``; ``config`` holds RandomConfig fields."""

def random_config_defaults() -> dict[str, Any]:
    """The default RandomConfig."""

def situation_ranges() -> dict[str, dict[str, list[float]]]:
    """The random generator's ranges per situation label: ``course_deg`` (relative to the own
    heading) and ``speed_ratio`` (the target's speed as a share of the own speed)."""

def simulate(
    scenario: Mapping[str, Any],
    policy: str = "los",
    params: Mapping[str, Any] | None = None,
    scoring: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """Runs one scenario with a policy; the episode as a dict of arrays (``colregs``: the report)."""

def simulate_many(
    scenarios: Sequence[Mapping[str, Any]],
    policy: str = "los",
    params: Mapping[str, Any] | None = None,
    threads: int = 0,
    scoring: Mapping[str, Any] | None = None,
) -> list[dict[str, Any]]:
    """Runs many scenarios in parallel (GIL released); episodes in input order."""

def simulate_traced(
    scenario: Mapping[str, Any],
    policy: str = "los",
    params: Mapping[str, Any] | None = None,
    trace_every: int = 10,
) -> tuple[dict[str, Any], list[tuple[float, Any]]]:
    """Like :func:`simulate`, plus ``(t, pilot debug state)`` every ``trace_every`` samples."""

def policy_names() -> list[str]:
    """Policy names the pilot factory knows (``los``, ``vo``, ``vo:improved``, ...)."""

# -- geometry (python/src/geometry.rs) -----------------------------------------------------------

def cpa(
    pa: tuple[float, float] | list[float],
    va: tuple[float, float] | list[float],
    pb: tuple[float, float] | list[float],
    vb: tuple[float, float] | list[float],
) -> tuple[float, float]:
    """``(t_cpa [s], d_cpa [m])`` of two constant-velocity points."""

def classify_encounter(
    own_pos: tuple[float, float] | list[float],
    own_heading_deg: float,
    own_speed: float,
    target_pos: tuple[float, float] | list[float],
    target_heading_deg: float,
    target_speed: float,
    classifier: str = "two_angle",
) -> str:
    """The own ship's situation label (``HO``, ``OT-GW``, ``OT-SO``, ``CR-GW``, ``CR-SO``, ``none``)."""

def reversals(signal: npt.NDArray[np.float64], h: float) -> list[tuple[int, float]]:
    """Every reversal of a continuous signal confirmed with hysteresis ``h``: ``(index, swing)``."""

# -- rule values (python/src/rules.rs) -------------------------------------------------------------

def rule_values() -> dict[str, Any]:
    """``{"rules", "r_col_m", "r_min_m", "imazu_cases", "situations"}``: the rule score names, the default R_col [m],
    the number of Imazu cases, and per situation label ``(own ship gives way, own ship stands on)``."""

# -- the Gymnasium core (python/src/gym.rs) ------------------------------------------------------

def reward_term_names() -> list[str]:
    """The reward terms, in the order of the terms arrays."""

def env_config_defaults() -> dict[str, Any]:
    """The default env config."""

def obs_features(config: Mapping[str, Any] | None = None) -> list[tuple[str, str, float, float]]:
    """``(name, description, low, high)`` of every observation index for a config."""

def validate_render_config(config: Mapping[str, Any]) -> dict[str, Any]:
    """Checks a render config; returns it with every default filled in."""

def validate_scoring(config: Mapping[str, Any]) -> dict[str, Any]:
    """Checks scoring overrides; returns the complete scoring config."""

@final
class PilotCore:
    """A scripted pilot (path following, VO, SBG) with its own state across steps."""

    def __new__(cls, name: str, params: Mapping[str, Any] | None = None) -> PilotCore: ...
    @property
    def name(self) -> str: ...
    def reset(self) -> None: ...
    def debug_state(self) -> Any:
        """The pilot's internal state (VO cones, SBG mode and waypoints...): a dict, or None."""
    def params(self) -> dict[str, Any]:
        """The parameters in force (the preset with its overrides)."""

@final
class GymCore:
    """One environment."""

    def __new__(cls, config: Mapping[str, Any]) -> GymCore: ...
    def config(self) -> dict[str, Any]:
        """The complete config (every default filled in)."""
    @property
    def obs_dim(self) -> int: ...
    @property
    def action_dim(self) -> int: ...
    @property
    def action_kind(self) -> str:
        """The action kind: ``continuous``, ``discrete`` or ``setpoint``."""
    def action_bounds(self) -> tuple[list[float], list[float]]:
        """The action box ``(low, high)`` of the present episode."""
    @property
    def n_discrete(self) -> int | None:
        """The number of discrete actions, or None for the continuous action space."""
    def obs_names(self) -> list[str]: ...
    @property
    def running(self) -> bool:
        """Whether an episode is under way (reset, and not ended: by its end or by a step that
        failed because a state stopped being finite)."""
    def obs_low(self) -> npt.NDArray[np.float32]: ...
    def obs_high(self) -> npt.NDArray[np.float32]: ...
    def reset(self, seed: int | None = None, case: int | None = None) -> npt.NDArray[np.float32]:
        """Starts an episode and returns the first observation."""
    def step(
        self, action: npt.NDArray[np.float32] | npt.NDArray[np.float64]
    ) -> tuple[npt.NDArray[np.float32], float, bool, bool, dict[str, float], bool, bool, bool]:
        """One decision step: ``(obs, reward, terminated, truncated, terms, collision, goal, grounding)``;
        ``action`` float32 (learning action spaces) or float64 (the set-point kind)."""
    def observe(self) -> npt.NDArray[np.float32]:
        """The current observation (without stepping)."""
    def pilot_action(self, pilot: PilotCore) -> npt.NDArray[np.float64]:
        """The action a scripted pilot takes now, in this env's action space."""
    def history(self) -> dict[str, Any]:
        """The current episode's record (as ``simulate``'s episode dict) and its ``actions``."""
    def score(self, scoring: Mapping[str, Any] | None = None) -> dict[str, Any]:
        """The COLREGs report of the current episode so far."""
    def scenario(self) -> dict[str, Any]:
        """The scenario of the current episode."""
    def world_state(self) -> dict[str, Any]:
        """``t``, ``own`` and ``targets`` states ``[x, y, psi, u, v, r]`` and the ``setpoint``."""
    def render(self, config: Mapping[str, Any] | None = None) -> npt.NDArray[np.uint8]:
        """An ``(H, W, 3)`` uint8 frame drawn with the render config ``config``."""
    def snapshot_json(self) -> str:
        """The full state as JSON text (for pickling; an opaque blob)."""
    @staticmethod
    def restore(json: str) -> GymCore:
        """Rebuilds an env from :meth:`snapshot_json` bit-identically."""

@final
class BatchCore:
    """N environments stepped in parallel in Rust, writing into numpy buffers bound once."""

    def __new__(cls, config: Mapping[str, Any], num_envs: int, autoreset: str = "next_step") -> BatchCore: ...
    @property
    def num_envs(self) -> int: ...
    @property
    def obs_dim(self) -> int: ...
    @property
    def action_dim(self) -> int: ...
    def bind(
        self,
        obs: npt.NDArray[np.float32],
        rewards: npt.NDArray[np.float64],
        terminated: npt.NDArray[np.bool_],
        truncated: npt.NDArray[np.bool_],
        terms: npt.NDArray[np.float64],
        flags: npt.NDArray[np.bool_] | None = None,
        columns: npt.NDArray[np.float64] | None = None,
    ) -> None:
        """Binds the output arrays: obs ``(N, obs_dim)`` float32, rewards float64, terminated and
        truncated bool ``(N,)``, terms ``(N, N_REWARD_TERMS)`` float64; optionally ``flags`` ``(3, N)``
        bool (collision, goal, grounding) and ``columns`` ``(N_REWARD_TERMS, N)`` float64 (the terms
        by column), both or neither."""
    def reset(self, seed: int | None = None) -> None:
        """Resets every env (env i with ``seed + i``) into the bound observations."""
    def reset_env(self, i: int, seed: int | None = None, case: int | None = None) -> None:
        """Resets env ``i`` alone into its row of the bound observations."""
    def step(self, actions: npt.NDArray[np.float32]) -> int:
        """Steps every env in parallel with the GIL released into the bound arrays; the number of
        envs whose episode ended."""
    def final_observations(self) -> npt.NDArray[np.float32]:
        """SAME_STEP: the final observations of the envs that ended in the last step (N × obs_dim)."""
    def final_mask(self) -> npt.NDArray[np.bool_]: ...
    def reset_mask(self) -> npt.NDArray[np.bool_]: ...
    def collisions(self) -> npt.NDArray[np.bool_]: ...
    def goals(self) -> npt.NDArray[np.bool_]: ...
    def groundings(self) -> npt.NDArray[np.bool_]: ...
    def history(self, i: int, last: bool = False) -> dict[str, Any]:
        """Env i's current (or, just after an autoreset, previous) episode record."""
    def score(self, i: int, last: bool = False, scoring: Mapping[str, Any] | None = None) -> dict[str, Any]:
        """The COLREGs report of env i's current episode, or of its previous one (``last``)."""
    def scenario(self, i: int) -> dict[str, Any]:
        """The scenario of env i's current episode."""
    def render(self, i: int, config: Mapping[str, Any] | None = None) -> npt.NDArray[np.uint8]: ...
    def env_copy(self, i: int) -> GymCore:
        """Env i as a standalone GymCore (a copy)."""

# -- the multi-agent core (python/src/multi.rs) -----------------------------------------------------

def multi_config_defaults() -> dict[str, Any]:
    """The default multi-agent env config as a dict."""

@final
class MultiCore:
    """One multi-agent env: every agent slot a row of the bound buffers."""

    def __new__(cls, config: Mapping[str, Any]) -> MultiCore: ...
    def config(self) -> dict[str, Any]:
        """The complete config (every default filled in) as a dict."""
    @property
    def agent_ships(self) -> list[int]:
        """The fleet index of every agent slot (slot k is ``ship_{agent_ships[k]}``)."""
    @property
    def max_ships(self) -> int: ...
    @property
    def obs_dim(self) -> int: ...
    @property
    def action_dim(self) -> int: ...
    @property
    def running(self) -> bool: ...
    @property
    def action_kind(self) -> str: ...
    @property
    def n_discrete(self) -> int | None: ...
    def obs_low(self) -> npt.NDArray[np.float32]: ...
    def obs_high(self) -> npt.NDArray[np.float32]: ...
    def bind(
        self,
        obs: npt.NDArray[np.float32],
        rewards: npt.NDArray[np.float64],
        terminated: npt.NDArray[np.bool_],
        truncated: npt.NDArray[np.bool_],
        terms: npt.NDArray[np.float64],
        flags: npt.NDArray[np.bool_] | None = None,
        columns: npt.NDArray[np.float64] | None = None,
    ) -> None:
        """Binds the output arrays: obs (agents, obs_dim) float32, rewards float64, terminated and
        truncated bool (agents,), terms (agents, N_REWARD_TERMS) float64; optionally ``flags``
        ``(3, agents)`` bool (collision, goal, grounding that ended a slot's episode in the step)
        and ``columns`` ``(N_REWARD_TERMS, agents)`` float64 (the terms by column), both or
        neither."""
    def reset(self, seed: int | None = None, case: int | None = None) -> None:
        """Starts an episode into the bound buffers."""
    def step(self, actions: npt.NDArray[np.float64]) -> None:
        """One decision step with ``actions`` (agents, action_dim) float64, into the bound buffers."""
    def active(self) -> npt.NDArray[np.bool_]:
        """Which agent slots are acting."""
    def finish(self, slot: int) -> tuple[str, int | None] | None:
        """How slot ``slot``'s episode ended: ``(collision, other ship)``, ``(arrival, None)``,
        ``(grounding, None)``, ``(timeout, None)``, or None."""
    def score(self, slot: int) -> dict[str, Any]:
        """Agent slot ``slot``'s COLREGs report so far."""
    def ship_score(self, ship: int) -> dict[str, Any]:
        """Ship ``ship``'s COLREGs report so far (fleet index: an agent's or a pilot-driven ship's)."""
    def ship_departure(self, ship: int) -> str | None:
        """How ship ``ship`` left the sea: ``collision``, ``arrival``, ``grounding``, or None."""
    @property
    def n_ships(self) -> int:
        """Number of ships in the present episode."""
    def state(self) -> tuple[npt.NDArray[np.float64], float]:
        """``(max_ships, 7)``: per ship ``[x, y, psi, u, v, r, at_sea]``; and the time."""
    def scenario(self) -> dict[str, Any]:
        """The fleet scenario of the present episode."""
    def render(self, config: Mapping[str, Any] | None = None) -> npt.NDArray[np.uint8]: ...

@final
class MultiBatchCore:
    """N multi-agent envs stepped in parallel: N·M rows (black death for finished agents)."""

    def __new__(cls, config: Mapping[str, Any], num_worlds: int) -> MultiBatchCore: ...
    @property
    def num_worlds(self) -> int: ...
    @property
    def slots(self) -> int: ...
    @property
    def rows(self) -> int: ...
    @property
    def obs_dim(self) -> int: ...
    @property
    def action_dim(self) -> int: ...
    def bind(
        self,
        obs: npt.NDArray[np.float32],
        rewards: npt.NDArray[np.float64],
        terminated: npt.NDArray[np.bool_],
        truncated: npt.NDArray[np.bool_],
        terms: npt.NDArray[np.float64],
        flags: npt.NDArray[np.bool_] | None = None,
        columns: npt.NDArray[np.float64] | None = None,
    ) -> None:
        """Binds the output arrays (``rows`` of them; shapes as :meth:`MultiCore.bind`)."""
    def reset(self, seed: int | None = None) -> None:
        """Resets every world (world w with ``seed + w``) into the bound buffers."""
    def step(self, actions: npt.NDArray[np.float32]) -> None:
        """Steps every world in parallel with the GIL released: actions (rows, action_dim) float32."""
    def final_observations(self) -> npt.NDArray[np.float32]:
        """The final observations of the rows that ended in the last step (rows × obs_dim)."""
    def final_mask(self) -> npt.NDArray[np.bool_]: ...
    def reset_mask(self) -> npt.NDArray[np.bool_]: ...
    def collisions(self) -> npt.NDArray[np.bool_]:
        """Per row: a collision ended its agent's episode in the last step."""
    def goals(self) -> npt.NDArray[np.bool_]:
        """Per row: arrival ended its agent's episode in the last step."""
    def groundings(self) -> npt.NDArray[np.bool_]:
        """Per row: grounding ended its agent's episode in the last step."""
