"""Evaluating policies that act through the Gymnasium env (trained SB3 models, or any callable) on
scenarios, producing the same :class:`~colregs_gym.episode.Episode` records as :func:`simulate`.

Episodes run in a :class:`~colregs_gym.ColregsEnv` whose source is the fixed scenario, so a model
sees exactly the observations it was trained on. Tracks are sampled once per decision step; the
control forces are not recorded on this path (``tau`` and ``setpoint`` are NaN), but the env integrates
the control effort over every simulation step (``Episode.effort_s``), so the benchmark's ``effort``
column is filled for models too.
"""

from __future__ import annotations

import json
import os
from typing import Any, Callable, Optional

import numpy as np

from .env import ColregsEnv
from .episode import Episode
from .scenarios import Scenario

__all__ = ["path_geometry", "run_episode", "model_runner", "load_model"]

ActFn = Callable[[np.ndarray, ColregsEnv], Any]


def path_geometry(waypoints: np.ndarray, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Signed cross-track error (+ starboard of the path) and progress along a polyline, for each
    point, taking the nearest segment (positions ``xy`` (n, 2), waypoints (m, 2), NED)."""
    a, b = waypoints[:-1], waypoints[1:]
    d = b - a
    seg_len = np.linalg.norm(d, axis=1)
    u = d / seg_len[:, None]
    cum = np.concatenate([[0.0], np.cumsum(seg_len)])
    rel = xy[:, None, :] - a[None, :, :]
    along = np.einsum("nkj,kj->nk", rel, u)
    cross = -rel[..., 0] * u[None, :, 1] + rel[..., 1] * u[None, :, 0]
    along_c = np.clip(along, 0.0, seg_len[None, :])
    foot = a[None] + along_c[..., None] * u[None]
    dist = np.linalg.norm(xy[:, None, :] - foot, axis=2)
    k = np.argmin(dist, axis=1)
    idx = np.arange(len(xy))
    return cross[idx, k], cum[k] + along_c[idx, k]


def run_episode(act: ActFn, scenario: Scenario, env_config: Optional[dict] = None, policy_name: str = "model") -> Episode:
    """Runs ``act(obs, env) -> action`` on ``scenario`` through a ColregsEnv."""
    cfg = dict(env_config or {})
    cfg["source"] = {"type": "fixed", "scenario": scenario.data}
    env = ColregsEnv(**cfg)
    obs, _ = env.reset(seed=0)
    while True:
        obs, _, terminated, truncated, info = env.step(act(obs, env))
        if terminated or truncated:
            break
    h = env.history()
    t = np.asarray(h["t"])
    own = np.asarray(h["own"])
    wps = np.asarray(scenario.data["own_ship"]["waypoints_m"], dtype=float)
    cross, progress = path_geometry(wps, own[:, :2])
    n = len(t)
    outcome = "collision" if info["collision"] else ("goal" if info["goal"] else "time_limit")
    return Episode(
        scenario=scenario,
        policy=policy_name,
        dt=float(t[1] - t[0]) if n > 1 else scenario.data["dt_s"],
        t=t,
        own=own,
        targets=np.asarray(h["targets"]),
        tau=np.full((n, 3), np.nan),
        setpoint=np.full((n, 2), np.nan),
        cross_track=cross,
        progress=progress,
        collision=bool(info["collision"]),
        contact=h["contact"],
        outcome=outcome,
        colregs=info["colregs"],
        effort_s=float(h["effort_s"]),
    )


def load_model(path: str) -> tuple[Any, Optional[Any], dict]:
    """Loads an SB3 model saved by ``training/train.py``: ``(model, obs_rms or None, env_config)``.
    The VecNormalize statistics and the env config are read from ``vecnormalize.pkl`` /
    ``<name>_vecnormalize.pkl`` and ``config.json`` beside the model, when present."""
    import pickle

    from stable_baselines3 import PPO, SAC

    if not os.path.exists(path):
        from . import _core

        raise _core.ColregsIOError(f"i/o error on `{path}`: no such model file")
    model = None
    for algo in (PPO, SAC):
        try:
            model = algo.load(path, device="cpu")
            break
        except Exception:  # wrong algorithm class: try the next one
            continue
    if model is None:
        from . import _core

        raise _core.ParseError(f"could not parse {path}: not a PPO or SAC model")
    folder = os.path.dirname(os.path.abspath(path))
    stem = os.path.splitext(os.path.basename(path))[0]
    obs_rms = None
    for cand in (f"{stem}_vecnormalize.pkl", "vecnormalize.pkl"):
        p = os.path.join(folder, cand)
        if os.path.exists(p):
            with open(p, "rb") as f:
                vn = pickle.load(f)
            obs_rms = (vn.obs_rms, vn.clip_obs, vn.epsilon) if getattr(vn, "norm_obs", False) else None
            break
    env_config: dict = {}
    p = os.path.join(folder, "config.json")
    if os.path.exists(p):
        with open(p, encoding="utf-8") as f:
            env_config = json.load(f).get("env_config", {})
    return model, obs_rms, env_config


def model_runner(path: str, deterministic: bool = True) -> Callable[[Scenario], Episode]:
    """A callable ``Scenario -> Episode`` that runs a saved SB3 model (see :func:`load_model`)."""
    model, obs_rms, env_config = load_model(path)
    name = f"model:{os.path.splitext(os.path.basename(path))[0]}"

    def act(obs: np.ndarray, env: ColregsEnv) -> Any:
        if obs_rms is not None:
            rms, clip, eps = obs_rms
            obs = np.clip((obs - rms.mean) / np.sqrt(rms.var + eps), -clip, clip).astype(np.float32)
        a, _ = model.predict(obs, deterministic=deterministic)
        return a

    return lambda scenario: run_episode(act, scenario, env_config, name)
