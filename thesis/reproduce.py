"""Reproduction of the thesis's Chapter 6 (VO and SBG collision avoidance), claim by claim.

``python -m thesis.reproduce --out DIR`` runs the five thesis situations
(:func:`colregs_gym.scenarios.thesis`) with ``los``, ``vo:thesis``, ``sbg:thesis``, ``vo:improved`` and
``sbg:improved``, the 22 Imazu cases with the same methods, and two ablations (which part of each
``improved`` preset does what), and writes to ``DIR``:

* ``results.json`` and ``results.md``: the per-scenario table, the Imazu table, the ablations and the
  evidence for each claim of the thesis's Chapters 6-8 (:data:`DEFINITIONS` says how every column is
  measured);
* the figures matching the thesis's Figures 6.1-6.13 (:data:`FIGURES` lists them), plus the same
  plots for the improved presets and the crossing from the left, an overview grid, the combined
  time series on one page, and the Imazu overlapping-radii cases.

Everything is measured from the recorded arrays of :class:`colregs_gym.Episode` (and the pilots'
debug traces for drawing the VO cones and SBG circles); nothing is simulated in Python. This module
runs the experiment and writes its outputs; the parts are

* :mod:`.runs`: the situations, methods and ablation variants, and the traced and reference runs;
* :mod:`.measure`: every measurement (the table rows, the Imazu rows and summaries, the claim
  evidence), with the COLREGs thresholds read from the core's scoring config;
* :mod:`.figures`: the matplotlib drawing (imported only when figures are written);
* :mod:`.report`: the Markdown tables and ``results.md``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from colregs_gym import _core, scenarios
from colregs_gym.episode import Episode

from .measure import DEFINITIONS, claim_evidence, imazu_rows, imazu_summary, reference_check, scenario_row
from .report import render_markdown
from .runs import METHODS, SBG_ABLATION, SITUATIONS, VO_ABLATION, Run, goal_time, reference_run, run_traced

__all__ = ["SITUATIONS", "METHODS", "DEFINITIONS", "FIGURES", "run_experiment", "main"]

#: Output figures: file name -> what it shows (the thesis figure it corresponds to).
FIGURES = {
    "fig6_01_head_on_vo.png": "Fig. 6.1: head-on with VO (vo:thesis)",
    "fig6_02_overtaking_vo.png": "Fig. 6.2: overtaking with VO",
    "fig6_03_crossing_right_vo.png": "Fig. 6.3: crossing (from the right) with VO",
    "fig6_04_head_on_sbg.png": "Fig. 6.4: head-on with SBG (sbg:thesis)",
    "fig6_05_overtaking_sbg.png": "Fig. 6.5: overtaking with SBG",
    "fig6_06_crossing_right_sbg.png": "Fig. 6.6: crossing (from the right) with SBG",
    "fig6_07_combined_sbg.png": "Fig. 6.7: combined situation with SBG",
    "fig6_08_combined_vo.png": "Fig. 6.8: combined situation with VO",
    "fig6_09_combined_positions.png": "Fig. 6.9: own-ship positions in the combined situation",
    "fig6_10_combined_position_difference.png": "Fig. 6.10: ||p_method(t) - p_ref(t)||, p_ref = path following "
    "without targets",
    "fig6_11_combined_speed.png": "Fig. 6.11: speed in the combined situation",
    "fig6_12_combined_heading.png": "Fig. 6.12: heading in the combined situation",
    "fig6_13_combined_tau.png": "Fig. 6.13: control forces tau in the combined situation",
    "overview.png": "every situation with the four avoiding presets (tracks and snapshots)",
    "combined_timeseries.png": "Figs. 6.10-6.13 on one page, all presets",
    "imazu_overlap.png": "Imazu multi-target cases where sbg:thesis is hit, with the outer circles at contact",
    "imazu_min_distance.png": "minimum distance per Imazu case and method",
    "traj_<situation>_<method>.png": "the same trajectory figure for every situation and avoiding method",
}

_THESIS_FIG = {
    ("head_on", "vo:thesis"): "fig6_01_head_on_vo.png",
    ("overtaking", "vo:thesis"): "fig6_02_overtaking_vo.png",
    ("crossing_right", "vo:thesis"): "fig6_03_crossing_right_vo.png",
    ("head_on", "sbg:thesis"): "fig6_04_head_on_sbg.png",
    ("overtaking", "sbg:thesis"): "fig6_05_overtaking_sbg.png",
    ("crossing_right", "sbg:thesis"): "fig6_06_crossing_right_sbg.png",
    ("combined", "sbg:thesis"): "fig6_07_combined_sbg.png",
    ("combined", "vo:thesis"): "fig6_08_combined_vo.png",
}


def run_experiment(
    out_dir: str,
    situations: Sequence[str] = SITUATIONS,
    methods: Sequence[str] = METHODS,
    imazu_cases: Sequence[int] | None = tuple(range(1, scenarios.IMAZU_CASES + 1)),
    ablation: bool = True,
    figures: bool = True,
    trace_every: int = 10,
    command: str = "",
) -> dict[str, Any]:
    """Runs everything and writes ``results.json``, ``results.md`` and the figures into ``out_dir``;
    returns the results dict (with the :class:`.runs.Run` objects under ``"_runs"`` and the reference
    episodes under ``"_refs"``, not written)."""
    os.makedirs(out_dir, exist_ok=True)
    unknown = [s for s in situations if s not in SITUATIONS]
    if unknown:
        raise _core.invalid_value("situations", str(unknown), ", ".join(SITUATIONS))
    runs: dict[tuple[str, str], Run] = {}
    refs: dict[str, Episode] = {}
    rows: dict[str, dict[str, Any]] = {}
    for s in situations:
        sc = scenarios.thesis(s)
        refs[s] = reference_run(sc)
        rows[s] = {}
        for m in methods:
            run = run_traced(sc, m, trace_every, s)
            runs[(s, m)] = run
            rows[s][m] = scenario_row(run, refs[s])
    ablations: dict[str, Any] = {}
    if ablation:
        for family, table in (("sbg", SBG_ABLATION), ("vo", VO_ABLATION)):
            ab_rows = {}
            for s in situations:
                sc = scenarios.thesis(s)
                ab_rows[s] = {lab: _short(scenario_row(run_traced(sc, lab, trace_every, s), refs[s])) for lab in table}
            ablations[family] = {"variants": {k: {"policy": v[0], "params": v[1]} for k, v in table.items()}, "thesis": ab_rows}
    imazu: dict[str, Any] = {}
    if imazu_cases:
        labels = list(methods)
        im_rows = imazu_rows(labels, imazu_cases)
        imazu = {"rows": im_rows, "summary": imazu_summary(im_rows, labels)}
        if ablation:
            ab_labels = list(SBG_ABLATION) + list(VO_ABLATION)
            ab = imazu_rows(ab_labels, imazu_cases)
            imazu["ablation_summary"] = imazu_summary(ab, ab_labels)
    ref_info = {s: {"t_goal_s": goal_time(scenarios.thesis(s))} for s in situations}
    result: dict[str, Any] = {
        "command": command,
        "version": _core.__version__,
        "definitions": DEFINITIONS,
        "reference": "pure path following (los) of the same scenario with the targets removed, run past the "
        "goal; with the targets present los is identical until its first contact",
        "reference_runs": ref_info,
        "situations": list(situations),
        "methods": list(methods),
        "thesis": rows,
        "ablation": ablations,
        "imazu": imazu,
    }
    if "los" in methods:
        result["reference_check"] = {
            s: reference_check(runs[(s, "los")].episode, refs[s]) for s in situations if (s, "los") in runs
        }
    result["claims"] = claim_evidence(result)
    written: list[str] = []
    if figures:
        written = _write_figures(out_dir, runs, refs, situations, methods, imazu)
    result["figures"] = [os.path.basename(p) for p in written]
    with open(os.path.join(out_dir, "results.json"), "w", encoding="utf-8") as f:
        json.dump(result, f, indent=1, default=_json_default)
    with open(os.path.join(out_dir, "results.md"), "w", encoding="utf-8") as f:
        f.write(render_markdown(result))
    result["_runs"] = runs
    result["_refs"] = refs
    return result


def _json_default(x: Any) -> Any:
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    raise TypeError(type(x).__name__)


def _short(row: dict[str, Any]) -> dict[str, Any]:
    """The columns of an ablation row."""
    keys = ("outcome", "collision", "d_min_m", "t_goal_s", "t_manoeuvre_s", "r_manoeuvre_m", "reversals", "wiggles",
            "int_fy", "fy_peaks", "max_xte_m", "overall")
    out = {k: row[k] for k in keys}
    out["d_min_per_target_m"] = [t["d_min_m"] for t in row["targets"]]
    out["sides"] = [t["side"] for t in row["targets"]]
    out["crossing"] = [t["crossing"] for t in row["targets"]]
    return out


def _write_figures(out: str, runs: Mapping[tuple[str, str], Run], refs: Mapping[str, Episode], situations: Sequence[str],
                   methods: Sequence[str], imazu: Mapping[str, Any]) -> list[str]:
    """Draws every figure of :data:`FIGURES` the runs allow; returns the paths written."""
    from .figures import combined_figures, imazu_distance_figure, imazu_overlap_figure, overview_figure, trajectory_figure

    written = []
    avoiders = [m for m in methods if m != "los"]
    for (s, m), run in runs.items():
        if m == "los":
            continue
        name = _THESIS_FIG.get((s, m), f"traj_{s}_{m.replace(':', '_')}.png")
        written.append(trajectory_figure(run, os.path.join(out, name)))
    if avoiders:
        written.append(overview_figure(runs, situations, avoiders, os.path.join(out, "overview.png")))
    if "combined" in situations and avoiders:
        comb = [runs[("combined", m)] for m in avoiders]
        thesis_runs = [runs[("combined", m)] for m in ("sbg:thesis", "vo:thesis") if ("combined", m) in runs] or comb
        written += combined_figures(comb, refs["combined"], out, thesis_runs)
    if imazu:
        rows = imazu["rows"]
        if all(m in rows[0]["methods"] for m in ("vo:thesis", "sbg:thesis", "sbg:improved")):
            p = imazu_overlap_figure(rows, os.path.join(out, "imazu_overlap.png"))
            if p:
                written.append(p)
        written.append(imazu_distance_figure(rows, [m for m in methods if m != "los"], os.path.join(out, "imazu_min_distance.png")))
    return written


# --------------------------------------------------------------------------------------------------
# Command line


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m thesis.reproduce",
        description="Reproduce the thesis's Chapter 6 (VO and SBG) and measure each of its claims.",
    )
    ap.add_argument("--out", required=True, help="output directory (results.json, results.md, figures)")
    ap.add_argument("--situations", nargs="+", default=list(SITUATIONS), choices=SITUATIONS, metavar="NAME",
                    help=f"thesis situations (default: all of {', '.join(SITUATIONS)})")
    ap.add_argument("--methods", nargs="+", default=list(METHODS), metavar="NAME",
                    help=f"methods (default: {' '.join(METHODS)})")
    ap.add_argument("--imazu", nargs="*", type=int, default=None, metavar="CASE",
                    help=f"Imazu cases (default: all {scenarios.IMAZU_CASES}; give none to skip)")
    ap.add_argument("--no-ablation", action="store_true", help="skip the SBG/VO ablations")
    ap.add_argument("--no-figures", action="store_true", help="write the tables only")
    ap.add_argument("--trace-every", type=int, default=10, help="samples between pilot-state snapshots (default 10)")
    args = ap.parse_args(argv)
    cases = list(range(1, scenarios.IMAZU_CASES + 1)) if args.imazu is None else args.imazu
    cmd = "python -m thesis.reproduce " + " ".join(argv if argv is not None else sys.argv[1:])
    res = run_experiment(args.out, args.situations, args.methods, cases, not args.no_ablation, not args.no_figures,
                         args.trace_every, command=cmd.strip())
    print(render_markdown({k: v for k, v in res.items() if not k.startswith("_")}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
