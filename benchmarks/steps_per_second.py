"""Steps per second of the Gymnasium face of colregs-gym, side by side in one run.

    python benchmarks/steps_per_second.py            # about a minute
    python benchmarks/steps_per_second.py --quick    # a few seconds

Measures, each as the median of a few repeats (episodes that end are reset inside the timed loop):
* one ``ColregsEnv`` (3 targets: a random encounter with exactly 3 ships), through ``gymnasium.make``
  (with its OrderEnforcing and PassiveEnvChecker wrappers) and unwrapped;
* the native vector env (``colregs_gym.make_vec``, ``copy=False``) at 1, 16, 256 and 1024 envs, in
  env-steps per second (N per ``step`` call);
* the time to render one frame (600 × 600 and 320 × 240);
* Gymnasium's ``CartPole-v1``, pure Python, as a yardstick, through ``make`` and unwrapped.

The rayon pool uses every core unless ``RAYON_NUM_THREADS`` says otherwise. Print-only: no figure here
is asserted anywhere.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import statistics
import time
from typing import Callable

import gymnasium as gym
import numpy as np

import colregs_gym as cg

#: Random encounters with exactly three target ships.
THREE_TARGETS = {"source": {"type": "random", "min_targets": 3, "max_targets": 3}}


def timed(run: Callable[[int], None], n: int, repeats: int) -> list[float]:
    """Seconds of ``run(n)``, ``repeats`` times (after one short warm-up)."""
    run(max(1, n // 10))
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        run(n)
        out.append(time.perf_counter() - t0)
    return out


def single_env_runner(env: gym.Env, seed: int = 0) -> Callable[[int], None]:
    rng = np.random.default_rng(seed)
    actions = rng.uniform(-1, 1, (4096, 2)).astype(np.float32) if isinstance(env.action_space, gym.spaces.Box) else None
    env.reset(seed=seed)

    def run(n: int) -> None:
        step, reset = env.step, env.reset
        for i in range(n):
            a = actions[i & 4095] if actions is not None else i & 1
            _, _, terminated, truncated, _ = step(a)
            if terminated or truncated:
                reset()

    return run


def vector_runner(num_envs: int, seed: int = 0) -> Callable[[int], None]:
    venv = cg.make_vec("colregs_gym/Encounter-v0", num_envs, copy=False, **THREE_TARGETS)
    venv.reset(seed=seed)
    actions = np.random.default_rng(seed).uniform(-1, 1, (8, num_envs, 2)).astype(np.float32)

    def run(n_calls: int) -> None:
        step = venv.step
        for i in range(n_calls):
            step(actions[i & 7])

    return run


def render_runner(width: int, height: int) -> Callable[[int], None]:
    env = cg.ColregsEnv(render_mode="rgb_array", render_config={"width": width, "height": height}, **THREE_TARGETS)
    env.reset(seed=0)
    for _ in range(40):  # some track behind the ships
        env.step(np.zeros(2, np.float32))

    def run(n: int) -> None:
        for _ in range(n):
            env.render()

    return run


def rate(seconds: list[float], units: float) -> tuple[float, float, float]:
    """(median, slowest, fastest) units per second."""
    rates = sorted(units / s for s in seconds)
    return statistics.median(rates), rates[0], rates[-1]


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--quick", action="store_true", help="short runs, 3 repeats (a few seconds)")
    p.add_argument("--repeats", type=int, default=None, help="repeats per figure (default 5, quick 3)")
    args = p.parse_args(argv)
    repeats = args.repeats or (3 if args.quick else 5)
    scale = 0.1 if args.quick else 1.0

    rows: list[tuple[str, str, float, float, float]] = []

    def add(what: str, unit: str, seconds: list[float], units: float) -> None:
        med, lo, hi = rate(seconds, units)
        rows.append((what, unit, med, lo, hi))
        print(f"  {what:<44} {med:>14,.0f} {unit}", flush=True)

    print(f"colregs-gym {cg.__version__}, gymnasium {gym.__version__}, numpy {np.__version__}, "
          f"Python {platform.python_version()}, {os.cpu_count()} cores, "
          f"RAYON_NUM_THREADS={os.environ.get('RAYON_NUM_THREADS', 'unset')}")
    load = " ".join(f"{x:.1f}" for x in os.getloadavg()) if hasattr(os, "getloadavg") else "n/a"
    print(f"{datetime.date.today().isoformat()}, {repeats} repeats, {'quick' if args.quick else 'full'} run, "
          f"load average {load} (other work on the machine lowers every figure)\n")

    n = int(20_000 * scale)
    made = gym.make("colregs_gym/Encounter-v0", **THREE_TARGETS)
    add("ColregsEnv, 3 targets, gymnasium.make", "steps/s", timed(single_env_runner(made), n, repeats), n)
    add("ColregsEnv, 3 targets, unwrapped", "steps/s", timed(single_env_runner(made.unwrapped), n, repeats), n)

    for num_envs in (1, 16, 256, 1024):
        calls = max(3, int(scale * 40_000 / num_envs ** 0.75))
        add(f"native vector env, {num_envs} envs, copy=False", "env-steps/s",
            timed(vector_runner(num_envs), calls, repeats), calls * num_envs)

    for w, h in ((600, 600), (320, 240)):
        frames = max(5, int(200 * scale))
        med, lo, hi = rate(timed(render_runner(w, h), frames, repeats), frames)
        rows.append((f"render rgb_array {w}x{h}", "ms/frame", 1e3 / med, 1e3 / lo, 1e3 / hi))
        print(f"  {'render rgb_array ' + f'{w}x{h}':<44} {1e3 / med:>14.2f} ms/frame", flush=True)

    n = int(50_000 * scale)
    cart = gym.make("CartPole-v1")
    add("CartPole-v1 (yardstick), gymnasium.make", "steps/s", timed(single_env_runner(cart), n, repeats), n)
    add("CartPole-v1 (yardstick), unwrapped", "steps/s", timed(single_env_runner(cart.unwrapped), n, repeats), n)

    # Machine speed varies run to run (shared VMs): the ratio to the pure-Python yardstick, measured
    # in the same run, is the figure to compare across machines.
    yardstick = next(med for what, _, med, _, _ in rows if what == "CartPole-v1 (yardstick), unwrapped")
    print("\n| what | median | slowest | fastest | unit | × CartPole-v1 unwrapped |")
    print("|---|---:|---:|---:|---|---:|")
    for what, unit, med, lo, hi in rows:
        fmt = "{:,.2f}" if unit == "ms/frame" else "{:,.0f}"
        ratio = "" if unit == "ms/frame" else f"{med / yardstick:.2f}"
        print(f"| {what} | {fmt.format(med)} | {fmt.format(lo)} | {fmt.format(hi)} | {unit} | {ratio} |")


if __name__ == "__main__":
    main()
