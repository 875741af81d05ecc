#!/usr/bin/env python3
"""Score a demonstrator of ``train.py``'s ``[pretrain]`` (a scripted expert through the env's
continuous action space, with or without the route gate) on train.py's validation encounters.

    python training/evaluate_demonstrator.py --expert sbmpc:improved
    python training/evaluate_demonstrator.py --expert sbmpc:improved --no-route-gate
    python training/evaluate_demonstrator.py --expert sbmpc:improved --params '{"d_safe_m": 150}'
    python training/evaluate_demonstrator.py --suite imazu      # a benchmark suite, to report (not to select on)

By default the episodes are train.py's periodic evaluation (``eval.suite = "random"``,
``eval.n_random`` 50 from seed 1,000,000, the env's default task), so the line compares with a run's
``eval.csv``; ``--suite random --seed 0 --n 200`` is the benchmark's random suite.
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--expert", default="sbmpc:improved", help="a baseline name (default sbmpc:improved)")
    ap.add_argument("--params", default="{}", help="the expert's parameter overrides, as JSON")
    ap.add_argument("--no-route-gate", action="store_true", help="the expert's action also while the route is due")
    ap.add_argument("--suite", default="random", help="random (default), imazu or thesis")
    ap.add_argument("--n", type=int, default=50, help="random encounters (default 50)")
    ap.add_argument("--seed", type=int, default=1_000_000, help="their first seed (default 1,000,000: validation)")
    args = ap.parse_args(argv)

    from colregs_gym.agents.demonstrations import Demonstrator
    from colregs_gym.evaluation import run_episode
    from colregs_gym.metrics import episode_metrics, inside_rcol_rate, validation_row
    from colregs_gym.registration import ENV_IDS
    from colregs_gym.tools import benchmark

    params = json.loads(args.params)
    cfg = dict(ENV_IDS["colregs_gym/Encounter-v2"])
    d = Demonstrator(args.expert, route_gate=not args.no_route_gate, params=params)
    ms = []
    for s in benchmark.suite_scenarios(args.suite, n_random=args.n, seed=args.seed):
        d.start_episode()
        ms.append(episode_metrics(run_episode(d, s, cfg)))
    row = {
        **validation_row(ms),
        "pass_inside_rcol_rate": inside_rcol_rate(ms),  # as training/evaluate_seeds.py counts it
        "wiggles_mean": float(np.mean([m["wiggles"] for m in ms])),
    }
    gate = "no route gate" if args.no_route_gate else "route gate"
    where = (f"random encounters from seed {args.seed}" if args.suite == "random" else f"{args.suite} encounters")
    print(f"{args.expert} {params or ''} ({gate}), {len(ms)} {where}: "
          + ", ".join(f"{k}={float(v):.3f}" for k, v in row.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
