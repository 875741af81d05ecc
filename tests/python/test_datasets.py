"""Dataset generation: identical bytes for identical arguments, complete records only, clear errors."""

import errno
import gzip
import json
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import colregs_gym as cg
from colregs_gym.tools import datasets


def test_same_arguments_same_bytes_for_any_thread_count(tmp_path):
    a, b = tmp_path / "a.jsonl.gz", tmp_path / "b.jsonl.gz"
    datasets.generate(12, a, policy="los", seed=3, threads=1, progress=False)
    datasets.generate(12, b, policy="los", seed=3, threads=2, progress=False)
    assert a.read_bytes() == b.read_bytes()
    with gzip.open(a, "rt") as f:
        assert len(f.readlines()) == 12


def test_records_replay_and_load_back(tmp_path):
    p = tmp_path / "d.jsonl"
    datasets.generate(4, p, policy="los", suite="imazu", sample_dt=0.5, progress=False)
    recs = datasets.load(p)
    assert [r["index"] for r in recs] == [0, 1, 2, 3]
    r = recs[2]
    assert r["scenario"].name == "imazu/03"
    assert r["own"].shape[1] == 6 and r["targets"].shape[0] == 1
    assert r["sample_dt_s"] == pytest.approx(0.5)
    # The stored scenario replays to the same trajectory (at the stored precision).
    ep = cg.simulate(r["scenario"], policy=r["policy"])
    stride = 5
    assert np.allclose(ep.own[::stride][: len(r["own"]) - 1], r["own"][:-1], atol=1e-3)
    assert r["outcome"]["collision"] == ep.collision


def test_the_record_keeps_the_policy_as_given_and_as_resolved_and_refuses_another_schema(tmp_path):
    p = tmp_path / "d.jsonl"
    datasets.generate(1, p, policy="sbmpc", suite="imazu", progress=False)
    (r,) = datasets.load(p)
    # README: sbmpc's default preset is johansen2016.
    assert r["schema"] == "colregs-gym/encounters-v2" and (r["policy"], r["policy_resolved"]) == ("sbmpc", "sbmpc:johansen2016")
    assert r["outcome"]["target_min_range_m"][0] == pytest.approx(r["colregs"]["min_range_m"], abs=1e-3)  # one target
    old = p.read_text().replace("encounters-v2", "encounters-v1")
    (tmp_path / "old.jsonl").write_text(old)
    with pytest.raises(cg.ParseError, match="regenerate it with this version's colregs-gym generate"):
        datasets.load(tmp_path / "old.jsonl")


def _interrupted_after(n):
    """A runner that simulates `n` episodes, then raises KeyboardInterrupt (as Ctrl-C would)."""
    calls = {"n": 0}

    def runner(s):
        calls["n"] += 1
        if calls["n"] > n:
            raise KeyboardInterrupt
        return cg.simulate(s)

    return runner


@pytest.mark.parametrize("name", ["i.jsonl", "i.jsonl.gz"])
def test_an_interrupted_run_leaves_no_final_file_and_resumes_to_the_same_bytes(tmp_path, name):
    p = tmp_path / name
    runner = _interrupted_after(10)
    with pytest.raises(KeyboardInterrupt):
        datasets.generate(40, p, runner=runner, threads=1, progress=False)
    assert not p.exists()  # the final name appears only when every record is written
    partial = tmp_path / (name + ".partial")
    kept = list(datasets._complete_lines(str(partial), name.endswith(".gz")))
    assert len(kept) == 8  # with one thread records go out in chunks of 8: the second chunk never completed
    r = datasets.generate(40, p, runner=cg.simulate, threads=1, progress=False, resume=True)
    assert r["resumed"] == 8 and r["episodes"] == 40 and not partial.exists()
    ref = tmp_path / ("ref-" + name)
    datasets.generate(40, ref, runner=cg.simulate, threads=1, progress=False)
    assert p.read_bytes() == ref.read_bytes()


class _FillsUp:
    """A dataset file on a disk that fills up: after ``budget`` writes, the next one gets half its
    text out and raises ENOSPC, and so does the last flush at close (as a full disk does)."""

    def __init__(self, f, budget):
        self.f, self.left = f, budget

    def write(self, text):
        if self.left == 0:
            self.f.write(text[: len(text) // 2])
            raise OSError(errno.ENOSPC, "No space left on device")
        self.left -= 1
        return self.f.write(text)

    def close(self):
        self.f.close()
        if self.left == 0:
            raise OSError(errno.ENOSPC, "No space left on device")


@pytest.mark.parametrize("name", ["f.jsonl", "f.jsonl.gz"])
def test_a_full_disk_ends_the_cli_with_one_line_and_resume_gives_the_same_bytes(tmp_path, name, monkeypatch, capsys):
    from colregs_gym.tools.cli import main

    out = tmp_path / name
    args = ["generate", "--n", "24", "--policy", "los", "--threads", "1", "--out", str(out), "--no-progress"]
    real = datasets._open_write
    monkeypatch.setattr(datasets, "_open_write", lambda path, compress: _FillsUp(real(path, compress), 2))
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert "the disk is full" in err and f"{out}.partial" in err and "run the same command with --resume" in err
    assert not out.exists()  # nothing under the final name
    monkeypatch.setattr(datasets, "_open_write", real)  # space freed
    assert main([*args, "--resume"]) == 0
    ref = tmp_path / ("ref-" + name)
    assert main([*args[:-2], str(ref), "--no-progress"]) == 0
    assert out.read_bytes() == ref.read_bytes()


def test_resume_refuses_the_records_of_another_run(tmp_path):
    p = tmp_path / "r.jsonl"
    runner = _interrupted_after(10)
    with pytest.raises(KeyboardInterrupt):
        datasets.generate(40, p, runner=runner, threads=1, progress=False, seed=0)
    with pytest.raises(cg.InvalidValueError, match="seed"):
        datasets.generate(40, p, runner=cg.simulate, threads=1, progress=False, seed=5, resume=True)
    assert not p.exists() and (tmp_path / "r.jsonl.partial").exists()


@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_the_cli_ends_a_signalled_run_with_one_line_and_its_exit_code(tmp_path, sig, code):
    out = tmp_path / "s.jsonl"
    args = [sys.executable, "-m", "colregs_gym", "generate", "--n", "100000", "--policy", "los", "--threads", "1",
            "--out", str(out), "--no-progress"]
    # The child gets the default SIGINT disposition whatever the test runner has: a shell's background
    # job starts with SIGINT ignored, and a Python started so never raises KeyboardInterrupt.
    proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    partial = tmp_path / "s.jsonl.partial"
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not (partial.exists() and b"\n" in partial.read_bytes()):
            time.sleep(0.05)  # until a record has reached the file
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:  # never leave a 100 000-episode run behind on a failure
            proc.kill()
            proc.communicate()
    assert proc.returncode == code, err
    assert err.strip().count("\n") == 0 and "--resume" in err, err
    assert not out.exists() and partial.exists()
    kept = list(datasets._complete_lines(str(partial), False))
    assert kept and all(json.loads(line)["index"] == i for i, line in enumerate(kept))


def test_bad_arguments_fail_at_once(tmp_path):
    with pytest.raises(cg.InvalidValueError, match="`n`"):
        datasets.generate(0, tmp_path / "x.jsonl", policy="los")
    with pytest.raises(cg.UnknownNameError, match="policy"):
        datasets.generate(2, tmp_path / "x.jsonl", policy="nope")
    with pytest.raises(cg.UnknownNameError, match="suite"):
        datasets.generate(2, tmp_path / "x.jsonl", policy="los", suite="nope")
    with pytest.raises(cg.ColregsIOError):
        datasets.generate(2, tmp_path / "no" / "dir" / "x.jsonl", policy="los")


def test_random_config_sets_the_generator(tmp_path):
    p = tmp_path / "three.jsonl"
    cfg = {"min_targets": 3, "max_targets": 3, "duration_s": 120.0}
    datasets.generate(5, p, policy="los", seed=7, random_config=cfg, progress=False)
    recs = datasets.load(p)
    for i, r in enumerate(recs):
        assert r["targets"].shape[0] == 3
        assert r["scenario"].data["duration_s"] == 120.0
        # The record's scenario is the generator's seed 7 + i with the same settings.
        assert r["scenario"].data == cg.scenarios.random(7 + i, **cfg).data


def test_bad_random_config_fails_before_writing(tmp_path):
    p = tmp_path / "x.jsonl"
    with pytest.raises(cg.ColregsError, match="max_targetz"):
        datasets.generate(2, p, policy="los", random_config={"max_targetz": 3})
    with pytest.raises(cg.ColregsError, match="min_targets"):
        datasets.generate(2, p, policy="los", random_config={"min_targets": -1})
    with pytest.raises(cg.InvalidValueError, match="duration_s"):
        datasets.generate(2, p, policy="los", random_config={"duration_s": -5.0})
    with pytest.raises(cg.InvalidValueError, match="only with suite `random`"):
        datasets.generate(2, p, policy="los", suite="imazu", random_config={"max_targets": 2})
    # min_targets alone above the default max_targets (3, random_defaults()): the key the user set is
    # named, with what to do, not max_targets, which the user never set.
    with pytest.raises(cg.InvalidValueError, match=r"`min_targets`: 9 \(allowed: at most max_targets, whose default is 3: "
                                                   r"set max_targets too") as e:
        datasets.generate(2, p, policy="los", random_config={"min_targets": 9})
    assert "`max_targets`" not in str(e.value)
    with pytest.raises(cg.InvalidValueError, match="`source.min_targets`: 9"):
        cg.ColregsEnv(source={"type": "random", "min_targets": 9})
    assert cg.scenarios.random(0, min_targets=3).n_targets == 3  # within the default max: as before
    assert not p.exists() and not (tmp_path / "x.jsonl.partial").exists()


def _write_own_suite(folder):
    """Three scenario files of one's own (the thesis presets, renamed) in `folder`."""
    folder.mkdir()
    for i, name in enumerate(("head_on", "crossing_right", "overtaking")):
        doc = cg.scenarios.thesis(name).data
        doc["name"] = f"mine/{i}-{name}"
        (folder / f"{i}-{name}.json").write_text(json.dumps(doc))
    return sorted(folder.glob("*.json"))


def test_a_folder_or_glob_of_ones_own_scenarios_is_a_suite(tmp_path):
    files = _write_own_suite(tmp_path / "mine")
    for spec in (str(tmp_path / "mine"), str(tmp_path / "mine" / "*.json")):
        out = tmp_path / "own.jsonl"
        datasets.generate(5, out, policy="vo:thesis", suite=spec, threads=1, progress=False)
        recs = list(datasets.iter_records(out))
        # Episode i uses file i mod 3, in name order; each is simulate's episode of that file.
        assert [r["scenario"]["name"] for r in recs] == [cg.scenarios.load(files[i % 3]).name for i in range(5)]
        ep = cg.simulate(cg.scenarios.load(files[1]), "vo:thesis")
        assert recs[1]["colregs"] == ep.colregs and recs[1]["seed"] is None
    from colregs_gym.tools import benchmark

    scs = benchmark.suite_scenarios(str(tmp_path / "mine"))
    assert [s.name for s in scs] == [cg.scenarios.load(f).name for f in files]


def test_a_bad_file_in_ones_own_suite_is_named_before_anything_is_written(tmp_path):
    files = _write_own_suite(tmp_path / "mine")
    doc = json.loads(files[2].read_text())
    doc["targets"][0]["speedx"] = 1.0
    files[2].write_text(json.dumps(doc))
    out = tmp_path / "x.jsonl"
    with pytest.raises(cg.ParseError, match=r"2-overtaking\.json.*targets\[0\]\.speedx"):
        datasets.generate(5, out, suite=str(tmp_path / "mine"), progress=False)
    assert not out.exists() and not (tmp_path / "x.jsonl.partial").exists()
    (tmp_path / "empty").mkdir()
    with pytest.raises(cg.InvalidValueError, match="suite"):
        datasets.generate(5, out, suite=str(tmp_path / "empty"), progress=False)
    with pytest.raises(cg.UnknownNameError, match="suite"):
        datasets.generate(5, out, suite="nowhere", progress=False)
