#!/usr/bin/env python3
"""What choosing SB-MPC's preferences per encounter could gain, measured before any training.

    python training/preference_oracle.py --n 1000 --start 2000000 --out oracle.json
    python training/preference_oracle.py --from oracle.json --cv

Issue 30 asks for a learner that starts where SB-MPC is and trades toward route keeping and better
COLREGs points. The residual's ``"preference"`` mode (environment.md, "Residual actions") lets the
action scale SB-MPC's course weights (K_χ, K_Δχ) and its speed weight (K_P) for its next decisions;
SB-MPC still assesses every candidate's collision risk. This program measures that design's
capacity with constant settings, no learning:

* it runs ``sbmpc:improved`` natively on random encounters ``start .. start+n-1`` once per setting
  ``(c, p, d)``: the course weights times ``c`` (``--course``), K_P times ``p`` (``--speed``) and
  ``d_safe_m`` = ``d`` (``--d-safe``; 190 m is the preset's). A constant preference ``(c, p)`` in the
  residual's mode is the same planner (``tests/python/test_residual.py``), so the rows are what a
  constant action would give;
* per setting it prints collisions, passes inside R_col, mean COLREGs, the median largest
  |cross-track| and the arrival rate;
* the **per-episode oracle** picks, in hindsight, each episode's best setting by the utility
  ``COLREGs − λ·[largest |xt| > 150 m] − μ·[not arrived] − 2·[contact or a pass inside R_col]``
  (``--lam``, ``--mu``): an upper bound for a learner that chooses one setting per encounter;
* with ``--cv``, a **chooser learned from the first observation** (the Encounter-v2 observation at
  the reset; a small MLP predicting each setting's COLREGs, its chance of a largest |xt| over 150 m,
  of arriving and of a pass inside R_col; 5-fold cross-validation over the episodes) picks, per
  episode, the setting with the best predicted ``COLREGs − λ P(xt > 150 m)`` among those predicted
  to arrive with probability at least ``--arrive``: what a learner could get from the encounter's
  first sight, without hindsight.

The figures of session 13 are in docs/results.md ("Choosing SB-MPC's preferences").
Use training seeds (the default start 2 000 000 is neither the benchmark's 0-199 nor the training
configs' validation seeds); the benchmark's seeds only for an upper bound.
"""

from __future__ import annotations

import argparse
import itertools
import json
import os
import sys
from collections.abc import Callable
from typing import Any

import numpy as np

if __package__ in (None, ""):
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from colregs_gym import scenarios  # noqa: E402
from colregs_gym.baselines import baseline  # noqa: E402
from colregs_gym.evaluation import evaluate_many  # noqa: E402
from colregs_gym.metrics import episode_metrics  # noqa: E402
from colregs_gym.rules import R_COL_M  # noqa: E402

#: The improved preset's course and speed weights (baselines/src/sbmpc.rs, Johansen et al. 2016's
#: values as the preset scales them), which ``c`` and ``p`` multiply.
COURSE_WEIGHTS = {"k_chi_starboard": 1.3, "k_chi_port": 2.6, "k_dchi_starboard": 0.9, "k_dchi_port": 1.2}
SPEED_WEIGHT = {"k_p": 2.5}
#: The planner and its own setting.
PRESET_NAME = "sbmpc:improved"
PRESET = (1.0, 1.0, 190.0)
#: The cross-track limit of issue 30's targets [m].
XT_LIMIT_M = 150.0
FIELDS = ("collision", "min_range_m", "overall", "max_cross_track_m", "arrived")


def overrides(c: float, p: float, d: float) -> dict[str, float]:
    """SB-MPC parameter overrides for the setting ``(c, p, d)``."""
    out = {k: v * c for k, v in COURSE_WEIGHTS.items()} | {k: v * p for k, v in SPEED_WEIGHT.items()}
    return out | {"d_safe_m": d}


def run_settings(n: int, start: int, course: list[float], speed: list[float], d_safe: list[float],
                 threads: int = 1, scs: list[Any] | None = None) -> dict[str, Any]:
    """Every setting's per-episode figures on random encounters ``start .. start+n-1`` (or ``scs``)."""
    scs = scenarios.suite("random", n, start) if scs is None else scs
    rows: dict[str, list[list[float]]] = {}
    for c, p, d in itertools.product(course, speed, d_safe):
        policy = PRESET_NAME if (c, p, d) == PRESET else baseline(PRESET_NAME, **overrides(c, p, d))
        ms = [episode_metrics(e) for e in evaluate_many(scs, policy, threads=threads)]
        rows[key(c, p, d)] = [[float(m[f]) for f in FIELDS] for m in ms]
        print(f"ran {key(c, p, d)}", file=sys.stderr, flush=True)
    return {"n": n, "start": start, "rows": rows}


def key(c: float, p: float, d: float) -> str:
    return f"{c:g},{p:g},{d:g}"


class Table:
    """The runs as arrays ``[setting, episode]``."""

    def __init__(self, data: dict[str, Any]):
        self.keys = list(data["rows"])
        self.raw = [data["rows"][k] for k in self.keys]
        a = np.array(self.raw, dtype=float)  # setting x episode x field
        self.collision, self.min_range, self.colregs, self.xt, self.arrived = (a[:, :, i] for i in range(len(FIELDS)))
        self.bad = (self.collision > 0) | (self.min_range < R_COL_M)
        self.n = a.shape[1]

    def utility(self, lam: float, mu: float) -> np.ndarray:
        return self.colregs - lam * (self.xt > XT_LIMIT_M) - mu * (1.0 - self.arrived) - 2.0 * self.bad

    def figures(self, choice: np.ndarray) -> dict[str, float]:
        """The figures of one setting per episode (``choice[e]`` the setting's row)."""
        e = np.arange(self.n)
        return {"collisions": int(self.collision[choice, e].sum()), "inside_rcol": int(self.bad[choice, e].sum()),
                "colregs": float(self.colregs[choice, e].mean()), "xt_median_m": float(np.median(self.xt[choice, e])),
                "arrival": float(self.arrived[choice, e].mean())}


def first_observations(scs: list[Any]) -> np.ndarray:
    """The Encounter-v2 observation at the reset of each scenario."""
    import gymnasium as gym

    import colregs_gym  # noqa: F401  (registers the envs)
    from colregs_gym.env import ColregsEnv

    kwargs: dict[str, Any] = dict(gym.spec("colregs_gym/Encounter-v2").kwargs)
    out = []
    for sc in scs:
        cfg: dict[str, Any] = kwargs | {"source": {"type": "fixed", "scenario": sc.data}}
        obs, _ = ColregsEnv(**cfg).reset(seed=0)
        out.append(obs)
    return np.asarray(out, dtype=np.float64)


def fit(x: np.ndarray, t: Table, epochs: int = 400, seed: int = 0) -> Callable[[np.ndarray], np.ndarray]:
    """An MLP from the first observation to each setting's COLREGs, P(xt > limit), P(arrived) and
    P(inside R_col) (least squares on the episodes' outcomes); returns ``predict(x) -> [4, setting,
    episode]``."""
    import torch

    torch.set_num_threads(1)
    mean, std = x.mean(0), x.std(0) + 1e-6
    k = len(t.keys)
    y = np.concatenate([t.colregs, (t.xt > XT_LIMIT_M), t.arrived, t.bad]).T.astype(np.float32)
    torch.manual_seed(seed)
    net = torch.nn.Sequential(torch.nn.Linear(x.shape[1], 128), torch.nn.Tanh(), torch.nn.Linear(128, 128),
                              torch.nn.Tanh(), torch.nn.Linear(128, 4 * k))
    opt = torch.optim.Adam(net.parameters(), 1e-3, weight_decay=1e-4)
    xs, ys = torch.tensor((x - mean) / std, dtype=torch.float32), torch.tensor(y)
    for _ in range(epochs):
        opt.zero_grad()
        loss = ((net(xs) - ys) ** 2).mean()
        loss.backward()
        opt.step()

    def predict(z: np.ndarray) -> np.ndarray:
        with torch.no_grad():
            out = net(torch.tensor((z - mean) / std, dtype=torch.float32)).numpy()
        return out.T.reshape(4, k, len(z))

    return predict


def cross_validated_predictions(x: np.ndarray, t: Table, folds: int = 5, seed: int = 0) -> np.ndarray:
    """Out-of-fold predictions ``[4, setting, episode]`` (:func:`fit` on the other folds)."""
    pred = np.zeros((4, len(t.keys), t.n))
    fold = np.arange(t.n) % folds
    for f in range(folds):
        tr, te = fold != f, fold == f
        sub = Table({"rows": {k: [r for r, m in zip(v, tr, strict=True) if m] for k, v in zip(t.keys, t.raw, strict=True)}})
        pred[:, :, te] = fit(x[tr], sub, seed=seed)(x[te])
    return pred


def choose(pred: np.ndarray, t: Table, lam: float, arrive: float) -> np.ndarray:
    """Per episode the setting with the best predicted ``COLREGs − λ P(xt > limit)`` among those
    predicted to arrive with probability ``arrive`` or more and unlikely to pass inside R_col; the
    preset where none is."""
    colregs, over, arrived, bad = pred
    score = colregs - lam * over
    ok = (arrived >= arrive) & (bad < 0.5)
    score = np.where(ok, score, -np.inf)
    preset = t.keys.index(key(*PRESET))
    none = ~ok.any(axis=0)
    choice = score.argmax(axis=0)
    choice[none] = preset
    return choice


def _row(label: str, f: dict[str, float]) -> str:
    return (f"| {label} | {f['collisions']} | {f['inside_rcol']} | {f['colregs']:.3f} | {f['xt_median_m']:.0f} m | "
            f"{100 * f['arrival']:.1f} % |")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--start", type=int, default=2_000_000)
    ap.add_argument("--course", default="0.25,1,4,16", help="course-weight factors c")
    ap.add_argument("--speed", default="0.25,1,4", help="speed-weight factors p")
    ap.add_argument("--d-safe", default="130,160,190", help="d_safe_m values [m]")
    ap.add_argument("--out", help="save the runs as JSON")
    ap.add_argument("--from", dest="load", help="read the runs from this JSON instead of running")
    ap.add_argument("--lam", type=float, default=0.3, help="the oracle's price of a largest |xt| over 150 m")
    ap.add_argument("--mu", type=float, default=1.0, help="the oracle's price of not arriving")
    ap.add_argument("--cv", action="store_true", help="also the chooser learned from the first observation")
    ap.add_argument("--arrive", default="0.8,0.9", help="the chooser's arrival thresholds (comma list)")
    ap.add_argument("--test", default="", help="also the chooser fitted on all the runs, on these suites "
                    "(comma list of evaluate_seeds.py's: random, imazu, imazu-variants, dnv)")
    ap.add_argument("--test-cache", help="a folder keeping the test suites' runs (SUITE.json)")
    ap.add_argument("--threads", type=int, default=1)
    a = ap.parse_args(argv)
    tests = [x for x in a.test.split(",") if x]
    from training.evaluate_seeds import SUITE_NAMES

    for name in tests:
        if name not in (*SUITE_NAMES, "dnv"):
            ap.error(f"--test {name!r}: one of {', '.join((*SUITE_NAMES, 'dnv'))}")

    def floats(field: str, s: str) -> list[float]:
        try:
            v = [float(x) for x in s.split(",") if x.strip()]
        except ValueError:
            ap.error(f"--{field} {s!r}: a comma list of positive numbers, e.g. 0.25,1,4")
        if not v or any(not np.isfinite(x) or x <= 0 for x in v):
            ap.error(f"--{field} {s!r}: a comma list of positive numbers, e.g. 0.25,1,4")
        return v

    if a.load:
        with open(a.load, encoding="utf-8") as fh:
            data = json.load(fh)
        if not isinstance(data, dict) or not isinstance(data.get("rows"), dict) or key(*PRESET) not in data["rows"]:
            ap.error(f"--from {a.load!r}: not this program's output (it needs the preset's row {key(*PRESET)})")
    else:
        if a.n < 5:
            ap.error(f"--n {a.n}: at least 5 episodes (the chooser's five folds)")
        course, speed, d_safe = floats("course", a.course), floats("speed", a.speed), floats("d-safe", a.d_safe)
        if 1.0 not in course or 1.0 not in speed or 190.0 not in d_safe:
            ap.error("the settings must include the preset's own (course 1, speed 1, d-safe 190)")
        data = run_settings(a.n, a.start, course, speed, d_safe, a.threads)
        if a.out:
            with open(a.out, "w", encoding="utf-8") as fh:
                json.dump(data, fh)
    try:
        t = Table(data)
        if t.n < 5 or t.colregs.ndim != 2:
            raise ValueError
    except (ValueError, TypeError, IndexError):
        ap.error(f"--from {a.load!r}: each setting's rows must be the same {len(FIELDS)} numbers ({', '.join(FIELDS)}) "
                 "for the same 5 or more episodes; make the file with --out")
    print(f"random encounters {data['start']} .. {data['start'] + data['n'] - 1}: {t.n} episodes, "
          f"{len(t.keys)} settings (c, p, d)\n")
    print("| setting (c, p, d) | collisions | inside R_col | COLREGs | median largest \\|xt\\| | arrival |")
    print("|---|---|---|---|---|---|")
    for i, k in enumerate(t.keys):
        print(_row(k + (" (SB-MPC)" if k == key(*PRESET) else ""), t.figures(np.full(t.n, i))))
    print(_row(f"oracle, λ {a.lam:g}, μ {a.mu:g}", t.figures(t.utility(a.lam, a.mu).argmax(axis=0))))
    arrives = floats("arrive", a.arrive)
    if a.cv or tests:
        x = first_observations(scenarios.suite("random", data["n"], data["start"]))
    if a.cv:
        pred = cross_validated_predictions(x, t)
        for arrive in arrives:
            print(_row(f"chooser (5-fold CV), λ {a.lam:g}, P(arrive) ≥ {arrive:g}", t.figures(choose(pred, t, a.lam, arrive))))
    if tests:
        from training.evaluate_seeds import suite

        predict = fit(x, t)
        settings = [tuple(float(v) for v in k.split(",")) for k in t.keys]
        for name in tests:
            scs = suite(name, 200)
            cache = os.path.join(a.test_cache, f"{name}.json") if a.test_cache else None
            if cache and os.path.exists(cache):
                with open(cache, encoding="utf-8") as fh:
                    run = json.load(fh)
            else:
                run = run_settings(len(scs), 0, sorted({c for c, _, _ in settings}), sorted({p for _, p, _ in settings}),
                                   sorted({d for _, _, d in settings}), a.threads, scs=scs)
                if cache:
                    os.makedirs(a.test_cache, exist_ok=True)
                    with open(cache, "w", encoding="utf-8") as fh:
                        json.dump(run, fh)
            tt = Table({"rows": {k: run["rows"][k] for k in t.keys}})
            pred = predict(first_observations(scs))
            print(f"\n{name} ({tt.n} episodes), the chooser fitted on all {t.n} runs above:\n")
            print(_row("SB-MPC (1,1,190)", tt.figures(np.full(tt.n, t.keys.index(key(*PRESET))))))
            for arrive in arrives:
                print(_row(f"chooser, λ {a.lam:g}, P(arrive) ≥ {arrive:g}", tt.figures(choose(pred, tt, a.lam, arrive))))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
