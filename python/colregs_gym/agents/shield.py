"""A safety filter (a *shield*) in front of a policy: a scripted baseline takes over while a
collision is imminent.

    from colregs_gym import evaluate
    from colregs_gym.agents.shield import Shielded

    policy = Shielded("training/models/ppo-encounter-v2/best_model.json", fallback="sbmpc")
    episode = evaluate("imazu:12", policy)
    policy.shares[-1]        # the share of decisions the fallback took in that episode

At every decision step the fallback (any baseline name: ``sbmpc``, ``vo:improved``, ...) is asked for
its action, so its own state (SB-MPC's held behaviour and encounter roles, VO's held decision) follows
the whole episode; its action is *applied* only on the steps where the shield fires:

    fires  ⇔  ∃ target i:  0 ≤ t_CPA,i ≤ tcpa_s  and  d_CPA,i < dcpa_m

with the CPA of the current positions and velocities over ground (thesis eqs. 3.27-3.28, constant
velocities). Otherwise the wrapped policy acts. Everything runs through the Gymnasium env with the
wrapped policy's env config (:func:`colregs_gym.evaluate`'s env path), so a shielded model is scored
exactly like the bare model.

The defaults (``dcpa_m`` 45 = 1.5 R_col, ``tcpa_s`` 60) were chosen on 100 random encounters from seed
1,000,000 (the training script's validation stream), not on the benchmark's suites; docs/results.md
gives the measurements. This is the classical answer to the residual collisions of a learned policy
(shielded reinforcement learning: Alshiekh et al. 2018, "Safe reinforcement learning via shielding");
the shielded agent is a hybrid, and its results are reported as such.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .. import _core
from ..baselines import Baseline, baseline
from ..policies import Actor, resolve_policy

__all__ = ["Shielded", "imminent"]

#: Default CPA distance below which the shield fires [m] (1.5 × R_col, the scoring's 30 m).
DCPA_M = 45.0
#: Default time horizon of the shield's CPA test [s].
TCPA_S = 60.0


def _velocity_ned(state: np.ndarray) -> np.ndarray:
    """Velocity over ground ``[ẋ, ẏ]`` in NED from a state ``[x, y, ψ, u, v, r]`` (thesis eq. 3.1)."""
    psi, u, v = state[2], state[3], state[4]
    return np.array([u * math.cos(psi) - v * math.sin(psi), u * math.sin(psi) + v * math.cos(psi)])


def imminent(own: np.ndarray, targets: np.ndarray, dcpa_m: float, tcpa_s: float) -> bool:
    """Whether any target's closest point of approach lies within ``tcpa_s`` ahead and closer than
    ``dcpa_m`` (states ``[x, y, ψ, u, v, r]``; ``targets`` of shape ``(k, 6)``)."""
    p_own, v_own = own[:2], _velocity_ned(own)
    for t in targets:
        p = t[:2] - p_own
        w = _velocity_ned(t) - v_own
        ww = float(w @ w)
        t_cpa = -float(p @ w) / ww if ww > 1e-12 else 0.0  # thesis eq. 3.27
        d_cpa = float(np.linalg.norm(p + w * max(t_cpa, 0.0)))  # eq. 3.28
        if 0.0 <= t_cpa <= tcpa_s and d_cpa < dcpa_m:
            return True
    return False


def _positive(field: str, value: Any) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise _core.invalid_value(field, repr(value), "a finite number > 0") from None
    if not (math.isfinite(x) and x > 0.0):
        raise _core.invalid_value(field, repr(value), "a finite number > 0")
    return x


class Shielded:
    """``policy`` behind a shield that hands control to the baseline ``fallback`` while a collision is
    imminent (see the module doc).

    Args:
        policy: a saved model (a path, see :func:`~colregs_gym.policies.resolve_policy`, or a
            :class:`ModelPolicy`), or a callable ``obs -> action`` in the env's action space (then give
            ``env_config``).
        fallback: a baseline name (:func:`colregs_gym.policy_names`), default ``sbmpc``.
        dcpa_m: the shield fires when a predicted CPA is closer than this [m]. Default 45.
        tcpa_s: ... and lies at most this far ahead [s]. Default 60.
        env_config: the env config for a callable (a model brings its own).
        trusted: a model path may be an SB3 zip, whose pickles run code when loaded (docs/security.md).
    """

    def __init__(self, policy: Any, fallback: str = "sbmpc", dcpa_m: float = DCPA_M, tcpa_s: float = TCPA_S,
                 env_config: dict | None = None, trusted: bool = False):
        inner = resolve_policy(policy, env_config, trusted=trusted)
        if inner.kind == "scripted":
            raise _core.invalid_value("policy", repr(policy), "a model or callable (a baseline needs no shield)")
        if inner.kind != "model" and inner.kind != "callable":
            raise _core.invalid_value("policy", repr(policy), "a saved SB3 model or a callable obs -> action")
        #: The shielded policy (a ModelPolicy or the callable given).
        self.policy = inner.policy
        self._inner = inner
        self._act: Actor = inner.start_episode()
        self.fallback_name = str(fallback)
        baseline(self.fallback_name)  # refuses an unknown name by name, before any episode runs
        self.dcpa_m = _positive("dcpa_m", dcpa_m)
        self.tcpa_s = _positive("tcpa_s", tcpa_s)
        self.env_config = dict(inner.env_config)
        #: The label of the shielded policy in episodes and tables.
        self.name = f"{inner.name}+shield:{self.fallback_name}"
        #: Per evaluated episode, the share of decision steps the fallback took, in order.
        self.shares: list[float] = []
        self._fallback: Baseline | None = None
        self._fired = 0
        self._steps = 0

    def start_episode(self) -> None:
        """A fresh fallback for a new episode (its state must not carry over)."""
        self._fallback = baseline(self.fallback_name)
        self._act = self._inner.start_episode()
        self._fired = self._steps = 0

    def end_episode(self) -> None:
        self.shares.append(self._fired / self._steps if self._steps else 0.0)

    def __call__(self, obs: np.ndarray, env: Any) -> Any:
        """The action for this decision step: the fallback's when the shield fires, else the policy's."""
        if self._fallback is None:
            self.start_episode()
        assert self._fallback is not None
        a_fallback = self._fallback(env)  # every step, so that the fallback's state follows the episode
        world = getattr(env, "unwrapped", env).core.world_state()
        self._steps += 1
        if imminent(world["own"], world["targets"], self.dcpa_m, self.tcpa_s):
            self._fired += 1
            return a_fallback
        return self._act(obs, env)

    def __repr__(self) -> str:
        return (f"Shielded({self.name!r}, fallback={self.fallback_name!r}, dcpa_m={self.dcpa_m}, "
                f"tcpa_s={self.tcpa_s})")
