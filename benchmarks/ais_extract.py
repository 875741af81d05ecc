"""Throughput and memory of the AIS extraction on a day-sized DMA file, phase by phase. Prints the
figures; asserts nothing.

    colregs-gym ais sample --day --rows 11000000 --out /tmp/day.csv     # once (a 1.3 GB file)
    python benchmarks/ais_extract.py /tmp/day.csv [--write 200]

Phases: reading and cleaning (streaming; rows/s over the file's lines), forming the tracks and finding
the encounters, and writing the first ``--write`` encounters' scenarios (their cost per scenario; the
generated day's ships sail random straight courses in a 300 km square, far denser in encounters than a
real day). Peak memory is the process's maximum resident set (``ru_maxrss``), CPU time its user + system
time, so a busy machine shows in the wall time but less in the CPU time.
"""

from __future__ import annotations

import argparse
import os
import resource
import tempfile
import time
from collections import Counter


def _cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file", help="a DMA (or NOAA, NMEA) file, e.g. from `colregs-gym ais sample --day`")
    ap.add_argument("--write", type=int, default=200, help="scenarios of the first N encounters to write (default 200)")
    args = ap.parse_args()
    from colregs_gym.tools.ais import extract as ex
    from colregs_gym.tools.ais.clean import Store, clean_batch, tracks
    from colregs_gym.tools.ais.encounters import find
    from colregs_gym.tools.ais.read import Static, read

    cfg = ex.ExtractConfig()
    counts: Counter = Counter()
    store = Store()
    statics: dict[int, Static] = {}
    w0, c0 = time.perf_counter(), _cpu()
    for batch in read(args.file, None, counts):
        for mmsi, s in batch.static.items():
            statics.setdefault(mmsi, Static()).update(s)
        clean_batch(batch, store, cfg.clean, counts)
    w1, c1 = time.perf_counter(), _cpu()
    kept = store.n
    segments = tracks(store, cfg.clean, counts)
    found = find(segments, cfg.encounters)
    w2, c2 = time.perf_counter(), _cpu()
    spans = ex.np.array([[s.t[0], s.t[-1]] for s in segments]).reshape(-1, 2)
    written = 0
    with tempfile.TemporaryDirectory() as out:
        for e in found[: args.write]:
            sa, sb = segments[e.a], segments[e.b]
            t1 = min(sa.t[-1], sb.t[-1], e.t_start + e.tcpa_s + cfg.after_cpa_s, e.t_start + cfg.max_duration_s)
            if t1 - e.t_start < cfg.min_duration_s:
                continue
            for own, tgt in ((sa, sb), (sb, sa)):
                ex._write_scenario(out, own, tgt, segments, spans, e, e.t_start, t1, store.origin or (0.0, 0.0),
                                   statics, cfg, os.path.basename(args.file))
                written += 1
    w3, c3 = time.perf_counter(), _cpu()
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    rows = counts["rows"]
    print(f"file: {args.file} ({os.path.getsize(args.file) / 1e6:,.0f} MB), {rows:,} lines, {kept:,} reports kept "
          f"({kept * 28 / 1e6:,.0f} MB in the store)")
    print(f"read + clean:   wall {w1 - w0:7.1f} s, CPU {c1 - c0:7.1f} s  -> {rows / (w1 - w0):,.0f} rows/s wall, "
          f"{rows / max(c1 - c0, 1e-9):,.0f} rows/s CPU")
    print(f"tracks + find:  wall {w2 - w1:7.1f} s, CPU {c2 - c1:7.1f} s  ({len(segments):,} segments, "
          f"{len(found):,} encounters)")
    if written:
        print(f"write:          wall {w3 - w2:7.1f} s, CPU {c3 - c2:7.1f} s  ({written} scenarios: "
              f"{(c3 - c2) / written * 1000:.0f} ms CPU each)")
    print(f"peak memory (max RSS): {peak:,.0f} MB")
    print("cleaning: " + ", ".join(f"{k} {v:,}" for k, v in sorted(counts.items()) if k != "rows"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
