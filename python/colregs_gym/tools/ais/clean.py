"""The cleaning rules for AIS position reports, each counted (:data:`RULES` names them), never raised.

Per batch, as it streams (:func:`clean_batch`):

1. ``position_out_of_range``: latitude outside [−90, 90] or longitude outside [−180, 180], or empty
   (91° and 181° are AIS's "not available", ITU-R M.1371-5 messages 1-3): the report is dropped.
2. ``sog_not_available`` (SOG empty or ≥ 102.2 kn: 102.3 is "not available"), ``cog_not_available``
   (COG empty or ≥ 360°) and ``heading_not_available`` (empty or > 359°: 511 is "not available"):
   the value becomes NaN, the report stays (its position is good).
3. ``duplicate``: a second report of a vessel at the same second: dropped.
4. ``thinned``: every report of a vessel but the first of each ``resample_s`` bucket of time: dropped,
   to bound memory.

Per vessel, at the end (:func:`tracks`), over every kept report in time order: rules 3 and 4 again
(so the reports kept do not depend on how the file was cut into batches: the first of a bucket over
all batches is the first of the batches' firsts; only whether a report at a batch's edge is counted a
duplicate or thinned may differ), then

5. ``outlier``: a report whose implied speed from the vessel's previous report *and* to its next is
   above ``max_speed_kn`` (a position jump, not a fast ship): dropped;
6. ``gap``: a vessel silent for more than ``gap_s`` has its track split there (two segments).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

import numpy as np

from .geo import KNOT_MPS, to_local
from .read import Batch

__all__ = ["CleanConfig", "clean_batch", "Store", "Segment", "tracks", "RULES"]

RULES = ("position_out_of_range", "sog_not_available", "cog_not_available", "heading_not_available", "duplicate",
         "outlier", "thinned", "gap")


@dataclass(frozen=True)
class CleanConfig:
    """The cleaning thresholds."""

    #: A position jump faster than this is an outlier [kn] (the fastest craft in AIS logs do ~50 kn).
    max_speed_kn: float = 60.0
    #: Keep at most one report per vessel per this many seconds [s].
    resample_s: float = 10.0
    #: Split a vessel's track where it is silent longer than this [s] (Class B at anchor reports
    #: every 3 min, ITU-R M.1371-5 Table 2).
    gap_s: float = 360.0


def _outliers(t: np.ndarray, x: np.ndarray, y: np.ndarray, same_prev: np.ndarray, max_mps: float) -> np.ndarray:
    """Reports (sorted by vessel and time) too fast to reach from the previous report and to leave for
    the next; ``same_prev[i]``: report ``i - 1`` is the same vessel's."""
    n = t.size
    if n < 3:
        return np.zeros(n, dtype=bool)
    d = np.hypot(np.diff(x), np.diff(y))
    dt = np.maximum(np.diff(t), 1.0)
    fast = (d / dt > max_mps) & same_prev[1:]
    bad = np.zeros(n, dtype=bool)
    bad[1:-1] = fast[:-1] & fast[1:]
    return bad


class Store:
    """The kept reports of every file, compactly (time float64, MMSI int32, position in a plane tangent
    at the first kept report as float32 metres, SOG and COG float32), a batch at a time."""

    def __init__(self) -> None:
        self.origin: tuple[float, float] | None = None
        self._cols: list[list[np.ndarray]] = [[] for _ in range(6)]
        self.n = 0

    def add(self, b: Batch, x: np.ndarray, y: np.ndarray) -> None:
        parts: tuple[np.ndarray, ...] = (b.t.astype(np.float64), b.mmsi.astype(np.int32), x.astype(np.float32), y.astype(np.float32),
                 b.sog.astype(np.float32), b.cog.astype(np.float32))
        for col, part in zip(self._cols, parts, strict=True):
            col.append(part)
        self.n += b.t.size

    def columns(self) -> tuple[np.ndarray, ...]:
        """The kept reports, sorted by vessel then time (the parts are released a column at a time)."""
        dtypes = ("f8", "i4", "f4", "f4", "f4", "f4")
        cols: list[np.ndarray] = []
        for k in range(6):
            cols.append(np.concatenate(self._cols[k]) if self._cols[k] else np.zeros(0, dtype=dtypes[k]))
            self._cols[k] = []
        order = np.lexsort((cols[0], cols[1]))
        for k in range(6):
            cols[k] = cols[k][order]
        return tuple(cols)

    @property
    def nbytes(self) -> int:
        return sum(a.nbytes for col in self._cols for a in col)


def clean_batch(b: Batch, store: Store, cfg: CleanConfig, counts: Counter) -> None:
    """Applies rules 1-4 to a batch and adds what is kept to ``store``."""
    bad_pos = ~(np.abs(b.lat) <= 90.0) | ~(np.abs(b.lon) <= 180.0)
    counts["position_out_of_range"] += int(bad_pos.sum())
    b = b.take(np.flatnonzero(~bad_pos))
    sog_na = ~(b.sog < 102.2) | (b.sog < 0)
    cog_na = ~(b.cog < 360.0) | (b.cog < 0)
    hdg_na = ~(b.heading <= 359.0) | (b.heading < 0)
    counts["sog_not_available"] += int(sog_na.sum())
    counts["cog_not_available"] += int(cog_na.sum())
    counts["heading_not_available"] += int(hdg_na.sum())
    b.sog = np.where(sog_na, np.nan, b.sog)
    b.cog = np.where(cog_na, np.nan, b.cog)
    b.heading = np.where(hdg_na, np.nan, b.heading)
    if len(b) == 0:
        return
    if store.origin is None:
        store.origin = (float(b.lat[0]), float(b.lon[0]))
    order = np.lexsort((b.t, b.mmsi))
    b = b.take(order)
    same_prev = np.zeros(len(b), dtype=bool)
    same_prev[1:] = b.mmsi[1:] == b.mmsi[:-1]
    dup = same_prev & np.concatenate([[False], b.t[1:] == b.t[:-1]])
    counts["duplicate"] += int(dup.sum())
    b = b.take(np.flatnonzero(~dup))
    thin = _thinned(b.t, b.mmsi, cfg.resample_s)
    counts["thinned"] += int(thin.sum())
    b = b.take(np.flatnonzero(~thin))
    x, y = to_local(b.lat, b.lon, *store.origin)
    store.add(b, x, y)


def _thinned(t: np.ndarray, mmsi: np.ndarray, resample_s: float) -> np.ndarray:
    """Reports (sorted by vessel and time) after the first of their vessel's ``resample_s`` bucket."""
    thin = np.zeros(t.size, dtype=bool)
    if resample_s > 0 and t.size > 1:
        bucket = np.floor(t / resample_s)
        thin[1:] = (mmsi[1:] == mmsi[:-1]) & (bucket[1:] == bucket[:-1])
    return thin


@dataclass
class Segment:
    """One vessel's track between gaps: times [POSIX s], positions in the store's plane [m], SOG [kn]
    and COG [deg] (NaN where not available)."""

    mmsi: int
    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    sog: np.ndarray
    cog: np.ndarray
    _v: tuple[np.ndarray, np.ndarray] | None = None

    def velocity(self) -> tuple[np.ndarray, np.ndarray]:
        """``(v_north, v_east)`` [m/s] at each fix: from SOG and COG where both are given, else from the
        neighbouring fixes (central differences). Computed once."""
        if self._v is None:
            self._v = self._velocity()
        return self._v

    def _velocity(self) -> tuple[np.ndarray, np.ndarray]:
        vn_fd = np.gradient(self.x, self.t) if self.t.size > 1 else np.zeros(1)
        ve_fd = np.gradient(self.y, self.t) if self.t.size > 1 else np.zeros(1)
        sog = self.sog.astype(np.float64) * KNOT_MPS
        cog = np.radians(self.cog.astype(np.float64))
        ok = np.isfinite(sog) & np.isfinite(cog)
        return np.where(ok, sog * np.cos(cog), vn_fd), np.where(ok, sog * np.sin(cog), ve_fd)


def tracks(store: Store, cfg: CleanConfig, counts: Counter, min_fixes: int = 3) -> list[Segment]:
    """Every vessel's segments from the store, after rules 3-4 across batches, the outlier and the gap
    rules."""
    t, mmsi, x, y, sog, cog = store.columns()
    n = t.size
    same_prev = np.zeros(n, dtype=bool)
    same_prev[1:] = mmsi[1:] == mmsi[:-1]
    dup = same_prev & np.concatenate([[False], t[1:] == t[:-1]])
    counts["duplicate"] += int(dup.sum())
    keep = ~dup
    t, mmsi, x, y, sog, cog, same_prev = (a[keep] for a in (t, mmsi, x, y, sog, cog, same_prev))
    thin = _thinned(t, mmsi, cfg.resample_s)
    counts["thinned"] += int(thin.sum())
    keep = ~thin
    t, mmsi, x, y, sog, cog, same_prev = (a[keep] for a in (t, mmsi, x, y, sog, cog, same_prev))
    out = _outliers(t, x.astype(np.float64), y.astype(np.float64), same_prev, cfg.max_speed_kn * KNOT_MPS)
    counts["outlier"] += int(out.sum())
    keep = ~out
    t, mmsi, x, y, sog, cog, same_prev = (a[keep] for a in (t, mmsi, x, y, sog, cog, same_prev))
    gap = same_prev & np.concatenate([[False], np.diff(t) > cfg.gap_s]) if t.size else same_prev
    counts["gap"] += int(gap.sum())
    starts = np.flatnonzero(~same_prev | gap)
    ends = np.append(starts[1:], t.size) if starts.size else starts
    segs = []
    for a, b in zip(starts, ends, strict=True):
        if b - a >= min_fixes:
            segs.append(Segment(int(mmsi[a]), t[a:b], x[a:b].astype(np.float64), y[a:b].astype(np.float64),
                                sog[a:b], cog[a:b]))
    return segs
