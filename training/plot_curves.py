#!/usr/bin/env python3
"""Learning curves of a training run: episode return (from SB3's progress.csv, or the stdout log) and
the periodic evaluation (eval.csv).

    python training/plot_curves.py runs/ppo --out docs/figures/training_curves.png
"""

from __future__ import annotations

import argparse
import csv
import glob
import os
import re
import sys


def read_progress(run: str, log: str | None) -> tuple[list[float], list[float]]:
    files = glob.glob(os.path.join(run, "**", "progress.csv"), recursive=True)
    if files:
        with open(files[0], encoding="utf-8") as f:
            rows = [r for r in csv.DictReader(f) if r.get("rollout/ep_rew_mean")]
        return [float(r["time/total_timesteps"]) for r in rows], [float(r["rollout/ep_rew_mean"]) for r in rows]
    if log is None:
        raise SystemExit("plot_curves.py: no progress.csv in the run; pass --log STDOUT_LOG")
    steps, rew = [], []
    last_rew = None
    with open(log, encoding="utf-8") as f:
        for line in f:
            m = re.search(r"ep_rew_mean\s*\|\s*(-?[\d.e+-]+)", line)
            if m:
                last_rew = float(m.group(1))
            m = re.search(r"total_timesteps\s*\|\s*(\d+)", line)
            if m and last_rew is not None:
                steps.append(float(m.group(1)))
                rew.append(last_rew)
    return steps, rew


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", help="the training output directory")
    ap.add_argument("--log", help="stdout log of the run (when it has no progress.csv)")
    ap.add_argument("--out", default="training_curves.png")
    args = ap.parse_args()
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    steps, rew = read_progress(args.run, args.log)
    with open(os.path.join(args.run, "eval.csv"), encoding="utf-8") as f:
        ev = list(csv.DictReader(f))
    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.2))
    a.plot([s / 1e6 for s in steps], rew, lw=1)
    a.set_xlabel("environment steps [M]")
    a.set_ylabel("mean episode return (training)")
    a.grid(alpha=0.3)
    x = [float(r["timesteps"]) / 1e6 for r in ev]
    b.plot(x, [float(r["collision_rate"]) for r in ev], "o-", label="collision rate")
    b.plot(x, [float(r["colregs_overall"]) for r in ev], "s-", label="mean COLREGs overall")
    b.plot(x, [float(r["goal_rate"]) for r in ev], "^-", label="goal rate")
    b.set_xlabel("environment steps [M]")
    b.set_title("evaluation on the 22 Imazu cases", fontsize=9)
    b.set_ylim(-0.05, 1.05)
    b.grid(alpha=0.3)
    b.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
