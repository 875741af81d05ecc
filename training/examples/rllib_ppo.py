"""PPO with RLlib's new API stack on colregs_gym/Encounter-v2 (the native vector env on each env runner).

    pip install "colregs-gym[rllib]"
    python training/examples/rllib_ppo.py --config training/configs/rllib_ppo.toml --iterations 200
    python training/examples/rllib_ppo.py --iterations 2 --set env_runners.num_env_runners=0 \
        --set training.train_batch_size_per_learner=256 --set training.minibatch_size=64   # a smoke run

Starts a local Ray instance (or connects to ``--address``), prints one line per iteration (the mean
episode return and length over the recent episodes, env steps so far) and saves a checkpoint at the end
(``--out``).
"""

from __future__ import annotations

import argparse
import ast
import json
import os
import sys
import time

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib  # type: ignore[no-redef]

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_CONFIG = os.path.join(HERE, "..", "configs", "rllib_ppo.toml")


def _set(settings: dict, assignment: str) -> None:
    """``a.b=value`` into ``settings["a"]["b"]``; the value a Python literal, else a string."""
    key, _, text = assignment.partition("=")
    try:
        value = ast.literal_eval(text)
    except (ValueError, SyntaxError):
        value = text
    *path, last = key.split(".")
    d = settings
    for p in path:
        d = d.setdefault(p, {})
    d[last] = value


def _metric(result: dict, *path: str) -> float:
    d = result
    for p in path:
        if not isinstance(d, dict) or p not in d:
            return float("nan")
        d = d[p]
    return float(d)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--config", default=DEFAULT_CONFIG, help="a TOML file (default training/configs/rllib_ppo.toml)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override one setting")
    p.add_argument("--iterations", type=int, default=200)
    p.add_argument("--address", help="an existing Ray cluster (auto or HOST:PORT); default: a local Ray")
    p.add_argument("--num-cpus", type=int, help="CPUs of the local Ray instance (default: every core)")
    p.add_argument("--out", default="runs/rllib-ppo", help="checkpoint folder")
    args = p.parse_args(argv)
    with open(args.config, "rb") as f:
        settings = tomllib.load(f)
    for a in args.set:
        _set(settings, a)

    import ray

    from colregs_gym.adapters import rllib

    ray.init(address=args.address, num_cpus=args.num_cpus, include_dashboard=False, logging_level="ERROR")
    try:
        algo = rllib.ppo_config(settings).build_algo()
        t0 = time.monotonic()
        for it in range(1, args.iterations + 1):
            r = algo.train()
            ret = _metric(r, "env_runners", "episode_return_mean")
            length = _metric(r, "env_runners", "episode_len_mean")
            steps = _metric(r, "num_env_steps_sampled_lifetime")
            print(f"iteration {it}: return {ret:.3f}, length {length:.0f}, {steps:.0f} env steps, "
                  f"{time.monotonic() - t0:.0f} s", flush=True)
        path = algo.save(os.path.abspath(args.out))
        print(f"saved {getattr(path, 'checkpoint', path).path if hasattr(path, 'checkpoint') else path}")
        print(json.dumps({"iterations": args.iterations, "env_steps": steps}))
        algo.stop()
    finally:
        ray.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
