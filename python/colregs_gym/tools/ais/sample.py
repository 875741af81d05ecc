"""AIS logs the project makes itself, in the real layouts (no real AIS data can be fetched here): the
project's own simulated ships reported as their transmitters would, with realistic noise, Class A/B
reporting intervals and the bad rows real archives hold.

* :func:`planted_crossing`: a crossing simulated by the project (the own ship by LOS path following,
  the target at constant course and speed, a closest approach of about 18 m between centres), and a
  far third vessel (Class B, 30 km away, with a reporting gap).
* :func:`write_dma`, :func:`write_noaa`, :func:`write_nmea`: reports to a file in each layout, with
  the bad rows of :func:`spoil` (out-of-range positions, SOG 102.3 and heading 511 "not available",
  duplicates, an outlier) and, in the CSVs, lines that do not parse (a wrong column count, a bad time).
* :func:`write_sample`: the small sample the tests and docs use, in all three layouts.
* :func:`write_day`: a day's worth of DMA rows (11 M by default) of kinematic ships, for the
  throughput measurement (``colregs-gym ais sample --day``).

Reporting (ITU-R M.1371-5, Annex 1 Table 1 for Class A, Table 2 for Class B "CS"): Class A every 10 s
at 0-14 kn, 6 s at 14-23 kn, 2 s above, 3 min at anchor; Class B every 30 s above 2 kn, 3 min below.
Each transmitter starts at a random phase. Noise: the reported position has a white Gaussian error of
3 m per axis (a GNSS receiver's; the environment's AIS sensor uses the same model), SOG an error of
σ = 0.1 kn rounded to 0.1 kn, COG σ = 0.5° rounded to 0.1°, the true heading rounded to 1°.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from dataclasses import dataclass, field
from datetime import datetime, timezone
from typing import Any

import numpy as np

from .geo import KNOT_MPS, to_geo
from .layouts import DMA_COLUMNS, DMA_TIME, NAV_STATUS, NOAA_COLUMNS, NOAA_TIME, ship_type_word

__all__ = ["Vessel", "Reports", "reporting_interval", "planted_crossing", "spoil", "write_dma", "write_noaa",
           "write_nmea", "write_sample", "write_day", "SAMPLE_START", "DMA_ORIGIN", "NOAA_ORIGIN"]

#: The sample's first second: 2026-12-01 00:00:00 UTC [POSIX s].
SAMPLE_START = datetime(2026, 12, 1, tzinfo=timezone.utc).timestamp()
#: Where the DMA sample's crossing happens (the Kattegat) and the NOAA sample's (off New York) [deg].
DMA_ORIGIN = (56.2, 11.5)
NOAA_ORIGIN = (40.4, -73.7)

POSITION_SIGMA_M = 3.0
SOG_SIGMA_KN = 0.1
COG_SIGMA_DEG = 0.5


@dataclass
class Vessel:
    """A vessel's static data (what AIS message 5 or 24 says)."""

    mmsi: int
    ais: str  # "A" or "B"
    name: str
    ship_type: int  # AIS code (Table 53)
    length_m: float
    width_m: float
    status: int = 0  # navigational status code


@dataclass
class Reports:
    """Position reports, one entry per report: time [POSIX s], MMSI, position [deg], SOG [kn], COG and
    heading [deg] (NaN: not available), the navigational status code; and each vessel's static data."""

    t: np.ndarray
    mmsi: np.ndarray
    lat: np.ndarray
    lon: np.ndarray
    sog: np.ndarray
    cog: np.ndarray
    heading: np.ndarray
    vessels: dict[int, Vessel] = field(default_factory=dict)

    def take(self, idx: np.ndarray) -> Reports:
        return Reports(self.t[idx], self.mmsi[idx], self.lat[idx], self.lon[idx], self.sog[idx], self.cog[idx],
                       self.heading[idx], self.vessels)

    @staticmethod
    def concat(parts: list[Reports]) -> Reports:
        vessels: dict[int, Vessel] = {}
        for p in parts:
            vessels.update(p.vessels)
        cat = [np.concatenate([getattr(p, k) for p in parts]) for k in ("t", "mmsi", "lat", "lon", "sog", "cog",
                                                                          "heading")]
        out = Reports(cat[0], cat[1], cat[2], cat[3], cat[4], cat[5], cat[6], vessels)
        return out.take(np.argsort(out.t, kind="stable"))

    def __len__(self) -> int:
        return len(self.t)


def reporting_interval(ais: str, sog_kn: float, status: int = 0) -> float:
    """Seconds between position reports (ITU-R M.1371-5 Annex 1 Tables 1-2, not changing course)."""
    if ais == "B":
        return 30.0 if sog_kn > 2.0 else 180.0
    if status in (1, 5) and sog_kn <= 3.0:  # at anchor or moored
        return 180.0
    if sog_kn <= 14.0:
        return 10.0
    if sog_kn <= 23.0:
        return 6.0
    return 2.0


def _report(vessel: Vessel, t: np.ndarray, states: np.ndarray, origin: tuple[float, float], t0: float,
            rng: np.random.Generator) -> Reports:
    """The reports of one vessel whose true states ``[x, y, psi, u, v, r]`` at times ``t`` [s from
    ``t0``] are ``states``, at its reporting interval from a random phase."""
    sog0 = float(np.hypot(states[0, 3], states[0, 4])) / KNOT_MPS
    dt = reporting_interval(vessel.ais, sog0, vessel.status)
    times = np.arange(rng.uniform(0.0, dt), t[-1], dt)
    x = np.interp(times, t, states[:, 0]) + rng.normal(0.0, POSITION_SIGMA_M, times.size)
    y = np.interp(times, t, states[:, 1]) + rng.normal(0.0, POSITION_SIGMA_M, times.size)
    psi = np.interp(times, t, np.unwrap(states[:, 2]))
    u = np.interp(times, t, states[:, 3])
    v = np.interp(times, t, states[:, 4])
    vn = u * np.cos(psi) - v * np.sin(psi)
    ve = u * np.sin(psi) + v * np.cos(psi)
    sog = np.round(np.hypot(vn, ve) / KNOT_MPS + rng.normal(0.0, SOG_SIGMA_KN, times.size), 1).clip(0.0, 102.2)
    cog = np.round((np.degrees(np.arctan2(ve, vn)) + rng.normal(0.0, COG_SIGMA_DEG, times.size)) % 360.0, 1) % 360.0
    heading = np.round(np.degrees(psi) % 360.0) % 360.0
    lat, lon = to_geo(x, y, *origin)
    return Reports(t0 + np.round(times), np.full(times.size, vessel.mmsi, np.int64), lat, lon, sog, cog, heading,
                   {vessel.mmsi: vessel})


def planted_crossing(origin: tuple[float, float] = DMA_ORIGIN, seed: int = 0, t0: float = SAMPLE_START) -> Reports:
    """The reports of a crossing the project simulates: vessel 219000001 (Class A) sails north at
    5 m/s by LOS path following; 219000002 (Class A) crosses from starboard heading west at 5 m/s
    (constant course and speed), its closest approach to the first about 18 m between centres at
    t ≈ 300 s (a near collision); 219000003 (Class B) sails north 30 km east, silent from 400 s to
    1000 s (a reporting gap). Ten minutes of the crossing, twenty of the far vessel."""
    from ...scenarios import Scenario
    from ...sim import simulate

    doc: dict[str, Any] = {
        "name": "planted_crossing", "dt_s": 0.5, "duration_s": 1200, "stop_at_goal": False,
        "own_ship": {"position_m": [0, 0], "heading_deg": 0, "speed_mps": 5,
                     "waypoints_m": [[0, 0], [8000, 0]], "cruise_speed_mps": 5},
        "targets": [
            {"position_m": [1525, 1500], "heading_deg": 270, "speed_mps": 5},
            {"position_m": [0, 30000], "heading_deg": 0, "speed_mps": 3},
        ],
    }
    ep = simulate(Scenario(doc), "los")
    t = np.asarray(ep.t)
    rng = np.random.default_rng(seed)
    ships = [
        (Vessel(219000001, "A", "PLANTED OWN", 70, 8.5, 2.9), np.asarray(ep.own), 600.0),
        (Vessel(219000002, "A", "PLANTED TARGET", 60, 8.5, 2.9), np.asarray(ep.targets[0]), 600.0),
        (Vessel(219000003, "B", "FAR AWAY", 37, 8.5, 2.9), np.asarray(ep.targets[1]), 1200.0),
    ]
    parts = []
    for vessel, states, end in ships:
        keep = t <= end
        parts.append(_report(vessel, t[keep], states[keep], origin, t0, rng))
    reports = Reports.concat(parts)
    gap = (reports.mmsi == 219000003) & (reports.t >= t0 + 400) & (reports.t < t0 + 1000)
    return reports.take(np.flatnonzero(~gap))


#: What :func:`spoil` adds, by kind (tests count them back).
SPOILED = {"position_out_of_range": 2, "sog_not_available": 3, "heading_not_available": 4, "duplicate": 3,
           "outlier": 1}


def spoil(r: Reports, seed: int = 0) -> Reports:
    """The reports with the bad rows real archives hold (:data:`SPOILED` of each kind): positions out
    of range (latitude 91, longitude 181), SOG 102.3 and heading 511 ("not available", ITU-R
    M.1371-5 messages 1-3), exact duplicates, and an outlier 3 km off the track. Only vessel
    219000002's and 219000001's middle reports are touched, never the first two of a vessel."""
    rng = np.random.default_rng(seed + 1)
    r = r.take(np.arange(len(r)))  # a copy
    r.lat, r.lon, r.sog, r.heading = r.lat.copy(), r.lon.copy(), r.sog.copy(), r.heading.copy()
    rows = np.flatnonzero(np.isin(r.mmsi, (219000001, 219000002)))[6:-6]
    pick = rng.choice(rows, sum(SPOILED.values()), replace=False)
    k = 0
    extra = []
    for kind, n in SPOILED.items():
        for i in pick[k:k + n]:
            if kind == "position_out_of_range":
                bad = r.take(np.array([i]))
                bad.lat, bad.lon = np.array([91.0]), np.array([181.0])
                extra.append(bad)
            elif kind == "sog_not_available":
                r.sog[i] = 102.3
            elif kind == "heading_not_available":
                r.heading[i] = 511.0
            elif kind == "duplicate":
                extra.append(r.take(np.array([i])))
            elif kind == "outlier":  # a bad fix: the report 3 km north of where the ship was
                r.lat[i] += 3000.0 / 111_195.0
        k += n
    return Reports.concat([r, *extra])


def _fmt(x: float, digits: int) -> str:
    return "" if not np.isfinite(x) else f"{x:.{digits}f}"


def write_dma(path: str | os.PathLike, r: Reports, garbage: bool = True) -> None:
    """The reports as a DMA CSV (its 26 columns); ``garbage`` adds a line of the wrong length, one with
    an unreadable time and a base station's report, as real files hold."""
    with open(path, "w", encoding="utf-8", newline="\n") as f:
        f.write("# " + ",".join(DMA_COLUMNS) + "\n")
        for i in range(len(r)):
            v = r.vessels[int(r.mmsi[i])]
            ts = datetime.fromtimestamp(float(r.t[i]), tz=timezone.utc).strftime(DMA_TIME)
            heading = "" if np.isnan(r.heading[i]) else f"{int(r.heading[i])}"
            f.write(",".join([
                ts, f"Class {v.ais}", str(v.mmsi), f"{r.lat[i]:.6f}", f"{r.lon[i]:.6f}", NAV_STATUS.get(v.status, ""),
                "0.0" if v.ais == "A" else "", _fmt(r.sog[i], 1), _fmt(r.cog[i], 1), heading, "Unknown", "",
                v.name, ship_type_word(v.ship_type), "", f"{v.width_m:g}", f"{v.length_m:g}", "GPS", "",
                "Unknown", "", "AIS", "", "", "", "",
            ]) + "\n")
            if garbage and i == len(r) // 3:
                f.write("01/12/2026 00:05:00,Class A,219000001,56.2\n")
                f.write("32/13/2026 25:00:00,Class A,219000001,56.200000,11.500000,Under way using engine,"
                        "0.0,9.7,0.0,0,Unknown,,X,Cargo,,3,8,GPS,,Unknown,,AIS,,,,\n")
                f.write(f"{ts},Base Station,2190064,56.716570,11.519047,Unknown value,,,,,Unknown,,,Undefined,,,,"
                        "GPS,,,,AIS,,,,\n")


def write_noaa(path: str | os.PathLike, r: Reports, garbage: bool = True) -> None:
    """The reports as a NOAA MarineCadastre CSV (its 17 columns; heading 511 when unavailable)."""
    with open(path, "w", encoding="utf-8", newline="\n") as f:
        f.write(",".join(NOAA_COLUMNS) + "\n")
        for i in range(len(r)):
            v = r.vessels[int(r.mmsi[i])]
            ts = datetime.fromtimestamp(float(r.t[i]), tz=timezone.utc).strftime(NOAA_TIME)
            heading = "511" if np.isnan(r.heading[i]) else f"{r.heading[i]:.1f}"
            f.write(",".join([
                str(v.mmsi), ts, f"{r.lat[i]:.5f}", f"{r.lon[i]:.5f}", _fmt(r.sog[i], 1), _fmt(r.cog[i], 1), heading,
                v.name, "", "", str(v.ship_type), str(v.status), f"{v.length_m:g}", f"{v.width_m:g}", "", "",
                v.ais,
            ]) + "\n")
            if garbage and i == len(r) // 3:
                f.write("219000001,2026-12-01T00:05:00,40.4\n")
                f.write("219000001,not a time,40.40000,-73.70000,9.7,0.0,0.0,X,,,70,0,8,3,,,A\n")


def _tag(t: float) -> str:
    body = f"c:{int(t)}"
    check = 0
    for ch in body:
        check ^= ord(ch)
    return f"\\{body}*{check:02X}\\"


def write_nmea(path: str | os.PathLike, r: Reports, garbage: bool = True) -> None:
    """The reports as raw ``!AIVDM`` sentences (encoded by ``pyais``), each after an NMEA 4.0 tag block
    with the receiver's time; each vessel's static message (5 or 24) once before its first report;
    ``garbage`` adds a sentence with a bad checksum and a line that is no sentence."""
    from pyais import encode_dict

    seen: set[int] = set()
    with open(path, "w", encoding="ascii", newline="\n") as f:
        for i in range(len(r)):
            v = r.vessels[int(r.mmsi[i])]
            tag = _tag(float(r.t[i]))
            if v.mmsi not in seen:
                seen.add(v.mmsi)
                dims = {"to_bow": int(round(v.length_m / 2)), "to_stern": int(round(v.length_m - round(v.length_m / 2))),
                        "to_port": int(round(v.width_m / 2)), "to_starboard": int(round(v.width_m - round(v.width_m / 2)))}
                static: list[dict[str, Any]]
                if v.ais == "A":
                    static = [{"type": 5, "mmsi": v.mmsi, "shipname": v.name, "ship_type": v.ship_type, **dims}]
                else:
                    static = [{"type": 24, "mmsi": v.mmsi, "partno": 0, "shipname": v.name},
                              {"type": 24, "mmsi": v.mmsi, "partno": 1, "ship_type": v.ship_type, **dims}]
                for k, msg in enumerate(static):
                    for s in encode_dict(msg, talker_id="AI", sentence_type="VDM", seq_id=k % 10):
                        f.write(tag + s + "\n")
            lat, lon = float(r.lat[i]), float(r.lon[i])
            pos: dict[str, Any] = {
                "mmsi": v.mmsi, "lat": lat if abs(lat) <= 90 else 91.0, "lon": lon if abs(lon) <= 180 else 181.0,
                "speed": 102.3 if not np.isfinite(r.sog[i]) or r.sog[i] >= 102.2 else float(r.sog[i]),
                "course": 360.0 if not np.isfinite(r.cog[i]) else float(r.cog[i]),
                "heading": 511 if not np.isfinite(r.heading[i]) or r.heading[i] > 359 else int(r.heading[i]),
                "second": int(r.t[i]) % 60,
            }
            pos.update({"type": 1, "status": v.status} if v.ais == "A" else {"type": 18})
            for s in encode_dict(pos, talker_id="AI", sentence_type="VDM"):
                f.write(tag + s + "\n")
            if garbage and i == len(r) // 3:
                f.write(tag + "!AIVDM,1,1,,A,13@ndh@P1Q0jFb0OhN83QBlIP000,0*FF\n")
                f.write("this is not a sentence\n")


def write_sample(out: str | os.PathLike, seed: int = 0) -> dict[str, str]:
    """The small sample in ``out``: ``dma.csv``, ``noaa.csv`` (the crossing off New York) and
    ``nmea.txt``, each :func:`planted_crossing` with :func:`spoil`'s bad rows. Returns the paths."""
    os.makedirs(out, exist_ok=True)
    paths = {k: os.path.join(out, name) for k, name in (("dma", "dma.csv"), ("noaa", "noaa.csv"), ("nmea", "nmea.txt"))}
    dma = spoil(planted_crossing(DMA_ORIGIN, seed), seed)
    write_dma(paths["dma"], dma)
    write_nmea(paths["nmea"], dma)
    write_noaa(paths["noaa"], spoil(planted_crossing(NOAA_ORIGIN, seed), seed))
    return paths


def _day_chunks(rows: int, seed: int, chunk_s: float = 600.0) -> Iterator[dict[str, np.ndarray]]:
    """A day of kinematic ships reporting, in time order, ``chunk_s`` at a time: enough ships that the
    day has about ``rows`` reports, on straight courses reflected inside a 300 km square."""
    rng = np.random.default_rng(seed)
    mix = np.array([0.7, 0.1, 0.2])  # Class A slow, Class A fast, Class B
    per_day = np.array([86400 / 10, 86400 / 6, 86400 / 30])
    n = max(2, int(round(rows / float(mix @ per_day))))
    kind = rng.choice(3, n, p=mix)
    speed_kn = np.where(kind == 1, rng.uniform(15, 22, n), rng.uniform(3, 13, n))
    interval = np.where(kind == 0, 10.0, np.where(kind == 1, 6.0, 30.0))
    course = rng.uniform(0, 2 * np.pi, n)
    side = 300_000.0
    p0 = rng.uniform(0, side, (n, 2))
    v = np.stack([np.cos(course), np.sin(course)], 1) * (speed_kn * KNOT_MPS)[:, None]
    phase = rng.uniform(0, interval)
    for start in np.arange(0.0, 86400.0, chunk_s):
        k0 = np.ceil((start - phase) / interval)
        k1 = np.ceil((start + chunk_s - phase) / interval)
        counts = (k1 - k0).astype(np.int64)
        ship = np.repeat(np.arange(n), counts)
        first = np.repeat(k0, counts)
        offs = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
        t = phase[ship] + (first + offs) * interval[ship]
        raw = p0[ship] + v[ship] * t[:, None]
        w = raw % (2 * side)  # reflected inside [0, side]: out on [0, side), back on [side, 2 side)
        back = w >= side
        folded = np.where(back, 2 * side - w, w)
        vel = np.where(back, -v[ship], v[ship])
        order = np.argsort(t, kind="stable")
        yield {"t": t[order], "ship": ship[order], "x": folded[order, 0] - side / 2, "y": folded[order, 1] - side / 2,
               "vn": vel[order, 0], "ve": vel[order, 1], "kind": kind[ship[order]], "rng": rng.random(order.size)}


def write_day(path: str | os.PathLike, rows: int = 11_000_000, seed: int = 0,
              origin: tuple[float, float] = DMA_ORIGIN) -> int:
    """A day of DMA rows (about ``rows``) in ``path``, written a chunk at a time (bounded memory), with
    about 0.5 % bad rows (out-of-range positions, SOG 102.3, heading 511, duplicates). Returns the
    number of rows written. Needs pyarrow."""
    import pyarrow as pa
    import pyarrow.compute as pc
    import pyarrow.csv as pacsv

    rng = np.random.default_rng(seed + 7)
    written = 0
    opts = pacsv.WriteOptions(include_header=False, quoting_style="none")
    with open(path, "wb") as f:
        f.write(("# " + ",".join(DMA_COLUMNS) + "\n").encode())
        for c in _day_chunks(rows, seed):
            m = c["t"].size
            lat, lon = to_geo(c["x"] + rng.normal(0, POSITION_SIGMA_M, m), c["y"] + rng.normal(0, POSITION_SIGMA_M, m),
                              *origin)
            sog = np.round(np.hypot(c["vn"], c["ve"]) / KNOT_MPS + rng.normal(0, SOG_SIGMA_KN, m), 1)
            cog = np.round(np.degrees(np.arctan2(c["ve"], c["vn"])) % 360.0, 1) % 360.0
            heading = np.round(cog).astype(np.int64) % 360
            u = c["rng"]
            lat = np.where(u < 0.001, 91.0, lat)
            sog = np.where((u >= 0.001) & (u < 0.003), 102.3, sog)
            heading = np.where((u >= 0.003) & (u < 0.005), 511, heading)
            dup = np.flatnonzero((u >= 0.005) & (u < 0.006))
            idx = np.sort(np.concatenate([np.arange(m), dup]))
            ts = pa.array((SAMPLE_START + np.floor(c["t"][idx])).astype("datetime64[s]"))

            mobile = np.where(c["kind"][idx] == 2, "Class B", "Class A")
            empty = pa.nulls(idx.size, pa.string())
            table = pa.table({
                "Timestamp": pc.strftime(ts, format=DMA_TIME),
                "Type of mobile": pa.array(mobile),
                "MMSI": pa.array(219_100_000 + c["ship"][idx]),
                "Latitude": pa.array(np.round(lat[idx], 6)), "Longitude": pa.array(np.round(lon[idx], 6)),
                "Navigational status": pa.array(np.where(c["kind"][idx] == 2, "Unknown value", "Under way using engine")),
                "ROT": empty, "SOG": pa.array(sog[idx]), "COG": pa.array(cog[idx]), "Heading": pa.array(heading[idx]),
                "IMO": empty, "Callsign": empty, "Name": empty, "Ship type": pa.array(np.full(idx.size, "Cargo")),
                **{k: empty for k in DMA_COLUMNS[14:]},
            })
            pacsv.write_csv(table, f, write_options=opts)
            written += idx.size
    return written
