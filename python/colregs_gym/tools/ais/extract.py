"""AIS logs to scenarios (``colregs-gym ais extract``): read and clean every file as it streams
(:mod:`.read`, :mod:`.clean`), find the encounters (:mod:`.encounters`), and write each encounter twice,
once from each ship's point of view, as a scenario file, with an index of all (``index.csv``, and
``index.parquet``).

In a scenario the own ship is one recorded vessel: it starts where and as the record has it at the
encounter's first tick (its course as heading, its speed over ground as speed) and its route is its
recorded track (fixes at least ``waypoint_spacing_m`` apart) at its median recorded speed. The other
ship, and every other vessel within ``range_m`` whose track covers the start, is a ``"track"`` target
replaying its recorded fixes (cubic Hermite through positions with the SOG/COG velocities;
``then`` hands it to a pilot after ``pilot_after_s`` when asked). The scenario's frame is the plane
tangent at the own ship's start (:mod:`.geo`); times start at 0 there.

The vessels' static data (MMSI, name, AIS ship type, navigational status, length and beam) go into the
index and the scenario's description; :func:`vessel_fields` is the one place that turns them into a
target's scenario fields (only its AIS class today; the vessel types and statuses of issue 25 map
here once they have landed).
"""

from __future__ import annotations

import json
import os
import resource
import time
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from datetime import datetime, timezone
from typing import Any

import numpy as np

from ... import _core
from .clean import RULES, CleanConfig, Segment, Store, clean_batch, tracks
from .encounters import Encounter, EncounterConfig, find, sample_segment
from .geo import to_geo, to_local
from .read import Static, read

__all__ = ["ExtractConfig", "ExtractReport", "extract", "vessel_fields", "INDEX_COLUMNS"]


@dataclass(frozen=True)
class ExtractConfig:
    """How encounters become scenarios."""

    clean: CleanConfig = field(default_factory=CleanConfig)
    encounters: EncounterConfig = field(default_factory=EncounterConfig)
    #: The scenario runs to the predicted CPA plus this [s] (and no further than the tracks).
    after_cpa_s: float = 180.0
    #: Shorter windows are skipped [s].
    min_duration_s: float = 60.0
    #: The longest scenario [s].
    max_duration_s: float = 1800.0
    #: The own ship's route keeps recorded fixes at least this far apart [m].
    waypoint_spacing_m: float = 100.0
    #: A pilot for the replayed ships after ``pilot_after_s`` (None: they replay to the end).
    pilot: str | None = None
    pilot_after_s: float = 60.0


@dataclass
class ExtractReport:
    """What an extraction read, dropped and wrote, and how fast."""

    files: list[str]
    counts: Counter
    vessels: int
    segments: int
    encounters: int
    scenarios: int
    skipped_short: int
    elapsed_s: float
    peak_rss_mb: float
    out: str
    #: Seconds spent reading and cleaning, forming tracks and finding encounters, writing scenarios.
    phases: dict[str, float] = field(default_factory=dict)

    @property
    def rows_per_s(self) -> float:
        return self.counts["rows"] / self.elapsed_s if self.elapsed_s > 0 else float("nan")

    def summary(self) -> str:
        c = self.counts
        lines = [f"read {c['rows']:,} rows from {len(self.files)} file(s) in {self.elapsed_s:.1f} s "
                 f"({self.rows_per_s:,.0f} rows/s, peak memory {self.peak_rss_mb:,.0f} MB; "
                 + ", ".join(f"{k[:-2].replace('_', ' and ')} {v:.1f} s" for k, v in self.phases.items()) + ")"]
        problems = ["malformed_line", "unreadable_time", "unreadable_mmsi", "not_a_vessel", "bad_checksum",
                    "undecodable_sentence", "not_a_sentence", *RULES]
        lines.append("cleaning: " + ", ".join(f"{k} {c[k]:,}" for k in problems if c[k]))
        lines.append(f"{self.vessels} vessels, {self.segments} track segments, {self.encounters} encounters "
                     f"-> {self.scenarios} scenarios in {self.out} (index.csv; {self.skipped_short} encounters "
                     "too short to write)")
        return "\n".join(lines)


#: The columns of ``index.csv`` / ``index.parquet``, one row per scenario written.
INDEX_COLUMNS = (
    "file", "own_mmsi", "target_mmsi", "start_utc", "duration_s", "situation", "range_m", "cpa_m", "tcpa_s",
    "min_range_m", "n_targets", "own_name", "own_ship_type", "own_status", "own_length_m", "own_width_m", "own_ais",
    "target_name", "target_ship_type", "target_status", "target_length_m", "target_width_m", "target_ais", "source",
)


def vessel_fields(static: Static) -> dict[str, Any]:
    """A target's scenario fields from its AIS static data: its AIS class (``"b"`` for Class B; Class
    A is the default), and its ``vessel`` and ``status`` by :func:`colregs_gym.vessel_from_ais` (the
    ITU-R M.1371 type of ship and navigational status onto the built-in models and statuses, sized by
    the reported length and beam; docs/scenarios.md, "AIS codes"). A vessel that reported neither
    type, status nor size keeps the defaults (a power-driven Viknes 830)."""
    out: dict[str, Any] = {"ais": "b"} if static.ais == "B" else {}
    if static.ship_type is None and static.status is None and not static.length_m:
        return out
    mapped = _core.vessel_from_ais(
        int(static.ship_type or 0), 15 if static.status is None else int(static.status),
        static.length_m or None, static.width_m or None)
    if mapped.get("vessel") != "viknes830":
        out["vessel"] = mapped["vessel"]
    if mapped.get("status") != "power_driven":
        out["status"] = mapped["status"]
    return out


def _utc(t: float) -> str:
    return datetime.fromtimestamp(t, tz=timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


class _Frame:
    """The store's plane to an encounter's plane (tangent at ``ref`` [deg])."""

    def __init__(self, store_origin: tuple[float, float], ref: tuple[float, float]):
        self.store_origin, self.ref = store_origin, ref

    def __call__(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        lat, lon = to_geo(x, y, *self.store_origin)
        return to_local(lat, lon, *self.ref)


def _window(seg: Segment, t0: float, t1: float) -> tuple[np.ndarray, ...]:
    """The segment's fixes in ``(t0, t1]`` plus the next one after ``t1``, after its state at ``t0``
    (position and velocity linear between fixes): ``(t - t0, x, y, vn, ve)``."""
    x0, y0, vn0, ve0 = sample_segment(seg, np.array([t0]))
    vn, ve = seg.velocity()
    inside = np.flatnonzero(seg.t > t0 + 1e-6)
    after = inside[seg.t[inside] > t1]
    inside = inside[seg.t[inside] <= t1]
    if after.size:
        inside = np.append(inside, after[0])
    return (np.concatenate([[0.0], seg.t[inside] - t0]), np.concatenate([x0, seg.x[inside]]),
            np.concatenate([y0, seg.y[inside]]), np.concatenate([vn0, vn[inside]]), np.concatenate([ve0, ve[inside]]))


def _heading_deg(vn: float, ve: float) -> float:
    return float(np.degrees(np.arctan2(ve, vn)) % 360.0)


def _track_target(seg: Segment, frame: _Frame, t0: float, t1: float, static: Static, label: str | None,
                  cfg: ExtractConfig) -> dict[str, Any]:
    t, x, y, vn, ve = _window(seg, t0, t1)
    lx, ly = frame(x, y)
    behaviour: dict[str, Any] = {
        "type": "track", "times_s": [round(float(v), 3) for v in t],
        "positions_m": [[float(a), float(b)] for a, b in zip(lx, ly, strict=True)],
        "velocities_mps": [[float(a), float(b)] for a, b in zip(vn, ve, strict=True)],
    }
    if cfg.pilot:
        behaviour["then"] = {"after_s": cfg.pilot_after_s, "name": cfg.pilot}
    target: dict[str, Any] = {
        "position_m": behaviour["positions_m"][0], "heading_deg": _heading_deg(vn[0], ve[0]),
        "speed_mps": float(np.hypot(vn[0], ve[0])), "behaviour": behaviour,
    }
    if label:
        target["label"] = label
    target.update(vessel_fields(static))
    return target


def _own_ship(seg: Segment, frame: _Frame, t0: float, t1: float, spacing: float) -> dict[str, Any]:
    t, x, y, vn, ve = _window(seg, t0, t1)
    keep = t <= t1 - t0 + 1e-6
    lx, ly = frame(x[keep], y[keep])
    route = [[float(lx[0]), float(ly[0])]]
    for a, b in zip(lx[1:], ly[1:], strict=True):
        if np.hypot(a - route[-1][0], b - route[-1][1]) >= spacing:
            route.append([float(a), float(b)])
    end = [float(lx[-1]), float(ly[-1])]
    if np.hypot(end[0] - route[-1][0], end[1] - route[-1][1]) > 1.0:
        route.append(end)
    if len(route) < 2:  # a route shorter than the spacing: straight ahead along the start course
        c = np.arctan2(ve[0], vn[0])
        route.append([route[0][0] + spacing * float(np.cos(c)), route[0][1] + spacing * float(np.sin(c))])
    speeds = np.hypot(vn[keep], ve[keep])
    return {"position_m": [float(lx[0]), float(ly[0])], "heading_deg": _heading_deg(vn[0], ve[0]),
            "speed_mps": float(speeds[0]), "waypoints_m": route, "cruise_speed_mps": float(np.median(speeds))}


def _static_cols(prefix: str, s: Static) -> dict[str, Any]:
    return {f"{prefix}_name": s.name or "", f"{prefix}_ship_type": s.ship_type, f"{prefix}_status": s.status,
            f"{prefix}_length_m": s.length_m, f"{prefix}_width_m": s.width_m, f"{prefix}_ais": s.ais or ""}


def _write_index(out: str, rows: list[dict[str, Any]]) -> None:
    import csv

    with open(os.path.join(out, "index.csv"), "w", encoding="utf-8", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(INDEX_COLUMNS))
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r[k] is None else r[k]) for k in INDEX_COLUMNS})
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pa.table({k: pa.array([r[k] for r in rows]) if rows else pa.array([], pa.string())
                      for k in INDEX_COLUMNS})
    pq.write_table(table, os.path.join(out, "index.parquet"))


def extract(files: Sequence[str | os.PathLike], out: str | os.PathLike, layout: str | None = None,
            config: ExtractConfig | None = None, progress: bool = False) -> ExtractReport:
    """Extracts the encounters of AIS ``files`` (each ``layout``, or detected) into scenario files in
    ``out``, with ``index.csv`` and ``index.parquet``. Bad rows are counted, never raised."""
    cfg = config or ExtractConfig()
    cfg.encounters.validate()
    out = os.fspath(out)
    os.makedirs(out, exist_ok=True)
    start = time.perf_counter()
    counts: Counter = Counter()
    store = Store()
    statics: dict[int, Static] = {}
    names = [os.fspath(f) for f in files]
    for path in names:
        for batch in read(path, layout, counts):
            for mmsi, s in batch.static.items():
                statics.setdefault(mmsi, Static()).update(s)
            clean_batch(batch, store, cfg.clean, counts)
            if progress:
                print(f"\r{path}: {counts['rows']:,} rows", end="", flush=True)
    if progress:
        print()
    phases = {"read_clean_s": time.perf_counter() - start}
    segments = tracks(store, cfg.clean, counts)
    found = find(segments, cfg.encounters)
    phases["tracks_find_s"] = time.perf_counter() - start - phases["read_clean_s"]
    spans = np.array([[s.t[0], s.t[-1]] for s in segments]).reshape(-1, 2)
    origin = store.origin or (0.0, 0.0)
    rows: list[dict[str, Any]] = []
    skipped = 0
    source = ", ".join(os.path.basename(n) for n in names)
    for e in found:
        sa, sb = segments[e.a], segments[e.b]
        t0 = e.t_start
        t1 = min(sa.t[-1], sb.t[-1], t0 + e.tcpa_s + cfg.after_cpa_s, t0 + cfg.max_duration_s)
        if t1 - t0 < cfg.min_duration_s:
            skipped += 1
            continue
        for own, tgt in ((sa, sb), (sb, sa)):
            rows.append(_write_scenario(out, own, tgt, segments, spans, e, t0, t1, origin, statics, cfg, source))
    _write_index(out, rows)
    elapsed = time.perf_counter() - start
    phases["write_s"] = elapsed - phases["read_clean_s"] - phases["tracks_find_s"]
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return ExtractReport(names, counts, len({s.mmsi for s in segments}), len(segments), len(found), len(rows),
                         skipped, elapsed, peak, out, phases)


def _write_scenario(out: str, own: Segment, tgt: Segment, segments: list[Segment], spans: np.ndarray,
                    e: Encounter, t0: float, t1: float, origin: tuple[float, float], statics: dict[int, Static], cfg: ExtractConfig,
                    source: str) -> dict[str, Any]:
    ox, oy, ovn, ove = (float(v[0]) for v in sample_segment(own, np.array([t0])))
    ref_lat, ref_lon = to_geo(np.array([ox]), np.array([oy]), *origin)
    frame = _Frame(origin, (float(ref_lat[0]), float(ref_lon[0])))
    own_doc = _own_ship(own, frame, t0, t1, cfg.waypoint_spacing_m)
    s_own, s_tgt = statics.get(own.mmsi, Static()), statics.get(tgt.mmsi, Static())
    main = _track_target(tgt, frame, t0, t1, s_tgt, None, cfg)
    situation = _core.classify_encounter(own_doc["position_m"], own_doc["heading_deg"], own_doc["speed_mps"],
                                         main["position_m"], main["heading_deg"], main["speed_mps"])
    main["label"] = situation
    vo = (own_doc["speed_mps"] * np.cos(np.radians(own_doc["heading_deg"])),
          own_doc["speed_mps"] * np.sin(np.radians(own_doc["heading_deg"])))
    vt = main["behaviour"]["velocities_mps"][0]
    tcpa, dcpa = _core.cpa(own_doc["position_m"], list(vo), main["position_m"], vt)
    targets = [main]
    for k in np.flatnonzero((spans[:, 0] <= t0) & (spans[:, 1] > t0)):
        other = segments[k]
        if other.mmsi in (own.mmsi, tgt.mmsi):
            continue
        px, py = np.interp(t0, other.t, other.x), np.interp(t0, other.t, other.y)
        if np.hypot(px - ox, py - oy) <= cfg.encounters.range_m:
            targets.append(_track_target(other, frame, t0, t1, statics.get(other.mmsi, Static()), "ais", cfg))
    ticks = np.arange(t0, t1, 1.0)
    a, b = sample_segment(own, ticks), sample_segment(tgt, ticks)
    min_range = float(np.min(np.hypot(a[0] - b[0], a[1] - b[1])))
    stamp = datetime.fromtimestamp(t0, tz=timezone.utc).strftime("%Y%m%dT%H%M%S")
    name = f"{own.mmsi}_{tgt.mmsi}_{stamp}"
    doc = {
        "name": f"ais/{name}",
        "description": (f"AIS encounter from {source}: own ship MMSI {own.mmsi} ({s_own.name or 'unnamed'}), "
                        f"target MMSI {tgt.mmsi} ({s_tgt.name or 'unnamed'}), from {_utc(t0)}; frame tangent at "
                        f"{frame.ref[0]:.6f} N, {frame.ref[1]:.6f} E"),
        "duration_s": round(t1 - t0, 3),
        "own_ship": own_doc,
        "targets": targets,
    }
    _core.validate_scenario(doc)
    with open(os.path.join(out, name + ".json"), "w", encoding="utf-8") as f:
        json.dump(doc, f, indent=1)
    return {"file": name + ".json", "own_mmsi": own.mmsi, "target_mmsi": tgt.mmsi, "start_utc": _utc(t0),
            "duration_s": round(t1 - t0, 3), "situation": situation, "range_m": round(e.range_m, 1),
            "cpa_m": round(float(dcpa), 1), "tcpa_s": round(float(tcpa), 1), "min_range_m": round(min_range, 1),
            "n_targets": len(targets), **_static_cols("own", s_own), **_static_cols("target", s_tgt),
            "source": source}
