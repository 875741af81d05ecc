"""AIS logs to encounters (colregs_gym.tools.ais): the layouts, the cleaning rules, the encounter finder
on hand-built tracks, streaming, and the planted crossing of the shipped sample in every layout."""

from __future__ import annotations

import csv
import json
import pathlib
from collections import Counter

import numpy as np
import pytest

pytest.importorskip("pyarrow")
pytest.importorskip("pyais")
pytest.importorskip("scipy")

import colregs_gym as cg  # noqa: E402
from colregs_gym.tools.ais import layouts, sample  # noqa: E402
from colregs_gym.tools.ais.clean import CleanConfig, Segment, Store, clean_batch, tracks  # noqa: E402
from colregs_gym.tools.ais.encounters import EncounterConfig, find  # noqa: E402
from colregs_gym.tools.ais.extract import extract  # noqa: E402
from colregs_gym.tools.ais.read import Batch, read  # noqa: E402
from colregs_gym.tools.cli import main  # noqa: E402

SAMPLE = pathlib.Path(__file__).resolve().parents[2] / "docs" / "data" / "ais-sample"
FILES = {"dma": SAMPLE / "dma.csv", "noaa": SAMPLE / "noaa.csv", "nmea": SAMPLE / "nmea.txt"}

# The archives' headers as their own documentation prints them (the DMA's aisdk files; NOAA
# MarineCadastre's AIS data dictionary).
DMA_HEADER = ("# Timestamp,Type of mobile,MMSI,Latitude,Longitude,Navigational status,ROT,SOG,COG,Heading,IMO,"
              "Callsign,Name,Ship type,Cargo type,Width,Length,Type of position fixing device,Draught,Destination,"
              "ETA,Data source type,A,B,C,D")
NOAA_HEADER = ("MMSI,BaseDateTime,LAT,LON,SOG,COG,Heading,VesselName,IMO,CallSign,VesselType,Status,Length,Width,"
               "Draft,Cargo,TransceiverClass")


def test_the_sample_files_are_in_the_archives_layouts():
    assert FILES["dma"].read_text().splitlines()[0] == DMA_HEADER
    assert FILES["noaa"].read_text().splitlines()[0] == NOAA_HEADER
    assert {k: layouts.detect(p.read_text().splitlines()[0]) for k, p in FILES.items()} == {
        "dma": "dma", "noaa": "noaa", "nmea": "nmea"}
    # A DMA data row has the header's 26 fields; times are dd/mm/YYYY.
    row = next(csv.reader([FILES["dma"].read_text().splitlines()[1]]))
    assert len(row) == 26 and row[0][2] == "/" and row[1] == "Class A"


def test_an_unknown_layout_is_a_clear_error(tmp_path, capsys):
    f = tmp_path / "x.csv"
    f.write_text("a,b,c\n1,2,3\n")
    assert main(["ais", "extract", str(f), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "format" in err and "--format" in err
    assert main(["ais", "extract", str(tmp_path / "none.csv"), "--out", str(tmp_path / "out")]) == 2


def _batch(rows):
    a = np.array(rows, dtype=np.float64)
    return Batch(a[:, 0], a[:, 1].astype(np.int64), a[:, 2], a[:, 3], a[:, 4], a[:, 5], a[:, 6],
                 np.ones(len(rows), np.int8))


def test_each_cleaning_rule_counts_what_it_drops_or_blanks():
    # One vessel at 56 N heading north at ~10 kn (0.0000463 deg of latitude per second is 5.15 m/s),
    # a report every 10 s; row 3 is a duplicate, row 5 jumps 3 km (an outlier, found once the vessel's
    # track is formed), row 6 is at latitude 91, row 7 says SOG 102.3, heading 511 and COG 360 ("not
    # available"), rows 8-9 are 4 s apart (thinned).
    lat = lambda t: 56.0 + 0.0000463 * t  # noqa: E731
    rows = [(t, 219000001, lat(t), 11.0, 10.0, 0.0, 0.0) for t in (0, 10, 20)]
    rows += [(20, 219000001, lat(20), 11.0, 10.0, 0.0, 0.0), (30, 219000001, lat(30), 11.0, 10.0, 0.0, 0.0),
             (40, 219000001, lat(40) + 0.027, 11.0, 10.0, 0.0, 0.0), (45, 219000001, 91.0, 11.0, 10.0, 0.0, 0.0),
             (50, 219000001, lat(50), 11.0, 102.3, 360.0, 511.0), (60, 219000001, lat(60), 11.0, 10.0, 0.0, 0.0),
             (64, 219000001, lat(64), 11.0, 10.0, 0.0, 0.0), (70, 219000001, lat(70), 11.0, 10.0, 0.0, 0.0)]
    counts: Counter = Counter()
    store = Store()
    clean_batch(_batch(rows), store, CleanConfig(resample_s=10.0), counts)
    assert counts == Counter({"position_out_of_range": 1, "sog_not_available": 1, "cog_not_available": 1,
                              "heading_not_available": 1, "duplicate": 1, "thinned": 1})
    (seg,) = tracks(store, CleanConfig(resample_s=10.0), counts)
    assert counts["outlier"] == 1 and counts["gap"] == 0
    assert seg.t.tolist() == [0, 10, 20, 30, 50, 60, 70]
    assert np.isnan(seg.sog[4]) and np.isnan(seg.cog[4]) and not np.isnan(seg.sog[3])


def _straight(mmsi, p0, course_deg, speed_mps, t0=0.0, t1=900.0, dt=10.0):
    t = np.arange(t0, t1 + 1e-9, dt)
    c = np.radians(course_deg)
    return Segment(mmsi, t, p0[0] + speed_mps * np.cos(c) * t, p0[1] + speed_mps * np.sin(c) * t,
                   np.full(t.size, speed_mps / (1852 / 3600), np.float32), np.full(t.size, course_deg % 360, np.float32))


def test_the_finder_on_hand_built_tracks():
    cfg = EncounterConfig(range_m=3000.0, cpa_m=500.0, tcpa_s=600.0)
    segs = [
        # A head-on pair closing at 10 m/s from 5 km, 100 m apart abeam: within 3 km once
        # 5000 - 10 t <= sqrt(3000² - 100²), t >= 200.17 s, so from the tick at 210 s; CPA 100 m at 500 s.
        _straight(1, (0.0, 0.0), 0.0, 5.0), _straight(2, (5000.0, 100.0), 180.0, 5.0),
        # Two ships 2 km apart on parallel courses at the same speed: in range, never closer (no CPA).
        _straight(3, (0.0, 20000.0), 90.0, 5.0), _straight(4, (2000.0, 20000.0), 90.0, 5.0),
        # Two ships 1 km apart moving away from each other.
        _straight(5, (0.0, -20000.0), 0.0, 5.0), _straight(6, (-1000.0, -20000.0), 180.0, 5.0),
        # A stopped ship that a fifth passes within 50 m: below the minimum speed, no encounter.
        _straight(7, (0.0, 40000.0), 0.0, 0.0), _straight(8, (-2000.0, 40050.0), 0.0, 5.0),
    ]
    found = find(segs, cfg)
    assert [(e.a, e.b) for e in found] == [(0, 1)]
    e = found[0]
    assert e.t_start == pytest.approx(210.0)
    assert e.range_m == pytest.approx(np.hypot(2900.0, 100.0))
    assert e.cpa_m == pytest.approx(100.0) and e.tcpa_s == pytest.approx(290.0)


def test_reading_streams_in_blocks(tmp_path):
    day = tmp_path / "day.csv"
    n = sample.write_day(day, rows=20_000, seed=1)
    counts: Counter = Counter()
    sizes = [len(b) for b in read(day, counts=counts, block_bytes=64 << 10)]
    assert len(sizes) > 5 and max(sizes) < n / 3  # many small batches, none holding the file
    one: Counter = Counter()
    assert sum(len(b) for b in read(day, counts=one)) == sum(sizes)
    assert counts["rows"] == one["rows"] == n
    # The reports kept do not depend on how the file is cut into batches.
    kept = []
    for block in (64 << 10, 16 << 20):
        store, c = Store(), Counter()
        for b in read(day, counts=c, block_bytes=block):
            clean_batch(b, store, CleanConfig(), c)
        kept.append([(s.mmsi, s.t.tolist()) for s in tracks(store, CleanConfig(), c)])
    assert kept[0] == kept[1] and sum(len(t) for _, t in kept[0]) > 10_000


@pytest.fixture(scope="module")
def extracted(tmp_path_factory):
    out = {}
    for layout, path in FILES.items():
        d = tmp_path_factory.mktemp(layout)
        out[layout] = (extract([path], d), d)
    return out


@pytest.mark.parametrize("layout", sorted(FILES))
def test_bad_rows_are_counted(extracted, layout):
    report, _ = extracted[layout]
    c = report.counts
    for kind, n in sample.SPOILED.items():
        assert c[kind] == n, (kind, dict(c))
    assert c["gap"] == 1  # the far vessel's ten silent minutes
    garbage = {"dma": ("malformed_line", "unreadable_time", "not_a_vessel"), "noaa": ("malformed_line", "unreadable_time"),
               "nmea": ("bad_checksum", "not_a_sentence")}[layout]
    assert all(c[k] == 1 for k in garbage), dict(c)


@pytest.mark.parametrize("layout", sorted(FILES))
def test_the_planted_crossing_comes_out_as_its_one_encounter(extracted, layout):
    report, d = extracted[layout]
    assert report.encounters == 1 and report.scenarios == 2
    with open(d / "index.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert {(r["own_mmsi"], r["target_mmsi"]) for r in rows} == {("219000001", "219000002"),
                                                                  ("219000002", "219000001")}
    by_own = {r["own_mmsi"]: r for r in rows}
    # The target crosses from the own ship's starboard: the own ship gives way (Rule 15).
    assert by_own["219000001"]["situation"] == "CR-GW" and by_own["219000002"]["situation"] == "CR-SO"
    # The planted closest approach: 25 m along the target's track, crossing at 90 deg and equal speed,
    # so 25 m x sin 45 deg = 17.7 m between centres (AIS noise and the 10 s fixes move it a little).
    for r in rows:
        assert abs(float(r["min_range_m"]) - 25 * np.sin(np.pi / 4)) < 5.0
        assert r["own_ship_type"] in ("70", "60") and r["own_length_m"] in ("8.5", "8.0")
    import pyarrow.parquet as pq

    assert pq.read_table(d / "index.parquet").num_rows == 2


@pytest.mark.parametrize("layout", sorted(FILES))
def test_the_replayed_target_keeps_its_record_path_following_nearly_collides_sbmpc_avoids(extracted, layout):
    _, d = extracted[layout]
    sc = cg.Scenario(str(next(d.glob("219000001_219000002_*.json"))))
    assert [t["behaviour"]["type"] for t in sc.data["targets"]] == ["track"]  # the far vessel is not in it
    los = cg.simulate(sc, "los")
    tgt = los.targets[0]
    # Its recorded speed (5 m/s) and course (270 deg: west), as planted.
    assert np.mean(np.hypot(tgt[:, 3], tgt[:, 4])) == pytest.approx(5.0, abs=0.15)
    assert abs((np.degrees(np.median(tgt[:, 2])) % 360) - 270.0) < 2.0
    assert los.min_range[0] < 30.0  # a near collision (hulls 8.5 m long)
    sbmpc = cg.simulate(sc, "sbmpc")
    assert not sbmpc.collision and sbmpc.min_range[0] > 50.0
    # The target moved the same whatever the own ship did.
    np.testing.assert_array_equal(sbmpc.targets[0][: len(tgt)], tgt[: len(sbmpc.targets[0])])


def test_an_extracted_folder_is_a_suite_and_a_dataset_source(extracted, tmp_path):
    _, d = extracted["dma"]
    suite = cg.scenarios.suite(str(d))
    assert len(suite) == 2 and all(s.name.startswith("ais/") for s in suite)
    from colregs_gym.tools.datasets import generate, load

    out = tmp_path / "ds.jsonl"
    generate(2, str(out), policy="los", suite=str(d), progress=False)
    recs = load(str(out))
    assert len(recs) == 2


def test_pilot_handover_and_cli(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["ais", "extract", str(FILES["dma"]), "--out", str(out), "--pilot", "vo", "--pilot-after", "30"]) == 0
    assert "1 encounters" in capsys.readouterr().out
    doc = json.loads(next(out.glob("219000001_*.json")).read_text())
    assert doc["targets"][0]["behaviour"]["then"] == {"after_s": 30.0, "name": "vo"}
    assert main(["ais", "extract", str(FILES["dma"]), "--out", str(out), "--pilot", "nobody"]) == 2


def test_garbage_never_stops_an_extraction(tmp_path):
    f = tmp_path / "junk.csv"
    lines = [DMA_HEADER, "x" * 50, ",,,,", "01/12/2026 00:00:00,Class A,abc,56,11," + "," * 21,
             "01/12/2026 00:00:00,Class A,219000001,nan,inf,,,,,,,,,,,,,,,,,,,,,", '"unclosed,' * 3]
    f.write_text("\n".join(lines) + "\n")
    report = extract([f], tmp_path / "out")
    c = report.counts
    assert report.encounters == 0 and c["rows"] >= 4 and c["malformed_line"] >= 2, dict(c)
    assert (tmp_path / "out" / "index.csv").exists()


def test_a_fresh_sample_holds_the_same_bad_rows(tmp_path):
    paths = sample.write_sample(tmp_path)
    report = extract([paths["noaa"]], tmp_path / "out")
    assert report.encounters == 1
    assert all(report.counts[k] == n for k, n in sample.SPOILED.items())


def test_vessel_fields_map_the_ais_codes_onto_the_scenarios_vessel_and_status():
    """ITU-R M.1371-5: navigational status 7 is "engaged in fishing", 8 "under way sailing", 0 "under
    way using engine"; type of ship 36 is a sailing vessel, 30 fishing, 70 cargo (Table 53). The
    vessel is sized by the reported length and beam; a vessel that reported nothing keeps the
    defaults (no field written)."""
    from colregs_gym.tools.ais.extract import vessel_fields
    from colregs_gym.tools.ais.read import Static

    sail = vessel_fields(Static(ship_type=36, status=8, length_m=12.0, width_m=4.0, ais="B"))
    assert sail["ais"] == "b" and sail["status"] == "sailing"
    assert sail["vessel"]["length"] == 12.0 and sail["vessel"]["beam"] == 4.0
    assert vessel_fields(Static(ship_type=30, status=7, length_m=20.0, width_m=6.0))["status"] == "fishing"
    cargo = vessel_fields(Static(ship_type=70, status=0, length_m=180.0, width_m=30.0, ais="A"))
    assert "status" not in cargo and cargo["vessel"]["length"] == 180.0
    assert vessel_fields(Static()) == {}
    sc = cg.Scenario({"name": "t", "own_ship": {"position_m": [0, 0], "heading_deg": 0, "speed_mps": 5,
                                               "waypoints_m": [[0, 0], [1000, 0]], "cruise_speed_mps": 5},
                      "targets": [{"position_m": [500, 500], "heading_deg": 270, "speed_mps": 3, **sail}]})
    assert sc.data["targets"][0]["status"] == "sailing"  # the core takes what the mapping writes
