"""Agent-steps per second of the multi-agent batch (``MultiAgentVecEnv``: N worlds × M agents stepped in
Rust), on 1 and 2 rayon threads, side by side in one run; and the single-agent vector env at 256 envs
against its own native batch step in the same process (the share the Python layer keeps).

    python benchmarks/multiagent_steps.py                 # about a minute
    python benchmarks/multiagent_steps.py --quick

Each figure is the median over ``steps × rounds`` calls, timed one by one, the native batch step and
the Python vector env's step alternately on the same envs (so that the load of other jobs weighs on
both alike), with random actions (worlds that end reset inside the loop). An agent-step is one row of one step, finished (black-death) rows
included, as a trainer sees them. The thread counts run in child processes (``RAYON_NUM_THREADS`` is
read once per process). Print-only: no figure here is asserted anywhere.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time


def measure(worlds: int, ships: int, steps: int, rounds: int) -> dict:
    import numpy as np

    from colregs_gym.adapters.sb3_multi import MultiAgentVecEnv

    venv = MultiAgentVecEnv(num_worlds=worlds, seed=0, source={"type": "ring", "ships": ships, "radius_m": 600.0,
                                                                 "jitter_deg": 5.0, "random_rotation": True})
    venv.reset()
    acts = np.random.default_rng(0).uniform(-1, 1, (16, venv.num_envs, 2)).astype(np.float32)
    core = venv.core
    return interleaved(lambda i: core.step(acts[i & 15]), lambda i: venv.step(acts[i & 15]), venv.num_envs, steps * rounds)


def interleaved(native, wrapped, rows: int, n: int) -> dict:
    """Median rates of ``native(i)`` and ``wrapped(i)`` timed call by call, alternately, so that the
    load of other jobs weighs on both alike."""
    pc = time.perf_counter
    t_native, t_wrapped = [], []
    for i in range(n):
        t0 = pc()
        native(i)
        t1 = pc()
        wrapped(i)
        t2 = pc()
        t_native.append(t1 - t0)
        t_wrapped.append(t2 - t1)
    return {"core": rows / statistics.median(t_native), "vec": rows / statistics.median(t_wrapped)}


def measure_single(num_envs: int, steps: int, rounds: int) -> dict:
    import numpy as np

    import colregs_gym as cg

    venv = cg.make_vec("colregs_gym/Encounter-v2", num_envs, copy=False,
                       source={"type": "random", "min_targets": 3, "max_targets": 3})
    venv.reset(seed=0)
    acts = np.random.default_rng(0).uniform(-1, 1, (16, num_envs, 2)).astype(np.float32)
    b = venv.core  # its buffers are the vector env's, bound once
    return interleaved(lambda i: b.step(acts[i & 15]), lambda i: venv.step(acts[i & 15]), num_envs, steps * rounds)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--worlds", type=int, default=32)
    ap.add_argument("--ships", type=int, default=8)
    ap.add_argument("--child", type=int, help=argparse.SUPPRESS)
    args = ap.parse_args()
    steps, rounds = (50, 3) if args.quick else (200, 5)
    if args.child:
        print(json.dumps({"multi": measure(args.worlds, args.ships, steps, rounds),
                          "single": measure_single(256, steps, rounds)}))
        return 0
    out = {}
    for threads in (1, 2):
        env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
        cmd = [sys.executable, __file__, "--child", str(threads), "--worlds", str(args.worlds), "--ships", str(args.ships)]
        if args.quick:
            cmd.append("--quick")
        res = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True)
        out[threads] = json.loads(res.stdout.strip().splitlines()[-1])
    print(f"multi-agent batch: {args.worlds} worlds x {args.ships} ships (ring), medians of {steps * rounds} interleaved calls")
    print("| threads | native step (agent-steps/s) | SB3 VecEnv step (agent-steps/s) | VecEnv / native |")
    print("|---|---|---|---|")
    for t, r in out.items():
        m = r["multi"]
        print(f"| {t} | {m['core']:,.0f} | {m['vec']:,.0f} | {m['vec'] / m['core']:.2f} |")
    m1, m2 = out[1]["multi"], out[2]["multi"]
    print(f"two-thread speed-up of the native multi-agent batch: {m2['core'] / m1['core']:.2f} "
          f"(of the VecEnv: {m2['vec'] / m1['vec']:.2f})")
    print()
    print("single-agent vector env (make_vec, copy=False, 256 envs, 3 targets) against its native batch step")
    print("| threads | native batch step (env-steps/s) | vector env step (env-steps/s) | vector / native |")
    print("|---|---|---|---|")
    for t, r in out.items():
        s1 = r["single"]
        print(f"| {t} | {s1['core']:,.0f} | {s1['vec']:,.0f} | {s1['vec'] / s1['core']:.2f} |")
    s1, s2 = out[1]["single"], out[2]["single"]
    print(f"two-thread speed-up of the native single-agent batch: {s2['core'] / s1['core']:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
