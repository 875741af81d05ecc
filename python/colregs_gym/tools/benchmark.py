"""``colregs-gym benchmark``: every method on the built-in suites, as tables, CSV, JSON and plots.

Suites: ``thesis`` (the five Chapter 6 situations), ``imazu`` (the 22 cases) and ``random`` (N seeded
encounters of 1-3 targets, seeds ``seed .. seed+N-1``). Methods: pure path following, VO and SBG in
their thesis and improved presets, and optionally a trained SB3 model.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import os
import sys
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any

import numpy as np

from .. import scenarios
from ..episode import Episode
from ..evaluation import evaluate_many
from ..metrics import RULES, episode_metrics, score_losses
from ..scenarios import Scenario
from ..sim import Policy
from .progress import Progress

__all__ = ["DEFAULT_METHODS", "SUITES", "DEFAULT_SUITES", "COASTAL_RANDOM", "COASTAL_RANDOM_CONFIG", "suite_scenarios", "run_benchmark", "summarise", "format_table", "format_markdown"]

DEFAULT_METHODS = ("los", "vo:thesis", "vo:improved", "sbg:thesis", "sbg:improved", "sbmpc")
#: The suites run when none are named (the open-sea ones; ``coastal`` is asked for by name).
DEFAULT_SUITES = ("thesis", "imazu", "random")
#: The suites and their scenarios: :data:`colregs_gym.scenarios.SUITES`, :func:`colregs_gym.scenarios.suite`.
SUITES = scenarios.SUITES
COASTAL_RANDOM = scenarios.COASTAL_RANDOM
COASTAL_RANDOM_CONFIG = scenarios.COASTAL_RANDOM_CONFIG
suite_scenarios = scenarios.suite


def _run_method(
    method: str | Policy, scs: list[Scenario], threads: int, model_runner: Callable | None, progress: Progress,
    label: str, backend: str = "local", address: str | None = None,
) -> list[Episode]:
    eps: list[Episode] = []
    if backend == "ray":
        from . import ray_backend

        return ray_backend.benchmark_method(method, scs, model_runner, lambda k: progress.update(k, label), address)
    if isinstance(method, str) and method.startswith("model:"):
        if model_runner is None:
            raise ValueError("a model method needs a model runner")
        for s in scs:
            eps.append(model_runner(s))
            progress.update(1, label)
        return eps
    chunk = max(4, 4 * (threads or os.cpu_count() or 1))
    for i in range(0, len(scs), chunk):
        part = scs[i : i + chunk]
        eps.extend(evaluate_many(part, method, threads=threads))
        progress.update(len(part), label)
    return eps


def run_benchmark(
    suites: Sequence[str] = DEFAULT_SUITES,
    methods: Sequence[str] = DEFAULT_METHODS,
    n_random: int = 100,
    seed: int = 0,
    threads: int = 0,
    model_runner: Callable[[Scenario], Episode] | None = None,
    model_name: str = "model",
    progress: bool = True,
    random_config: dict | None = None,
    backend: str = "local",
    address: str | None = None,
    variants: Mapping[str, Policy] | None = None,
) -> dict[str, Any]:
    """Runs every method on every suite; returns ``{"rows": per-episode metrics, "episodes": ...,
    "seconds", "episodes_per_s"}``. ``random_config`` overrides the random generator's settings for
    the random suite. ``backend="ray"`` runs the episodes as Ray tasks (:mod:`colregs_gym.tools.ray_backend`;
    ``address`` an existing cluster, none starts a local Ray), with the same rows. ``variants``:
    baselines with parameter overrides, run after ``methods`` under their labels, e.g.
    ``{"sbmpc:share": Policy("sbmpc:improved", stand_on_speed_share=1/6)}`` (the parameters are
    checked before any episode runs)."""
    variants = dict(variants or {})
    taken = set(methods) | set(scenarios._core.policy_names())
    for label, pol in variants.items():
        if not isinstance(pol, Policy):
            raise scenarios._core.invalid_value(f"variants[{label!r}]", repr(pol), "a colregs_gym.Policy")
        if not isinstance(label, str) or not label or label in taken or label.startswith("model:"):
            raise scenarios._core.invalid_value(
                "variants", repr(label), "a label that is neither a policy name, a method given nor 'model:...'"
            )
        scenarios._core.PilotCore(pol.name, pol.params or None)  # refuses a bad name or parameter by name
    if backend not in ("local", "ray"):
        raise scenarios._core.unknown_name("backend", str(backend), "local, ray")
    if address is not None and backend != "ray":
        raise scenarios._core.invalid_value("address", repr(address), "only with backend 'ray'")
    if random_config is not None and "random" not in suites:
        raise scenarios._core.invalid_value(
            "random_config", f"given with suites {list(suites)}", "only with the random suite"
        )
    plan = [(suite, suite_scenarios(suite, n_random, seed, random_config)) for suite in suites]
    all_methods = list(methods) + list(variants) + ([f"model:{model_name}"] if model_runner is not None else [])
    total = sum(len(scs) for _, scs in plan) * len(all_methods)
    if backend == "ray":
        from . import ray_backend

        ray_backend.init(address)  # before the clock starts
    t0 = time.monotonic()
    bar = Progress(total, progress)
    rows: list[dict[str, Any]] = []
    episodes: dict[tuple[str, str], list[Episode]] = {}
    try:
        for suite, scs in plan:
            for method in all_methods:
                eps = _run_method(variants.get(method, method), scs, threads, model_runner, bar, f"{suite} / {method}",
                                  backend, address)
                if method in variants:  # plots and reports name an episode by its policy
                    eps = [dataclasses.replace(ep, policy=method) for ep in eps]
                episodes[(suite, method)] = eps
                for ep in eps:
                    m = episode_metrics(ep)
                    m["suite"], m["method"] = suite, method
                    rows.append(m)
    finally:
        bar.close()
    secs = time.monotonic() - t0
    return {"rows": rows, "episodes": episodes, "suites": list(suites), "methods": all_methods, "seconds": secs,
            "episodes_per_s": total / secs if secs > 0 else math.inf}


def _nanmean(x: Iterable[float]) -> float:
    a = np.array([v for v in x if not math.isnan(v)], dtype=float)
    return float(a.mean()) if a.size else math.nan


def _nanmedian(x: Iterable[float]) -> float:
    a = np.array([v for v in x if not math.isnan(v)], dtype=float)
    return float(np.median(a)) if a.size else math.nan


def _nanmin(x: Iterable[float]) -> float:
    a = np.array([v for v in x if not math.isnan(v)], dtype=float)
    return float(a.min()) if a.size else math.nan


def summarise(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per (suite, method): rates, medians, means and worst cases."""
    out = []
    # Suites in their built-in order, methods in the order they ran.
    order = {m: i for i, m in enumerate(dict.fromkeys(r["method"] for r in rows))}
    keys = sorted(
        {(r["suite"], r["method"]) for r in rows},
        key=lambda k: (SUITES.index(k[0]) if k[0] in SUITES else len(SUITES), order[k[1]]),
    )
    for suite, method in keys:
        rs = [r for r in rows if r["suite"] == suite and r["method"] == method]
        mr = np.array([r["min_range_m"] for r in rs if math.isfinite(r["min_range_m"])])
        s: dict[str, Any] = {
            "suite": suite,
            "method": method,
            "episodes": len(rs),
            "collision_rate": float(np.mean([r["collision"] for r in rs])),
            "grounding_rate": float(np.mean([r.get("grounding", False) for r in rs])),
            "goal_rate": float(np.mean([r["goal"] for r in rs])),
            "min_range_median_m": float(np.median(mr)) if mr.size else math.nan,
            "min_range_worst_m": float(mr.min()) if mr.size else math.nan,
            "overall_mean": _nanmean(r["overall"] for r in rs),
            "overall_worst": _nanmin(r["overall"] for r in rs),
        }
        for rule in RULES:
            s[f"{rule}_mean"] = _nanmean(r[rule] for r in rs)
            s[f"{rule}_worst"] = _nanmin(r[rule] for r in rs)
        s["arrival_rate"] = float(np.mean([r["arrived"] for r in rs]))
        s["max_cross_track_mean_m"] = _nanmean(r["max_cross_track_m"] for r in rs)
        s["max_cross_track_median_m"] = _nanmedian(r["max_cross_track_m"] for r in rs)
        s["mean_cross_track_median_m"] = _nanmedian(r["mean_abs_cross_track_m"] for r in rs)
        after = [r["cross_track_after_clear_m"] for r in rs if not math.isnan(r["cross_track_after_clear_m"])]
        s["cross_track_after_clear_median_m"] = float(np.median(after)) if after else math.nan
        s["cross_track_after_clear_n"] = len(after)
        s["time_to_goal_mean_s"] = _nanmean(r["time_to_goal_s"] for r in rs)
        s["wiggles_mean"] = _nanmean(float(r["wiggles"]) for r in rs if r["wiggles"] >= 0)
        s["effort_mean"] = _nanmean(r["effort"] for r in rs)
        s["rule18_required"] = int(sum(r.get("rule18_required", 0) for r in rs))
        s["rule18_kept_clear"] = int(sum(r.get("rule18_kept_clear", 0) for r in rs))
        out.append(s)
    return out


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return "—" if math.isnan(v) else f"{v:.3g}" if abs(v) < 1000 else f"{v:.0f}"
    return str(v)


#: Table columns: (summary key, plain-text header, Markdown header).
_COLUMNS = (
    [
        ("method", "method", "method"),
        ("episodes", "n", "n"),
        ("collision_rate", "coll", "collision rate"),
        ("grounding_rate", "ground", "grounding rate"),
        ("min_range_median_m", "dmin med", "d_min median [m]"),
        ("min_range_worst_m", "dmin worst", "d_min worst [m]"),
        ("overall_mean", "COLREGs", "COLREGs overall (mean)"),
        ("overall_worst", "worst", "overall (worst)"),
    ]
    + [(f"{r}_mean", f"{r} (worst)", f"{r} mean (worst)") for r in RULES]
    + [
        ("arrival_rate", "arrive", "arrived (acceptance radius)"),
        ("max_cross_track_median_m", "xt max", "largest \\|cross-track\\| median [m]"),
        ("mean_cross_track_median_m", "xt mean", "mean \\|cross-track\\| median [m]"),
        ("cross_track_after_clear_median_m", "xt+60s", "\\|cross-track\\| 60 s after clear, median [m] (n)"),
        ("time_to_goal_mean_s", "t goal", "time to goal [s]"),
        ("wiggles_mean", "wiggle", "wiggles"),
        ("effort_mean", "effort", "effort [s]"),
    ]
)


def _cell(s: dict[str, Any], key: str) -> str:
    if key in ("collision_rate", "arrival_rate"):
        return f"{s[key]:.3f}"
    if key == "cross_track_after_clear_median_m":
        return f"{_fmt(s[key])} ({s['cross_track_after_clear_n']})"
    if key.endswith("_mean") and key[: -len("_mean")] in RULES:
        # A rule's mean over episodes, and its worst episode in brackets.
        worst = s[key[: -len("_mean")] + "_worst"]
        return _fmt(s[key]) if math.isnan(worst) else f"{_fmt(s[key])} ({_fmt(worst)})"
    return _fmt(s[key])


def _cells(summary: list[dict[str, Any]], suite: str) -> list[list[str]]:
    return [[_cell(s, k) for k, _, _ in _COLUMNS] for s in summary if s["suite"] == suite]


def format_table(summary: list[dict[str, Any]], suite: str) -> str:
    """A plain-text table of one suite."""
    table = [[h for _, h, _ in _COLUMNS]] + _cells(summary, suite)
    widths = [max(len(r[i]) for r in table) for i in range(len(_COLUMNS))]
    lines = ["  ".join(c.rjust(w) if i else c.ljust(w) for i, (c, w) in enumerate(zip(r, widths, strict=True))) for r in table]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


def format_markdown(summary: list[dict[str, Any]], suite: str) -> str:
    """A Markdown table of one suite (the same figures as :func:`format_table`)."""
    head = [h for _, _, h in _COLUMNS]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(r) + " |" for r in _cells(summary, suite)]
    rule18 = [s for s in summary if s["suite"] == suite and s.get("rule18_required", 0) > 0]
    if rule18:
        lines += [""] + [
            f"Rule 18 ({s['method']}): gave way to {s['rule18_kept_clear']} of the {s['rule18_required']} "
            "vessels it had to keep out of the way of (a manoeuvre, and passed at R_min or more)."
            for s in rule18
        ]
    return "\n".join(lines)


def format_losses_markdown(losses: list[dict[str, Any]], suite: str) -> str:
    """A Markdown table of one suite's :func:`colregs_gym.metrics.score_losses` rows: per method,
    what set the episodes' overall COLREGs score and the points it cost."""
    head = ["method", "set by", "episodes", "share", "points lost per episode", "of which in a role conflict",
            "its r_maneuver median [m]", "its r_cpa median [m]"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in losses:
        if r["suite"] == suite:
            cells = [r["method"], r["bottleneck"], str(r["episodes"]), f"{r['share']:.3f}", f"{r['points_lost']:.3f}",
                     f"{r['points_lost_in_conflict']:.3f}", _fmt(r["r_maneuver_median_m"]), _fmt(r["r_cpa_median_m"])]
            lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _finite_or_none(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [{k: None if isinstance(v, float) and not math.isfinite(v) else v for k, v in r.items()} for r in rows]


def write_outputs(result: dict[str, Any], out_dir: str, plots: bool = True) -> list[str]:
    """Writes ``episodes.csv``, ``summary.csv``, ``summary.json`` (strict JSON: null where a figure
    does not apply or is infinite), ``summary.md`` (a Markdown table per suite), ``losses.csv`` and
    ``losses.md`` (where each method's COLREGs points go: :func:`colregs_gym.metrics.score_losses`)
    and plots into ``out_dir``."""
    os.makedirs(out_dir, exist_ok=True)
    written = []
    rows = result["rows"]
    summary = summarise(rows)
    losses = score_losses(rows)
    tables = [("episodes.csv", rows), ("summary.csv", summary)] + ([("losses.csv", losses)] if losses else [])
    for name, data in tables:
        path = os.path.join(out_dir, name)
        with open(path, "w", newline="", encoding="utf-8") as f:
            w = csv.DictWriter(f, fieldnames=list(data[0].keys()))
            w.writeheader()
            w.writerows(data)
        written.append(path)
    path = os.path.join(out_dir, "summary.json")
    with open(path, "w", encoding="utf-8") as f:
        # Strict JSON: a figure that does not apply (NaN, or an infinite range without targets) is null.
        json.dump(
            {"summary": _finite_or_none(summary), "episodes": _finite_or_none(rows)}, f, indent=1, allow_nan=False
        )
    written.append(path)
    path = os.path.join(out_dir, "summary.md")
    suites = list(dict.fromkeys(s["suite"] for s in summary))
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n\n".join(f"### {suite}\n\n{format_markdown(summary, suite)}" for suite in suites) + "\n")
    written.append(path)
    if losses:
        path = os.path.join(out_dir, "losses.md")
        with open(path, "w", encoding="utf-8") as f:
            f.write("Where the COLREGs points go: the pair and rule that set each episode's overall score (the "
                    "minimum over pairs and rules), and the points lost to it per episode (per method they add "
                    "up to 1 - the mean overall score), of which in a role conflict: a stand-on pair charged for "
                    "a manoeuvre the own ship made while giving way to another target.\n\n")
            f.write("\n\n".join(f"### {suite}\n\n{format_losses_markdown(losses, suite)}" for suite in suites) + "\n")
        written.append(path)
    if plots:
        try:
            from . import plots as _plots
        except ImportError:  # matplotlib missing
            print("matplotlib not installed: no plots (pip install 'colregs-gym[plot]')", file=sys.stderr)
        else:
            written += _plots.benchmark_plots(result, out_dir)
    return written
