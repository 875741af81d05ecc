"""Saved agents as policies: an SB3 model with its observation statistics and env config
(:class:`ModelPolicy`, :func:`load_model`), and an ensemble of them (:class:`EnsemblePolicy`,
:func:`write_ensemble`). Loading a model needs the ``train`` extra (stable-baselines3, torch); they
are imported when a model is loaded, not before."""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .. import _core

__all__ = ["ModelPolicy", "EnsemblePolicy", "write_ensemble", "is_model_path", "load_model"]


class ModelPolicy:
    """A saved SB3 model as a policy ``obs -> action``, with the VecNormalize observation statistics
    and the env config it was trained with (see :func:`load_model`)."""

    def __init__(self, model: Any, obs_rms: Any = None, env_config: Mapping[str, Any] | None = None,
                 name: str = "model", deterministic: bool = True):
        self.model = model
        self.obs_rms = obs_rms
        self.env_config = dict(env_config or {})
        self.name = name
        self.deterministic = deterministic

    @classmethod
    def load(cls, path: str | os.PathLike, deterministic: bool = True) -> ModelPolicy:
        """A saved SB3 model (``.zip``), or an ensemble manifest (``.json``, see
        :class:`EnsemblePolicy`)."""
        if os.fspath(path).endswith(".json"):
            return EnsemblePolicy.load(path, deterministic)
        model, obs_rms, env_config = load_model(os.fspath(path))
        name = f"model:{os.path.splitext(os.path.basename(os.fspath(path)))[0]}"
        return cls(model, obs_rms, env_config, name, deterministic)

    def __call__(self, obs: np.ndarray) -> Any:
        if self.obs_rms is not None:
            rms, clip, eps = self.obs_rms
            obs = np.clip((obs - rms.mean) / np.sqrt(rms.var + eps), -clip, clip).astype(np.float32)
        a, _ = self.model.predict(obs, deterministic=self.deterministic)
        return a


class EnsemblePolicy(ModelPolicy):
    """Several saved models acting as one: the mean of their actions, each model with its own
    observation statistics. Behaviour-cloned policies trained from different seeds err in different
    states, and their mean errs less (docs/results.md, "An ensemble of clones").

    Saved as a manifest ``ENSEMBLE.json``: ``{"members": ["PATH.zip", ...]}``, each path relative to
    the manifest's folder (:func:`write_ensemble`). Every member must have been trained with the
    same env config; the ensemble acts with it."""

    def __init__(self, members: Sequence[ModelPolicy], name: str = "ensemble", deterministic: bool = True):
        if not members:
            raise _core.invalid_value("members", "[]", "one saved model or more")
        for i, m in enumerate(members[1:], start=1):
            if m.env_config != members[0].env_config:
                raise _core.invalid_value(
                    f"members[{i}]", f"{m.name} (env config {json.dumps(m.env_config, sort_keys=True)})",
                    f"the env config of members[0], {members[0].name}: {json.dumps(members[0].env_config, sort_keys=True)}")
        super().__init__(None, None, members[0].env_config, name, deterministic)
        self.members = list(members)

    @classmethod
    def load(cls, path: str | os.PathLike, deterministic: bool = True) -> EnsemblePolicy:
        path = os.fspath(path)
        if not os.path.exists(path):
            raise _core.io_error(path, "no such ensemble manifest")
        with open(path, encoding="utf-8") as f:
            try:
                manifest = json.load(f)
            except json.JSONDecodeError as e:
                raise _core.ParseError(f"could not parse {path}: {e}") from None
        members = manifest.get("members") if isinstance(manifest, dict) else None
        if not isinstance(members, list) or not members or not all(isinstance(m, str) for m in members):
            raise _core.invalid_value("members", f"{members!r} in {path}", "a non-empty list of model paths (.zip)")
        folder = os.path.dirname(os.path.abspath(path))
        loaded = [ModelPolicy.load(os.path.join(folder, m), deterministic) for m in members]
        name = f"model:{os.path.splitext(os.path.basename(path))[0]}"
        return cls(loaded, name, deterministic)

    def __call__(self, obs: np.ndarray) -> Any:
        return np.mean([m(obs) for m in self.members], axis=0)


def write_ensemble(path: str | os.PathLike, members: Sequence[str | os.PathLike]) -> str:
    """Writes the manifest of an :class:`EnsemblePolicy` at ``path`` (``.json``), the member paths
    stored relative to its folder, after loading them (a bad member is refused and nothing is
    written). Returns the path."""
    path = os.fspath(path)
    if not path.endswith(".json"):
        raise _core.invalid_value("path", path, "a manifest file name ending in .json")
    EnsemblePolicy([ModelPolicy.load(os.fspath(m)) for m in members])  # refuses bad members before writing
    folder = os.path.dirname(os.path.abspath(path))
    rel = [os.path.relpath(os.path.abspath(os.fspath(m)), folder) for m in members]
    os.makedirs(folder, exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        json.dump({"members": rel}, f, indent=1)
        f.write("\n")
    return path


def is_model_path(policy: Any) -> bool:
    """Whether ``policy`` names a saved model: a path object, ``MODEL.zip``, an ensemble manifest
    ``ENSEMBLE.json``, or ``model:PATH``."""
    if isinstance(policy, os.PathLike):
        return True
    return isinstance(policy, str) and (policy.endswith((".zip", ".json")) or policy.startswith("model:"))


def load_model(path: str) -> tuple[Any, Any | None, dict]:
    """Loads an SB3 model saved by ``training/train.py``: ``(model, obs_rms or None, env_config)``.
    The VecNormalize statistics and the env config are read from ``vecnormalize.pkl`` /
    ``<name>_vecnormalize.pkl`` and ``config.json`` beside the model, when present."""
    import pickle

    import torch
    from stable_baselines3 import PPO, SAC

    # One observation at a time through a small MLP gains nothing from torch's thread pool, and on a
    # busy machine (training beside it) the pool made evaluation 70x slower (10 s against 0.14 s for
    # one random encounter). This sets torch's process-wide thread count.
    torch.set_num_threads(1)

    if not os.path.exists(path):
        raise _core.io_error(path, "no such model file")
    folder = os.path.dirname(os.path.abspath(path))
    stem = os.path.splitext(os.path.basename(path))[0]
    saved: dict = {}
    p = os.path.join(folder, "config.json")
    if os.path.exists(p):
        with open(p, encoding="utf-8") as f:
            saved = json.load(f)
    algo: Any = {"ppo": PPO, "sac": SAC}[_algorithm(path, saved)]
    try:
        model = algo.load(path, device="cpu")
    except Exception as e:  # a corrupt or foreign file: say what it is, not where SB3 tripped
        raise _core.ParseError(f"could not parse {path}: not a {algo.__name__} model ({type(e).__name__}: {e})") from None
    obs_rms = None
    stats = (f"{stem}_vecnormalize.pkl", "vecnormalize.pkl")
    for cand in stats:
        p = os.path.join(folder, cand)
        if os.path.exists(p):
            with open(p, "rb") as f:
                vn = pickle.load(f)
            obs_rms = (vn.obs_rms, vn.clip_obs, vn.epsilon) if getattr(vn, "norm_obs", False) else None
            break
    else:
        _missing_statistics(path, folder, stats, saved)
    env_config: dict = saved.get("env_config", {})
    env_id = saved.get("env_id")
    _check_observation(path, model, env_config, env_id)
    return model, obs_rms, env_config


def _missing_statistics(path: str, folder: str, stats: tuple[str, ...], saved: dict) -> None:
    """No observation statistics beside the model: refused when its ``config.json`` says it was
    trained on normalised observations (it would act on raw ones, unseen in training), a warning
    when there is no ``config.json`` to say (a model trained without VecNormalize is fine)."""
    names = " or ".join(stats)
    if (saved.get("vecnormalize") or {}).get("norm_obs"):
        raise _core.invalid_value(
            "model", f"{path} without its observation statistics ({names} in {folder})",
            "the statistics file beside it: config.json says it was trained on normalised observations; copy "
            f"{stats[0]} from its training run's folder")
    if not saved:
        import warnings

        warnings.warn(f"{path}: no observation statistics ({names}) and no config.json beside it: the model acts on "
                      "raw observations. If it was trained under VecNormalize, put its statistics file beside it",
                      UserWarning, stacklevel=3)


def _algorithm(path: str, saved: dict) -> str:
    """The algorithm a saved model was trained with: ``algo`` of the ``config.json`` that
    ``training/train.py`` writes beside it, else the module of the policy class recorded in the
    model file's ``data`` (SAC's policies live in ``stable_baselines3.sac``; PPO's actor-critic in
    ``stable_baselines3.common``)."""
    algo = saved.get("algo")
    if algo is not None:
        if algo not in ("ppo", "sac"):
            raise _core.invalid_value("algo", f"{algo!r} (config.json beside {path})", "ppo or sac")
        return str(algo)
    import zipfile

    try:
        with zipfile.ZipFile(path) as z:
            data = json.loads(z.read("data"))
        module = str(data["policy_class"]["__module__"])
    except (OSError, KeyError, TypeError, ValueError, zipfile.BadZipFile) as e:
        raise _core.ParseError(f"could not parse {path}: not an SB3 model file ({type(e).__name__}: {e})") from None
    return "sac" if ".sac." in module else "ppo"


def _check_observation(path: str, model: Any, env_config: dict, env_id: str | None) -> None:
    """Refuses a model whose observation does not match what this version's env gives for its
    config (a model trained on an older env version: its layout differs)."""
    from ..env import ColregsEnv

    shape = getattr(model.observation_space, "shape", None)
    try:
        want = ColregsEnv(**env_config).observation_space.shape
    except Exception:  # a config this version refuses: evaluation reports it by name later
        return
    if shape is not None and want is not None and tuple(shape) != tuple(want):
        trained = f" on {env_id}" if env_id else ""
        raise _core.invalid_value(
            "model",
            f"{path} (trained{trained}: observations of {shape[0]} features)",
            f"a model trained on this version's observation ({want[0]} features for its config; "
            "the env ids' version history in colregs_gym.env says what changed): retrain with training/train.py",
        )
