"""colregs-gym: ships meeting at sea under the COLREGs, simulated in Rust.

The top of the package is the environment:

* :func:`simulate` runs a scenario with a policy (``los``, ``vo``, ``sbg`` ...) on the own ship.
* :mod:`colregs_gym.scenarios` builds the thesis situations, the Imazu cases, random encounters and
  the suites.
* :func:`evaluate` runs any policy (a baseline name or object, a saved SB3 model, a callable
  ``obs -> action``) on a scenario through the one runner and scorer; :mod:`colregs_gym.policies`
  decides what a policy is.
* :class:`ColregsEnv` is the Gymnasium environment (ids ``colregs_gym/Encounter-v2``,
  ``colregs_gym/Imazu-v2``, ``colregs_gym/HeadOn-v2`` ...), :func:`make_vec` the native vector env.
* :mod:`colregs_gym.metrics` reads figures off an episode; :mod:`colregs_gym.rules` holds the rule
  values the core defines.

The rest is in sub-packages, by whom they serve: ``adapters`` (SB3, PettingZoo, RLlib), ``agents``
(saved models and ensembles, the shield, demonstrations) and ``tools`` (CLI, benchmark, datasets and
their formats, the Ray backend, plots, the HTML report, video, GeoJSON). Each is imported on first
use (``colregs_gym.tools.benchmark``), so a heavy dependency loads only with the part that needs it.
"""

import importlib
from typing import Any

# _versions checks numpy's and gymnasium's versions before anything imports their newer API.
from . import _compat, _versions, baselines, scenarios  # noqa: F401  (_versions: its import is the check)
from ._core import (
    ColregsError,
    ColregsIOError,
    InvalidValueError,
    ParseError,
    UnknownNameError,
    __version__,
    classify_encounter,
    cpa,
)
from .env import ColregsEnv
from .episode import Episode
from .evaluation import evaluate, evaluate_many
from .registration import ENV_IDS, register_envs
from .scenarios import Scenario, nav_statuses, vessel_from_ais, vessel_model, vessel_names
from .sim import Policy, policy_names, simulate, simulate_many
from .vector import ColregsVectorEnv, make_vec

register_envs()
_compat.install()

#: Modules imported on first attribute access (``colregs_gym.tools``, ``colregs_gym.metrics``).
_LAZY_SUBMODULES = ("adapters", "agents", "tools", "metrics", "policies", "rules", "evaluation")


def __getattr__(name: str) -> Any:
    if name in _LAZY_SUBMODULES:
        return importlib.import_module(f"{__name__}.{name}")
    if name in _compat.MOVED:
        return _compat.moved_module(name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "__version__",
    "simulate",
    "simulate_many",
    "evaluate",
    "evaluate_many",
    "baselines",
    "Policy",
    "policy_names",
    "Episode",
    "ColregsEnv",
    "ColregsVectorEnv",
    "make_vec",
    "ENV_IDS",
    "Scenario",
    "scenarios",
    "vessel_names",
    "vessel_model",
    "nav_statuses",
    "vessel_from_ais",
    "cpa",
    "classify_encounter",
    "ColregsError",
    "ColregsIOError",
    "InvalidValueError",
    "ParseError",
    "UnknownNameError",
]
