"""RLlib (new API stack) for single-agent training at scale: :func:`register` and :func:`ppo_config`.

:func:`register` registers each env id with ``ray.tune.register_env`` and a creator that imports
``colregs_gym`` itself, so an RLlib worker process (which has not imported the package, and would
otherwise fail with ``NamespaceNotFound``) builds the env. RLlib's ``SingleAgentEnvRunner`` calls the
creator with ``num_envs`` when it builds a vector env; the creator then returns the native vector env
(:class:`colregs_gym.ColregsVectorEnv`: N envs stepped in Rust, Gymnasium's next-step autoreset), used
when the config asks for ``gym_env_vectorize_mode="vector_entry_point"`` (as :func:`ppo_config` does);
with ``"sync"`` or ``"async"`` Gymnasium wraps single envs instead.

Without :func:`register`, the id form ``"colregs_gym:colregs_gym/Encounter-v2"`` makes
``gymnasium.make``/``make_vec`` import the package on each worker first.

Multi-agent: :func:`multi_env_creator` wraps :func:`colregs_gym.adapters.pettingzoo.parallel_env` as an RLlib
``MultiAgentEnv`` (every ship an agent), :func:`register_multi` registers it under
``colregs_gym/Multi-v0``, and :func:`multi_ppo_config` trains one policy shared by every agent
(``policy_mapping_fn`` maps each ``ship_N`` to ``"shared"``).

Needs ``pip install "colregs-gym[rllib]"`` (RLlib pins its gymnasium version: see docs/datasets.md).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

__all__ = ["register", "env_creator", "ppo_config", "MULTI_ENV", "multi_env_creator", "register_multi", "multi_ppo_config",
           "shared_policy"]

#: The RLlib name :func:`register_multi` gives the multi-agent env.
MULTI_ENV = "colregs_gym/Multi-v0"
#: The id of the policy every agent shares.
SHARED_POLICY = "shared"


def env_creator(config: Mapping[str, Any] | None = None) -> Any:
    """Builds the env for RLlib: ``config`` holds ``env_id`` (default ``colregs_gym/Encounter-v2``)
    and the env config; with ``num_envs`` (RLlib's vector entry point) it is the native vector env."""
    import colregs_gym  # the worker's first import of the package registers the ids too

    cfg = dict(config or {})
    env_id = cfg.pop("env_id", "colregs_gym/Encounter-v2")
    if env_id not in colregs_gym.ENV_IDS:
        raise colregs_gym._core.unknown_name("env_id", str(env_id), ", ".join(colregs_gym.ENV_IDS))
    num_envs = cfg.pop("num_envs", None)
    kwargs = {**colregs_gym.ENV_IDS[env_id], **cfg}
    if num_envs is None:
        return colregs_gym.ColregsEnv(**kwargs)
    return colregs_gym.ColregsVectorEnv(int(num_envs), **kwargs)


def _bind(env_id: str) -> Any:
    def creator(config: Mapping[str, Any] | None = None) -> Any:
        return env_creator({"env_id": env_id, **dict(config or {})})

    return creator


def register(env_ids: str | list[str] | None = None) -> list[str]:
    """Registers the env ids (default: every id in :data:`colregs_gym.ENV_IDS`) as RLlib envs under
    the same names; returns them. Use the name in ``config.environment("colregs_gym/Encounter-v2",
    env_config={...})``."""
    from ray import tune

    import colregs_gym

    ids = list(colregs_gym.ENV_IDS) if env_ids is None else [env_ids] if isinstance(env_ids, str) else list(env_ids)
    for env_id in ids:
        if env_id not in colregs_gym.ENV_IDS:
            raise colregs_gym._core.unknown_name("env_id", str(env_id), ", ".join(colregs_gym.ENV_IDS))
        tune.register_env(env_id, _bind(env_id))
    return ids


def ppo_config(settings: Mapping[str, Any] | None = None) -> Any:
    """An RLlib ``PPOConfig`` (new API stack) from a settings dict, as ``training/configs/rllib_ppo.toml``
    holds it: ``env`` (an id), ``env_config``, ``[env_runners]`` (``num_env_runners``,
    ``num_envs_per_env_runner``, ...), ``[training]`` (``lr``, ``gamma``, ``train_batch_size_per_learner``,
    ``minibatch_size``, ``num_epochs``, ...), ``[rl_module]`` (``model_config``: ``fcnet_hiddens``, ...)
    and ``seed``. The env is :func:`register`-ed and built by the native vector env."""
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.rllib.core.rl_module.default_model_config import DefaultModelConfig

    s = dict(settings or {})
    env_id = s.get("env", "colregs_gym/Encounter-v2")
    register(env_id)
    runners = {"gym_env_vectorize_mode": "vector_entry_point", **dict(s.get("env_runners") or {})}
    config = (
        PPOConfig()
        .environment(env_id, env_config=dict(s.get("env_config") or {}))
        .env_runners(**runners)
        .training(**dict(s.get("training") or {}))
        .debugging(seed=s.get("seed"))
    )
    module = dict(s.get("rl_module") or {})
    if module.get("model_config"):
        config = config.rl_module(model_config=DefaultModelConfig(**module["model_config"]))
    return config


def shared_policy(agent_id: Any, episode: Any = None, **kwargs: Any) -> str:
    """RLlib's ``policy_mapping_fn``: every agent (``ship_N``) acts with the one shared policy."""
    return SHARED_POLICY


_ADAPTER: Any = None


def _adapter_class() -> Any:
    """The ``MultiAgentEnv`` adapter class (built once, when Ray is imported)."""
    global _ADAPTER
    if _ADAPTER is not None:
        return _ADAPTER
    from ray.rllib.env.multi_agent_env import MultiAgentEnv

    class ColregsMultiAgentEnv(MultiAgentEnv):
        """:class:`colregs_gym.adapters.pettingzoo.ColregsParallelEnv` under RLlib's ``MultiAgentEnv`` API: the
        same agents, spaces, observations, rewards and infos; ``terminateds``/``truncateds`` carry
        ``"__all__"``, true once no agent is left."""

        def __init__(self, config: Mapping[str, Any] | None = None):
            super().__init__()
            from .pettingzoo import parallel_env

            self.par_env = parallel_env(**dict(config or {}))
            ids: list[str] = list(self.par_env.possible_agents)
            self.possible_agents = list(ids)
            self.agents = []
            self.observation_spaces = {a: self.par_env.observation_space(a) for a in ids}
            self.action_spaces = {a: self.par_env.action_space(a) for a in ids}

        def reset(self, *, seed: int | None = None, options: dict | None = None):
            obs, infos = self.par_env.reset(seed=seed, options=options)
            self.agents = list(self.par_env.agents)
            return obs, infos

        def step(self, action_dict):
            obs, rew, term, trunc, infos = self.par_env.step(action_dict)
            self.agents = list(self.par_env.agents)
            done = not self.agents
            term = {**term, "__all__": done and not any(trunc.values())}
            trunc = {**trunc, "__all__": done and any(trunc.values())}
            # COLREGs reports are nested dicts of lists; RLlib's episode keeps infos as they are.
            return obs, rew, term, trunc, infos

    _ADAPTER = ColregsMultiAgentEnv
    return _ADAPTER


def multi_env_creator(config: Mapping[str, Any] | None = None) -> Any:
    """The multi-agent env (the multi-agent core config ``config``) as an RLlib ``MultiAgentEnv``."""
    return _adapter_class()(config)


def register_multi(name: str = MULTI_ENV) -> str:
    """Registers :func:`multi_env_creator` with ``ray.tune.register_env`` under ``name``; returns it."""
    from ray import tune

    tune.register_env(name, multi_env_creator)
    return name


def multi_ppo_config(settings: Mapping[str, Any] | None = None) -> Any:
    """An RLlib ``PPOConfig`` (new API stack) training one policy shared by every agent of the
    multi-agent env: ``env_config`` (the multi-agent core config), ``[env_runners]``, ``[training]``,
    ``[rl_module]`` and ``seed`` as in :func:`ppo_config`."""
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.rllib.core.rl_module.default_model_config import DefaultModelConfig

    s = dict(settings or {})
    name = register_multi(s.get("env", MULTI_ENV))
    config = (
        PPOConfig()
        .environment(name, env_config=dict(s.get("env_config") or {}))
        .env_runners(**dict(s.get("env_runners") or {}))
        .training(**dict(s.get("training") or {}))
        .multi_agent(policies={SHARED_POLICY}, policy_mapping_fn=shared_policy)
        .debugging(seed=s.get("seed"))
    )
    module = dict(s.get("rl_module") or {})
    if module.get("model_config"):
        config = config.rl_module(model_config=DefaultModelConfig(**module["model_config"]))
    return config
