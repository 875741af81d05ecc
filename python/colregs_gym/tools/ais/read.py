"""Streaming readers of the AIS layouts (:mod:`.layouts`): a file in, batches of position reports out,
never the whole file in memory (the CSVs through pyarrow's streaming CSV reader, a block at a time;
NMEA a line at a time through ``pyais``).

Every batch is a :class:`Batch` of the same columns whatever the layout: time [POSIX s], MMSI, position
[deg], SOG [kn], COG and heading [deg] (NaN when empty or unreadable: :mod:`.clean` applies the "not
available" rules), the transceiver class, and the latest static data of each vessel in the batch. What
cannot be read at all (a line of the wrong length, an unreadable time or MMSI, a sentence with a bad
checksum, a base station's report) is counted in ``counts`` and skipped, never raised.
"""

from __future__ import annotations

import os
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ... import _core
from .layouts import DMA_COLUMNS, DMA_TIME, LAYOUTS, NAV_STATUS_CODE, NOAA_COLUMNS, NOAA_TIME, detect, ship_type_code

__all__ = ["Batch", "Static", "read", "layout_of", "BLOCK_BYTES"]

#: Bytes the CSV reader parses at a time (its memory is a few of these).
BLOCK_BYTES = 4 << 20


@dataclass
class Static:
    """A vessel's AIS static and voyage data, as far as the log says (None: not said)."""

    name: str | None = None
    ship_type: int | None = None  # AIS code (ITU-R M.1371-5 Table 53)
    status: int | None = None  # navigational status code
    length_m: float | None = None
    width_m: float | None = None
    ais: str | None = None  # "A" or "B"

    def update(self, other: Static) -> None:
        for k, v in vars(other).items():
            if v is not None and v != "":
                setattr(self, k, v)


@dataclass
class Batch:
    """Position reports (one entry per report) and the static data seen with them."""

    t: np.ndarray
    mmsi: np.ndarray
    lat: np.ndarray
    lon: np.ndarray
    sog: np.ndarray
    cog: np.ndarray
    heading: np.ndarray
    ais: np.ndarray  # int8: 1 Class A, 2 Class B
    static: dict[int, Static] = field(default_factory=dict)

    def take(self, keep: np.ndarray) -> Batch:
        return Batch(self.t[keep], self.mmsi[keep], self.lat[keep], self.lon[keep], self.sog[keep],
                     self.cog[keep], self.heading[keep], self.ais[keep], self.static)

    def __len__(self) -> int:
        return int(self.t.size)


def layout_of(path: str | os.PathLike) -> str:
    """The layout of a file from its first line (:func:`.layouts.detect`); a clear error if unknown."""
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            first = f.readline()
    except OSError as e:
        raise _core.io_error(os.fspath(path), str(e.strerror or e)) from None
    found = detect(first)
    if found is None:
        raise _core.invalid_value(
            "format", f"{os.fspath(path)} starting {first[:60]!r}",
            "a DMA CSV ('# Timestamp,Type of mobile,MMSI,...'), a NOAA CSV ('MMSI,BaseDateTime,...') or NMEA "
            "('!AIVDM,...' lines); name it with --format dma|noaa|nmea if the header is missing")
    return found


def read(path: str | os.PathLike, layout: str | None = None, counts: Counter | None = None,
         block_bytes: int = BLOCK_BYTES) -> Iterator[Batch]:
    """The position reports of one file, a batch at a time. ``layout``: ``dma``, ``noaa``, ``nmea``
    or None (detected from the first line). Problems are counted in ``counts``."""
    counts = Counter() if counts is None else counts
    layout = layout or layout_of(path)
    if layout not in LAYOUTS:
        raise _core.invalid_value("format", repr(layout), ", ".join(LAYOUTS))
    if layout == "nmea":
        yield from _read_nmea(path, counts)
    else:
        yield from _read_csv(path, layout, counts, block_bytes)


_NUMBER = r"^\s*-?[0-9]+(\.[0-9]*)?\s*$"


def _numbers(arr: Any) -> np.ndarray:
    """A string column as float64, NaN where it is empty or not a number."""
    import pyarrow as pa
    import pyarrow.compute as pc

    ok = pc.fill_null(pc.match_substring_regex(arr, _NUMBER), False)
    clean = pc.if_else(ok, pc.utf8_trim_whitespace(arr), pa.scalar(None, pa.string()))
    return np.asarray(pc.cast(clean, pa.float64()).to_numpy(zero_copy_only=False), dtype=np.float64)


def _read_csv(path: str | os.PathLike, layout: str, counts: Counter, block_bytes: int) -> Iterator[Batch]:
    import pyarrow as pa
    import pyarrow.compute as pc
    import pyarrow.csv as pacsv

    columns = DMA_COLUMNS if layout == "dma" else NOAA_COLUMNS
    if layout == "dma":
        names = {"t": "Timestamp", "cls": "Type of mobile", "mmsi": "MMSI", "lat": "Latitude", "lon": "Longitude",
                 "sog": "SOG", "cog": "COG", "heading": "Heading", "name": "Name", "type": "Ship type",
                 "status": "Navigational status", "length": "Length", "width": "Width"}
        time_format = DMA_TIME
    else:
        names = {"t": "BaseDateTime", "cls": "TransceiverClass", "mmsi": "MMSI", "lat": "LAT", "lon": "LON",
                 "sog": "SOG", "cog": "COG", "heading": "Heading", "name": "VesselName", "type": "VesselType",
                 "status": "Status", "length": "Length", "width": "Width"}
        time_format = NOAA_TIME

    def bad_row(row: Any) -> str:
        counts["malformed_line"] += 1
        counts["rows"] += 1  # a line read, though not a row
        return "skip"

    reader = pacsv.open_csv(
        os.fspath(path),
        read_options=pacsv.ReadOptions(column_names=list(columns), skip_rows=1, block_size=block_bytes),
        parse_options=pacsv.ParseOptions(invalid_row_handler=bad_row),
        convert_options=pacsv.ConvertOptions(
            include_columns=list(names.values()),
            column_types={c: pa.string() for c in names.values()},
            strings_can_be_null=True,
        ),
    )
    for rb in reader:
        counts["rows"] += rb.num_rows
        col = {k: rb.column(v) for k, v in names.items()}
        ts = pc.strptime(col["t"], format=time_format, unit="s", error_is_null=True)
        t = np.asarray(pc.cast(ts, pa.int64()).to_numpy(zero_copy_only=False), dtype=np.float64)
        mmsi_f = _numbers(col["mmsi"])
        cls_text = np.asarray(col["cls"].to_numpy(zero_copy_only=False), dtype=object)
        if layout == "dma":
            ais = np.where(cls_text == "Class A", 1, np.where(cls_text == "Class B", 2, 0)).astype(np.int8)
        else:
            ais = np.where(cls_text == "A", 1, np.where(cls_text == "B", 2, 0)).astype(np.int8)
        bad_t = ~np.isfinite(t)
        bad_id = ~np.isfinite(mmsi_f)
        not_vessel = (ais == 0) & ~bad_t & ~bad_id
        counts["unreadable_time"] += int(bad_t.sum())
        counts["unreadable_mmsi"] += int((bad_id & ~bad_t).sum())
        counts["not_a_vessel"] += int(not_vessel.sum())
        keep = np.flatnonzero(~bad_t & ~bad_id & ~not_vessel)
        batch = Batch(t[keep], mmsi_f[keep].astype(np.int64), _numbers(col["lat"])[keep], _numbers(col["lon"])[keep],
                      _numbers(col["sog"])[keep], _numbers(col["cog"])[keep], _numbers(col["heading"])[keep], ais[keep])
        if keep.size:
            batch.static = _csv_static(layout, batch.mmsi, keep, col, ais)
        yield batch


def _csv_static(layout: str, mmsi: np.ndarray, keep: np.ndarray, col: dict[str, Any], ais: np.ndarray
                ) -> dict[int, Static]:
    """The static data of the last row of each vessel in a batch."""
    _, last = np.unique(mmsi[::-1], return_index=True)
    rows = keep[mmsi.size - 1 - last]
    take = {k: col[k].take(rows).to_pylist() for k in ("name", "type", "status", "length", "width")}
    out: dict[int, Static] = {}
    for j, r in enumerate(rows):
        st, ty = take["status"][j], take["type"][j]
        if layout == "dma":
            status = NAV_STATUS_CODE.get(st) if st else None
            ship_type = ship_type_code(ty) if ty else None
        else:
            status = int(float(st)) if st and st.replace(".", "", 1).isdigit() else None
            ship_type = int(float(ty)) if ty and ty.replace(".", "", 1).isdigit() else None
        out[int(mmsi[mmsi.size - 1 - last[j]])] = Static(
            name=take["name"][j] or None, ship_type=ship_type, status=status, length_m=_float(take["length"][j]),
            width_m=_float(take["width"][j]), ais="A" if ais[r] == 1 else "B")
    return out


def _float(s: str | None) -> float | None:
    try:
        return float(s) if s else None
    except ValueError:
        return None


#: Reports per NMEA batch.
NMEA_BATCH = 50_000


def _read_nmea(path: str | os.PathLike, counts: Counter) -> Iterator[Batch]:
    from pyais.stream import IterMessages

    def lines() -> Iterator[bytes]:
        with open(path, "rb") as f:
            for raw in f:
                counts["rows"] += 1
                line = raw.strip()
                if line.startswith((b"!", b"\\")):
                    yield line
                elif line:
                    counts["not_a_sentence"] += 1

    rows: list[tuple[float, int, float, float, float, float, float, int]] = []
    static: dict[int, Static] = {}
    for msg in IterMessages(lines()):
        if not msg.is_valid:
            counts["bad_checksum"] += 1
            continue
        try:
            d: dict[str, Any] = dict(msg.decode().asdict())
        except Exception:  # pyais raises several kinds on a payload it cannot decode
            counts["undecodable_sentence"] += 1
            continue
        kind = d.get("msg_type")
        raw_mmsi = d.get("mmsi")
        if not isinstance(raw_mmsi, int):
            counts["unreadable_mmsi"] += 1
            continue
        mmsi: int = raw_mmsi
        if kind in (1, 2, 3, 18, 19):
            t = _tag_time(msg)
            if t is None:
                counts["unreadable_time"] += 1
                continue
            ais = 1 if kind in (1, 2, 3) else 2
            rows.append((t, int(mmsi), _nan(d.get("lat")), _nan(d.get("lon")), _nan(d.get("speed")),
                         _nan(d.get("course")), _nan(d.get("heading")), ais))
            if kind in (1, 2, 3) and d.get("status") is not None:
                static.setdefault(int(mmsi), Static()).update(Static(status=int(d["status"]), ais="A"))
        elif kind in (5, 24):
            s = Static(ais="A" if kind == 5 else "B")
            if d.get("shipname"):
                s.name = str(d["shipname"]).strip() or None
            if d.get("ship_type") is not None:
                s.ship_type = int(d["ship_type"])
            if d.get("to_bow") is not None and d.get("to_stern") is not None:
                s.length_m = float(d["to_bow"] + d["to_stern"]) or None
                s.width_m = float((d.get("to_port") or 0) + (d.get("to_starboard") or 0)) or None
            static.setdefault(int(mmsi), Static()).update(s)
        else:
            counts["other_message"] += 1
        if len(rows) >= NMEA_BATCH:
            yield _nmea_batch(rows, static)
            rows, static = [], {}
    if rows or static:
        yield _nmea_batch(rows, static)


def _nan(x: Any) -> float:
    return float("nan") if x is None else float(x)


def _tag_time(msg: Any) -> float | None:
    tb = msg.tag_block
    if tb is None:
        return None
    try:
        tb.init()
        t = tb.receiver_timestamp
        return float(t) if t else None
    except Exception:  # a malformed tag block
        return None


def _nmea_batch(rows: list, static: dict[int, Static]) -> Batch:
    a = np.array(rows, dtype=np.float64).reshape(-1, 8)
    return Batch(a[:, 0], a[:, 1].astype(np.int64), a[:, 2], a[:, 3], a[:, 4], a[:, 5], a[:, 6],
                 a[:, 7].astype(np.int8), static)
