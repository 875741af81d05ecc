"""The benchmark runner: suites, summaries and outputs."""

import json

import pytest

import colregs_gym as cg
from colregs_gym import benchmark


def test_thesis_suite_with_path_following_collides_every_time(tmp_path):
    # The thesis presets are collision courses by construction (docs/scenarios.md), so pure path
    # following must collide in all five.
    res = benchmark.run_benchmark(["thesis"], ["los"], progress=False)
    summary = benchmark.summarise(res["rows"])
    assert summary[0]["episodes"] == 5
    assert summary[0]["collision_rate"] == 1.0
    table = benchmark.format_table(summary, "thesis")
    assert "los" in table and "coll" in table
    files = benchmark.write_outputs(res, str(tmp_path), plots=False)
    d = json.loads((tmp_path / "summary.json").read_text())
    assert d["summary"][0]["method"] == "los"
    assert any(f.endswith("episodes.csv") for f in files)


def test_suites_and_errors():
    assert len(benchmark.suite_scenarios("imazu")) == 22
    assert len(benchmark.suite_scenarios("random", n_random=7)) == 7
    with pytest.raises(cg.UnknownNameError):
        benchmark.suite_scenarios("nope")
    with pytest.raises(cg.InvalidValueError):
        benchmark.suite_scenarios("random", n_random=0)
