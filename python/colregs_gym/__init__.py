"""colregs-gym: ships meeting at sea under the COLREGs, simulated in Rust.

* :func:`simulate` runs a scenario with a policy (``los``, ``vo``, ``sbg`` ...) on the own ship.
* :mod:`colregs_gym.scenarios` builds the thesis situations, the Imazu cases and random encounters.
* :class:`ColregsEnv` is the Gymnasium environment (ids ``colregs_gym/Encounter-v0``,
  ``colregs_gym/Imazu-v0``, ``colregs_gym/HeadOn-v0`` ...), :func:`make_vec` the native vector env.
"""

from . import scenarios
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
from .episode import Episode
from .scenarios import Scenario
from .sim import Policy, policy_names, simulate, simulate_many
from .env import ColregsEnv
from .vector import ColregsVectorEnv, make_vec
from .registration import ENV_IDS, register_envs

register_envs()

__all__ = [
    "__version__",
    "simulate",
    "simulate_many",
    "Policy",
    "policy_names",
    "Episode",
    "ColregsEnv",
    "ColregsVectorEnv",
    "make_vec",
    "ENV_IDS",
    "Scenario",
    "scenarios",
    "cpa",
    "classify_encounter",
    "ColregsError",
    "ColregsIOError",
    "InvalidValueError",
    "ParseError",
    "UnknownNameError",
]
