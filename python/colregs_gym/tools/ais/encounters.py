"""Encounters in cleaned AIS tracks: pairs of moving vessels within ``range_m`` whose closest point of
approach, predicted from their velocities, is nearer than ``cpa_m`` within ``tcpa_s``.

Every segment (:class:`.clean.Segment`) is sampled on a common clock every ``step_s`` (positions
linear between fixes, velocities from SOG/COG); at each tick the pairs within ``range_m`` are found
(a k-d tree) and screened by the CPA of two constant-velocity points (thesis eqs. 3.27-3.28:
``t_cpa = −(Δp·Δv)/|Δv|²``, ``d_cpa = |Δp + t_cpa Δv|``, vectorised here over the candidates). The ticks of a
pair that pass, with no more than ``merge_s`` between them, are one encounter; it starts at its first
tick. The encounter's situation and its reported CPA come from the project's classifier and CPA through
the binding (:func:`colregs_gym.classify_encounter`, ``_core.cpa``), from each ship's point of view.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ... import _core
from .clean import Segment
from .geo import KNOT_MPS

__all__ = ["EncounterConfig", "Encounter", "find", "sample_segment"]


@dataclass(frozen=True)
class EncounterConfig:
    """What counts as an encounter (defaults: 3 NM, 0.5 NM within 15 min, both above 2 kn)."""

    range_m: float = 5556.0  # 3 NM
    cpa_m: float = 926.0  # 0.5 NM
    tcpa_s: float = 900.0
    min_speed_kn: float = 2.0
    step_s: float = 10.0
    merge_s: float = 120.0

    def validate(self) -> None:
        for name in ("range_m", "cpa_m", "tcpa_s", "step_s", "merge_s"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise _core.invalid_value(name, repr(v), "a finite number > 0")
        if not (np.isfinite(self.min_speed_kn) and self.min_speed_kn >= 0):
            raise _core.invalid_value("min_speed_kn", repr(self.min_speed_kn), "a finite number >= 0")


@dataclass
class Encounter:
    """A pair's encounter: segments ``a`` and ``b`` (indices into the segment list), its first tick
    [POSIX s], the range and predicted CPA/TCPA there, and its last passing tick."""

    a: int
    b: int
    t_start: float
    t_last: float
    range_m: float
    cpa_m: float
    tcpa_s: float


def sample_segment(seg: Segment, times: np.ndarray) -> tuple[np.ndarray, ...]:
    """``(x, y, vn, ve)`` of a segment at ``times`` inside its span: positions linear between fixes,
    velocities linear between the fixes' velocities (:meth:`.clean.Segment.velocity`)."""
    vn, ve = seg.velocity()
    return (np.interp(times, seg.t, seg.x), np.interp(times, seg.t, seg.y), np.interp(times, seg.t, vn),
            np.interp(times, seg.t, ve))


#: Ticks per window of the clock (an hour at the default 10 s).
WINDOW_TICKS = 360


def _window_hits(segments: list[Segment], spans: np.ndarray, mmsi: np.ndarray, t_lo: float, t_hi: float,
                 cfg: EncounterConfig, min_speed: float, hits: list[np.ndarray]) -> None:
    """The passing pair-ticks in ``[t_lo, t_hi]``, appended to ``hits`` as rows ``[seg_lo, seg_hi, t,
    range, d_cpa, t_cpa]``."""
    from scipy.spatial import cKDTree

    t_all, seg_all, x_all, y_all, vn_all, ve_all = [], [], [], [], [], []
    for k in np.flatnonzero((spans[:, 0] <= t_hi) & (spans[:, 1] >= t_lo)):
        s = segments[k]
        lo = max(np.ceil(s.t[0] / cfg.step_s), np.ceil(t_lo / cfg.step_s - 1e-9))
        hi = min(np.floor(s.t[-1] / cfg.step_s), np.floor(t_hi / cfg.step_s + 1e-9))
        ticks = np.arange(lo, hi + 1) * cfg.step_s
        if ticks.size == 0:
            continue
        x, y, vn, ve = sample_segment(s, ticks)
        t_all.append(ticks)
        seg_all.append(np.full(ticks.size, k, np.int64))
        x_all.append(x)
        y_all.append(y)
        vn_all.append(vn)
        ve_all.append(ve)
    if not t_all:
        return
    t: np.ndarray = np.concatenate(t_all)
    order = np.argsort(t, kind="stable")
    t = t[order]
    seg: np.ndarray = np.concatenate(seg_all)[order]
    x, y, vn, ve = (np.concatenate(a)[order] for a in (x_all, y_all, vn_all, ve_all))
    bounds = np.flatnonzero(np.diff(t)) + 1
    starts = np.concatenate([[0], bounds])
    ends = np.concatenate([bounds, [t.size]])
    for a0, a1 in zip(starts, ends, strict=True):
        if a1 - a0 < 2:
            continue
        pts = np.stack([x[a0:a1], y[a0:a1]], 1)
        pairs = cKDTree(pts).query_pairs(cfg.range_m, output_type="ndarray")
        if pairs.size == 0:
            continue
        i, j = pairs[:, 0] + a0, pairs[:, 1] + a0
        keep = mmsi[seg[i]] != mmsi[seg[j]]
        keep &= (np.hypot(vn[i], ve[i]) >= min_speed) & (np.hypot(vn[j], ve[j]) >= min_speed)
        i, j = i[keep], j[keep]
        dx, dy = x[j] - x[i], y[j] - y[i]
        dvx, dvy = vn[j] - vn[i], ve[j] - ve[i]
        dv2 = dvx * dvx + dvy * dvy
        tc = np.where(dv2 > 1e-12, -(dx * dvx + dy * dvy) / np.maximum(dv2, 1e-12), 0.0)  # thesis eq. (3.27)
        dc = np.hypot(dx + tc * dvx, dy + tc * dvy)  # thesis eq. (3.28)
        ok = (tc >= 0) & (tc <= cfg.tcpa_s) & (dc <= cfg.cpa_m)
        if ok.any():
            i, j = i[ok], j[ok]
            lo_, hi_ = np.minimum(seg[i], seg[j]), np.maximum(seg[i], seg[j])
            hits.append(np.stack([lo_, hi_, t[i], np.hypot(dx[ok], dy[ok]), dc[ok], tc[ok]], 1))


def find(segments: list[Segment], cfg: EncounterConfig) -> list[Encounter]:
    """Every encounter among ``segments`` (those of one vessel never meet each other)."""
    cfg.validate()
    if len(segments) < 2:
        return []
    mmsi = np.array([s.mmsi for s in segments], dtype=np.int64)
    spans = np.array([[s.t[0], s.t[-1]] for s in segments])
    min_speed = cfg.min_speed_kn * KNOT_MPS
    hits: list[np.ndarray] = []
    # The clock in windows of WINDOW_TICKS ticks, so that the samples in memory are an hour's, not a day's.
    first = np.ceil(spans[:, 0].min() / cfg.step_s)
    last = np.floor(spans[:, 1].max() / cfg.step_s)
    for w0 in np.arange(first, last + 1, WINDOW_TICKS):
        w1 = min(w0 + WINDOW_TICKS - 1, last)
        _window_hits(segments, spans, mmsi, w0 * cfg.step_s, w1 * cfg.step_s, cfg, min_speed, hits)
    if not hits:
        return []
    h = np.concatenate(hits)
    h = h[np.lexsort((h[:, 2], h[:, 1], h[:, 0]))]
    out: list[Encounter] = []
    new = np.ones(len(h), dtype=bool)
    new[1:] = (h[1:, 0] != h[:-1, 0]) | (h[1:, 1] != h[:-1, 1]) | (h[1:, 2] - h[:-1, 2] > cfg.merge_s)
    firsts = np.flatnonzero(new)
    lasts = np.append(firsts[1:], len(h)) - 1
    for f, last in zip(firsts, lasts, strict=True):
        r = h[f]
        out.append(Encounter(int(r[0]), int(r[1]), float(r[2]), float(h[last, 2]), float(r[3]), float(r[4]),
                             float(r[5])))
    return out
