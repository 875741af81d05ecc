"""Every ship an agent: a PettingZoo ``ParallelEnv`` on the native multi-agent core.

``parallel_env(**config)`` builds :class:`ColregsParallelEnv`. Each agent ``ship_N`` is a ship of the
fleet (``N`` its index in the scenario); it acts in the single-agent env's action space, observes the
sea from its own body frame with the single-agent layout (own features, the K riskiest other ships,
sectors: :func:`colregs_gym.obs_features`) and is rewarded by the single-agent reward from its own
COLREGs encounter tracker, so it may be give-way to one ship and stand-on to another. See
``docs/multiagent.md``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from .. import _core
from .._pickling import RebuiltFromArgs
from ..policies import resolve_policy

__all__ = ["ColregsParallelEnv", "parallel_env", "ring", "random_fleet", "imazu_fleet", "evaluate_fleet"]

#: The driver name that makes a ship an agent.
AGENT = "agent"


def ring(ships: int = 4, radius_m: float = 1000.0, speed_mps: float = 8.0, jitter_deg: float = 0.0,
         random_rotation: bool = False) -> dict[str, Any]:
    """The source of ``ships`` ships around the clock, converging on the centre."""
    return {"type": "ring", "ships": ships, "radius_m": radius_m, "speed_mps": speed_mps,
            "jitter_deg": jitter_deg, "random_rotation": random_rotation}


def random_fleet(ships: int = 4, **encounters: Any) -> dict[str, Any]:
    """The source of random encounters around ship 0 (the random encounter generator's settings)."""
    return {"type": "random", "ships": ships, "encounters": encounters}


def imazu_fleet(case: int | None = None, own_speed_mps: float = 8.0, meeting_time_s: float = 150.0) -> dict[str, Any]:
    """The source of the Imazu cases with every ship an agent (``case`` None: drawn at every reset)."""
    return {"type": "imazu", "case": case, "own_speed_mps": own_speed_mps, "meeting_time_s": meeting_time_s}


def _split_drivers(drivers: Sequence[Any]) -> tuple[list[str], dict[int, str]]:
    """The core's drivers (a saved model is an agent there) and the ships driven by saved models."""
    core: list[str] = []
    models: dict[int, str] = {}
    for i, d in enumerate(drivers):
        if isinstance(d, Mapping):
            if set(d) != {"model"}:
                raise _core.invalid_value(f"drivers[{i}]", repr(dict(d)), "a name or {'model': PATH}")
            models[i] = str(d["model"])
            core.append(AGENT)
        elif isinstance(d, str) and d.startswith("model:"):
            models[i] = d.removeprefix("model:")
            core.append(AGENT)
        elif isinstance(d, str):
            core.append(d)
        else:
            raise _core.invalid_value(f"drivers[{i}]", repr(d), "agent, a baseline name, 'model:PATH' or {'model': PATH}")
    return core, models


class ColregsParallelEnv(RebuiltFromArgs, ParallelEnv):
    """Ships meeting at sea, every controlled ship an agent (PettingZoo Parallel API).

    ## Description
    A fleet of Viknes 830 ships, each following its path by LOS guidance, from a source: ``ring``
    (N ships around the clock converging on the centre), ``random`` (random typed encounters around
    ship 0), ``imazu`` (the 22 Imazu cases, every ship an agent) or ``fixed`` (a fleet scenario).
    ``drivers`` chooses per ship: ``"agent"``, a baseline (``los``, ``vo``, ``sbg``, ``sbmpc``,
    optionally ``:preset``) or a saved model (``"model:PATH"``: the safe format ``NAME.json``, or an
    SB3 zip only with ``trusted=True``), which then steers its ship here.

    ## Action Space
    Each agent's is the single-agent env's: ``Box(-1, 1, (2,))`` (course offset on the LOS heading,
    speed), or ``Discrete(n)`` with ``action={"kind": "discrete"}``.

    ## Observation Space
    Each agent's is the single-agent env's ``Box`` (``colregs_gym.obs_features(config)``), from its
    own ship: the other ships are its targets.

    ## Rewards
    The single-agent reward, per agent, from its own encounter tracker; ``infos[agent]["rewards"]``
    holds the weighted terms by name.

    ## Starting State
    The source's fleet; ``reset(seed=...)`` seeds it, ``options={"case": k}`` forces an Imazu case.

    ## Episode End
    An agent whose hull touches another ship's (both terminate) or that reaches its last waypoint is
    terminated and leaves ``agents``; its ship leaves the sea. When the source's duration runs out,
    every remaining agent is truncated. ``infos[agent]`` then carries ``"outcome"`` (``collision``,
    ``arrival``, ``timeout``) and ``"colregs"``, the agent's COLREGs report.

    ## Arguments
    ``render_mode`` (None or ``"rgb_array"``), ``render_config`` (the render settings), ``trusted``
    (default False: a driver's model may be an SB3 zip with pickled statistics, whose pickles run
    code when loaded, ``docs/security.md``; otherwise such a file is refused by name), and the
    multi-agent core config's keys (``source``, ``drivers``, ``decision_steps``, ``action``,
    ``observation``, ``risk``, ``reward``, ``scoring``, ``classifier``; ``docs/multiagent.md``).

    ``pickle`` and ``copy.deepcopy`` give an equal env, mid-episode too: rebuilt from these
    arguments, then the resets since the last seeded one and the present episode's steps replayed
    (episodes are deterministic, and only a reset draws from the random stream); the spaces are
    copied with their random state. So SuperSuit's ``concat_vec_envs_v1`` can send it to workers.

    ## Version History
    * v0: first version.
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "name": "colregs_multi_v0", "render_fps": 2.0}

    def __init__(self, render_mode: str | None = None, render_config: Mapping[str, Any] | None = None,
                 trusted: bool = False, **config: Any):
        self._remember_args(render_mode=render_mode, render_config=render_config, trusted=trusted, **config)
        # What a copy replays: the resets since the last seeded one, the present episode's actions.
        self._resets: list[tuple[int | None, dict | None]] = []
        self._steps: list[dict[str, np.ndarray]] = []
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise _core.invalid_value("render_mode", repr(render_mode), "None, 'rgb_array'")
        config = dict(config)
        models: dict[int, str] = {}
        if "drivers" in config:
            config["drivers"], models = _split_drivers(config["drivers"])
        self._core = _core.MultiCore(config)
        self._config = self._core.config()
        self.render_mode = render_mode
        self._render = _core.validate_render_config(dict(render_config)) if render_config else None
        ships = list(self._core.agent_ships)
        self._slots = {f"ship_{i}": k for k, i in enumerate(ships)}
        self._model_slots: dict[int, Any] = {}
        if models:
            from ..agents.models import ModelPolicy

            for i, path in models.items():
                self._model_slots[ships.index(i)] = ModelPolicy.load(path, deterministic=True, trusted=trusted)
        self.possible_agents = [f"ship_{i}" for k, i in enumerate(ships) if k not in self._model_slots]
        if not self.possible_agents:
            raise _core.invalid_value("drivers", repr(config.get("drivers")), "at least one ship driven by 'agent'")
        self.agents: list[str] = []
        m, d = len(ships), self._core.obs_dim
        self._obs = np.zeros((m, d), np.float32)
        self._rewards = np.zeros(m, np.float64)
        self._terminated = np.zeros(m, bool)
        self._truncated = np.zeros(m, bool)
        self._terms = np.zeros((m, _core.N_REWARD_TERMS), np.float64)
        self._core.bind(self._obs, self._rewards, self._terminated, self._truncated, self._terms)
        self._actions = np.zeros((m, self._core.action_dim), np.float64)
        self._term_names = tuple(_core.reward_term_names())
        n = self._core.n_discrete
        if self._core.action_kind == "setpoint":
            raise _core.invalid_value("action.kind", "'setpoint'", "'continuous' or 'discrete' (agents learn)")
        self._discrete = n is not None
        # One space object per agent, the same at every call (seeding one does not seed another).
        self._obs_spaces = {a: spaces.Box(low=self._core.obs_low(), high=self._core.obs_high(), dtype=np.float32)
                            for a in self.possible_agents}
        self._act_spaces: dict[str, spaces.Space] = {
            a: spaces.Discrete(n) if n is not None else spaces.Box(-1.0, 1.0, (2,), np.float32) for a in self.possible_agents
        }
        self.metadata = {**type(self).metadata, "render_fps": 1.0 / (0.1 * self._config["decision_steps"])}
        self.state_space = spaces.Box(-np.inf, np.inf, (self._core.max_ships * 7,), np.float32)

    def observation_space(self, agent: str) -> spaces.Space:
        return self._obs_spaces[self.possible_agents[self._index(agent)]]

    def action_space(self, agent: str) -> spaces.Space:
        return self._act_spaces[self.possible_agents[self._index(agent)]]

    def _index(self, agent: str) -> int:
        try:
            return self.possible_agents.index(agent)
        except ValueError:
            raise _core.invalid_value("agent", repr(agent), ", ".join(self.possible_agents)) from None

    @property
    def config(self) -> dict[str, Any]:
        """The complete core config (every default filled in)."""
        return self._config

    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[dict[str, np.ndarray], dict[str, dict]]:
        case = None
        if options:
            case = options.get("case")
        self._core.reset(seed, case)
        record = (seed, dict(options) if options else None)
        self._resets = [record] if seed is not None else [*self._resets, record]
        self._steps = []
        active = self._core.active()
        self.agents = [a for a in self.possible_agents if active[self._slots[a]]]
        obs = {a: self._obs[self._slots[a]].copy() for a in self.agents}
        return obs, {a: {} for a in self.agents}

    def step(self, actions: Mapping[str, Any]):
        acting = self.agents
        self._actions.fill(0.0)
        for a, act in actions.items():
            if a not in self._slots:
                raise _core.invalid_value("actions", repr(a), "agents of " + ", ".join(self.possible_agents))
            self._actions[self._slots[a]] = np.asarray(act, np.float64).reshape(-1)
        for k, policy in self._model_slots.items():
            self._actions[k] = np.asarray(policy(self._obs[k]), np.float64).reshape(-1)
        self._core.step(self._actions)
        self._steps.append({a: np.array(act, copy=True) for a, act in actions.items()})
        obs, rew, term, trunc, infos = {}, {}, {}, {}, {}
        for a in acting:
            k = self._slots[a]
            obs[a] = self._obs[k].copy()
            rew[a] = float(self._rewards[k])
            term[a] = bool(self._terminated[k])
            trunc[a] = bool(self._truncated[k])
            info: dict[str, Any] = {"rewards": dict(zip(self._term_names, self._terms[k].tolist(), strict=True))}
            if term[a] or trunc[a]:
                fin = self._core.finish(k)
                info["outcome"] = fin[0] if fin else None
                if fin and fin[1] is not None:
                    info["collided_with"] = f"ship_{fin[1]}"
                info["colregs"] = self._core.score(k)
            infos[a] = info
        self.agents = [a for a in acting if not (term[a] or trunc[a])]
        return obs, rew, term, trunc, infos

    def render(self) -> np.ndarray | None:
        if self.render_mode is None:
            return None
        return self._core.render(self._render)

    def state(self) -> np.ndarray:
        """Every ship's ``[x, y, psi, u, v, r, at_sea]`` (zeros for a ship not in the episode), flat."""
        s, _t = self._core.state()
        return s.astype(np.float32).reshape(-1)

    def scenario(self) -> dict[str, Any]:
        """The present episode's fleet scenario."""
        return self._core.scenario()

    def close(self) -> None:
        pass

    def _extra_state(self) -> dict[str, Any]:
        return {"resets": self._resets, "steps": self._steps, "spaces": (self._obs_spaces, self._act_spaces)}

    def _restore_extra(self, state: dict[str, Any]) -> None:
        for seed, options in state["resets"]:
            self.reset(seed=seed, options=options)
        for actions in state["steps"]:
            self.step(actions)
        self._obs_spaces, self._act_spaces = state["spaces"]


def parallel_env(render_mode: str | None = None, trusted: bool = False, **config: Any) -> ColregsParallelEnv:
    """A :class:`ColregsParallelEnv` of the multi-agent core config ``config`` (keyword arguments);
    ``trusted``: a driver's saved model may be an SB3 zip (its pickles run code when loaded)."""
    return ColregsParallelEnv(render_mode=render_mode, trusted=trusted, **config)


def evaluate_fleet(policy: Any, source: Mapping[str, Any], seeds: Sequence[int],
                   config: Mapping[str, Any] | None = None, trusted: bool = False) -> list[dict[str, Any]]:
    """One episode per seed of ``source``, every ship steered by ``policy``: a baseline name (``vo``,
    ``sbg``, ``sbmpc``, ``los``, with ``:preset``: every ship that pilot) or a shared policy for every
    ship as an agent (a callable ``obs (n, obs_dim) -> actions (n, action_dim)``, e.g. a
    :class:`~colregs_gym.agents.models.ModelPolicy`; ``config`` the rest of its core config).

    Returns one dict per episode: ``seed``, ``ships``, and over its ships the shares that collided, grounded,
    arrived and timed out, the mean COLREGs ``overall`` score (0 for a ship that collided), the mean
    of its pairs' ``safety`` scores, and the smallest range between any two ships ``min_range_m``.
    ``trusted``: a saved model given by path may be an SB3 zip with pickled statistics, which run
    code when loaded (otherwise only the safe format loads: docs/security.md)."""
    resolved = resolve_policy(policy, trusted=trusted)
    if resolved.kind not in ("scripted", "model", "callable"):
        raise _core.invalid_value("policy", repr(policy), "a baseline name, a saved model or a callable obs -> actions")
    if resolved.scripted is not None and resolved.scripted.params:
        raise _core.invalid_value("policy", repr(policy), "a baseline by name, without parameter overrides")
    act = resolved.policy
    out = []
    for seed in seeds:
        cfg = dict(config or {})
        cfg["source"] = dict(source)
        if resolved.scripted is not None:
            n = _core.MultiCore({"source": dict(source)}).max_ships
            cfg = {"source": dict(source), "drivers": [resolved.scripted.name] * n,
                   **{k: v for k, v in cfg.items() if k in ("decision_steps", "scoring", "classifier", "risk")}}
        core = _core.MultiCore(cfg)
        m, d = len(core.agent_ships), core.obs_dim
        obs = np.zeros((m, d), np.float32)
        rew = np.zeros(m, np.float64)
        te = np.zeros(m, bool)
        tr = np.zeros(m, bool)
        terms = np.zeros((m, _core.N_REWARD_TERMS), np.float64)
        core.bind(obs, rew, te, tr, terms)
        actions = np.zeros((m, core.action_dim), np.float64)
        core.reset(int(seed))
        while core.running:
            if m:
                active = core.active()
                actions[:] = 0.0
                if active.any():
                    actions[active] = np.asarray(act(obs[active]), np.float64).reshape(int(active.sum()), -1)
            core.step(actions)
        n = core.n_ships
        reports = [core.ship_score(i) for i in range(n)]
        dep = [core.ship_departure(i) for i in range(n)]
        ranges = [r["min_range_m"] for r in reports if r.get("min_range_m") is not None]
        out.append({
            "seed": int(seed),
            "ships": n,
            "collision_rate": sum(x == "collision" for x in dep) / n,
            "arrival_rate": sum(x == "arrival" for x in dep) / n,
            "grounding_rate": sum(x == "grounding" for x in dep) / n,
            "timeout_rate": sum(x is None for x in dep) / n,
            "colregs_overall": float(np.mean([r["overall"] for r in reports])),
            "safety_mean": float(np.mean([np.mean([p["scores"]["safety"] for p in r["pairs"]]) for r in reports])),
            "min_range_m": float(min(ranges)) if ranges else float("nan"),
        })
    return out
