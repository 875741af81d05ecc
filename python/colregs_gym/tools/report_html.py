"""``colregs-gym benchmark --html``: one self-contained ``report.html``.

The page needs no server and no network: its CSS, its script and its data are inline, and the
figures are PNGs in ``data:`` URIs. It holds the benchmark's tables (the same cells as
``summary.md``), its figures, and an interactive playback of every episode drawn on a canvas from the
recorded tracks: a slider scrubs through time, hovering a ship shows its state and its role, and the
report's closest points of approach, manoeuvre onsets and contacts are marked. Nothing is recomputed:
the situations, roles, CPA times and ranges are the COLREGs report's (the core's encounter tracker).

The tracks are downsampled to keep the file small: every :data:`FINE_S` seconds within
:data:`CPA_WINDOW_S` of a reported CPA or a contact, and every ``coarse`` seconds elsewhere, with
``coarse`` the shortest of :data:`COARSE_STEPS` that keeps all episodes together within
:data:`SAMPLE_BUDGET` ship-samples (own ship and targets at each kept time). Each series is stored as
integer steps (positions in 0.1 m, headings in 0.1°, speeds in 0.01 m/s). The playback interpolates
linearly between samples.

The URL's hash selects an episode and a time, ``report.html#ep=3&t=120`` (for links and for the
browser test).
"""

from __future__ import annotations

import base64
import html
import json
import os
import re
from collections.abc import Sequence
from importlib import resources
from typing import Any

import numpy as np

from .. import _core
from ..episode import Episode

__all__ = ["write_report", "episode_data", "FINE_S", "CPA_WINDOW_S", "SAMPLE_BUDGET", "COARSE_STEPS"]

#: Sample period of the playback near a reported CPA or contact [s].
FINE_S = 1.0
#: Half-width of the window round each CPA and contact sampled every :data:`FINE_S` [s].
CPA_WINDOW_S = 20.0
#: How many ship-samples (own ship and targets, per kept time) the whole report holds at most,
#: unless even the longest coarse period exceeds it.
SAMPLE_BUDGET = 300_000
#: The coarse sample periods tried, shortest first [s].
COARSE_STEPS = (1.0, 2.0, 3.0, 5.0, 10.0, 20.0)


def _kept(ep: Episode, coarse: float) -> np.ndarray:
    """Indices of the samples kept for the playback."""
    t = ep.t
    keep = np.zeros(len(ep), dtype=bool)
    # A sample is kept when it is the first at or after a multiple of the period.
    for period, mask in ((coarse, np.ones(len(ep), dtype=bool)), (FINE_S, _near_events(ep))):
        slot = np.floor(t / period + 1e-9)
        first = np.concatenate([[True], slot[1:] != slot[:-1]])
        keep |= first & mask
    keep[0] = keep[-1] = True
    return np.flatnonzero(keep)


def _near_events(ep: Episode) -> np.ndarray:
    events = [p["t_cpa_s"] for p in (ep.colregs or {}).get("pairs", []) if p.get("t_cpa_s") is not None]
    if ep.contact:
        events.append(float(ep.contact["t"]))
    mask = np.zeros(len(ep), dtype=bool)
    for te in events:
        mask |= np.abs(ep.t - te) <= CPA_WINDOW_S
    return mask


def _coarse_period(eps: Sequence[Episode]) -> float:
    """The shortest of :data:`COARSE_STEPS` [s] that keeps all episodes within :data:`SAMPLE_BUDGET`."""
    for step in COARSE_STEPS:
        total = sum(_kept(ep, step).size * (1 + ep.targets.shape[0]) for ep in eps)
        if total <= SAMPLE_BUDGET:
            return step
    return COARSE_STEPS[-1]


def _steps(x: np.ndarray, unit: float) -> list[int]:
    """``x`` in integer ``unit``s, as its first value and then the differences."""
    q = np.round(np.asarray(x, dtype=float) / unit).astype(np.int64)
    return np.diff(q, prepend=0).tolist()


def episode_data(ep: Episode, suite: str, coarse: float = 1.0) -> dict[str, Any]:
    """The playback's data of one episode (JSON-ready): the kept times (integer steps of 0.01 s), per
    ship north and east (steps of 0.1 m), heading (0.1°) and speed over ground (0.01 m/s), the report's
    pairs with the positions at their CPA [m], the contact."""
    idx = _kept(ep, coarse)

    def ship(s: np.ndarray) -> dict[str, list]:
        return {
            "n": _steps(s[idx, 0], 0.1),
            "e": _steps(s[idx, 1], 0.1),
            "psi": _steps(np.degrees(s[idx, 2]), 0.1),
            "sog": _steps(np.hypot(s[idx, 3], s[idx, 4]), 0.01),
        }

    rep = ep.colregs or {}
    pairs = []
    for p in rep.get("pairs", []):
        k = p.get("target")
        if k is None or not 0 <= k < ep.targets.shape[0]:
            continue
        tc = p.get("t_cpa_s")
        cpa = None
        if tc is not None:
            own = [float(np.interp(tc, ep.t, ep.own[:, j])) for j in (0, 1)]
            tgt = [float(np.interp(tc, ep.t, ep.targets[k][:, j])) for j in (0, 1)]
            cpa = [round(v, 1) for v in own + tgt]

        def num(key: str, p: dict = p) -> float | None:
            v = p.get(key)
            return None if v is None else round(float(v), 2)

        pairs.append({
            "target": int(k), "situation": p.get("situation"), "role": p.get("role"),
            "t_detect": num("t_detect_s"), "t_maneuver": num("t_maneuver_s"), "t_cpa": num("t_cpa_s"),
            "r_cpa": num("r_cpa_m"), "t_clear": num("t_clear_s"), "cpa": cpa,
        })
    vessel = ep.scenario.data.get("vessel", {})
    overall = rep.get("overall")
    return {
        "suite": suite,
        "scenario": ep.scenario.name,
        "method": ep.policy,
        "outcome": ep.outcome,
        "overall": None if overall is None else round(float(overall), 3),
        "length": float(vessel.get("length", 8.5)),
        "beam": float(vessel.get("beam", 3.0)),
        "path": [[round(float(a), 1), round(float(b), 1)] for a, b in ep.scenario.data["own_ship"]["waypoints_m"]],
        "t": _steps(ep.t[idx], 0.01),
        "own": ship(ep.own),
        "targets": [ship(tr) for tr in ep.targets],
        "pairs": pairs,
        "contact": None if not ep.contact else {"t": float(ep.contact["t"]), "target": int(ep.contact["target"])},
    }


#: Method colours when matplotlib (and so :func:`colregs_gym.tools.plots.method_colours`) is missing.
_FALLBACK_COLOURS = ("#737373", "#ff7f0e", "#d62728", "#1f77b4", "#9467bd", "#000000", "#17becf", "#e377c2")


def _method_colours(methods: Sequence[str]) -> dict[str, str]:
    """A CSS colour per method: the figures' colours (:func:`colregs_gym.tools.plots.method_colours`)."""
    try:
        from matplotlib.colors import to_hex

        from .plots import method_colours
    except ImportError:
        return {m: _FALLBACK_COLOURS[i % len(_FALLBACK_COLOURS)] for i, m in enumerate(methods)}
    return {m: to_hex(c) for m, c in method_colours(methods).items()}


_CELL_SPLIT = re.compile(r"(?<!\\)\|")


def _markdown_table_html(md: str) -> str:
    """An HTML table from a Markdown table (``benchmark.format_markdown``'s, pipes escaped as ``\\|``)."""
    lines = [ln.strip() for ln in md.strip().splitlines()]
    rows = [[c.strip().replace("\\|", "|") for c in _CELL_SPLIT.split(ln)[1:-1]] for ln in lines if ln.startswith("|")]
    if len(rows) < 2:
        return ""
    head, body = rows[0], rows[2:]
    out = ["<table><thead><tr>" + "".join(f"<th>{html.escape(c)}</th>" for c in head) + "</tr></thead><tbody>"]
    for r in body:
        out.append("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in r) + "</tr>")
    out.append("</tbody></table>")
    return "\n".join(out)


def _figure_html(path: str) -> str:
    with open(path, "rb") as f:
        b64 = base64.b64encode(f.read()).decode("ascii")
    name = html.escape(os.path.basename(path))
    return (f'<figure><img alt="{name}" src="data:image/png;base64,{b64}"><figcaption>{name}</figcaption></figure>')


def _asset(name: str) -> str:
    """A file of the report's package data (``tools/report/``: the page template and its player script)."""
    return resources.files(__package__).joinpath("report").joinpath(name).read_text(encoding="utf-8")


def write_report(result: dict[str, Any], path: str, figures: Sequence[str] = ()) -> str:
    """Writes the report of a benchmark ``result`` (:func:`colregs_gym.tools.benchmark.run_benchmark`) to
    ``path``, embedding the PNG files among ``figures``; returns ``path``."""
    from . import benchmark

    eps_by_key: dict[tuple[str, str], list[Episode]] = result["episodes"]
    all_eps = [ep for eps in eps_by_key.values() for ep in eps]
    coarse = _coarse_period(all_eps) if all_eps else 1.0
    data = []
    for suite in result["suites"]:
        for method in result["methods"]:
            data += [episode_data(ep, suite, coarse) for ep in eps_by_key[(suite, method)]]
    summary = benchmark.summarise(result["rows"])
    tables = "\n".join(
        f"<h3>{html.escape(suite)}</h3>\n{_markdown_table_html(benchmark.format_markdown(summary, suite))}"
        for suite in result["suites"]
    )
    figs = "\n".join(_figure_html(f) for f in figures if f.lower().endswith(".png") and os.path.isfile(f))
    sampling = (f"Tracks kept every {coarse:g} s." if coarse <= FINE_S else
                f"Tracks kept every {coarse:g} s, and every {FINE_S:g} s within {CPA_WINDOW_S:g} s of a CPA or contact.")
    # JSON inside <script>: "</" would end the element early.
    blob = json.dumps({"episodes": data, "coarse_s": coarse, "fine_s": FINE_S,
                       "colours": _method_colours(result["methods"])}, separators=(",", ":"),
                      allow_nan=False).replace("</", "<\\/")
    page = (_asset("template.html")
            .replace("%VERSION%", html.escape(_core.__version__))
            .replace("%SUITES%", html.escape(", ".join(result["suites"])))
            .replace("%METHODS%", html.escape(", ".join(result["methods"])))
            .replace("%N%", str(len(data)))
            .replace("%SAMPLING%", sampling)
            .replace("%TABLES%", tables)
            .replace("%FIGURES%", figs or "<p>No figures (run without --no-plots, with matplotlib installed).</p>")
            .replace("%SCRIPT%", _asset("player.js"))
            .replace("%DATA%", blob))
    try:
        with open(path, "w", encoding="utf-8") as f:
            f.write(page)
    except OSError as e:
        raise _core.io_error(path, str(e)) from None
    return path
