"""Saved agents as policies: a saved model with its observation statistics and env config
(:class:`ModelPolicy`), and an ensemble of them (:class:`EnsemblePolicy`, :func:`write_ensemble`).

Two formats load (docs/security.md):

* the safe format (``NAME.json`` + ``NAME.safetensors``, :mod:`colregs_gym.agents.model_format`),
  which cannot run code: it loads from anyone;
* an SB3 ``.zip`` with its pickled VecNormalize statistics (``NAME_vecnormalize.pkl``), only with
  ``trusted=True``: unpickling runs whatever code the file's author put in it. Refused otherwise,
  by file and why (:class:`UntrustedModelError`). :func:`convert_model` turns one you trust into
  the safe format.

Loading needs the ``train`` extra (torch, safetensors; stable-baselines3 for an SB3 zip); they are
imported when a model is loaded, not before."""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import _core
from .model_format import is_safe_model, read_safe_model, write_safe_model

__all__ = ["ModelPolicy", "EnsemblePolicy", "ObsStats", "UntrustedModelError", "write_ensemble", "is_model_path",
           "load_model", "convert_model", "save_model"]


class UntrustedModelError(_core.ColregsError):
    """A file that loading would run code from (a pickle, an SB3 zip), refused because the caller did
    not say it trusts it (``trusted=True``, the CLI's ``--trust-model``)."""


def _untrusted(path: str, what: str) -> UntrustedModelError:
    return UntrustedModelError(
        f"refused to load {path}: {what}, and unpickling runs any code its author put in it. Load it only if "
        "you trust where it came from: pass trusted=True (the CLI: --trust-model), or convert it once to the "
        "safe format, which cannot run code: colregs-gym convert-model MODEL.zip --out DIR --trust-model "
        "(docs/security.md)")


@dataclass(frozen=True)
class ObsStats:
    """The observation statistics a model was trained with (SB3's VecNormalize):
    ``clip((obs − mean) / √(var + epsilon), −clip, clip)``, in float64, handed on as float32."""

    mean: np.ndarray
    var: np.ndarray
    clip: float
    epsilon: float

    def normalize(self, obs: np.ndarray) -> np.ndarray:
        return np.clip((obs - self.mean) / np.sqrt(self.var + self.epsilon), -self.clip, self.clip).astype(np.float32)

    def to_json(self) -> dict[str, Any]:
        return {"mean": [float(v) for v in self.mean], "var": [float(v) for v in self.var],
                "clip": float(self.clip), "epsilon": float(self.epsilon)}

    @classmethod
    def of(cls, vec_normalize: Any) -> ObsStats | None:
        """The statistics of an SB3 VecNormalize, or None when it does not normalise observations."""
        if not getattr(vec_normalize, "norm_obs", False):
            return None
        rms = vec_normalize.obs_rms
        return cls(np.asarray(rms.mean, dtype=np.float64), np.asarray(rms.var, dtype=np.float64),
                   float(vec_normalize.clip_obs), float(vec_normalize.epsilon))

    @classmethod
    def from_json(cls, doc: Mapping[str, Any]) -> ObsStats:
        return cls(np.asarray(doc["mean"], dtype=np.float64), np.asarray(doc["var"], dtype=np.float64),
                   float(doc["clip"]), float(doc["epsilon"]))


class ModelPolicy:
    """A saved model as a policy ``obs -> action``, with the observation statistics and the env config
    it was trained with. ``model`` is anything with SB3's ``predict(obs, deterministic)``: a
    :class:`~colregs_gym.agents.model_format.SafeModel`, or a loaded SB3 model."""

    def __init__(self, model: Any, obs_stats: ObsStats | None = None, env_config: Mapping[str, Any] | None = None,
                 name: str = "model", deterministic: bool = True):
        self.model = model
        self.obs_stats = obs_stats
        self.env_config = dict(env_config or {})
        self.name = name
        self.deterministic = deterministic

    @classmethod
    def load(cls, path: str | os.PathLike, deterministic: bool = True, trusted: bool = False) -> ModelPolicy:
        """A saved model: ``NAME.json`` of the safe format, an ensemble manifest (``.json``, see
        :class:`EnsemblePolicy`), or, with ``trusted=True`` only, an SB3 ``.zip``."""
        path = os.fspath(path)
        name = f"model:{os.path.splitext(os.path.basename(path))[0]}"
        if path.endswith(".json"):
            doc = _read_json(path)
            if not is_safe_model(doc):
                return EnsemblePolicy.load(path, deterministic, trusted, doc=doc)
            model, meta = read_safe_model(path)
            stats = ObsStats.from_json(meta["normalization"]) if meta["normalization"] is not None else None
            _check_observation(path, model.observation_size, meta.get("env_config", {}), meta.get("env_id"))
            return cls(model, stats, meta.get("env_config", {}), name, deterministic)
        model, stats, env_config = load_model(path, trusted=trusted)
        return cls(model, stats, env_config, name, deterministic)

    def __call__(self, obs: np.ndarray) -> Any:
        if self.obs_stats is not None:
            obs = self.obs_stats.normalize(obs)
        a, _ = self.model.predict(obs, deterministic=self.deterministic)
        return a


def _read_json(path: str) -> Any:
    if not os.path.exists(path):
        raise _core.io_error(path, "no such model file or ensemble manifest")
    with open(path, encoding="utf-8") as f:
        try:
            return json.load(f)
        except (json.JSONDecodeError, UnicodeDecodeError) as e:
            raise _core.ParseError(f"could not parse {path}: {e}") from None


class EnsemblePolicy(ModelPolicy):
    """Several saved models acting as one: the mean of their actions, each model with its own
    observation statistics. Behaviour-cloned policies trained from different seeds err in different
    states, and their mean errs less (docs/results.md, "An ensemble of clones").

    Saved as a manifest ``ENSEMBLE.json``: ``{"members": ["PATH.json", ...]}``, each path relative to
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
    def load(cls, path: str | os.PathLike, deterministic: bool = True, trusted: bool = False,
             doc: Any = None) -> EnsemblePolicy:
        """The manifest at ``path`` (``doc``: its parsed JSON, when the caller has read it); members that
        are SB3 zips load only with ``trusted=True``."""
        path = os.fspath(path)
        manifest = _read_json(path) if doc is None else doc
        members = manifest.get("members") if isinstance(manifest, dict) else None
        if not isinstance(members, list) or not members or not all(isinstance(m, str) for m in members):
            raise _core.invalid_value("members", f"{members!r} in {path}",
                                      "a non-empty list of model paths (NAME.json), or a model of the safe format")
        folder = os.path.dirname(os.path.abspath(path))
        loaded = [ModelPolicy.load(os.path.join(folder, m), deterministic, trusted) for m in members]
        name = f"model:{os.path.splitext(os.path.basename(path))[0]}"
        return cls(loaded, name, deterministic)

    def __call__(self, obs: np.ndarray) -> Any:
        return np.mean([m(obs) for m in self.members], axis=0)


def write_ensemble(path: str | os.PathLike, members: Sequence[str | os.PathLike]) -> str:
    """Writes the manifest of an :class:`EnsemblePolicy` at ``path`` (``.json``), the member paths
    stored relative to its folder, after loading them (a bad member is refused and nothing is
    written). Members are models of the safe format (an SB3 zip is refused: convert it first, with
    :func:`convert_model`), so the ensemble loads from anyone. Returns the path."""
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
    """Whether ``policy`` names a saved model: a path object, ``NAME.json`` (a model of the safe format
    or an ensemble manifest), an SB3 ``MODEL.zip``, or ``model:PATH``."""
    if isinstance(policy, os.PathLike):
        return True
    return isinstance(policy, str) and (policy.endswith((".zip", ".json")) or policy.startswith("model:"))


def _statistics_file(path: str) -> str | None:
    """The VecNormalize statistics beside an SB3 model: ``<name>_vecnormalize.pkl`` or
    ``vecnormalize.pkl``, or None."""
    folder = os.path.dirname(os.path.abspath(path))
    stem = os.path.splitext(os.path.basename(path))[0]
    for cand in (f"{stem}_vecnormalize.pkl", "vecnormalize.pkl"):
        if os.path.exists(os.path.join(folder, cand)):
            return os.path.join(folder, cand)
    return None


def load_model(path: str, trusted: bool = False) -> tuple[Any, ObsStats | None, dict]:
    """Loads an SB3 model saved by ``training/train.py``: ``(model, statistics or None, env_config)``,
    only with ``trusted=True`` (an SB3 zip and its statistics are pickles: loading them runs any code
    in them; refused otherwise by :class:`UntrustedModelError`). The VecNormalize statistics and the env
    config are read from ``<name>_vecnormalize.pkl`` / ``vecnormalize.pkl`` and ``config.json`` beside
    the model. A model without its statistics is refused, unless its ``config.json`` says it was
    trained on raw observations (``vecnormalize.norm_obs = false``): run un-normalised, it would act
    on observations it never saw."""
    if not os.path.exists(path):
        raise _core.io_error(path, "no such model file")
    if not trusted:
        raise _untrusted(path, "an SB3 model zip: its data holds cloudpickled objects and its weights torch pickles")
    stats_path = _statistics_file(path)
    folder = os.path.dirname(os.path.abspath(path))
    saved: dict = {}
    p = os.path.join(folder, "config.json")
    if os.path.exists(p):
        with open(p, encoding="utf-8") as f:
            saved = json.load(f)
    norm_obs = (saved.get("vecnormalize") or {}).get("norm_obs", True)
    if stats_path is None and norm_obs:
        stem = os.path.splitext(os.path.basename(path))[0]
        why = ("its config.json says vecnormalize.norm_obs = true" if "vecnormalize" in saved
               else "no config.json beside it says it was trained on raw observations")
        raise _core.invalid_value(
            "observation statistics", f"missing for {path} (no {stem}_vecnormalize.pkl or vecnormalize.pkl beside it; {why})",
            "the VecNormalize statistics the model was trained with, beside it: un-normalised it would act on "
            "observations it never saw (a model trained on raw observations: vecnormalize.norm_obs = false in its config.json)")

    import pickle

    from stable_baselines3 import PPO, SAC

    from .model_format import single_thread_torch

    single_thread_torch()
    algo: Any = {"ppo": PPO, "sac": SAC}[_algorithm(path, saved)]
    try:
        model = algo.load(path, device="cpu")
    except Exception as e:  # a corrupt or foreign file: say what it is, not where SB3 tripped
        raise _core.ParseError(f"could not parse {path}: not a {algo.__name__} model ({type(e).__name__}: {e})") from None
    stats = None
    if stats_path is not None:
        with open(stats_path, "rb") as f:
            stats = ObsStats.of(pickle.load(f))  # trusted: the caller said so
    env_config: dict = saved.get("env_config", {})
    shape = getattr(model.observation_space, "shape", None)
    if shape is not None:
        _check_observation(path, int(np.prod(shape)), env_config, saved.get("env_id"))
    return model, stats, env_config


def convert_model(path: str | os.PathLike, out: str | os.PathLike, trusted: bool = False) -> str:
    """Converts an SB3 model saved by ``training/train.py`` (``MODEL.zip``, its statistics and
    ``config.json`` beside it) to the safe format (:mod:`colregs_gym.agents.model_format`): writes
    ``NAME.json`` and ``NAME.safetensors`` at ``out`` (a ``.json`` path, or a folder, where the zip's
    stem is used). Loading the zip runs its pickles, so this needs ``trusted=True``: run it once, as
    the user who trusts the file, and share the result. Returns the JSON file's path."""
    path = os.fspath(path)
    model, stats, env_config = load_model(path, trusted=trusted)
    folder = os.path.dirname(os.path.abspath(path))
    saved: dict = {}
    if os.path.exists(os.path.join(folder, "config.json")):
        with open(os.path.join(folder, "config.json"), encoding="utf-8") as f:
            saved = json.load(f)
    out = os.fspath(out)
    if not out.endswith(".json"):
        out = os.path.join(out, os.path.splitext(os.path.basename(path))[0] + ".json")
    return save_model(out, model, stats, {**saved, "env_config": env_config}, source=path)


def save_model(path: str | os.PathLike, model: Any, stats: ObsStats | None, config: Mapping[str, Any],
               source: str | None = None) -> str:
    """Saves an SB3 PPO or SAC model (in memory) in the safe format at ``path`` (``NAME.json``, with
    ``NAME.safetensors`` beside it): its actor, ``stats`` (the observation statistics, None for raw
    observations) and ``config``, the training config with its ``env_config`` and ``env_id``
    (``training/train.py``'s ``config.json``). ``source``: the file it came from, recorded. Returns the
    JSON file's path."""
    where = source or os.fspath(path)
    meta, tensors = _actor(where, model)
    meta.update({
        "observation_size": int(np.prod(model.observation_space.shape)),
        "action": {"low": [float(v) for v in model.action_space.low], "high": [float(v) for v in model.action_space.high]},
        "normalization": stats.to_json() if stats is not None else None,
        "env_id": config.get("env_id"),
        "env_config": dict(config.get("env_config") or {}),
        "training_config": {k: v for k, v in config.items() if k != "env_config"},
    })
    if source is not None:
        meta["converted_from"] = os.path.basename(source)
    return write_safe_model(path, meta, tensors)


def _actor(path: str, model: Any) -> tuple[dict[str, Any], dict[str, Any]]:
    """The actor of an SB3 PPO or SAC model as the safe format's layers and tensors (an MLP on the
    flattened observation; anything else is refused by name)."""
    import torch
    from gymnasium import spaces
    from stable_baselines3 import PPO, SAC
    from stable_baselines3.common.torch_layers import FlattenExtractor

    def layers(prefix: str, seq: Any) -> list[dict[str, Any]]:
        out: list[dict[str, Any]] = []
        for i, m in enumerate(seq):
            if isinstance(m, torch.nn.Linear):
                out.append({"type": "linear", "weight": f"{prefix}.{i}.weight", "bias": f"{prefix}.{i}.bias"})
            elif isinstance(m, (torch.nn.Tanh, torch.nn.ReLU)):
                out.append({"type": "tanh" if isinstance(m, torch.nn.Tanh) else "relu"})
            else:
                raise _core.invalid_value(f"{prefix}[{i}]", f"{type(m).__name__} in {path}", "Linear, Tanh or ReLU layers")
        return out

    if not isinstance(model.action_space, spaces.Box):
        raise _core.invalid_value("action space", f"{model.action_space} in {path}", "a Box")
    pol: Any
    trunk: Any
    if isinstance(model, PPO):
        pol, prefix, algo = model.policy, "", "ppo"
        head, log_std = "action_net", "log_std"
        trunk_name, trunk = "mlp_extractor.policy_net", pol.mlp_extractor.policy_net
        extractor = pol.pi_features_extractor if not pol.share_features_extractor else pol.features_extractor
    elif isinstance(model, SAC):
        pol, prefix, algo = model.actor, "actor.", "sac"
        head, log_std = "mu", None
        trunk_name, trunk = "latent_pi", pol.latent_pi
        extractor = pol.features_extractor
    else:
        raise _core.invalid_value("algorithm", f"{type(model).__name__} in {path}", "PPO or SAC")
    if not isinstance(extractor, FlattenExtractor):
        raise _core.invalid_value("features extractor", f"{type(extractor).__name__} in {path}", "FlattenExtractor (an MLP policy)")
    if getattr(pol, "use_sde", False):
        raise _core.invalid_value("use_sde", f"True in {path}", "False (gSDE's exploration is not in the safe format)")
    state = {(prefix + k): v for k, v in pol.state_dict().items()}
    net = layers(prefix + trunk_name, trunk) + [
        {"type": "linear", "weight": f"{prefix}{head}.weight", "bias": f"{prefix}{head}.bias"}]
    meta: dict[str, Any] = {"algo": algo, "network": net, "squash": algo == "sac"}
    if algo == "ppo":
        meta["log_std"] = log_std
    else:
        meta["log_std_head"] = {"type": "linear", "weight": "actor.log_std.weight", "bias": "actor.log_std.bias"}
    names = {n for layer in net for n in (layer.get("weight"), layer.get("bias")) if n}
    names |= {meta["log_std"]} if algo == "ppo" else {"actor.log_std.weight", "actor.log_std.bias"}
    return meta, {n: state[n].detach().to(torch.float32).clone() for n in sorted(names)}


def _algorithm(path: str, saved: dict) -> str:
    """The algorithm a saved model was trained with: ``algo`` of the ``config.json`` that
    ``training/train.py`` writes beside it, else the module of the policy class recorded in the
    model file's ``data`` (plain JSON, read without unpickling; SAC's policies live in
    ``stable_baselines3.sac``; PPO's actor-critic in ``stable_baselines3.common``)."""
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


def _check_observation(path: str, features: int, env_config: dict, env_id: str | None) -> None:
    """Refuses a model whose observation does not match what this version's env gives for its
    config (a model trained on an older env version: its layout differs)."""
    from ..env import ColregsEnv

    try:
        want = ColregsEnv(**env_config).observation_space.shape
    except Exception:  # a config this version refuses: evaluation reports it by name later
        return
    if want is not None and features != int(np.prod(want)):
        trained = f" on {env_id}" if env_id else ""
        raise _core.invalid_value(
            "model",
            f"{path} (trained{trained}: observations of {features} features)",
            f"a model trained on this version's observation ({want[0]} features for its config; "
            "the env ids' version history in colregs_gym.env says what changed): retrain with training/train.py",
        )
