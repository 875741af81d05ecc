"""Copying an env whose native core cannot be pickled (the batch and multi-agent cores): ``pickle``
and ``copy.deepcopy`` give an env rebuilt from the arguments it was made with. So SuperSuit's
``concat_vec_envs_v1``, Gymnasium's ``AsyncVectorEnv`` and RLlib's workers, which pickle an env to
send it to another process, work on every env of the package. (The single-agent
:class:`~colregs_gym.env.ColregsEnv` pickles its core's snapshot instead, mid-episode included.)"""

from __future__ import annotations

import copy
from typing import Any, cast

__all__ = ["RebuiltFromArgs"]


class RebuiltFromArgs:
    """Mixin: pickled and copied as its constructor's arguments, and rebuilt from them.

    The constructor calls :meth:`_remember_args` with its arguments (deep-copied there, so a
    caller's later change to a config dict does not reach the copy). A rebuilt env starts as a new
    one (un-reset) unless the class restores more in :meth:`_restore_extra` from what
    :meth:`_extra_state` kept (the multi-agent ParallelEnv replays its episode so far). The
    ``spec`` that ``gymnasium.make``/``make_vec`` sets is kept."""

    _init_kwargs: dict[str, Any]

    def _remember_args(self, **kwargs: Any) -> None:
        self._init_kwargs = copy.deepcopy(kwargs)

    def _extra_state(self) -> dict[str, Any]:
        return {}

    def _restore_extra(self, state: dict[str, Any]) -> None:
        pass

    def __getstate__(self) -> dict[str, Any]:
        return {"init": self._init_kwargs, "spec": self.__dict__.get("spec"), **self._extra_state()}

    def __setstate__(self, state: dict[str, Any]) -> None:
        cast(Any, self).__init__(**copy.deepcopy(state["init"]))
        if state.get("spec") is not None:
            cast(Any, self).spec = state["spec"]
        self._restore_extra(state)
