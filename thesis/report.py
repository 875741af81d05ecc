"""The Markdown of the thesis reproduction: ``results.md`` from the results dict of
:func:`.thesis.run_experiment` (every number comes from it; nothing is measured here)."""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np

from .runs import SBG_OUTER_M

__all__ = [
    "scenario_table",
    "quality_table",
    "rules_table",
    "claim_tables",
    "imazu_table",
    "imazu_summary_table",
    "overlap_table",
    "ablation_table",
    "render_markdown",
]


def _f(x: Any, nd: int = 1) -> str:
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    if isinstance(x, float):
        if math.isnan(x):
            return "-"
        if math.isinf(x):
            return "inf"
        return f"{x:.{nd}f}"
    return str(x)


def _side_str(t: Mapping[str, Any]) -> str:
    s = t["side"][0].upper()
    if t.get("crossing"):
        s += "/" + t["crossing"]
    return s


def _table(head: Sequence[str], rows: Iterable[Sequence[str]]) -> str:
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def scenario_table(result: Mapping[str, Any]) -> str:
    """Table 1: outcome, distances, sides, timing and the overall COLREGs score, every method."""
    head = ["situation", "method", "collision", "d_min per target [m]", "side / crossing", "Δψ per target [deg]",
            "t_goal [s]", "delay [s]", "t_manoeuvre [s]", "r_manoeuvre [m]", "overall"]
    rows = []
    for s in result["situations"]:
        for m in result["methods"]:
            r = result["thesis"][s][m]
            rows.append([s, m, _f(r["collision"]), ", ".join(_f(t["d_min_m"]) for t in r["targets"]),
                         ", ".join(_side_str(t) for t in r["targets"]), ", ".join(_f(t["dpsi_deg"]) for t in r["targets"]),
                         _f(r["t_goal_s"]), _f(r.get("delay_s")), _f(r["t_manoeuvre_s"]), _f(r["r_manoeuvre_m"], 0),
                         _f(r["overall"], 2)])
    return _table(head, rows)


def quality_table(result: Mapping[str, Any]) -> str:
    """Table 2: manoeuvre quality of the avoiding methods."""
    head = ["situation", "method", "reversals", "wiggles", "turns", "straight", "∫\\|F_x\\| [s]", "F_x eased [s]",
            "∫\\|F_y\\| [s]", "F_y peaks", "F_y sat. [s]", "max xte [m]", "on path at [s]", "on heading at [s]",
            "speed reversals", "U_min [m/s]", "slowed [s]", "‖p−p_ref‖ at end [m]", "max \\|r\\| [deg/s]", "max ψ_d jump [deg]"]
    rows = []
    for s in result["situations"]:
        for m in (x for x in result["methods"] if x != "los"):
            r = result["thesis"][s][m]
            rows.append([s, m, str(r["reversals"]), str(r["wiggles"]), str(r["turns"]), _f(r["straight"], 2), _f(r["int_fx"]),
                         _f(r["fx_off_s"]), _f(r["int_fy"]), str(r["fy_peaks"]), _f(r["fy_sat_s"]), _f(r["max_xte_m"]),
                         _f(r["t_on_path_s"]), _f(r["t_on_heading_s"]), str(r["speed_reversals"]), _f(r["u_min_mps"], 2),
                         _f(r["t_slow_s"]), _f(r.get("dp_end_m")), _f(r["r_max_deg_s"], 2), _f(r["psi_d_jump_deg"])])
    return _table(head, rows)


def rules_table(result: Mapping[str, Any]) -> str:
    """Table 3: the COLREGs report's rule scores and S_safety (minimum over pairs) of the avoiding methods."""
    names = ("S8", "S13", "S14", "S15", "S16", "S17", "safety")
    rows = []
    for s in result["situations"]:
        for m in (x for x in result["methods"] if x != "los"):
            r = result["thesis"][s][m]
            rows.append([s, m] + [_f(r["rules"].get(n), 2) for n in names] + [_f(r["overall"], 2)])
    return _table(["situation", "method", *names, "overall"], rows)


#: Claim tables: title -> (situations filter, columns).
_CLAIM_TABLES = (
    ("Rule 8(b): heading changes (C2)", "C2_rule8b_straighter_fewer_steps",
     ("reversals", "wiggles", "turns", "straight", "dpsi_deg")),
    ("Rule 16: first manoeuvre (C3)", "C3_rule16_vo_acts_earlier", ("t_manoeuvre_s", "r_manoeuvre_m")),
    ("Control forces (C4)", "C4_tau_peaks", ("fy_peaks", "fy_sat_s", "int_fy")),
    ("Deviation and return (C5)", "C5_sbg_deviates_more_returns_later",
     ("max_xte_m", "t_on_path_s", "delay_s", "dp_end_m")),
    ("Combined situation: speed and heading, Figs. 6.11-6.12 (C6)", "C6_speed_and_heading_combined",
     ("speed_reversals", "u_min_mps", "reversals_first_30s", "t_on_heading_s")),
)


def _cell(v: Any, column: str) -> str:
    if isinstance(v, list):
        return "/".join(_f(x, 0) if isinstance(x, float) else _f(x) for x in v)
    return _f(v, 2 if column in ("straight", "u_min_mps") else 1)


def claim_tables(result: Mapping[str, Any]) -> str:
    """The claim evidence as tables, VO beside SBG (same preset family) per situation."""
    out = []
    for title, key, cols in _CLAIM_TABLES:
        ev = result["claims"].get(key) or {}
        if not ev:
            continue
        head = ["situation", "presets"] + [f"{c} {w}" for c in cols for w in ("VO", "SBG")]
        rows = []
        for k, v in ev.items():
            s, p = k.split("|")
            rows.append([s, p] + [_cell(v[c][w], c) for c in cols for w in ("vo", "sbg")])
        out += [f"### {title}", "", _table(head, rows), ""]
    cl = result["claims"].get("C7_crossing_left_stand_on")
    if cl:
        head = ["method", "collision", "d_min [m]", "t_manoeuvre [s]", "r_manoeuvre [m]", "largest turn to port / "
                "starboard before CPA [deg]", "side / crossing", "S17", "overall"]
        rows = [[m, _f(x["collision"]), _f(x["d_min_m"]), _f(x["t_manoeuvre_s"]), _f(x["r_manoeuvre_m"], 0),
                 f"{_f(x['dpsi_port_deg'])} / {_f(x['dpsi_starboard_deg'])}",
                 _side_str({"side": x["side"], "crossing": x["crossing"]}), _f(x["S17"], 2), _f(x["overall"], 2)]
                for m, x in cl.items()]
        out += ["### Crossing from the left, the target does not give way (C7)", "", _table(head, rows), ""]
    return "\n".join(out)


def imazu_table(result: Mapping[str, Any]) -> str:
    """Minimum distance to any target per Imazu case and method (**X** collision, T time limit)."""
    im = result["imazu"]
    labels = list(im["summary"])
    lines = ["| case | targets | " + " | ".join(labels) + " |", "|" + "---|" * (len(labels) + 2)]
    for r in im["rows"]:
        cells = []
        for m in labels:
            x = r["methods"][m]
            tag = " **X**" if x["collision"] else (" T" if x["outcome"] == "time_limit" else "")
            cells.append(f"{x['d_min_m']:.1f}{tag}")
        lines.append(f"| {r['case']} | {r['n_targets']} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def imazu_summary_table(summary: Mapping[str, Any]) -> str:
    """Per method: the Imazu collisions and how they came about, distances, goal times, overall score."""
    n = next((x["n_single"] + x["n_multi"] for x in summary.values()), 0)  # the cases run
    lines = [f"| method | collisions (of {n}) | single-target | multi-target | hit by a target the own ship stands on "
             "for (CR-SO) | hit by a target it gives way to | SBG at contact: stood on / avoiding another / avoiding "
             "it / path following | time limits | worst d_min [m] | median d_min [m] | median t_goal [s] | mean overall |",
             "|" + "---|" * 12]
    for m, x in summary.items():
        dg = x.get("diagnoses")
        dgs = " / ".join(str(v) for v in dg.values()) if dg else "-"
        lines.append(f"| {m} | {x['collisions']} ({', '.join(map(str, x['collision_cases'])) or '-'}) | "
                     f"{x['collisions_single']}/{x['n_single']} | {x['collisions_multi']}/{x['n_multi']} | {x['hits_on_stand_on']} "
                     f"| {x['hits_on_give_way']} | {dgs} | {x['time_limits']} | {x['worst_d_min_m']:.1f} | {x['median_d_min_m']:.1f} "
                     f"| {_f(x['median_t_goal_s'])} | {x['mean_overall']:.2f} |")
    return "\n".join(lines)


def overlap_table(result: Mapping[str, Any]) -> str:
    """Multi-target Imazu cases: time inside two outer circles at once, and what SBG was doing when hit."""
    rows = [r for r in result["imazu"]["rows"] if r["n_targets"] > 1]
    labels = [m for m in ("sbg:thesis", "sbg:improved", "vo:thesis") if m in result["imazu"]["summary"]]
    if "sbg:thesis" not in labels:
        return ""
    lines = [f"| case | targets | sbg:thesis: time inside ≥2 outer ({SBG_OUTER_M:g} m) circles [s] | sbg:thesis: target hit (scoring "
             "situation) | sbg:thesis at contact: avoiding (its situation, side) | diagnosis | "
             + " | ".join(f"{m} d_min [m]" for m in labels) + " |", "|" + "---|" * (6 + len(labels))]
    for r in rows:
        x = r["methods"]["sbg:thesis"]
        hit = f"{x['hit_target']} ({x['hit_situation']})" if x["collision"] else "-"
        a = x.get("sbg_at_contact") or {}
        doing = (f"{a['avoiding_target']} ({a['situation']}, {a['side'] or 'keep course'})"
                 if a.get("avoiding_target") is not None else (a.get("mode") or "-"))
        lines.append(f"| {r['case']} | {r['n_targets']} | {x['overlap_s']:.1f} | {hit} | {doing if a else '-'} | "
                     f"{a.get('diagnosis', '-')} | "
                     + " | ".join(f"{r['methods'][m]['d_min_m']:.1f}{' X' if r['methods'][m]['collision'] else ''}" for m in labels) + " |")
    return "\n".join(lines)


def ablation_table(result: Mapping[str, Any], family: str) -> str:
    """One ablation family (``sbg`` or ``vo``): d_min and first manoeuvre per situation and variant, and
    the Imazu collisions of each variant ("" if the family was not run)."""
    ab = result["ablation"].get(family)
    if not ab:
        return ""
    labels = list(ab["variants"])
    lines = ["| situation | " + " | ".join(labels) + " |", "|" + "---|" * (len(labels) + 1)]
    for s, per in ab["thesis"].items():
        cells = []
        for lab in labels:
            r = per[lab]
            d = "/".join(f"{d:.0f}" for d in r["d_min_per_target_m"])
            cells.append(("HIT " if r["collision"] else "") + f"{d} m, {_f(r['t_manoeuvre_s'])} s")
        lines.append(f"| {s} | " + " | ".join(cells) + " |")
    im = result["imazu"].get("ablation_summary", {})
    if im:
        lines.append("| Imazu collisions | " + " | ".join(
            f"{im[lab]['collisions']} ({', '.join(map(str, im[lab]['collision_cases'])) or '-'})" for lab in labels) + " |")
        lines.append("| Imazu worst d_min [m] | " + " | ".join(f"{im[lab]['worst_d_min_m']:.1f}" for lab in labels) + " |")
        if family == "sbg":
            lines.append("| Imazu, at contact: stood on / avoiding another / avoiding it / path following | " + " | ".join(
                " / ".join(str(v) for v in (im[lab]["diagnoses"] or {}).values()) or "-" for lab in labels) + " |")
    return "\n".join(lines)


def render_markdown(result: Mapping[str, Any]) -> str:
    """The whole ``results.md``."""
    out = [
        "# Thesis Chapter 6 reproduction: results",
        "",
        f"Generated by `{result['command'] or 'thesis.reproduce'}` (colregs-gym {result['version']}).",
        "",
        "## Definitions",
        "",
    ]
    out += [f"- `{k}`: {v}" for k, v in result["definitions"].items()]
    out += ["", f"Reference run: {result['reference']}."]
    if result.get("reference_check"):
        out += ["", "Check that `los` equals the no-target reference until its contact: " + ", ".join(
            f"{s}: contact at {v['los_t_end_s']:.1f} s, max |Δp| {v['max_position_difference_m']:.3g} m"
            for s, v in result["reference_check"].items())]
    out += ["", "Path following without targets reaches the last waypoint at: " + ", ".join(
        f"{s} {_f(v['t_goal_s'])} s" for s, v in result["reference_runs"].items())]
    out += ["", "## Thesis situations", "", "### Table 1: outcome", "",
            "Side: P/S/A = the target on the own ship's port/starboard side (or dead ahead) at the closest approach; "
            "for crossings, whether the own ship crossed the target's track ahead of or astern of it. Δψ: the "
            "COLREGs report's largest course change before the closest approach.", "", scenario_table(result), "",
            "### Table 2: manoeuvre quality", "", quality_table(result), "", "### Table 3: COLREGs rule scores", "",
            rules_table(result), "", "## Claim evidence", "", claim_tables(result)]
    for fam in ("sbg", "vo"):
        t = ablation_table(result, fam)
        if t:
            ab = result["ablation"][fam]["variants"]
            out += ["", f"## Ablation: {fam.upper()} (d_min per target, first manoeuvre)", "",
                    "Variants: " + "; ".join(f"`{k}` = `{v['policy']}` + {json.dumps(v['params'])}" for k, v in ab.items()), "", t]
    if result.get("imazu"):
        out += ["", "## Imazu cases (minimum distance to any target [m]; **X** collision, T time limit)", "",
                imazu_table(result), "", imazu_summary_table(result["imazu"]["summary"]), ""]
        ot = overlap_table(result)
        if ot:
            out += ["### Multi-target cases: overlapping SBG circles", "", ot, ""]
    out += ["(Every number of the claim tables is also in `results.json` under `claims`.)", ""]
    if result.get("figures"):
        out += ["## Figures", ""] + [f"- `{f}`" for f in result["figures"]]
    return "\n".join(out) + "\n"
