"""Steps per second of the Gymnasium face of colregs-gym, side by side in one run.

    python benchmarks/steps_per_second.py            # about a minute
    python benchmarks/steps_per_second.py --quick    # a few seconds

Measures, each as the median of a few rounds (episodes that end are reset inside the timed loop):
* one ``ColregsEnv`` (3 targets: a random encounter with exactly 3 ships), through ``gymnasium.make``
  (with its OrderEnforcing and PassiveEnvChecker wrappers) and unwrapped;
* the native vector env (``colregs_gym.make_vec``, ``copy=False``) at 1, 16, 256 and 1024 envs, in
  env-steps per second (N per ``step`` call);
* the same single env and a 16-env vector env sensing with AIS and radar (``sensors="ais+radar"``:
  the observation from the tracks), against the same with the truth (issue 24's cost target: at most
  twice a perfect-sensing step);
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
from collections.abc import Callable

import gymnasium as gym
import numpy as np

import colregs_gym as cg

#: The pure-Python yardstick every figure is divided by.
YARDSTICK = "CartPole-v1 (yardstick), unwrapped"

#: Random encounters with exactly three target ships.
THREE_TARGETS = {"source": {"type": "random", "min_targets": 3, "max_targets": 3}}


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


def vector_runner(num_envs: int, seed: int = 0, **config) -> Callable[[int], None]:
    venv = cg.make_vec("colregs_gym/Encounter-v2", num_envs, copy=False, **{**THREE_TARGETS, **config})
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


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--quick", action="store_true", help="short runs, 3 rounds (a few seconds)")
    p.add_argument("--repeats", type=int, default=None, help="rounds (default 5, quick 3)")
    args = p.parse_args(argv)
    repeats = args.repeats or (3 if args.quick else 5)
    scale = 0.1 if args.quick else 1.0

    print(f"colregs-gym {cg.__version__}, gymnasium {gym.__version__}, numpy {np.__version__}, "
          f"Python {platform.python_version()}, {os.cpu_count()} cores, "
          f"RAYON_NUM_THREADS={os.environ.get('RAYON_NUM_THREADS', 'unset')}")
    load = " ".join(f"{x:.1f}" for x in os.getloadavg()) if hasattr(os, "getloadavg") else "n/a"
    print(f"{datetime.date.today().isoformat()}, {repeats} rounds, {'quick' if args.quick else 'full'} run, "
          f"load average {load} (other work on the machine lowers every figure)\n")

    # (label, unit, run, units per run): "units" are steps, env-steps or frames.
    cases: list[tuple[str, str, Callable[[int], None], int, int]] = []
    n = int(20_000 * scale)
    made = gym.make("colregs_gym/Encounter-v2", **THREE_TARGETS)
    cases.append(("ColregsEnv, 3 targets, gymnasium.make", "steps/s", single_env_runner(made), n, n))
    cases.append(("ColregsEnv, 3 targets, unwrapped", "steps/s", single_env_runner(made.unwrapped), n, n))
    sensed = gym.make("colregs_gym/Encounter-v2", sensors="ais+radar", **THREE_TARGETS)
    cases.append(("ColregsEnv, 3 targets, unwrapped, sensors ais+radar", "steps/s",
                  single_env_runner(sensed.unwrapped), n, n))
    calls16 = max(3, int(scale * 40_000 / 16 ** 0.75))
    cases.append(("native vector env, 16 envs, copy=False, sensors ais+radar", "env-steps/s",
                  vector_runner(16, sensors="ais+radar"), calls16, calls16 * 16))
    for num_envs in (1, 16, 256, 1024):
        calls = max(3, int(scale * 40_000 / num_envs ** 0.75))
        cases.append((f"native vector env, {num_envs} envs, copy=False", "env-steps/s",
                      vector_runner(num_envs), calls, calls * num_envs))
    for w, h in ((600, 600), (320, 240)):
        frames = max(5, int(200 * scale))
        cases.append((f"render rgb_array {w}x{h}", "ms/frame", render_runner(w, h), frames, frames))
    n = int(50_000 * scale)
    cart = gym.make("CartPole-v1")
    cases.append(("CartPole-v1 (yardstick), gymnasium.make", "steps/s", single_env_runner(cart), n, n))
    cases.append((YARDSTICK, "steps/s", single_env_runner(cart.unwrapped), n, n))

    # Shared VMs change speed from minute to minute, so the repeats are interleaved: each round times
    # every case once, and each figure's ratio to the pure-Python yardstick is taken within a round.
    # The ratio is the figure to compare across machines.
    for _, _, run, calls, _ in cases:
        run(max(1, calls // 10))  # warm-up
    rates: list[list[float]] = [[] for _ in cases]
    for r in range(repeats):
        for k, (_, _, run, calls, units) in enumerate(cases):
            t0 = time.perf_counter()
            run(calls)
            rates[k].append(units / (time.perf_counter() - t0))
        print(f"  round {r + 1}/{repeats} done", flush=True)
    yard = rates[[c[0] for c in cases].index(YARDSTICK)]

    print("\n| what | median | slowest | fastest | unit | × CartPole-v1 unwrapped (median of rounds) |")
    print("|---|---:|---:|---:|---|---:|")
    for (what, unit, _, _, _), rs in zip(cases, rates, strict=True):
        med, lo, hi = statistics.median(rs), min(rs), max(rs)
        if unit == "ms/frame":
            print(f"| {what} | {1e3 / med:,.2f} | {1e3 / lo:,.2f} | {1e3 / hi:,.2f} | {unit} | |")
        else:
            ratio = statistics.median(x / y for x, y in zip(rs, yard, strict=True))
            print(f"| {what} | {med:,.0f} | {lo:,.0f} | {hi:,.0f} | {unit} | {ratio:.2f} |")


if __name__ == "__main__":
    main()
