"""The table of docs/benchmark.md's stress section: distinct collisions per seed of the search, the
generator and uniform draws, read from the ``summary.json`` of ``colregs-gym stress`` runs, with 95 %
bootstrap intervals over seeds.

    for p in vo:thesis sbg:improved; do for s in 0 1 2 3 4 5 6 7 8 9; do
      colregs-gym stress --policy $p --budget 400 --seed $s --out runs/stress/${p/:/-}-s$s; done; done
    python scripts/stress_table.py runs/stress/vo-thesis-s* runs/stress/sbg-improved-s*

Per policy: each seed's distinct collisions (clusters in brackets) of the three ways of drawing, the
search's ratio to the generator at that seed, then the ratio of the totals and the mean distinct per
run and the mean of the per-seed ratios (over the seeds where the generator found any), each with a
percentile bootstrap interval over seeds (10 000 resamples, numpy's generator seeded
0, so the same runs print the same intervals), and the smallest run and the smallest per-seed ratio;
then the breadth: clusters and situation kinds per run of each way of drawing, and the search's
paired difference from the generator and from uniform draws (seed by seed), with the same intervals;
then the search's runs against the mean generator count over the seeds (the expected number in
``budget`` random encounters: runs below max(10, 3x that mean)), and, when the summaries have it, the
distinct count with the number of targets left out of the key (``n_distinct_pairs``) per run.
"""

from __future__ import annotations

import argparse
import json
import os
from collections import defaultdict

import numpy as np

RESAMPLES = 10_000


def _interval(values: np.ndarray, stat, rng: np.random.Generator) -> tuple[float, float]:
    idx = rng.integers(0, len(values), size=(RESAMPLES, len(values)))
    draws = np.array([stat(values[i]) for i in idx])
    lo, hi = np.percentile(draws, [2.5, 97.5])
    return float(lo), float(hi)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", help="output folders of colregs-gym stress (with summary.json)")
    args = ap.parse_args(argv)
    by_policy: dict[str, list[dict]] = defaultdict(list)
    for folder in args.runs:
        with open(os.path.join(folder, "summary.json"), encoding="utf-8") as fh:
            s = json.load(fh)
        by_policy[s["policy"]].append(s)
    for policy, runs in by_policy.items():
        runs.sort(key=lambda s: s["seed"])
        labels = [lb for lb in ("search", "generator", "uniform") if lb in runs[0]["runs"]]
        print(f"\n{policy}, budget {runs[0]['budget']}, objective {runs[0]['objective']}\n")
        print("| drawn by | " + " | ".join(f"seed {s['seed']}" for s in runs) + " | total |")
        print("|---|" + "---|" * (len(runs) + 1))
        for lb in labels:
            cells = [f"{s['runs'][lb]['n_distinct']} ({s['runs'][lb]['clusters']})" for s in runs]
            print(f"| {lb} | " + " | ".join(cells) + f" | {sum(s['runs'][lb]['n_distinct'] for s in runs)} |")
        if "generator" not in labels:
            continue
        search = np.array([s["runs"]["search"]["n_distinct"] for s in runs], float)
        gen = np.array([s["runs"]["generator"]["n_distinct"] for s in runs], float)
        ratios = [f"{a / b:.1f}" if b else "∞" for a, b in zip(search, gen, strict=True)]
        print("| search / generator | " + " | ".join(ratios) + f" | {search.sum() / gen.sum():.2f} |")
        pairs = np.stack([search, gen], axis=1)
        rng = np.random.default_rng(0)
        lo, hi = _interval(pairs, lambda p: p[:, 0].sum() / max(p[:, 1].sum(), 1e-9), rng)
        mlo, mhi = _interval(search, np.mean, rng)
        per_seed = np.array([a / b for a, b in zip(search, gen, strict=True) if b])
        plo, phi = _interval(per_seed, np.mean, rng)
        print(f"\nratio of totals {search.sum() / gen.sum():.2f} (95 % bootstrap over seeds {lo:.2f}-{hi:.2f}); "
              f"distinct per run {search.mean():.1f} ({mlo:.1f}-{mhi:.1f}), smallest {int(search.min())}; "
              f"runs below 10: {int((search < 10).sum())}; runs below 3x the generator: "
              f"{int((search < 3 * gen).sum())}; per-seed ratio (seeds where the generator found any) mean "
              f"{per_seed.mean():.2f} ({plo:.2f}-{phi:.2f}), smallest {per_seed.min():.2f}")
        _breadth(runs, labels, rng)
        _against_mean(search, gen)
        _pairs(runs, rng)


def _breadth(runs: list[dict], labels: list[str], rng: np.random.Generator) -> None:
    """Per run: the mean clusters and situation kinds of each way of drawing, and the search's paired
    difference from each of the others, with bootstrap intervals over seeds."""
    print("\n| per run | " + " | ".join(labels) + " | " + " | ".join(f"search - {lb}" for lb in labels[1:]) + " |")
    print("|---|" + "---|" * (2 * len(labels) - 1))
    for name, get in (("clusters", lambda r: r["clusters"]), ("situation kinds", lambda r: len(r["kinds"]))):
        per = {lb: np.array([get(s["runs"][lb]) for s in runs], float) for lb in labels}
        cells = []
        for lb in labels:
            lo, hi = _interval(per[lb], np.mean, rng)
            cells.append(f"{per[lb].mean():.1f} ({lo:.1f}-{hi:.1f})")
        for lb in labels[1:]:
            diff = per["search"] - per[lb]
            lo, hi = _interval(diff, np.mean, rng)
            cells.append(f"{diff.mean():+.1f} ({lo:+.1f} to {hi:+.1f})")
        print(f"| {name} | " + " | ".join(cells) + " |")


def _against_mean(search: np.ndarray, gen: np.ndarray) -> None:
    """The search's runs against the mean generator count over the seeds (the expected number in
    ``budget`` random encounters), beside the per-seed comparison above."""
    need = max(10.0, 3 * gen.mean())
    print(f"\nagainst the mean generator count {gen.mean():.2f} (3x = {3 * gen.mean():.1f}): runs below max(10, 3x mean) "
          f"{int((search < need).sum())} of {len(search)}; smallest run / mean generator {search.min() / max(gen.mean(), 1e-9):.2f}")


def _pairs(runs: list[dict], rng: np.random.Generator) -> None:
    """Distinct failing pairs with the number of targets left out of the key (``n_distinct_pairs``, when
    the summaries have it): per run of each way of drawing, with bootstrap intervals, and the search's
    runs below 3x the same seed's generator on that count."""
    if not all("n_distinct_pairs" in r for s in runs for r in s["runs"].values()):
        return
    per = {lb: np.array([s["runs"][lb]["n_distinct_pairs"] for s in runs], float) for lb in runs[0]["runs"]}
    cells = []
    for lb, v in per.items():
        lo, hi = _interval(v, np.mean, rng)
        cells.append(f"{lb} {v.mean():.1f} ({lo:.1f}-{hi:.1f})")
    below = int((per["search"] < np.maximum(10, 3 * per["generator"])).sum()) if "generator" in per else 0
    print(f"\ndistinct pairs, number of targets left out of the key, per run: {'; '.join(cells)}; "
          f"search runs below max(10, 3x the generator's) on it: {below}")


if __name__ == "__main__":
    main()
