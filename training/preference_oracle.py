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

``--at detection`` shows the chooser the observation at the first detection of a target instead of
the one at the reset (an encounter that starts beyond the observation's 2,500 m shows nothing at the
reset); ``--ensemble N`` averages N fits; ``--seeds S`` reports S such choosers (seeds 0..).
``--random-config`` runs other encounter families of the generator (e.g. another own speed), and
``--from a.json,b.json`` merges runs of the same settings on different encounters, to fit the chooser
on more than one family.

The figures of sessions 13 and 14 are in docs/results.md ("Choosing SB-MPC's preferences").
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
                 threads: int = 1, scs: list[Any] | None = None,
                 random_config: dict[str, Any] | None = None) -> dict[str, Any]:
    """Every setting's per-episode figures on random encounters ``start .. start+n-1`` with the
    generator settings ``random_config`` over its defaults (or on ``scs``)."""
    scs = scenarios.suite("random", n, start, random_config) if scs is None else scs
    rows: dict[str, list[list[float]]] = {}
    for c, p, d in itertools.product(course, speed, d_safe):
        policy = PRESET_NAME if (c, p, d) == PRESET else baseline(PRESET_NAME, **overrides(c, p, d))
        ms = [episode_metrics(e) for e in evaluate_many(scs, policy, threads=threads)]
        rows[key(c, p, d)] = [[float(m[f]) for f in FIELDS] for m in ms]
        print(f"ran {key(c, p, d)}", file=sys.stderr, flush=True)
    return {"n": n, "start": start, "random_config": dict(random_config or {}), "rows": rows}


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


#: When the chooser looks (``--at``): at the reset, or at the first step whose observation shows a
#: target (some slot's ``targetN.present`` is 1; until then the own ship follows its route at the
#: zero action).
AT = ("first", "detection")


def present_slots(config: dict[str, Any]) -> list[int]:
    """The indices of the targets' ``present`` flags in the observation of the env config ``config``."""
    from colregs_gym import _core

    return [i for i, (name, *_) in enumerate(_core.obs_features(config)) if name.endswith(".present")]


def first_observations(scs: list[Any], at: str = "first") -> np.ndarray:
    """The Encounter-v2 observation of each scenario at the reset (``at="first"``) or at its first
    detection (:data:`AT`; a scenario whose targets never enter the observation: its last one)."""
    import gymnasium as gym

    import colregs_gym  # noqa: F401  (registers the envs)
    from colregs_gym.env import ColregsEnv

    kwargs: dict[str, Any] = dict(gym.spec("colregs_gym/Encounter-v2").kwargs)
    present = present_slots(kwargs)
    out = []
    for sc in scs:
        cfg: dict[str, Any] = kwargs | {"source": {"type": "fixed", "scenario": sc.data}}
        env = ColregsEnv(**cfg)
        obs, _ = env.reset(seed=0)
        zero = np.zeros(env.action_space.shape or (), dtype=np.float32)  # a Box: its shape
        done = False
        while at == "detection" and not done and not np.any(obs[present] == 1.0):
            obs, _, term, trunc, _ = env.step(zero)
            done = term or trunc
        out.append(obs)
    return np.asarray(out, dtype=np.float64)


def observations(data: dict[str, Any], at: str) -> np.ndarray:
    """:func:`first_observations` of a run's encounters (its ``start``, ``n`` and ``random_config``;
    a merged run, :func:`merge`: each part's in turn)."""
    parts = data.get("parts", [data])
    return np.concatenate([first_observations(scenarios.suite("random", d["n"], d["start"], d.get("random_config") or None), at)
                           for d in parts])


def merge(runs: list[dict[str, Any]]) -> dict[str, Any]:
    """Runs of the same settings on different encounters as one (their episodes in turn)."""
    keys = list(runs[0]["rows"])
    for r in runs[1:]:
        if sorted(r["rows"]) != sorted(keys):
            raise ValueError("the files ran different settings")
    if len(runs) == 1:
        return runs[0]
    return {"n": sum(r["n"] for r in runs), "start": runs[0]["start"], "parts": runs,
            "rows": {k: [row for r in runs for row in r["rows"][k]] for k in keys}}


def restrict(data: dict[str, Any], course: list[float] | None = None, speed: list[float] | None = None,
             d_safe: list[float] | None = None) -> dict[str, Any]:
    """The runs of only the settings ``(c, p, d)`` with ``c`` in ``course``, ``p`` in ``speed`` and ``d``
    in ``d_safe`` (None: any), in the file's order; every value asked for must be in the file, and the
    preset's own setting must stay (the chooser's fallback and the comparison)."""
    keep = {}
    for k, v in data["rows"].items():
        try:
            c, p, d = (float(x) for x in k.split(","))
        except ValueError:
            raise ValueError(f"setting {k!r} is not 'c,p,d'; make the file with --out") from None
        if all(vs is None or x in vs for x, vs in ((c, course), (p, speed), (d, d_safe))):
            keep[k] = v
    if key(*PRESET) not in keep:
        raise ValueError(f"the settings kept leave out the preset's own {key(*PRESET)}; keep course 1, speed 1 and d-safe 190")
    kept = [tuple(float(x) for x in k.split(",")) for k in keep]
    for i, (name, vs) in enumerate((("course", course), ("speed", speed), ("d-safe", d_safe))):
        for x in vs or []:
            if x not in {s[i] for s in kept}:
                ran = sorted({float(k.split(",")[i]) for k in data["rows"]})
                raise ValueError(f"--{name} {x:g} was not run (the file has {', '.join(f'{r:g}' for r in ran)})")
    return data | {"rows": keep}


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


def fit_ensemble(x: np.ndarray, t: Table, size: int = 1, seed: int = 0) -> Callable[[np.ndarray], np.ndarray]:
    """The mean prediction of ``size`` fits (:func:`fit`) with seeds ``seed .. seed+size-1``."""
    fns = [fit(x, t, seed=seed + i) for i in range(size)]
    return lambda z: np.mean([f(z) for f in fns], axis=0)


def cross_validated_predictions(x: np.ndarray, t: Table, folds: int = 5, seed: int = 0, size: int = 1) -> np.ndarray:
    """Out-of-fold predictions ``[4, setting, episode]`` (:func:`fit_ensemble` on the other folds)."""
    pred = np.zeros((4, len(t.keys), t.n))
    fold = np.arange(t.n) % folds
    for f in range(folds):
        tr, te = fold != f, fold == f
        sub = Table({"rows": {k: [r for r, m in zip(v, tr, strict=True) if m] for k, v in zip(t.keys, t.raw, strict=True)}})
        pred[:, :, te] = fit_ensemble(x[tr], sub, size, seed)(x[te])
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


def iqm_cell(values: list[float], fmt: str, scale: float = 1.0, unit: str = "") -> str:
    """``IQM<unit> [lo, hi]`` of ``values`` times ``scale``: rliable's IQM with its 95 %
    stratified-bootstrap interval (``training.stats.iqm_ci``), each number formatted with ``fmt``."""
    from training.stats import iqm_ci

    m, lo, hi = (scale * v for v in iqm_ci(values, reps=2000))
    return f"{m:{fmt}}{unit} [{lo:{fmt}}, {hi:{fmt}}]"


def _summary(label: str, fs: list[dict[str, float]]) -> str:
    """The IQM over choosers of each figure with rliable's 95 % stratified-bootstrap interval; the
    collisions and passes inside R_col summed."""
    def cell(field: str, scale: float, fmt: str) -> str:
        return iqm_cell([f[field] for f in fs], fmt, scale)

    return (f"| {label} | {sum(f['collisions'] for f in fs)} | {sum(f['inside_rcol'] for f in fs)} | "
            f"{cell('colregs', 1, '.3f')} | {cell('xt_median_m', 1, '.0f')} m | {cell('arrival', 100, '.1f')} % |")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--start", type=int, default=2_000_000)
    ap.add_argument("--course", help="course-weight factors c (default 0.25,1,4,16); with --from, keep only "
                    "the loaded settings with these")
    ap.add_argument("--speed", help="speed-weight factors p (default 0.25,1,4); with --from, the same")
    ap.add_argument("--d-safe", help="d_safe_m values [m] (default 130,160,190); with --from, the same (e.g. 190: "
                    "the settings the residual's preference action can set)")
    ap.add_argument("--random-config", default="{}", help="the generator's settings over its defaults for the "
                    "run, a JSON object, e.g. '{\"own_speed_mps\": 5}' (docs/scenarios.md)")
    ap.add_argument("--out", help="save the runs as JSON")
    ap.add_argument("--from", dest="load", help="read the runs from this JSON instead of running (a comma list: "
                    "runs of the same settings on other encounters, merged)")
    ap.add_argument("--at", default="first", choices=AT, help="the chooser's observation: at the reset or at "
                    "the first detection of a target")
    ap.add_argument("--ensemble", type=int, default=1, help="the chooser's prediction: the mean of this many fits")
    ap.add_argument("--seeds", type=int, default=1, help="choosers fitted with seeds 0.., each an ensemble "
                    "(seeds s*ensemble ..): each one's row on the test suites")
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

    for name, v in (("ensemble", a.ensemble), ("seeds", a.seeds)):
        if v < 1:
            ap.error(f"--{name} {v}: an integer >= 1")
    try:
        random_config = json.loads(a.random_config)
        if not isinstance(random_config, dict):
            raise ValueError
        scenarios.random(a.start, **random_config)  # the generator checks every setting, by name
    except ValueError as e:
        ap.error(f"--random-config {a.random_config!r}: a JSON object of the random generator's settings "
                 f"(docs/scenarios.md, e.g. '{{\"own_speed_mps\": 5}}'): {e}")
    if a.load:
        runs = []
        for path in a.load.split(","):
            try:
                with open(path, encoding="utf-8") as fh:
                    data = json.load(fh)
            except (OSError, ValueError) as e:
                ap.error(f"--from {path!r}: cannot read it as JSON ({e}); give files made with --out")
            if not isinstance(data, dict) or not isinstance(data.get("rows"), dict) or key(*PRESET) not in data["rows"]:
                ap.error(f"--from {path!r}: not this program's output (it needs the preset's row {key(*PRESET)})")
            if not all(isinstance(data.get(k), int) and data[k] >= 0 for k in ("n", "start")):
                ap.error(f"--from {path!r}: not this program's output (it needs `n` and `start`, the encounters it ran)")
            runs.append(data)
        try:
            data = merge(runs)
        except ValueError as e:
            ap.error(f"--from {a.load!r}: {e}; merge only runs of the same --course, --speed and --d-safe")
        grid = {name: floats(name, v) for name, v in (("course", a.course), ("speed", a.speed), ("d-safe", a.d_safe))
                if v is not None}
        try:
            data = restrict(data, grid.get("course"), grid.get("speed"), grid.get("d-safe"))
        except ValueError as e:
            ap.error(f"--from {a.load!r}: {e}")
    else:
        if a.n < 5:
            ap.error(f"--n {a.n}: at least 5 episodes (the chooser's five folds)")
        course, speed, d_safe = (floats(name, v or default) for name, v, default in (
            ("course", a.course, "0.25,1,4,16"), ("speed", a.speed, "0.25,1,4"), ("d-safe", a.d_safe, "130,160,190")))
        if 1.0 not in course or 1.0 not in speed or 190.0 not in d_safe:
            ap.error("the settings must include the preset's own (course 1, speed 1, d-safe 190)")
        data = run_settings(a.n, a.start, course, speed, d_safe, a.threads, random_config=random_config)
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
    for d in data.get("parts", [data]):
        print(f"random encounters {d['start']} .. {d['start'] + d['n'] - 1}"
              + (f" with {json.dumps(d['random_config'])}" if d.get("random_config") else "") + f": {d['n']} episodes")
    print(f"{t.n} episodes, {len(t.keys)} settings (c, p, d)\n")
    print("| setting (c, p, d) | collisions | inside R_col | COLREGs | median largest \\|xt\\| | arrival |")
    print("|---|---|---|---|---|---|")
    for i, k in enumerate(t.keys):
        print(_row(k + (" (SB-MPC)" if k == key(*PRESET) else ""), t.figures(np.full(t.n, i))))
    print(_row(f"oracle, λ {a.lam:g}, μ {a.mu:g}", t.figures(t.utility(a.lam, a.mu).argmax(axis=0))))
    arrives = floats("arrive", a.arrive)
    if a.cv or tests:
        x = observations(data, a.at)
    if a.cv:
        pred = cross_validated_predictions(x, t, size=a.ensemble)
        for arrive in arrives:
            print(_row(f"chooser (5-fold CV), λ {a.lam:g}, P(arrive) ≥ {arrive:g}", t.figures(choose(pred, t, a.lam, arrive))))
    if tests:
        from training.evaluate_seeds import suite

        predicts = [fit_ensemble(x, t, a.ensemble, s * a.ensemble) for s in range(a.seeds)]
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
            xs = first_observations(scs, a.at)
            print(f"\n{name} ({tt.n} episodes), the chooser fitted on all {t.n} runs above (observation at {a.at}"
                  + (f", an ensemble of {a.ensemble}" if a.ensemble > 1 else "") + "):\n")
            print(_row("SB-MPC (1,1,190)", tt.figures(np.full(tt.n, t.keys.index(key(*PRESET))))))
            print(_row(f"oracle (hindsight), λ {a.lam:g}, μ {a.mu:g}", tt.figures(tt.utility(a.lam, a.mu).argmax(axis=0))))
            per_seed: dict[float, list[dict[str, float]]] = {arrive: [] for arrive in arrives}
            for s, predict in enumerate(predicts):
                pred = predict(xs)
                for arrive in arrives:
                    label = f"chooser{f' seed {s}' if a.seeds > 1 else ''}, λ {a.lam:g}, P(arrive) ≥ {arrive:g}"
                    per_seed[arrive].append(tt.figures(choose(pred, tt, a.lam, arrive)))
                    print(_row(label, per_seed[arrive][-1]))
            if a.seeds > 1:
                for arrive, fs in per_seed.items():
                    print(_summary(f"IQM of {a.seeds} choosers [95 % CI], P(arrive) ≥ {arrive:g}", fs))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
