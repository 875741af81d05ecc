"""The command line: simulate and scenario, success and clear failures."""

import json
import subprocess
import sys

import pytest

import colregs_gym as cg
from colregs_gym.tools.cli import main


def test_simulate_preset_writes_an_episode(tmp_path, capsys):
    out = tmp_path / "ep.json"
    assert main(["simulate", "thesis:head_on", "--policy", "los", "--out", str(out)]) == 0
    d = json.loads(out.read_text())
    assert d["collision"] is True
    assert "thesis/head_on" in capsys.readouterr().out


def test_scenario_export_then_simulate_file(tmp_path):
    f = tmp_path / "imazu3.json"
    assert main(["scenario", "imazu:3", "--out", str(f)]) == 0
    assert cg.Scenario(str(f)).name == "imazu/03"
    assert main(["simulate", str(f)]) == 0


def test_bad_input_exits_non_zero_with_a_message(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    d = cg.scenarios.thesis("head_on").data
    d["dt_s"] = 0
    bad.write_text(json.dumps(d))
    assert main(["simulate", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "dt_s" in err and "error" in err
    assert main(["simulate", "thesis:head_on", "--policy", "nope"]) == 2
    assert main(["simulate", "/no/such/file.json"]) == 2


def test_console_script_is_installed():
    r = subprocess.run(
        [sys.executable, "-m", "colregs_gym", "simulate", "imazu:1"], capture_output=True, text=True, check=False
    )
    assert r.returncode == 0, r.stderr
    assert "imazu/01" in r.stdout


def test_every_preset_runs_from_the_cli(capsys):
    specs = [f"thesis:{n}" for n in cg.scenarios.thesis_names()] + [f"imazu:{c}" for c in range(1, 23)]
    for spec in specs:
        assert main(["simulate", spec, "--policy", "los"]) == 0, spec
    out = capsys.readouterr().out
    assert out.count("COLREGs overall score") == len(specs)


def test_generate_and_benchmark_commands(tmp_path, capsys):
    out = tmp_path / "d.jsonl"
    assert main(["generate", "--n", "3", "--policy", "sbg:improved", "--suite", "thesis", "--out", str(out), "--no-progress"]) == 0
    assert len(out.read_text().splitlines()) == 3
    assert main(["generate", "--n", "0", "--policy", "vo", "--out", str(out)]) == 2
    assert main(["generate", "--n", "2", "--policy", "nope", "--out", str(out)]) == 2
    assert main(["benchmark", "--suites", "thesis", "--methods", "los,vo", "--out", str(tmp_path / "b"),
                 "--no-plots", "--no-progress"]) == 0
    assert "vo" in capsys.readouterr().out
    assert main(["benchmark", "--suites", "nope", "--out", str(tmp_path / "b")]) == 2


def test_random_config_option(tmp_path, capsys):
    out = tmp_path / "r.jsonl"
    cfg = '{"min_targets": 2, "max_targets": 2, "duration_s": 60}'
    assert main(["generate", "--n", "2", "--policy", "los", "--random-config", cfg, "--out", str(out), "--no-progress"]) == 0
    for line in out.read_text().splitlines():
        rec = json.loads(line)
        assert len(rec["scenario"]["targets"]) == 2 and rec["scenario"]["duration_s"] == 60
    assert main(["benchmark", "--suites", "random", "--n-random", "2", "--methods", "los", "--random-config", cfg,
                 "--out", str(tmp_path / "b"), "--no-plots", "--no-progress"]) == 0
    capsys.readouterr()
    assert main(["generate", "--n", "2", "--random-config", "{not json", "--out", str(out)]) == 2
    assert "--random-config" in capsys.readouterr().err
    assert main(["generate", "--n", "2", "--random-config", "[1]", "--out", str(out)]) == 2
    assert main(["benchmark", "--suites", "thesis", "--random-config", cfg, "--out", str(tmp_path / "b")]) == 2
    assert "only with the random suite" in capsys.readouterr().err


def test_model_labels():
    from colregs_gym.tools.cli import _model_label

    assert _model_label("training/models/ppo-encounter-v2/best_model.zip") == "ppo-encounter-v2/best_model"
    assert _model_label("runs/ppo/ppo_500000_steps.zip") == "ppo_500000_steps"


def test_version(capsys):
    with pytest.raises(SystemExit) as e:
        main(["--version"])
    assert e.value.code == 0 and capsys.readouterr().out.strip() == f"colregs-gym {cg.__version__}"


def test_benchmark_and_generate_take_a_folder_of_ones_own_scenarios(tmp_path, capsys):
    folder = tmp_path / "mine"
    folder.mkdir()
    for c in (3, 7):
        cg.scenarios.imazu(c).save(folder / f"imazu{c}.json")
    out = tmp_path / "res"
    assert main(["benchmark", "--suites", str(folder), "--methods", "los,vo:thesis", "--no-plots",
                 "--no-progress", "--out", str(out)]) == 0
    rows = json.loads((out / "summary.json").read_text())
    assert {r["method"] for r in rows["summary"]} == {"los", "vo:thesis"}
    assert all(r["episodes"] == 2 and r["suite"] == str(folder) for r in rows["summary"])
    # Imazu cases are collision courses by construction (every target meets the own ship at the origin).
    assert [r["collision_rate"] for r in rows["summary"] if r["method"] == "los"] == [1.0]
    assert main(["generate", "--n", "2", "--suite", str(folder / "*.json"), "--policy", "los",
                 "--out", str(tmp_path / "d.jsonl"), "--no-progress"]) == 0
    (folder / "bad.json").write_text("{}")
    assert main(["benchmark", "--suites", str(folder), "--methods", "los", "--no-plots", "--out", str(out)]) == 2
    assert "bad.json" in capsys.readouterr().err


def test_benchmark_output_below_a_file_is_refused_before_any_episode(tmp_path, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    rc = main(["benchmark", "--suites", "thesis", "--methods", "los", "--out", str(blocker / "results"), "--no-plots"])
    assert rc == 2
    err = capsys.readouterr()
    assert "is not a directory" in err.err
    assert "==" not in err.out  # no table: nothing ran


def test_benchmark_variants_from_the_command_line(tmp_path, capsys):
    out = tmp_path / "v"
    assert main(["benchmark", "--suites", "thesis", "--methods", "vo", "--variant", "vo:slow", "vo", '{"t_max_s": 60}',
                 "--no-plots", "--no-progress", "--out", str(out)]) == 0
    rows = json.loads((out / "summary.json").read_text())
    assert [r["method"] for r in rows["summary"]] == ["vo", "vo:slow"]
    for bad, named in ((["vo:x", "vo", "{not json"], "--variant vo:x PARAMS"), (["vo:x", "nope", "{}"], "nope"),
                       (["vo:x", "vo", '{"t_max": 1}'], "t_max"), (["vo:x", "vo", "[1]"], "a JSON object"),
                       (["vo:x", "vo", '{"name": 1}'], "name"), (["vo:thesis", "vo", "{}"], "label")):
        assert main(["benchmark", "--suites", "thesis", "--methods", "vo", "--variant", *bad, "--no-plots",
                     "--out", str(out)]) == 2
        assert named in capsys.readouterr().err
