"""The training configuration: :data:`DEFAULTS`, TOML files over them (:func:`apply_config_file`, with
``extends``), ``--set key=value`` overrides (:func:`parse_set`) and :func:`load_config`, which
``training/train.py`` calls. Importable by name (``from training.configs import load_config``)."""

from __future__ import annotations

import copy
import json
import os
import sys
from typing import Any

if sys.version_info >= (3, 11):
    import tomllib
else:  # Python 3.10
    import tomli as tomllib

DEFAULTS: dict[str, Any] = {
    "algo": "ppo",
    "env_id": "colregs_gym/Encounter-v2",
    "env": {},
    "multiagent": False,
    "multi": {},
    "num_envs": 16,
    "seed": 0,
    "total_timesteps": 2_000_000,
    "torch_threads": 1,
    "ppo": {
        "n_steps": 256,
        "batch_size": 1024,
        "n_epochs": 5,
        "learning_rate": 3e-4,
        "gamma": 0.995,
        "gae_lambda": 0.95,
        "clip_range": 0.2,
        "ent_coef": 0.0,
        "net_arch": [128, 128],
        "log_std_init": 0.0,
    },
    "sac": {
        "learning_rate": 3e-4,
        "buffer_size": 300_000,
        "batch_size": 256,
        "gamma": 0.995,
        "tau": 0.005,
        "train_freq": 1,
        "gradient_steps": 1,
        "learning_starts": 10_000,
        "net_arch": [256, 256],
    },
    "vecnormalize": {"norm_obs": True, "norm_reward": True, "clip_obs": 10.0, "gamma": 0.995},
    # Checkpoint selection (train.py): fewest collisions, then COLREGs + arrival on this suite. With
    # `cross_track_limit_m` > 0 the share of its episodes whose largest |cross-track| exceeds that
    # limit is subtracted too (issue 30's route target is 150 m; single-agent runs only, the fleet's
    # evaluation has no route figure); 0 leaves it out.
    "eval": {"every_steps": 200_000, "suite": "imazu", "n_random": 0, "seed": 1_000_000, "cross_track_limit_m": 0.0},
    "checkpoint_every_steps": 500_000,
    # Hard cases to train on (single-agent): `from` a folder of scenario files (a stress run's
    # `distinct/`, a folder of extracted encounters); each reset draws one of them, or with
    # probability `random_share` an encounter of the env's random source (the env's source is then
    # the core's `list` source, colregs_gym.scenarios.list_source). `from` empty: the env's own source.
    "scenarios": {"from": "", "random_share": 0.0},
    # A warm start from a scripted expert (PPO only; `episodes` 0: none): behaviour cloning on
    # `episodes` expert episodes, `dagger_rounds` rounds of DAgger, then PPO with the actor frozen for
    # `critic_warmup_steps` (the critic learns the cloned policy's values first); after it, `bc_batches`
    # behaviour-cloning batches on the demonstrations after every PPO update, falling linearly to 0 at
    # `bc_until_steps` (a BC term that keeps the actor near the expert while RL takes over). With
    # `fix_obs_stats` the observation statistics stay the demonstrations' throughout.
    "pretrain": {
        "episodes": 0,
        "expert": "sbmpc:improved",
        "expert_params": {},
        "route_gate": True,
        "seed": 10_000_000,
        "dagger_rounds": 0,
        "dagger_episodes": 50,
        "dagger_beta": 0.5,
        "epochs": 30,
        "dagger_epochs": 5,
        "learning_rate": 1e-3,
        "batch_size": 256,
        "critic_warmup_steps": 0,
        "fix_obs_stats": True,
        "bc_batches": 0,
        "bc_until_steps": 0,
    },
}


def deep_update(base: dict, upd: dict, path: str = "") -> dict:
    for k, v in upd.items():
        key = f"{path}{k}"
        if k not in base:
            raise SystemExit(f"train.py: unknown config key `{key}` (known: {', '.join(sorted(base))})")
        if isinstance(base[k], dict) and k not in FREE_TABLES:
            if not isinstance(v, dict):
                raise SystemExit(f"train.py: `{key}` must be a table")
            deep_update(base[k], v, key + ".")
        else:
            base[k] = v
    return base


def parse_set(items: list[str]) -> dict:
    out: dict = {}
    for item in items:
        if "=" not in item:
            raise SystemExit(f"train.py: --set expects key=value, got `{item}`")
        key, raw = item.split("=", 1)
        node = out
        parts = key.split(".")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        node[parts[-1]] = _value(raw)
    return out


def _value(raw: str) -> Any:
    """A ``--set`` value: JSON if it parses, else the text itself."""
    try:
        return json.loads(raw)
    except json.JSONDecodeError:
        return raw


def apply_config_file(cfg: dict, path: str) -> None:
    """Applies a TOML config over ``cfg``; a top-level ``extends = "OTHER.toml"`` (relative to the
    file) is applied first, so a config can be another one with a few keys changed."""
    with open(path, "rb") as f:
        data = tomllib.load(f)
    base = data.pop("extends", None)
    if base is not None:
        apply_config_file(cfg, os.path.join(os.path.dirname(os.path.abspath(path)), str(base)))
    deep_update(cfg, data)


#: The tables whose keys the env (or the expert) checks, not :data:`DEFAULTS`: a config file's table
#: replaces them whole, and a dotted ``--set`` key below one sets that key alone.
FREE_TABLES = ("env", "multi", "expert_params")


def _set_free_keys(cfg: dict, sets: list[str]) -> list[str]:
    """Applies the ``--set`` items whose dotted key goes below a :data:`FREE_TABLES` table (e.g.
    ``env.reward.weights.collision=30``) by setting that key alone in the table the config files
    built, and returns the other items. ``--set env={...}`` (the table itself) still replaces it."""
    rest = []
    for item in sets:
        key, _, raw = item.partition("=")
        parts = key.split(".")
        if "=" not in item or len(parts) == 1 or parts[0] not in FREE_TABLES:
            rest.append(item)
            continue
        node = cfg
        for p in parts[:-1]:
            if not isinstance(node.get(p, {}), dict):
                raise SystemExit(f"train.py: --set {key}: `{p}` is {node[p]!r}, not a table")
            node = node.setdefault(p, {})
        node[parts[-1]] = _value(raw)
    return rest


def load_config(path: str | None, sets: list[str]) -> dict:
    cfg = copy.deepcopy(DEFAULTS)
    if path:
        apply_config_file(cfg, path)
    sets = _set_free_keys(cfg, sets)
    deep_update(cfg, parse_set(sets))
    if cfg["algo"] not in ("ppo", "sac"):
        raise SystemExit(f"train.py: invalid value for `algo`: {cfg['algo']!r} (allowed: ppo, sac)")
    return cfg
