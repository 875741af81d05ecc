"""Environment ids, registered when ``colregs_gym`` is imported (idempotently)."""

from __future__ import annotations

import gymnasium as gym

__all__ = ["ENV_IDS", "register_envs", "make_env"]

_THESIS = {
    "HeadOn": "head_on",
    "Overtaking": "overtaking",
    "CrossingLeft": "crossing_left",
    "CrossingRight": "crossing_right",
    "Combined": "combined",
}

#: id -> default keyword arguments.
ENV_IDS: dict[str, dict] = {
    "colregs_gym/Encounter-v2": {"source": {"type": "random"}},
    "colregs_gym/Imazu-v2": {"source": {"type": "imazu"}},
    **{f"colregs_gym/{k}-v2": {"source": {"type": "thesis", "name": v}} for k, v in _THESIS.items()},
    # Encounter-v2's episodes sensed by AIS and radar at their defaults (docs/environment.md,
    # "Sensing"): the observation holds the own ship's confirmed tracks and their quality.
    "colregs_gym/SensedEncounter-v2": {
        "source": {"type": "random"},
        "sensors": "ais+radar",
        "observation": {"track_quality": True},
    },
}


def make_env(**kwargs):
    """The entry point of every id: :class:`~colregs_gym.env.ColregsEnv` with ``kwargs``.

    A function rather than the class, so that ``gymnasium.make`` reads the render modes from
    :data:`make_env.metadata`, which lists ``"human"`` whether or not pygame is installed: without it
    ``make`` swaps ``render_mode="human"`` for its ``HumanRendering`` wrapper, whose error asks for
    ``gymnasium[classic-control]`` instead of naming our extra. The env itself advertises ``"human"``
    only with pygame (so Gymnasium's env checker passes either way) and refuses it by name without.
    """
    from .env import ColregsEnv

    return ColregsEnv(**kwargs)


make_env.metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 10}  # type: ignore[attr-defined]


def register_envs() -> None:
    """Registers every id in :data:`ENV_IDS` (no time limit: the core truncates at the duration)."""
    for env_id, kwargs in ENV_IDS.items():
        if env_id in gym.registry:
            continue
        gym.register(
            id=env_id,
            entry_point="colregs_gym.registration:make_env",
            vector_entry_point="colregs_gym.vector:ColregsVectorEnv",
            kwargs=kwargs,
            max_episode_steps=None,
            disable_env_checker=False,
        )
