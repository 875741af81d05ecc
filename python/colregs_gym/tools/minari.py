"""Minari datasets for offline RL: ``colregs-gym generate --format minari --dataset-id ID``.

Episodes are recorded through the Gymnasium env (``gymnasium.make("colregs_gym/Encounter-v2",
**config)``, whose spec the dataset keeps, so ``minari.load_dataset(ID).recover_environment()``
gives the same env): observations, actions, rewards, terminations, truncations, and as infos the
weighted reward terms (``infos["rewards"][term]``) and the ``collision`` and ``goal`` flags. Each
episode's metadata holds its reset ``seed`` and ``options``, which replay it, and its scenario name,
outcome and COLREGs report (JSON text; the report's shape differs between episodes, so it cannot be
a per-step info).

Episode ``i`` is ``env.reset(seed=SEED + i)`` for the random suite (the env's own random source,
with ``random_config`` over its defaults), ``reset(seed=i, options={"case": i mod 22 + 1})`` for
the Imazu suite and ``options={"case": i mod 5 + 1}`` for the thesis suite. A baseline by name acts
in the env's own action space at its decision rate (``actions="env"``, the default: ``Box(-1, 1,
(2,), float32)`` every 0.5 s for the default config), so a policy learned offline from the dataset
runs on ``colregs_gym/Encounter-v2`` unchanged; ``actions="setpoint"`` records instead its course
[rad] and speed [m/s] set-point at every simulation step (0.1 s), the episode it gives natively
(:data:`colregs_gym.policies.SCRIPTED_ACTIONS`). A saved SB3 model acts with the env config it was
trained with (its own action space); a callable ``obs -> action`` with ``env_config``.

Written shard by shard into a staging folder (``MINARI_DATASETS_PATH/.colregs-gym-partial/ID``);
the dataset appears under its id only when every episode is in it. ``resume=True`` continues from
the staging folder's complete shards.

Needs ``pip install "colregs-gym[minari]"`` (minari with h5py).
"""

from __future__ import annotations

import json
import os
import pickle
import shutil
import time
import warnings
from collections.abc import Mapping
from typing import Any, cast

import numpy as np

from .. import _core
from ..policies import resolve_policy
from ..rules import IMAZU_CASES
from ..scenarios import thesis_names
from .progress import Progress
from .shards import spans, write_failed

__all__ = ["generate", "partial_path", "ENV_ID"]

#: The env the episodes are recorded on (its spec, with the run's config, is in the dataset).
ENV_ID = "colregs_gym/Encounter-v2"



def _minari() -> Any:
    try:
        import minari
    except ImportError:
        raise _core.invalid_value("format", "'minari'", "an installed minari: pip install 'colregs-gym[minari]'") from None
    return minari


def _root() -> str:
    return os.environ.get("MINARI_DATASETS_PATH") or os.path.join(os.path.expanduser("~"), ".minari", "datasets")


def partial_path(dataset_id: str) -> str:
    """The staging folder of an unfinished run of ``dataset_id``."""
    return os.path.join(_root(), ".colregs-gym-partial", dataset_id)


def _env_kwargs(cfg: Mapping[str, Any], suite: str, random_config: Mapping[str, Any] | None) -> dict[str, Any]:
    kw = {k: v for k, v in cfg.items() if k not in ("source", "record_every")}
    if suite == "random":
        kw["source"] = {"type": "random", **(random_config or {})}
    else:
        kw["source"] = {"type": suite, **({"name": None} if suite == "thesis" else {"case": None})}
    return kw


def _reset_args(suite: str, seed: int, i: int) -> tuple[int, dict | None]:
    if suite == "random":
        return seed + i, None
    n_cases = IMAZU_CASES if suite == "imazu" else len(thesis_names())
    return i, {"case": i % n_cases + 1}


def _info_row(info: Mapping[str, Any]) -> dict[str, Any]:
    return {"rewards": {k: float(v) for k, v in info["rewards"].items()}, "collision": bool(info["collision"]),
            "goal": bool(info["goal"])}


def _stack_infos(rows: list[dict[str, Any]]) -> dict[str, Any]:
    return {
        "rewards": {k: np.array([r["rewards"][k] for r in rows], np.float64) for k in rows[0]["rewards"]},
        "collision": np.array([r["collision"] for r in rows], np.bool_),
        "goal": np.array([r["goal"] for r in rows], np.bool_),
    }


def _episodes(policy: Any, env_config: Mapping[str, Any] | None, actions: str, suite: str, seed: int,
              random_config: Mapping[str, Any] | None, start: int, stop: int) -> list[dict[str, Any]]:
    """Episodes ``start..stop`` recorded through the env, as plain dicts of arrays (a Ray task's result)."""
    import gymnasium as gym

    import colregs_gym  # noqa: F401  (registers the ids in a fresh worker)

    resolved = resolve_policy(policy, env_config, actions=actions)
    cfg, name = resolved.env_config, resolved.name
    env = gym.make(ENV_ID, **_env_kwargs(cfg, suite, random_config))
    out = []
    try:
        for i in range(start, stop):
            s, options = _reset_args(suite, seed, i)
            obs, info = env.reset(seed=s, options=options)
            act = resolved.start_episode()
            observations, taken, rewards, terms, truncs, infos = [obs], [], [], [], [], [_info_row(info)]
            while True:
                a = act(obs, env)
                obs, r, terminated, truncated, info = env.step(a)
                observations.append(obs)
                taken.append(np.asarray(a))
                rewards.append(float(r))
                terms.append(bool(terminated))
                truncs.append(bool(truncated))
                infos.append(_info_row(info))
                if terminated or truncated:
                    break
            report = info.get("colregs")
            core = cast(Any, env.unwrapped).core
            out.append({
                "id": i, "seed": s, "options": options,
                "observations": np.stack(observations), "actions": np.stack(taken),
                "rewards": rewards, "terminations": terms, "truncations": truncs, "infos": _stack_infos(infos),
                "metadata": {
                    "scenario_name": str(core.scenario()["name"]), "policy": name,
                    "outcome": "collision" if info["collision"] else "grounding" if info.get("grounding")
                    else "goal" if info["goal"] else "time_limit",
                    "colregs_overall": float(report["overall"]) if report else float("nan"),
                    "colregs_report": json.dumps(report) if report else "",
                },
            })
    finally:
        env.close()
    return out


def _write_atomic(path: str, data: bytes) -> None:
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(data)
    os.replace(tmp, path)


def generate(
    n: int,
    dataset_id: str | None,
    policy: Any = "vo:thesis",
    suite: str = "random",
    seed: int = 0,
    random_config: dict | None = None,
    own: list | None = None,
    progress: bool = True,
    resume: bool = False,
    backend: str = "local",
    address: str | None = None,
    shard_size: int = 256,
    env_config: Mapping[str, Any] | None = None,
    description: str | None = None,
    author: str = "colregs-gym",
    author_email: str = "n/a",
    actions: str = "env",
) -> dict[str, Any]:
    """Records ``n`` episodes of ``policy`` through the env into the Minari dataset ``dataset_id``
    (see the module's doc; :func:`colregs_gym.tools.datasets.generate` checks the common arguments and
    calls this with ``format="minari"``). Returns ``{"episodes", "seconds", "episodes_per_s",
    "path", "resumed", "dataset_id"}``. ``actions``: how a baseline acts, ``"env"`` (the env's own
    action space at its decision rate, default) or ``"setpoint"``."""
    minari = _minari()
    from minari.storage.datasets_root_dir import get_dataset_path

    if not dataset_id or not isinstance(dataset_id, str):
        raise _core.invalid_value("dataset_id", repr(dataset_id), "a Minari dataset id such as colregs/encounter-vo-v0")
    try:
        from minari.dataset.minari_dataset import parse_dataset_id

        parse_dataset_id(dataset_id)
    except ValueError as e:
        raise _core.invalid_value("dataset_id", repr(dataset_id), f"(namespace/)name-vN ({e})") from None
    if own is not None:
        raise _core.invalid_value("suite", "a folder of one's own scenarios", "random, imazu or thesis with --format "
                                  "minari (the env replays an episode from its seed and options)")
    final = str(get_dataset_path(dataset_id))
    if os.path.exists(final):
        raise _core.io_error(final, f"a Minari dataset {dataset_id} exists already (minari.delete_dataset to remove it)")
    resolved = resolve_policy(policy, env_config, actions=actions)
    cfg, name = resolved.env_config, resolved.name
    kwargs = _env_kwargs(cfg, suite, random_config)
    import gymnasium as gym

    env = gym.make(ENV_ID, **kwargs)  # checks the config now, before any episode runs
    spec = env.spec
    env.close()
    assert spec is not None
    staging = partial_path(dataset_id)
    run = {"n": n, "policy": name, "actions": actions, "suite": suite, "seed": seed, "shard_size": shard_size,
           "env": spec.to_json()}
    shards = os.path.join(staging, "shards")
    done = 0
    if resume and os.path.isdir(shards):
        with open(os.path.join(staging, "run.json"), encoding="utf-8") as f:
            before = json.load(f)
        for key, value in run.items():
            if before.get(key) != value:
                raise _core.invalid_value(f"{staging}: {key}", repr(before.get(key))[:200],
                                          f"{value!r}, as in the run being resumed"[:300])
        while os.path.exists(os.path.join(shards, f"shard-{done // shard_size:05d}.pkl")) and done < n:
            done = min(n, done + shard_size)
    else:
        shutil.rmtree(staging, ignore_errors=True)
        os.makedirs(shards)
        _write_atomic(os.path.join(staging, "run.json"), json.dumps(run).encode())
    resumed = done
    t0 = time.monotonic()
    bar = Progress(n, progress, done)
    task_args = [(policy, env_config, actions, suite, seed, random_config, a, b) for a, b in spans(done, n, shard_size)]
    try:
        if backend == "ray":
            from . import ray_backend

            results = ray_backend.ordered_map(_episodes, task_args, address=address)
        else:
            results = (_episodes(*t) for t in task_args)
        for args, eps in zip(task_args, results, strict=False):
            a, b = args[-2], args[-1]
            try:
                _write_atomic(os.path.join(shards, f"shard-{a // shard_size:05d}.pkl"), pickle.dumps(eps))
            except OSError as e:  # a shard is whole or absent (.tmp, then renamed)
                raise write_failed(dataset_id, staging, e) from None
            done = b
            bar.update(b - a)
    finally:
        bar.close()
    how = " (a baseline's set-points every simulation step)" if actions == "setpoint" and resolved.kind == "scripted" else ""
    try:
        _assemble(minari, dataset_id, staging, spec, n, shard_size, name, suite, seed,
                  description or f"colregs-gym: {n} episodes of {name} on the {suite} suite (seed {seed}), recorded "
                  f"through {ENV_ID}{how}", author, author_email)
    except OSError as e:  # the dataset is built in the staging folder and moved only when whole
        raise write_failed(dataset_id, staging, e) from None
    secs = time.monotonic() - t0
    ran = done - resumed
    return {"episodes": done, "seconds": secs, "episodes_per_s": ran / secs if secs > 0 else float("inf"),
            "path": final, "resumed": resumed, "dataset_id": dataset_id}


def _assemble(minari: Any, dataset_id: str, staging: str, spec: Any, n: int, shard_size: int, name: str, suite: str,
              seed: int, description: str, author: str, author_email: str) -> None:
    """The staged shards as one Minari dataset, built in the staging folder and then moved under its id."""
    from minari.data_collector.episode_buffer import EpisodeBuffer
    from minari.dataset.minari_dataset import parse_dataset_id
    from minari.namespace import create_namespace, list_local_namespaces

    root = os.path.join(staging, "root")
    shutil.rmtree(root, ignore_errors=True)
    real_root, before = _root(), os.environ.get("MINARI_DATASETS_PATH")
    os.environ["MINARI_DATASETS_PATH"] = root  # Minari places a new dataset by this variable
    try:
        with warnings.catch_warnings():
            # Minari warns when optional metadata is left out; every field is given but `code_permalink`.
            warnings.simplefilter("ignore", UserWarning)
            ds = minari.create_dataset_from_buffers(
                dataset_id, buffer=[], env=spec, eval_env=spec, algorithm_name=name, author=author,
                author_email=author_email, code_permalink="https://pypi.org/project/colregs-gym/",
                description=description, requirements=[f"colregs-gym=={_core.__version__}"],
            )
        metas: list[dict[str, Any]] = []
        for k in range((n + shard_size - 1) // shard_size):
            with open(os.path.join(staging, "shards", f"shard-{k:05d}.pkl"), "rb") as f:
                eps = pickle.load(f)
            ds.storage.update_episodes([
                EpisodeBuffer(id=e["id"], seed=e["seed"], options=e["options"], observations=e["observations"],
                              actions=e["actions"], rewards=e["rewards"], terminations=e["terminations"],
                              truncations=e["truncations"], infos=e["infos"])
                for e in eps
            ])
            metas.extend(e["metadata"] for e in eps)
        ds.storage.update_episode_metadata(metas, range(len(metas)))
    finally:
        if before is None:
            del os.environ["MINARI_DATASETS_PATH"]
        else:
            os.environ["MINARI_DATASETS_PATH"] = before
    namespace = parse_dataset_id(dataset_id)[0]
    if namespace is not None and namespace not in list_local_namespaces():
        create_namespace(namespace)
    target = os.path.join(real_root, dataset_id)
    os.makedirs(os.path.dirname(target), exist_ok=True)
    os.replace(os.path.join(root, dataset_id), target)
    shutil.rmtree(staging)
    top = os.path.join(real_root, ".colregs-gym-partial")
    parent = os.path.dirname(staging)
    while os.path.commonpath([parent, top]) == top:  # the namespace folders left empty
        try:
            os.rmdir(parent)
        except OSError:
            break
        parent = os.path.dirname(parent)
