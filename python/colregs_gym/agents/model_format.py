"""The safe model format: a saved policy that loading cannot turn into code.

A model is two files with one stem, ``NAME.json`` and ``NAME.safetensors``:

* ``NAME.safetensors`` holds the actor's weights and nothing else (safetensors: a JSON header of
  names, dtypes and shapes, then raw little-endian numbers; reading it parses that header and copies
  bytes, it never unpickles or evaluates anything);
* ``NAME.json`` holds everything else as plain data: ``format`` (``"colregs-gym-model"``) and
  ``version`` (1); ``algo`` (``ppo`` or ``sac``, the algorithm it was trained with); ``network``, the
  actor as a list of layers from the observation to the action mean (``{"type": "linear", "weight":
  NAME, "bias": NAME}``, ``{"type": "tanh"}``, ``{"type": "relu"}``; tensor names index the
  safetensors file), with ``log_std`` (PPO: the name of its state-independent log standard deviation)
  or ``log_std_head`` (SAC: a linear layer on the last hidden layer, clamped to [-20, 2]) and
  ``squash`` (SAC: tanh, then scaled to the action bounds; PPO: clipped to them);
  ``observation_size``; ``action``: ``low`` and ``high``; ``normalization``: the observation
  statistics (``mean``, ``var``, ``clip``, ``epsilon``: ``clip((obs - mean) / sqrt(var + epsilon))``)
  or null for a model trained on raw observations; ``env_id`` and ``env_config``, the task it was
  trained on; ``training_config``, the training script's config (a record; nothing reads it).

Inference runs the same torch operations in the same order as stable-baselines3's ``predict``
(``F.linear``, ``torch.tanh``, the Gaussian's mean or sample, the clip or tanh-and-scale), so a model
converted from SB3 (:func:`colregs_gym.agents.models.convert_model`) gives the same actions bit for
bit. It needs torch and safetensors (the ``train`` extra), not stable-baselines3.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .. import _core

__all__ = ["FORMAT", "VERSION", "SafeModel", "is_safe_model", "read_safe_model", "write_safe_model", "safe_paths",
           "single_thread_torch"]

#: The ``format`` field of a model's JSON file.
FORMAT = "colregs-gym-model"
#: The version of the format this module reads and writes.
VERSION = 1
#: The layer types of ``network``.
LAYER_TYPES = ("linear", "tanh", "relu")
#: SAC's clamp of its state-dependent log standard deviation (stable_baselines3.sac.policies).
LOG_STD_MIN, LOG_STD_MAX = -20.0, 2.0


def single_thread_torch() -> None:
    """One torch thread for inference. One observation at a time through a small MLP gains nothing from
    torch's thread pool, and on a busy machine (training beside it) the pool made evaluation 70x slower
    (10 s against 0.14 s for one random encounter). This sets torch's process-wide thread count."""
    import torch

    torch.set_num_threads(1)


def safe_paths(path: str | os.PathLike) -> tuple[str, str]:
    """``(NAME.json, NAME.safetensors)`` for ``NAME.json`` (or ``NAME``)."""
    p = os.fspath(path)
    stem = p[: -len(".json")] if p.endswith(".json") else p
    return stem + ".json", stem + ".safetensors"


def is_safe_model(doc: Any) -> bool:
    """Whether a parsed JSON document is a model of this format (an ensemble manifest is not)."""
    return isinstance(doc, dict) and doc.get("format") == FORMAT


class SafeModel:
    """A policy of the safe format: ``predict(obs, deterministic) -> (action, None)`` as SB3's, on the
    normalised observation (the caller normalises, as with an SB3 model and its VecNormalize)."""

    def __init__(self, meta: Mapping[str, Any], tensors: Mapping[str, Any], path: str = "model"):
        import torch

        self.meta = dict(meta)
        self.path = path
        self.algo = str(meta["algo"])
        self.layers = [(layer["type"], tensors.get(layer.get("weight", "")), tensors.get(layer.get("bias", "")))
                       for layer in meta["network"]]
        self.log_std = tensors.get(meta.get("log_std") or "")
        head = meta.get("log_std_head")
        self.log_std_head = (tensors[head["weight"]], tensors[head["bias"]]) if head else None
        self.squash = bool(meta.get("squash", False))
        self.low = np.asarray(meta["action"]["low"], dtype=np.float32)
        self.high = np.asarray(meta["action"]["high"], dtype=np.float32)
        self.observation_size = int(meta["observation_size"])
        self._torch = torch

    def _forward(self, x: Any) -> tuple[Any, Any]:
        """The action mean and the last hidden layer (SAC's log-std head reads it)."""
        F = self._torch.nn.functional
        hidden = x
        for i, (kind, w, b) in enumerate(self.layers):
            if kind == "linear":
                x = F.linear(x, w, b)
            elif kind == "tanh":
                x = self._torch.tanh(x)
            else:
                x = self._torch.relu(x)
            if i == len(self.layers) - 2:
                hidden = x
        return x, hidden

    def predict(self, observation: np.ndarray, deterministic: bool = True) -> tuple[np.ndarray, None]:
        torch = self._torch
        obs = np.asarray(observation, dtype=np.float32)
        single = obs.ndim == 1
        with torch.no_grad():
            x = torch.as_tensor(obs.reshape(-1, self.observation_size)).float()
            mean, hidden = self._forward(x)
            if self.squash:  # SAC: a squashed Gaussian
                if deterministic:
                    a = torch.tanh(mean)
                else:
                    assert self.log_std_head is not None
                    log_std = torch.clamp(torch.nn.functional.linear(hidden, *self.log_std_head), LOG_STD_MIN, LOG_STD_MAX)
                    a = torch.tanh(torch.distributions.Normal(mean, log_std.exp()).rsample())
            elif deterministic or self.log_std is None:
                a = mean
            else:  # PPO: a diagonal Gaussian with a state-independent std
                a = torch.distributions.Normal(mean, torch.ones_like(mean) * self.log_std.exp()).sample()
        out = a.cpu().numpy().reshape((-1, *self.low.shape))
        if self.squash:
            out = self.low + (0.5 * (out + 1.0) * (self.high - self.low))
        else:
            out = np.clip(out, self.low, self.high)
        return (out.squeeze(axis=0) if single else out), None


def _bad(path: str, field: str, value: Any, allowed: str) -> Exception:
    return _core.invalid_value(field, f"{value!r} in {path}", allowed)


def _floats(path: str, field: str, value: Any, n: int | None = None) -> list[float]:
    if (not isinstance(value, list) or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
            or (n is not None and len(value) != n)):
        want = f"a list of {n} numbers" if n is not None else "a list of numbers"
        raise _bad(path, field, value if not isinstance(value, list) or len(value) < 8 else f"a list of {len(value)}", want)
    return [float(v) for v in value]


def _validate(path: str, meta: Any, tensors: Mapping[str, Any]) -> None:
    """Every field of a model's JSON checked against the format and its tensors, before anything runs:
    a bad file is refused by the field that is wrong, never half-loaded."""
    if not is_safe_model(meta):
        raise _bad(path, "format", meta.get("format") if isinstance(meta, dict) else meta, f'"{FORMAT}"')
    if meta.get("version") != VERSION:
        raise _bad(path, "version", meta.get("version"), f"{VERSION} (this version of colregs-gym reads format {VERSION})")
    if meta.get("algo") not in ("ppo", "sac"):
        raise _bad(path, "algo", meta.get("algo"), "ppo or sac")
    n_obs = meta.get("observation_size")
    if not isinstance(n_obs, int) or isinstance(n_obs, bool) or n_obs < 1:
        raise _bad(path, "observation_size", n_obs, "an integer >= 1")
    act = meta.get("action")
    if not isinstance(act, dict):
        raise _bad(path, "action", act, 'an object {"low": [...], "high": [...]}')
    low = _floats(path, "action.low", act.get("low"))
    high = _floats(path, "action.high", act.get("high"), len(low))
    if not low or not all(math.isfinite(lo) and math.isfinite(hi) and lo < hi for lo, hi in zip(low, high, strict=True)):
        raise _bad(path, "action", act, "finite bounds with low < high for every action")
    layers = meta.get("network")
    if not isinstance(layers, list) or not layers:
        raise _bad(path, "network", layers, "a non-empty list of layers")
    width = n_obs
    for i, layer in enumerate(layers):
        field = f"network[{i}]"
        kind = layer.get("type") if isinstance(layer, dict) else None
        if kind not in LAYER_TYPES:
            raise _bad(path, f"{field}.type", kind, ", ".join(LAYER_TYPES))
        if kind == "linear":
            width = _linear(path, field, layer, tensors, width)
    if layers[-1].get("type") != "linear" or width != len(low):
        raise _bad(path, "network", f"ending in {layers[-1].get('type')} of width {width}",
                   f"a last linear layer giving the {len(low)} action means")
    if meta.get("squash") not in (None, True, False):
        raise _bad(path, "squash", meta.get("squash"), "true or false")
    if meta.get("log_std") is not None:
        t = tensors.get(meta["log_std"]) if isinstance(meta["log_std"], str) else None
        if t is None or tuple(t.shape) != (len(low),):
            raise _bad(path, "log_std", meta["log_std"], f"the name of a tensor of shape ({len(low)},) in the safetensors file")
    if meta.get("log_std_head") is not None:
        hidden = _hidden_width(layers, tensors, n_obs)
        _linear(path, "log_std_head", meta["log_std_head"], tensors, hidden, len(low))
    norm = meta.get("normalization", "missing")
    if norm == "missing":
        raise _bad(path, "normalization", "missing", "the observation statistics, or null for a model trained on raw observations")
    if norm is not None:
        if not isinstance(norm, dict):
            raise _bad(path, "normalization", norm, 'an object {"mean", "var", "clip", "epsilon"} or null')
        mean = _floats(path, "normalization.mean", norm.get("mean"), n_obs)
        if not all(math.isfinite(v) for v in mean):
            raise _bad(path, "normalization.mean", "a non-finite mean", "finite means")
        var = _floats(path, "normalization.var", norm.get("var"), n_obs)
        if not all(math.isfinite(v) and v >= 0.0 for v in var):
            raise _bad(path, "normalization.var", "a negative or non-finite variance", "variances >= 0")
        for k in ("clip", "epsilon"):
            v = norm.get(k)
            if not isinstance(v, (int, float)) or isinstance(v, bool) or not (math.isfinite(v) and v > 0):
                raise _bad(path, f"normalization.{k}", v, "a finite number > 0")
    if not isinstance(meta.get("env_config", {}), dict):
        raise _bad(path, "env_config", meta.get("env_config"), "an object (the env config the model was trained with)")


def _linear(path: str, field: str, layer: Any, tensors: Mapping[str, Any], n_in: int, n_out: int | None = None) -> int:
    if not isinstance(layer, dict):
        raise _bad(path, field, layer, 'a linear layer {"weight": NAME, "bias": NAME}')
    w, b = tensors.get(str(layer.get("weight"))), tensors.get(str(layer.get("bias")))
    if w is None or b is None:
        raise _bad(path, field, layer, "weight and bias naming tensors of the safetensors file")
    if w.ndim != 2 or w.shape[1] != n_in or tuple(b.shape) != (w.shape[0],) or (n_out is not None and w.shape[0] != n_out):
        raise _bad(path, field, f"weight {tuple(w.shape)}, bias {tuple(b.shape)}",
                   f"weight (out, {n_in}) and bias (out,)" + (f" with out = {n_out}" if n_out is not None else ""))
    return int(w.shape[0])


def _hidden_width(layers: Sequence[Mapping[str, Any]], tensors: Mapping[str, Any], n_obs: int) -> int:
    """The width of the layer before the last (the input of the action head)."""
    width = n_obs
    for layer in layers[:-1]:
        if layer.get("type") == "linear":
            width = int(tensors[layer["weight"]].shape[0])
    return width


def read_safe_model(path: str | os.PathLike) -> tuple[SafeModel, dict[str, Any]]:
    """Reads ``NAME.json`` and ``NAME.safetensors``: ``(SafeModel, the JSON document)``. Nothing in
    either file can run code; every field is checked (a bad one is refused by name)."""
    import torch
    from safetensors import SafetensorError
    from safetensors.torch import load_file

    single_thread_torch()
    meta_path, weights_path = safe_paths(path)
    try:
        with open(meta_path, encoding="utf-8") as f:
            meta = json.load(f)
    except FileNotFoundError:
        raise _core.io_error(meta_path, "no such model file") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise _core.ParseError(f"could not parse {meta_path}: {e}") from None
    if not os.path.exists(weights_path):
        raise _core.io_error(weights_path, f"no such file: the weights of {meta_path}")
    try:
        tensors = load_file(weights_path, device="cpu")
    except (SafetensorError, OSError, ValueError) as e:
        raise _core.ParseError(f"could not parse {weights_path}: not a safetensors file ({e})") from None
    for name, t in tensors.items():
        if t.dtype != torch.float32:
            raise _bad(weights_path, f"tensor {name}", str(t.dtype), "float32")
        if not bool(torch.isfinite(t).all()):
            raise _bad(weights_path, f"tensor {name}", "non-finite values", "finite weights")
    _validate(meta_path, meta, tensors)
    return SafeModel(meta, tensors, meta_path), meta


def write_safe_model(path: str | os.PathLike, meta: Mapping[str, Any], tensors: Mapping[str, Any]) -> str:
    """Writes ``NAME.json`` and ``NAME.safetensors`` (``meta`` without ``format`` and ``version``,
    which this adds; float32 torch tensors), after checking them as :func:`read_safe_model` does.
    Returns the JSON file's path."""
    from safetensors.torch import save_file

    meta_path, weights_path = safe_paths(path)
    doc = {"format": FORMAT, "version": VERSION, **meta}
    tensors = {k: v.detach().to("cpu").contiguous() for k, v in tensors.items()}
    _validate(meta_path, doc, tensors)
    os.makedirs(os.path.dirname(os.path.abspath(meta_path)), exist_ok=True)
    save_file(tensors, weights_path)
    with open(meta_path, "w", encoding="utf-8") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    return meta_path
