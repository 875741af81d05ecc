"""Parquet datasets: the same records as JSON Lines at full precision, typed columns, interrupt-safe."""

import json

import numpy as np
import pytest

import colregs_gym as cg
from colregs_gym.tools import datasets, parquet

pa = pytest.importorskip("pyarrow")
pq = pytest.importorskip("pyarrow.parquet")

# The JSON Lines precision (docs/datasets.md: times to 1 ms, states to 1e-4, ranges to 1 mm).
_DIGITS = {"t": 3, "own": 4, "targets": 4}


def _assert_same_content(jsonl_recs, parquet_recs):
    """A Parquet record rounded as JSON Lines rounds is the JSON Lines record, key for key."""
    assert len(jsonl_recs) == len(parquet_recs)
    for j, p in zip(jsonl_recs, parquet_recs, strict=True):
        assert set(j) == set(p)
        for key in j:
            if key in _DIGITS:
                assert p[key].dtype == np.float64 and p[key].shape == j[key].shape
                assert np.array_equal(np.round(p[key], _DIGITS[key]), j[key]), key
            elif key == "scenario":
                assert p[key].data == j[key].data
            elif key == "outcome":
                assert dict(p[key], target_min_range_m=[round(x, 3) for x in p[key]["target_min_range_m"]]) == j[key]
            else:
                assert p[key] == j[key], key


@pytest.mark.parametrize("suite", ["random", "imazu"])
def test_parquet_round_trip_is_the_jsonl_content(tmp_path, suite):
    kw = dict(policy="vo:thesis", suite=suite, seed=4, progress=False, shard_size=5)
    datasets.generate(12, tmp_path / "d.jsonl", **kw)
    datasets.generate(12, tmp_path / "d.parquet", **kw)
    datasets.generate(12, str(tmp_path / "shards") + "/", **kw)
    j = datasets.load(tmp_path / "d.jsonl")
    _assert_same_content(j, datasets.load(tmp_path / "d.parquet"))
    _assert_same_content(j, datasets.load(tmp_path / "shards"))
    assert sorted(p.name for p in (tmp_path / "shards").iterdir()) == [f"part-0000{k}.parquet" for k in range(3)]
    # One file: the shards are its row groups.
    assert pq.ParquetFile(tmp_path / "d.parquet").metadata.num_row_groups == 3


def test_trajectories_at_full_precision_and_typed_columns(tmp_path):
    p = tmp_path / "d.parquet"
    datasets.generate(3, p, policy="los", suite="thesis", sample_dt=0.1, progress=False)
    t = datasets.load(p, as_="arrow")
    assert t.schema.equals(parquet.arrow_schema())
    # Named columns with their units, one list each (README: states x, y, psi, u, v, r; NED, m, rad, m/s, rad/s).
    track = pa.struct([(k, pa.list_(pa.float64())) for k in ("x_m", "y_m", "psi_rad", "u_mps", "v_mps", "r_radps")])
    assert t.schema.field("own").type == track and t.schema.field("targets").type == pa.list_(track)
    assert pa.types.is_struct(t.schema.field("colregs").type)
    rec = datasets.load(p)[1]
    ep = cg.simulate(cg.scenarios.thesis(cg.scenarios.thesis_names()[1]), "los")
    # sample_dt = dt: every simulation step, bit for bit.
    assert np.array_equal(rec["own"], ep.own) and np.array_equal(rec["targets"], ep.targets)
    assert rec["colregs"] == ep.colregs
    row = t.slice(1, 1).to_pylist()[0]
    assert row["own"]["psi_rad"] == ep.own[:, 2].tolist() and row["targets"][0]["u_mps"] == ep.targets[0][:, 3].tolist()
    # One form per quantity: the report's min_range_m is a number, the outcome's per-target ranges a list.
    assert isinstance(row["colregs"]["min_range_m"], float) and len(row["outcome"]["target_min_range_m"]) == len(ep.targets)
    assert row["policy"] == "los" and row["policy_resolved"] == "los"
    assert row["scenario_name"] == ep.scenario.name and json.loads(row["scenario"]) == ep.scenario.data
    assert row["colregs"]["pairs"][0]["situation"] == ep.colregs["pairs"][0]["situation"]
    assert row["labels"][0]["own_role"] in ("give-way", "give-way (both)", "stand-on", "none")


def test_every_report_field_has_a_column(tmp_path):
    # A collision (collision_target), stand-on and give-way pairs, a head-on: every optional report
    # field the core writes must have a column (to_table refuses a report key it would drop).
    recs = []
    for spec, pol in (("imazu:3", "los"), ("thesis:head_on", "sbg:thesis"), ("thesis:crossing_left", "vo:thesis")):
        ep = cg.simulate(spec, pol)
        recs.append(datasets._record(ep, len(recs), "thesis", 0, 1.0, pol))
    back = list(parquet.to_records(parquet.to_table(recs)))
    assert [r["colregs"] for r in back] == [r["colregs"] for r in recs]
    bad = dict(recs[0], colregs=dict(recs[0]["colregs"], new_field=1.0))
    with pytest.raises(cg.InvalidValueError, match="new_field"):
        parquet.to_table([bad])


def test_pandas_frame_and_jsonl_as_arrow(tmp_path):
    pytest.importorskip("pandas")
    datasets.generate(4, tmp_path / "d.jsonl.gz", policy="los", progress=False)
    df = datasets.load(tmp_path / "d.jsonl.gz", as_="pandas")
    assert list(df["index"]) == [0, 1, 2, 3] and "colregs" in df.columns
    assert datasets.load(tmp_path / "d.jsonl.gz", as_="arrow").schema.equals(parquet.arrow_schema())
    with pytest.raises(cg.InvalidValueError, match="as_"):
        datasets.load(tmp_path / "d.jsonl.gz", as_="polars")


def test_the_parquet_extra_brings_what_load_as_pandas_needs(tmp_path, monkeypatch):
    import pathlib
    import re
    import sys

    # docs/datasets.md documents load(..., as_="pandas") after pip install ".[parquet]".
    text = (pathlib.Path(__file__).resolve().parents[2] / "pyproject.toml").read_text()
    extra = re.findall(r'"([A-Za-z0-9_-]+)[<>=]', re.search(r"^parquet = \[(.*)\]$", text, re.M).group(1))
    assert {"pyarrow", "pandas"} <= set(extra)
    datasets.generate(2, tmp_path / "d.jsonl", policy="los", progress=False)
    monkeypatch.setitem(sys.modules, "pandas", None)  # as if not installed
    with pytest.raises(cg.InvalidValueError, match=r"pip install 'colregs-gym\[parquet\]'"):
        datasets.load(tmp_path / "d.jsonl", as_="pandas")


def _interrupted_after(n):
    calls = {"n": 0}

    def runner(s):
        calls["n"] += 1
        if calls["n"] > n:
            raise KeyboardInterrupt
        return cg.simulate(s)

    return runner


@pytest.mark.parametrize("name", ["i.parquet", "shards/"])
def test_an_interrupted_parquet_run_resumes_to_the_same_rows(tmp_path, name):
    out = f"{tmp_path}/{name}"
    with pytest.raises(KeyboardInterrupt):
        datasets.generate(20, out, runner=_interrupted_after(13), progress=False, shard_size=6)
    final = out.rstrip("/")
    partial = tmp_path / (final.rsplit("/", 1)[1] + ".partial")
    import os

    assert not os.path.exists(final)
    assert sorted(x.name for x in partial.iterdir()) == ["part-00000.parquet", "part-00001.parquet"]
    r = datasets.generate(20, out, runner=cg.simulate, progress=False, shard_size=6, resume=True)
    assert r["resumed"] == 12 and r["episodes"] == 20 and not partial.exists()
    ref = f"{tmp_path}/ref-{name}"
    datasets.generate(20, ref, runner=cg.simulate, progress=False, shard_size=6)
    assert datasets.load(final, as_="arrow").equals(datasets.load(ref.rstrip("/"), as_="arrow"))


def test_parquet_resume_refuses_another_runs_shards(tmp_path):
    out = tmp_path / "r.parquet"
    with pytest.raises(KeyboardInterrupt):
        datasets.generate(20, out, runner=_interrupted_after(7), progress=False, shard_size=6, seed=0)
    with pytest.raises(cg.InvalidValueError, match="seed"):
        datasets.generate(20, out, runner=cg.simulate, progress=False, shard_size=6, seed=3, resume=True)
    assert not out.exists()


def test_format_and_output_checks(tmp_path):
    with pytest.raises(cg.InvalidValueError, match="out"):
        datasets.generate(2, tmp_path / "x.csv", policy="los")
    with pytest.raises(cg.InvalidValueError, match="out"):
        datasets.generate(2, tmp_path / "x.parquet", policy="los", format="jsonl")
    with pytest.raises(cg.InvalidValueError, match="address"):
        datasets.generate(2, tmp_path / "x.parquet", policy="los", address="auto")
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("keep me")
    with pytest.raises(cg.ColregsIOError, match="other files"):
        datasets.generate(2, tmp_path / "mine", policy="los", format="parquet")
    assert (tmp_path / "mine" / "notes.txt").exists()


def test_the_cli_ends_a_signalled_parquet_run_keeping_whole_shards(tmp_path):
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "s.parquet"
    args = [sys.executable, "-m", "colregs_gym", "generate", "--n", "100000", "--policy", "los", "--threads", "1",
            "--shard-size", "8", "--out", str(out), "--no-progress"]
    proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    first = tmp_path / "s.parquet.partial" / "part-00000.parquet"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not first.exists():
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    assert err.strip().count("\n") == 0 and "s.parquet.partial" in err and "--resume" in err, err
    assert not out.exists()
    rows = datasets.load(tmp_path / "s.parquet.partial", as_="arrow").column("index").to_pylist()
    assert rows == list(range(len(rows))) and len(rows) % 8 == 0 and rows


def test_polars_and_duckdb_read_the_named_columns(tmp_path):
    p = tmp_path / "d.parquet"
    datasets.generate(3, p, policy="vo", suite="imazu", progress=False)
    recs = datasets.load(p)
    pl = pytest.importorskip("polars")
    df = pl.read_parquet(p)
    psi = df.select(pl.col("own").struct.field("psi_rad")).to_series().to_list()
    assert [np.array_equal(a, r["own"][:, 2]) for a, r in zip(psi, recs, strict=True)] == [True] * 3
    assert df["policy"].to_list() == ["vo"] * 3 and df["policy_resolved"].to_list() == ["vo:thesis"] * 3
    duckdb = pytest.importorskip("duckdb")
    rows = duckdb.sql(f"SELECT index, len(own.x_m), list_min(outcome.target_min_range_m) FROM '{p}' ORDER BY index").fetchall()
    assert rows == [(i, len(r["t"]), min(r["outcome"]["target_min_range_m"])) for i, r in enumerate(recs)]
