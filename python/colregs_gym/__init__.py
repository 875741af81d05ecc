"""colregs-gym: ships meeting at sea under the COLREGs, simulated in Rust.

* :func:`simulate` runs a scenario with a policy (``los``, ``vo``, ``sbg`` ...) on the own ship.
* :mod:`colregs_gym.scenarios` builds the thesis situations, the Imazu cases and random encounters.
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

__all__ = [
    "__version__",
    "simulate",
    "simulate_many",
    "Policy",
    "policy_names",
    "Episode",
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
