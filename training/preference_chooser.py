#!/usr/bin/env python3
"""A closed-loop chooser of SB-MPC's preferences: it re-chooses at each new detection (issue 30).

    python training/preference_chooser.py --n 1000 --families b4 --out labels.json          # the labels
    python training/preference_chooser.py --from labels.json --seeds 5 --ensemble 5 \\
        --test random,imazu,imazu-variants,dnv                                              # the choosers

The policy acts in the residual ``"preference"`` env (``residual = {"base": "sbmpc:improved", "mode":
"preference"}``, docs/environment.md "Residual actions"): its action scales SB-MPC's course weights by
``c`` and its slow-down weight K_P by ``p``. It chooses among the 12 settings ``c`` in {1/4, 1, 4, 16},
``p`` in {1/4, 1, 4} (:data:`SETTINGS`; ``d_safe_m`` stays the preset's 190 m, which the action cannot
set), holds the chosen action constant, and chooses again at each **detection**: each step whose
observation shows more targets present than the step before (the first step of the episode counts
from none, so an encounter that starts within the observation's 2,500 m is a detection at the reset).
Until its first detection it is SB-MPC (the zero action).

At a detection it predicts, for each setting held from now to the end, the episode's COLREGs overall
score, P(largest |cross-track| > 150 m), P(arrive) and P(a pass inside R_col), with an ensemble of
MLPs (``training/preference_oracle.py``'s :func:`~training.preference_oracle.fit`) from the
Encounter-v2 observation, the setting it holds and the detection's index; it takes the best
``COLREGs − λ·P(xt > 150 m)`` among the settings predicted to arrive with probability ``--arrive``
or more and unlikely to pass inside R_col (:func:`~training.preference_oracle.choose`), SB-MPC's own
setting when none is (session 13's rule, λ 0.2 and 0.8, fixed before this program).

**Labels by branching.** Episodes are deterministic for a scenario, so "the chooser's settings at
detections 1 .. j−1, then setting B at detection j, held to the end" is a replay with an action
schedule (:class:`EventPolicy`; envs copy by re-building, not mid-episode state). Round j runs, for
every training encounter with a j-th detection, the 12 branches at it:

1. round 1: each setting from the first detection (the prefix is SB-MPC, the same for all);
2. round j > 1: the prefix is the choices of the chooser fitted on rounds 1 .. j−1, cross-fitted
   (each encounter's choices by a chooser fitted on the other folds, as at test time); the branch of
   the setting already held is the prefix's own run, not run again.

Every branch is one episode through :func:`colregs_gym.evaluate`, as a user would run the chooser.
The labels stop at ``--rounds`` detections (a later one holds the last choice in them); the
chooser itself chooses at every detection (the index it sees stops at :data:`MAX_INDEX`).

Use training seeds: the default ``--start`` 2 000 000 and the families' 3 000 000 + 10 000·i are
neither the benchmark's 0-199 nor the configs' validation seeds. The figures of session 15 are in
docs/results.md, "A chooser that re-chooses at each detection".
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

if __package__ in (None, ""):
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from colregs_gym import scenarios  # noqa: E402
from colregs_gym.evaluation import evaluate  # noqa: E402
from colregs_gym.metrics import episode_metrics  # noqa: E402
from training import preference_oracle as po  # noqa: E402

#: The env the chooser acts in: SB-MPC with the preference action (docs/environment.md), and
#: Encounter-v2's observation (its default config).
ENV_CONFIG: dict[str, Any] = {"residual": {"base": "sbmpc:improved", "mode": "preference"}}
#: The preference mode's default ranges [lo, hi] of the course and the speed factor (environment.md).
COURSE_RANGE, SPEED_RANGE = (0.25, 16.0), (0.25, 4.0)
#: The settings ``(c, p)`` chosen among: session 13's grid with the preset's d_safe (190 m).
SETTINGS: tuple[tuple[float, float], ...] = tuple((c, p) for c in (0.25, 1.0, 4.0, 16.0) for p in (0.25, 1.0, 4.0))
PRESET = (1.0, 1.0)
#: The episode figures kept per branch: preference_oracle.py's five (the Table's), then the route
#: and effort figures of issue 30's targets.
FIELDS = (*po.FIELDS, "cross_track_after_clear_m", "effort")
#: The detection index the features carry, over this and capped at it (the index 0 the first; a
#: fifth detection looks like a fourth; the labels of three rounds reach the third, index 2).
MAX_INDEX = 3
#: Issue 30's "back within 50 m of the route at the end" [m].
BACK_M = 50.0
#: Named encounter families of the generator: each one's first seed and its settings over the
#: generator's defaults. The first four are session 14's "b4" (docs/results.md), at its seeds;
#: "staggered" (session 15) meets 2-3 targets at TCPAs spread over 60-500 s, so that they come
#: into the observation's 2,500 m one after another (chosen for the re-choice, knowing that DNV's
#: targets come so).
FAMILIES: dict[str, tuple[int, dict[str, Any]]] = {
    "slow-long": (3_000_000, {"own_speed_mps": 5, "tcpa_s": [150, 500], "dcpa_m": [0, 100]}),
    "mid": (3_010_000, {"own_speed_mps": 6.5, "tcpa_s": [60, 300], "dcpa_m": [0, 100]}),
    "fast-long": (3_020_000, {"own_speed_mps": 8, "tcpa_s": [150, 400], "dcpa_m": [0, 100], "max_targets": 2}),
    "dense": (3_030_000, {"own_speed_mps": 7, "tcpa_s": [60, 200], "dcpa_m": [0, 150], "min_targets": 2,
                          "max_targets": 4}),
    "staggered": (3_100_000, {"own_speed_mps": 8, "tcpa_s": [60, 500], "dcpa_m": [0, 100], "min_targets": 2,
                              "max_targets": 3}),
}
FAMILY_SETS = {"b4": ("slow-long", "mid", "fast-long", "dense")}


def action(c: float, p: float) -> np.ndarray:
    """The preference action whose factors are ``(c, p)``: ``a = log(w)/log(hi)`` at or above 1 and
    ``−log(w)/log(lo)`` below (the inverse of environment.md's ``w = hi^a``, ``lo^(−a)``)."""
    def one(w: float, lo: float, hi: float) -> float:
        if not lo <= w <= hi:
            raise ValueError(f"factor {w:g} is outside the preference range [{lo:g}, {hi:g}]")
        return math.log(w) / math.log(hi) if w >= 1.0 else -math.log(w) / math.log(lo)

    return np.array([one(c, *COURSE_RANGE), one(p, *SPEED_RANGE)], dtype=np.float32)


class EventPolicy:
    """An episode policy (``colregs_gym.policies``) in :data:`ENV_CONFIG` that holds one setting and
    may change it at each detection (module doc): ``decide(obs, held, index)`` returns the setting's
    index in :data:`SETTINGS` to hold from there (or None: keep it), where ``held`` is the index held
    so far (None before the first detection: SB-MPC's zero action) and ``index`` the detection's
    (0 the first). It records each detection's ``(step, obs, held, index)`` in ``events``."""

    def __init__(self, decide: Callable[[np.ndarray, int | None, int], int | None], name: str = "chooser",
                 env_config: Mapping[str, Any] | None = None):
        self.decide = decide
        self.name = name
        self.env_config = dict(env_config or ENV_CONFIG)
        self._present = po.present_slots(self.env_config)
        self.events: list[tuple[int, np.ndarray, int | None, int]] = []
        self.start_episode()

    def start_episode(self) -> None:
        self.events = []
        self._held: int | None = None
        self._count = 0
        self._step = 0
        self._action = np.zeros(2, dtype=np.float32)

    def end_episode(self) -> None:
        pass

    def __call__(self, obs: np.ndarray, env: Any = None) -> np.ndarray:
        count = int(np.sum(obs[self._present] == 1.0))
        if count > self._count:
            index = len(self.events)
            self.events.append((self._step, np.array(obs, dtype=np.float64), self._held, index))
            new = self.decide(obs, self._held, index)
            if new is not None:
                self._held = new
                self._action = action(*SETTINGS[new])
        self._count = count
        self._step += 1
        return self._action


def schedule(choices: Sequence[int]) -> Callable[[np.ndarray, int | None, int], int | None]:
    """``decide`` for :class:`EventPolicy` that takes ``choices[j]`` at detection ``j`` and holds the
    last one after."""
    return lambda obs, held, index: choices[index] if index < len(choices) else None


def features(obs: np.ndarray, held: int | None, index: int) -> np.ndarray:
    """The chooser's input at a detection: the observation, the held setting's action (zero: SB-MPC
    before the first detection) and the detection's index over :data:`MAX_INDEX`."""
    a = action(*SETTINGS[held]) if held is not None else np.zeros(2, dtype=np.float32)
    return np.concatenate([np.asarray(obs, dtype=np.float64), a.astype(np.float64), [min(index, MAX_INDEX) / MAX_INDEX]])


def run(sc: Any, choices: Sequence[int]) -> tuple[list[float], list[tuple[int, np.ndarray, int | None, int]]]:
    """One branch: the episode of ``choices`` (:func:`schedule`) through ``colregs_gym.evaluate``; its
    :data:`FIELDS` and its detections."""
    pol = EventPolicy(schedule(choices))
    m = episode_metrics(evaluate(sc, pol))
    return [float(m[f]) for f in FIELDS], pol.events


def keys() -> list[str]:
    """The settings' keys as preference_oracle.py's tables name them (``c,p,190``)."""
    return [po.key(c, p, po.PRESET[2]) for c, p in SETTINGS]


def table(samples: Sequence[Mapping[str, Any]]) -> po.Table:
    """preference_oracle.py's Table of the samples' outcomes, one "episode" a sample."""
    return po.Table({"rows": {k: [s["y"][i][:len(po.FIELDS)] for s in samples] for i, k in enumerate(keys())}})


Predict = Callable[[np.ndarray], np.ndarray]


def fit_samples(samples: Sequence[Mapping[str, Any]], size: int, seed: int) -> Predict:
    """The ensemble (:func:`training.preference_oracle.fit_ensemble`) fitted on the samples."""
    x = np.array([s["x"] for s in samples], dtype=np.float64)
    return po.fit_ensemble(x, table(samples), size, seed)


def choose_one(predict: Predict, x: np.ndarray, lam: float, arrive: float) -> int:
    """The setting the rule (:func:`training.preference_oracle.choose`) takes for one input."""
    t = po.Table({"rows": {k: [[0, 1e9, 0, 0, 1]] for k in keys()}})
    return int(po.choose(predict(x[None, :]), t, lam, arrive)[0])


def labels(scs: Sequence[Any], groups: Sequence[int], rounds: int, lam: float, arrive: float, size: int = 1,
           log: Callable[[str], None] | None = None) -> list[dict[str, Any]]:
    """The branching labels (module doc): one sample per (encounter, round) with ``x`` its
    :func:`features`, ``y`` each setting's :data:`FIELDS` held from that detection, ``scenario`` its
    index and ``round``. ``groups[i]`` is encounter i's fold for the cross-fitted prefixes."""
    samples: list[dict[str, Any]] = []
    # Per encounter: the prefix chosen so far and, per setting, the branch's outcome and detections.
    prefix: list[list[int]] = [[] for _ in scs]
    branches: list[list[tuple[list[float], list[Any]]] | None] = [None for _ in scs]
    for r in range(rounds):
        live = [i for i in range(len(scs))
                if r == 0 or (branches[i] is not None and len(prefix[i]) == r
                              and len(branches[i][prefix[i][-1]][1]) > r)]  # type: ignore[index]
        if not live:
            break
        for n_done, i in enumerate(live):
            sc = scs[i]
            held_run = branches[i][prefix[i][-1]] if r > 0 else None  # type: ignore[index]
            new: list[tuple[list[float], list[Any]]] = []
            for b in range(len(SETTINGS)):
                new.append(held_run if held_run is not None and b == prefix[i][-1] else run(sc, [*prefix[i], b]))
                if b == 0 and len(new[0][1]) <= r:
                    break  # no detection at all (targets never within range): SB-MPC throughout
            if len(new) < len(SETTINGS):
                continue
            step, obs, held, index = new[0][1][r]
            branches[i] = new
            samples.append({"x": features(obs, held, index).tolist(), "y": [y for y, _ in new], "scenario": i,
                            "round": r, "step": step})
            if log and (n_done + 1) % 100 == 0:
                log(f"round {r + 1}: {n_done + 1} / {len(live)} encounters")
        if log:
            log(f"round {r + 1}: {len(live)} encounters branched")
        if r + 1 == rounds:
            break
        # The prefixes' next choice: the chooser of rounds 1 .. r+1, fitted on the other folds.
        fitted = list(samples)
        for f in sorted(set(groups)):
            train = [s for s in fitted if groups[s["scenario"]] != f]
            predict = fit_samples(train, size, 0) if train else None
            for s in fitted:
                if s["round"] == r and groups[s["scenario"]] == f:
                    prefix[s["scenario"]].append(SETTINGS.index(PRESET) if predict is None
                                                 else choose_one(predict, np.array(s["x"]), lam, arrive))
    return samples


class Chooser(EventPolicy):
    """The closed-loop chooser as a policy object for ``colregs_gym.evaluate`` (module doc): at each
    detection (at the first only, with ``once``) it takes the rule's setting for its ensemble's
    prediction (``predict``, :func:`fit_samples`)."""

    def __init__(self, predict: Predict, lam: float = 0.2, arrive: float = 0.8, once: bool = False,
                 name: str = "chooser"):
        def decide(obs: np.ndarray, held: int | None, index: int) -> int | None:
            if once and index > 0:
                return None
            return choose_one(predict, features(obs, held, index), lam, arrive)

        super().__init__(decide, name)


def suite_figures(ms: Sequence[Mapping[str, float]]) -> dict[str, float]:
    """A suite's figures of issue 30's targets from the episodes' :data:`FIELDS` (as dicts)."""
    after = [m["cross_track_after_clear_m"] for m in ms if not math.isnan(m["cross_track_after_clear_m"])]
    return {
        "collisions": int(sum(m["collision"] > 0 for m in ms)),
        "inside_rcol": int(sum((m["collision"] > 0) or m["min_range_m"] < po.R_COL_M for m in ms)),
        "colregs": float(np.mean([m["overall"] for m in ms])),
        "xt_median_m": float(np.median([m["max_cross_track_m"] for m in ms])),
        "arrival": float(np.mean([m["arrived"] for m in ms])),
        "after_clear_median_m": float(np.median(after)) if after else math.nan,
        "after_clear_within": float(np.mean([a <= BACK_M for a in after])) if after else math.nan,
        "effort_s": float(np.mean([m["effort"] for m in ms])),
    }


def best_branch(branches: Sequence[tuple[list[float], Any]], lam: float, mu: float = 1.0) -> int:
    """The branch (one per setting) of the best utility in hindsight: preference_oracle.py's
    ``Table.utility`` of their :data:`FIELDS`."""
    return int(table([{"y": [y for y, _ in branches]}]).utility(lam, mu)[:, 0].argmax())


def oracle_figures(scs: Sequence[Any], lam: float, mu: float = 1.0, rounds: int = 1) -> dict[str, float]:
    """:func:`suite_figures` of the hindsight oracle: per episode the setting with the best
    :func:`utility`, held from the first detection; with ``rounds`` > 1 it chooses again in
    hindsight at each of the next detections (the 12 branches from there, the setting held so far
    among them, so the utility never falls), up to ``rounds`` detections in all."""
    out = []
    for sc in scs:
        branches = [run(sc, [b]) for b in range(len(SETTINGS))]
        prefix: list[int] = []
        for r in range(rounds):
            best = best_branch(branches, lam, mu)
            prefix.append(best)
            held = branches[best]
            if r + 1 == rounds or len(held[1]) <= r + 1:
                break
            branches = [held if b == best else run(sc, [*prefix, b]) for b in range(len(SETTINGS))]
        out.append(dict(zip(FIELDS, held[0], strict=True)))
    return suite_figures(out)


def cross_validated(samples: Sequence[Mapping[str, Any]], folds: int = 5, size: int = 1) -> np.ndarray:
    """Out-of-fold predictions ``[4, setting, sample]``: the samples of encounter ``i`` (all its
    detections) predicted by :func:`fit_samples` on the encounters of the other folds (``i mod folds``)."""
    x = np.array([s["x"] for s in samples], dtype=np.float64)
    fold = np.array([s["scenario"] % folds for s in samples])
    pred = np.zeros((4, len(SETTINGS), len(samples)))
    for f in range(folds):
        train = [s for s, g in zip(samples, fold, strict=True) if g != f]
        if train and np.any(fold == f):
            pred[:, :, fold == f] = fit_samples(train, size, 0)(x[fold == f])
    return pred


def held_setting(sample: Mapping[str, Any]) -> int:
    """The setting a sample's detection held (its features' action; SB-MPC's at the first)."""
    a = np.array(sample["x"][-3:-1])
    return int(np.argmin([np.abs(a - action(*st)).sum() for st in SETTINGS]))


def _metrics(scs: Sequence[Any], policy: Any) -> list[dict[str, float]]:
    out = []
    for sc in scs:
        m = episode_metrics(evaluate(sc, policy))
        out.append({f: float(m[f]) for f in FIELDS})
    return out


def _row(label: str, f: Mapping[str, float], vo_effort: float) -> str:
    return (f"| {label} | {f['collisions']} | {f['inside_rcol']} | {f['colregs']:.3f} | {f['xt_median_m']:.0f} m | "
            f"{100 * f['arrival']:.1f} % | {f['after_clear_median_m']:.2f} m ({100 * f['after_clear_within']:.0f} %) | "
            f"{f['effort_s']:.0f} s ({f['effort_s'] / vo_effort:.2f}×) |")


def _summary(label: str, fs: Sequence[Mapping[str, float]], vo_effort: float) -> str:
    def cell(field: str, scale: float, fmt: str) -> str:
        return po.iqm_cell([f[field] for f in fs], fmt, scale)

    eff = po.iqm_cell([f["effort_s"] / vo_effort for f in fs], ".2f", unit="×")
    return (f"| {label} | {sum(f['collisions'] for f in fs)} | {sum(f['inside_rcol'] for f in fs)} | "
            f"{cell('colregs', 1, '.3f')} | {cell('xt_median_m', 1, '.0f')} m | {cell('arrival', 100, '.1f')} % | "
            f"{cell('after_clear_median_m', 1, '.2f')} m | {eff} |")


HEADER = ("| policy | collisions | inside R_col | COLREGs | median largest \\|xt\\| | arrival | "
          "\\|xt\\| 60 s after clear, median (share ≤ 50 m) | effort (× vo:improved's) |\n|---|---|---|---|---|---|---|---|")


def training_scenarios(n: int, start: int, families: Sequence[str], n_family: int) -> tuple[list[Any], list[str]]:
    """The training encounters: ``n`` default ones from ``start``, then ``n_family`` of each family
    (:data:`FAMILIES`, from its first seed); with each one's family name."""
    scs = list(scenarios.suite("random", n, start)) if n else []
    names = ["default"] * n
    for name in families:
        first, config = FAMILIES[name]
        scs += list(scenarios.suite("random", n_family, first, config))
        names += [name] * n_family
    return scs, names


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=int, default=600, help="default random training encounters")
    ap.add_argument("--start", type=int, default=2_000_000, help="their first seed")
    ap.add_argument("--families", default="b4", help="families of the generator added (comma list of "
                    f"{', '.join(FAMILIES)}, or b4 for all four; '' for none)")
    ap.add_argument("--n-family", type=int, default=200, help="encounters of each family")
    ap.add_argument("--rounds", type=int, default=3, help="detections branched at (the later hold)")
    ap.add_argument("--out", help="save the labels as JSON")
    ap.add_argument("--from", dest="load", help="read the labels from this JSON instead of running")
    ap.add_argument("--lam", type=float, default=0.2, help="the rule's price of P(largest |xt| > 150 m)")
    ap.add_argument("--arrive", type=float, default=0.8, help="the rule's arrival threshold")
    ap.add_argument("--ensemble", type=int, default=5, help="fits averaged per chooser")
    ap.add_argument("--prefix-ensemble", type=int, default=1, help="fits averaged per chooser of the prefixes")
    ap.add_argument("--seeds", type=int, default=5, help="choosers on the test suites (fit seeds s*ensemble ..)")
    ap.add_argument("--test", default="", help="suites run through colregs_gym.evaluate with the choosers "
                    "(comma list of random, imazu, imazu-variants, dnv)")
    ap.add_argument("--cv", default="", help="also the rule's figures, 5-fold cross-validated over the training "
                    "encounters, at these λ (comma list), per kind of sample (default family, other families, "
                    "later detections) beside holding and the hindsight best")
    ap.add_argument("--once", action="store_true", help="also each chooser choosing at the first detection only")
    ap.add_argument("--oracle", action="store_true", help="also the hindsight oracle on each test suite: each "
                    "episode's best setting by preference_oracle.py's utility (μ 1), held from the first detection, "
                    "and again at each of the next detections up to --rounds in all; each run through "
                    "colregs_gym.evaluate (12 runs a detection)")
    a = ap.parse_args(argv)
    from training.evaluate_seeds import SUITE_NAMES, suite

    tests = [x for x in a.test.split(",") if x]
    for name in tests:
        if name not in (*SUITE_NAMES, "dnv"):
            ap.error(f"--test {name!r}: one of {', '.join((*SUITE_NAMES, 'dnv'))}")
    fams = [f for f in a.families.split(",") if f]
    fams = [g for f in fams for g in FAMILY_SETS.get(f, (f,))]
    for f in fams:
        if f not in FAMILIES:
            ap.error(f"--families {a.families!r}: {f!r} is not one of {', '.join(FAMILIES)} or b4")
    for name in ("ensemble", "prefix_ensemble", "seeds", "rounds"):
        if getattr(a, name) < 1:
            ap.error(f"--{name.replace('_', '-')} {getattr(a, name)}: an integer >= 1")
    if not 0.0 <= a.arrive <= 1.0:
        ap.error(f"--arrive {a.arrive}: a probability in [0, 1]")
    try:
        cv_lams = [float(v) for v in a.cv.split(",") if v.strip()]
        if any(not math.isfinite(v) or v < 0 for v in cv_lams):
            raise ValueError
    except ValueError:
        ap.error(f"--cv {a.cv!r}: a comma list of λ >= 0, e.g. 0.2,0.5")

    def log(s: str) -> None:
        print(s, file=sys.stderr, flush=True)

    if a.load:
        try:
            with open(a.load, encoding="utf-8") as fh:
                data = json.load(fh)
            samples = data["samples"]
            if not samples or any(len(s["y"]) != len(SETTINGS) or any(len(y) != len(FIELDS) for y in s["y"]) for s in samples):
                raise ValueError("a sample without each setting's figures")
        except (OSError, ValueError, KeyError, TypeError) as e:
            ap.error(f"--from {a.load!r}: not this program's labels ({e}); make them with --out")
    else:
        if a.n < 0 or a.n_family < 0 or a.n + a.n_family * len(fams) < 10:
            ap.error(f"--n {a.n}, --n-family {a.n_family}: at least 10 training encounters in all")
        scs, names = training_scenarios(a.n, a.start, fams, a.n_family)
        groups = [i % 5 for i in range(len(scs))]
        samples = labels(scs, groups, a.rounds, a.lam, a.arrive, a.prefix_ensemble, log=log)
        data = {"n": a.n, "start": a.start, "families": fams, "n_family": a.n_family, "rounds": a.rounds,
                "lam": a.lam, "arrive": a.arrive, "settings": [list(s) for s in SETTINGS], "fields": list(FIELDS),
                "family_of": names, "samples": samples}
        if a.out:
            with open(a.out, "w", encoding="utf-8") as fh:
                json.dump(data, fh)
    by_round: dict[int, int] = {}
    for s in samples:
        by_round[s["round"]] = by_round.get(s["round"], 0) + 1
    print(f"{len(samples)} samples: " + ", ".join(f"detection {r + 1}: {k}" for r, k in sorted(by_round.items())))
    if cv_lams:
        pred = cross_validated(samples, size=a.ensemble)
        family_of = data.get("family_of") or []
        kinds = {"default family, first detection": lambda s: s["round"] == 0 and family_of[s["scenario"]] == "default",
                 "other families, first detection": lambda s: s["round"] == 0 and family_of[s["scenario"]] != "default",
                 "later detections": lambda s: s["round"] > 0}
        print(f"\n5-fold cross-validated over the training encounters (ensembles of {a.ensemble}), "
              f"P(arrive) ≥ {a.arrive:g}:\n")
        print("| samples | choice | collisions | inside R_col | COLREGs | median largest \\|xt\\| | arrival |")
        print("|---|---|---|---|---|---|---|")
        for kind, keep in kinds.items():
            idx = [i for i, s in enumerate(samples) if keep(s)]
            if not idx:
                continue
            t = table([samples[i] for i in idx])
            rows = [("held (SB-MPC at the first)", np.array([held_setting(samples[i]) for i in idx])),
                    ("hindsight best, λ 0.2, μ 1", t.utility(0.2, 1.0).argmax(axis=0))]
            rows += [(f"rule, λ {lam:g}", po.choose(pred[:, :, idx], t, lam, a.arrive)) for lam in cv_lams]
            for label, choice in rows:
                f = t.figures(choice)
                print(f"| {kind} ({t.n}) | {label} | {f['collisions']} | {f['inside_rcol']} | {f['colregs']:.3f} | "
                      f"{f['xt_median_m']:.0f} m | {100 * f['arrival']:.1f} % |")
    if not tests:
        return 0
    predicts = [fit_samples(samples, a.ensemble, s * a.ensemble) for s in range(a.seeds)]
    for name in tests:
        scs = suite(name, 200)
        sb = _metrics(scs, po.PRESET_NAME)
        vo = _metrics(scs, "vo:improved")
        vo_effort = suite_figures(vo)["effort_s"]
        print(f"\n{name} ({len(scs)} episodes, each through colregs_gym.evaluate; λ {a.lam:g}, P(arrive) ≥ {a.arrive:g}, "
              f"ensembles of {a.ensemble}):\n")
        print(HEADER)
        print(_row("sbmpc:improved", suite_figures(sb), vo_effort))
        print(_row("vo:improved", suite_figures(vo), vo_effort))
        if a.oracle:
            print(_row(f"oracle in hindsight at up to {a.rounds} detection(s), λ {a.lam:g}, μ 1",
                       oracle_figures(scs, a.lam, rounds=a.rounds), vo_effort), flush=True)
        for once in ((False, True) if a.once else (False,)):
            label = "at the first detection only" if once else "at each detection"
            fs = []
            for s, predict in enumerate(predicts):
                fs.append(suite_figures(_metrics(scs, Chooser(predict, a.lam, a.arrive, once))))
                print(_row(f"chooser seed {s}, {label}", fs[-1], vo_effort), flush=True)
            if a.seeds > 1:
                print(_summary(f"IQM of {a.seeds} choosers [95 % CI], {label}", fs, vo_effort), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
