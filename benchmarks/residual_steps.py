"""What the residual action mode's base planner adds to an env step, side by side in one run.

    python benchmarks/residual_steps.py            # about a minute
    python benchmarks/residual_steps.py --quick    # a few seconds

Measures env-steps per second of the native vector env (``colregs_gym.make_vec``, ``copy=False``,
16 envs, 3 target ships: the training setting of ``training/configs/ppo-residual.toml``) with random
actions, without ``residual`` and with each base planner (``sbmpc:improved``: SB-MPC decides every 5 s
and keeps its encounter tracker at every simulation step; ``vo:improved`` decides at every
simulation step), SB-MPC in the ``"preference"`` mode (the action sets its cost weights for its next
decisions instead of correcting its set-point), and the time each adds to one env step (5 simulation
steps). Rounds are
interleaved (each round times every case once) and the figures are medians of the rounds.
Print-only: no figure here is asserted anywhere. ``RAYON_NUM_THREADS`` sets the batch's threads.
"""

from __future__ import annotations

import argparse
import datetime
import os
import statistics
import time
from collections.abc import Callable

import numpy as np

import colregs_gym as cg

THREE_TARGETS = {"source": {"type": "random", "min_targets": 3, "max_targets": 3}}
#: The cases: a label and the env's ``residual`` config (None: the plain env).
CASES: tuple[tuple[str, dict | None], ...] = (
    ("none (plain env)", None),
    ("sbmpc:improved", {"base": "sbmpc:improved"}),
    ("sbmpc:improved, preference mode", {"base": "sbmpc:improved", "mode": "preference"}),
    ("vo:improved", {"base": "vo:improved"}),
)


def runner(num_envs: int, residual: dict | None, seed: int = 0) -> Callable[[int], None]:
    extra = {} if residual is None else {"residual": residual}
    venv = cg.make_vec("colregs_gym/Encounter-v2", num_envs, copy=False, **THREE_TARGETS, **extra)
    venv.reset(seed=seed)
    actions = np.random.default_rng(seed).uniform(-1, 1, (8, num_envs, 2)).astype(np.float32)

    def run(n_calls: int) -> None:
        step = venv.step
        for i in range(n_calls):
            step(actions[i & 7])

    return run


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--quick", action="store_true", help="short runs, 3 rounds")
    p.add_argument("--num-envs", type=int, default=16)
    p.add_argument("--repeats", type=int, default=None, help="rounds (default 5, quick 3)")
    args = p.parse_args(argv)
    repeats = args.repeats or (3 if args.quick else 5)
    calls = 200 if args.quick else 2000
    load = " ".join(f"{x:.1f}" for x in os.getloadavg()) if hasattr(os, "getloadavg") else "n/a"
    print(f"colregs-gym {cg.__version__}, {os.cpu_count()} cores, RAYON_NUM_THREADS="
          f"{os.environ.get('RAYON_NUM_THREADS', 'unset')}, {datetime.date.today().isoformat()}, "
          f"{repeats} rounds of {calls} calls x {args.num_envs} envs, load average {load}\n")
    runs = [runner(args.num_envs, r) for _, r in CASES]
    for run in runs:
        run(max(1, calls // 10))  # warm-up
    rates: list[list[float]] = [[] for _ in CASES]
    for _ in range(repeats):
        for k, run in enumerate(runs):
            t0 = time.perf_counter()
            run(calls)
            rates[k].append(calls * args.num_envs / (time.perf_counter() - t0))
    plain = statistics.median(rates[0])
    print("| residual base | env-steps/s (median) | slowest | fastest | added per env step (µs, median) | × plain |")
    print("|---|---:|---:|---:|---:|---:|")
    for (label, _), rs in zip(CASES, rates, strict=True):
        med = statistics.median(rs)
        added = 1e6 * (1.0 / med - 1.0 / plain)
        print(f"| {label} | {med:,.0f} | {min(rs):,.0f} | {max(rs):,.0f} | "
              f"{added:,.1f} | {med / plain:.2f} |")


if __name__ == "__main__":
    main()
