#!/usr/bin/env python3
"""Evaluate shared multi-agent policies against all-baseline traffic on the same fleets.

    python training/evaluate_multi.py --model runs/multi/best_model.json --ships 4 8 16 --seeds 0 20
    python training/evaluate_multi.py --model runs/multi/best_model.json --imazu
    python training/evaluate_multi.py --models runs/multi-s*/best_model.json --ships 4 8 16 --imazu --out results/multi

Every ship of each episode is steered by the method: the trained policy (every ship an agent, one
shared policy), or a baseline (every ship that pilot: ``vo``, ``sbg``, ``sbmpc``). The fleets are the
ring of N ships around the clock (``--radius``, places jittered by ``--jitter`` degrees, a random
rotation), seeds ``[first, first + n)``, and with ``--imazu`` the 22 Imazu cases with every ship an
agent, so every method meets the same fleets.

With one ``--model``: a Markdown table per suite, per method the mean over episodes of the shares of
ships that collided, arrived and timed out, of the ships' COLREGs ``overall`` score and of their pairs'
``safety`` score, each with a 95 % interval (normal, over episodes). With several ``--models`` (one per
training seed): each run's value of a metric is its mean over the episodes, and the table gives the
interquartile mean over runs with a 95 % stratified-bootstrap interval (rliable, as
``evaluate_seeds.py``), each run's value, and the baselines' means over episodes (deterministic: one
value). ``--out`` writes ``stats.json`` (every figure), ``stats.md`` and ``episodes.csv``. A model's
episodes are cached beside it (``eval-multi.json``), the baselines' in ``--out``, keyed by the
fleets' settings, so that a later call with more seeds evaluates only what is new.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import sys
from typing import Any

import numpy as np

if __package__ in (None, ""):  # run as `python training/NAME.py`: the repository root on the path
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from training.stats import interval, iqm_ci  # noqa: E402

#: Per-episode metrics: key, column label.
METRICS = (
    ("collision_rate", "collided"),
    ("arrival_rate", "arrived"),
    ("grounding_rate", "grounded"),
    ("timeout_rate", "timed out"),
    ("colregs_overall", "COLREGs overall"),
    ("safety_mean", "pair safety"),
)


def aggregate(per_run: dict[str, dict[str, list[dict]]], reps: int) -> dict[str, dict[str, dict[str, Any]]]:
    """``per_run[run][suite]`` episodes -> ``[suite][metric]``: IQM over runs of each run's mean over its
    episodes, the 95 % interval and the per-run values."""
    suites = next(iter(per_run.values())).keys()
    out: dict[str, dict[str, dict[str, Any]]] = {}
    for s in suites:
        out[s] = {}
        for key, _ in METRICS:
            vals = [float(np.mean([e[key] for e in per_run[r][s]])) for r in per_run]
            est, lo, hi = iqm_ci(vals, reps)
            out[s][key] = {"iqm": est, "ci95": [lo, hi], "per_run": vals}
    return out


def load_policy(path: str, trusted: bool = False) -> tuple[Any, dict]:
    """A saved model as a shared policy, with the core config it was trained with (but its source);
    ``trusted``: it may be an SB3 zip (its pickles run code when loaded: docs/security.md)."""
    from colregs_gym import _core
    from colregs_gym.agents.models import ModelPolicy

    policy = ModelPolicy.load(path, True, trusted)
    cfg_path = os.path.join(os.path.dirname(os.path.abspath(path)), "config.json")
    core_cfg: dict = {}
    if os.path.exists(cfg_path):
        with open(cfg_path, encoding="utf-8") as f:
            core_cfg = json.load(f)["env_config"]
    elif policy.env_config:  # the safe format carries it: a single-agent model (e.g. a residual one)
        core_cfg = dict(policy.env_config)
    # A single-agent model's config has keys the fleet env has not (record_tracks, sensors, ...):
    # the fleet keeps the agent's sections (decision period, action, observation, reward, residual).
    fleet_keys = set(_core.multi_config_defaults()) - {"source", "drivers"}
    return policy, {k: v for k, v in core_cfg.items() if k in fleet_keys}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", help="a model saved by train.py with multiagent = true")
    ap.add_argument("--models", nargs="+", default=[], help="several such models, one per training seed")
    ap.add_argument("--trust-model", action="store_true",
                    help="the models may be SB3 zips: their pickles run code when loaded (docs/security.md)")
    ap.add_argument("--methods", nargs="*", default=["vo", "sbg", "sbmpc"], help="baselines to compare")
    ap.add_argument("--ships", nargs="*", type=int, default=None, help="ring sizes (default 4 8 16 without --imazu)")
    ap.add_argument("--seeds", nargs=2, type=int, default=[0, 20], metavar=("FIRST", "N"))
    ap.add_argument("--radius", type=float, default=600.0)
    ap.add_argument("--jitter", type=float, default=5.0)
    ap.add_argument("--imazu", action="store_true", help="also the 22 Imazu cases, every ship an agent")
    ap.add_argument("--reps", type=int, default=2000, help="bootstrap resamples (several models)")
    ap.add_argument("--out", help="folder for stats.json, stats.md and episodes.csv")
    args = ap.parse_args(argv)

    from colregs_gym.adapters.pettingzoo import evaluate_fleet, imazu_fleet, ring

    if args.out:
        os.makedirs(args.out, exist_ok=True)
    ships = args.ships if args.ships is not None else ([] if args.imazu else [4, 8, 16])
    first, n = args.seeds
    seeds = range(first, first + n)
    suites: dict[str, list[tuple[dict, list[int]]]] = {}
    for k in ships:
        src = ring(k, radius_m=args.radius, jitter_deg=min(args.jitter, 180.0 / k - 1e-6), random_rotation=True)
        suites[f"ring-{k}"] = [(src, list(seeds))]
    if args.imazu:
        suites["imazu"] = [(imazu_fleet(case), [0]) for case in range(1, 23)]

    def cached(cache: str | None, key: str, episodes: Any, label: str) -> dict[str, list[dict]]:
        """Every suite's episodes of one method, from ``episodes(suite)``, cached in the JSON file
        ``cache`` under ``key`` (the method and the suites' settings); no cache when None."""
        stored: dict = {}
        if cache and os.path.exists(cache):
            with open(cache, encoding="utf-8") as f:
                stored = json.load(f)
        have = stored.get(key, {})
        missing = [s for s in suites if s not in have]
        for s in missing:
            have[s] = episodes(s)
        if cache and missing:
            stored[key] = have
            with open(cache, "w", encoding="utf-8") as f:
                json.dump(stored, f)
        print(f"evaluated {label}" + ("" if missing else " (cached)"), file=sys.stderr, flush=True)
        return {s: have[s] for s in suites}

    def run(pol: Any, cfg: dict) -> Any:
        return lambda s: [e for src, sd in suites[s] for e in evaluate_fleet(pol, src, sd, cfg)]

    def run_model(path: str) -> Any:
        loaded: list = []

        def episodes(s: str) -> list[dict]:
            if not loaded:
                loaded.extend(load_policy(path, args.trust_model))
            return run(*loaded)(s)

        return episodes

    settings = [args.radius, args.jitter, first, n]
    models = ([args.model] if args.model else []) + list(args.models)
    # A model's episodes are cached beside it, the baselines' in --out.
    model_eps = {p: cached(os.path.join(os.path.dirname(os.path.abspath(p)), "eval-multi.json"),
                           json.dumps([os.path.basename(p), *settings]), run_model(p), p) for p in models}
    base_cache = os.path.join(args.out, "eval-multi-baselines.json") if args.out else None
    base_eps = {m: cached(base_cache, json.dumps([m, *settings]), run(m, {}), m) for m in args.methods}

    header = f"ring radius {args.radius} m, jitter {args.jitter}°, random rotation; seeds {first}..{first + n - 1}"
    md = [header + ("; the 22 Imazu cases (own speed 8 m/s, meeting after 150 s)" if args.imazu else ""), ""]
    stats: dict[str, Any] = {"models": models, "suites": list(suites), "seeds": [first, n], "baselines": {}}
    for m, eps in base_eps.items():
        stats["baselines"][m] = {s: {k: float(np.mean([e[k] for e in es])) for k, _ in METRICS} for s, es in eps.items()}
    if len(models) > 1:
        agg = aggregate(model_eps, args.reps)
        stats["model"] = agg
        md += [f"shared PPO: IQM over {len(models)} runs [95 % stratified-bootstrap CI, {args.reps} resamples] of "
               "each run's mean over the episodes (each run's values below); baselines: mean over the "
               "episodes.", ""]
        md += ["| method | suite | " + " | ".join(label for _, label in METRICS) + " |", "|---|---|" + "---|" * len(METRICS)]
        for s in suites:
            cells = [f"{agg[s][k]['iqm']:.2f} [{agg[s][k]['ci95'][0]:.2f}, {agg[s][k]['ci95'][1]:.2f}]" for k, _ in METRICS]
            md.append(f"| shared PPO ({len(models)} seeds) | {s} | " + " | ".join(cells) + " |")
            for m in args.methods:
                md.append(f"| {m} | {s} | " + " | ".join(f"{stats['baselines'][m][s][k]:.2f}" for k, _ in METRICS) + " |")
        md += ["", "Per run (mean over the episodes):", "",
               "| run | suite | " + " | ".join(label for _, label in METRICS) + " |", "|---|---|" + "---|" * len(METRICS)]
        for i, path in enumerate(models):
            for s in suites:
                md.append(f"| {path} | {s} | " + " | ".join(f"{agg[s][k]['per_run'][i]:.2f}" for k, _ in METRICS) + " |")
    else:
        md += ["| method | suite | " + " | ".join(label for _, label in METRICS) + " |", "|---|---|" + "---|" * len(METRICS)]
        named = [(f"shared PPO ({os.path.basename(p)})", e) for p, e in model_eps.items()] + list(base_eps.items())
        for s in suites:
            for name, eps in named:
                md.append(f"| {name} | {s} | " + " | ".join(interval([e[k] for e in eps[s]]) for k, _ in METRICS) + " |")
    print("\n".join(md))
    if args.out:
        with open(os.path.join(args.out, "stats.json"), "w", encoding="utf-8") as f:
            json.dump(stats, f, indent=1)
        with open(os.path.join(args.out, "stats.md"), "w", encoding="utf-8") as f:
            f.write("\n".join(md) + "\n")
        rows = [{"method": name, "suite": s, **e} for name, eps in [*model_eps.items(), *base_eps.items()]
                for s, es in eps.items() for e in es]
        with open(os.path.join(args.out, "episodes.csv"), "w", newline="", encoding="utf-8") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
