"""Files from others are untrusted: loading a model folder never runs code hidden in it.

Two booby-trapped copies of a saved model folder (as training/train.py writes one): one with its
VecNormalize statistics replaced by a pickle that writes a file when loaded, one with a serialized
field of the zip's ``data`` replaced the same way. Through every entry point that takes a saved
model (evaluate, evaluate_many, the benchmark's runner, the shield, the dataset generator, the CLI's
simulate / compare / benchmark / generate, the multi-agent drivers, an ensemble manifest) neither
runs: each is refused by file and why. With ``trusted=True`` the same files do run their payload
(the first test), which is what shows these traps are real."""

import base64
import json
import pickle
import shutil

import numpy as np
import pytest

sb3 = pytest.importorskip("stable_baselines3")
pytest.importorskip("safetensors")

import colregs_gym as cg  # noqa: E402
from colregs_gym.agents.models import ModelPolicy, UntrustedModelError, save_model  # noqa: E402


class _Trap:
    """A pickle that writes ``path`` when it is loaded (the payload of a booby-trapped file)."""

    def __init__(self, path):
        self.path = str(path)

    def __reduce__(self):
        return (exec, (f"__import__('pathlib').Path({self.path!r}).write_text('ran')",))


def _folder(tmp_path, name):
    """A model folder as training/train.py writes one: both formats, statistics, config.json."""
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    folder = tmp_path / name
    folder.mkdir()
    venv = VecNormalize(DummyVecEnv([cg.ColregsEnv]), norm_reward=False)
    model = sb3.PPO("MlpPolicy", venv, n_steps=16, batch_size=16, device="cpu", seed=0, policy_kwargs={"net_arch": [8]})
    model.save(folder / "best_model.zip")
    venv.save(str(folder / "best_model_vecnormalize.pkl"))
    config = {"algo": "ppo", "env_config": {}, "vecnormalize": {"norm_obs": True}}
    (folder / "config.json").write_text(json.dumps(config))
    save_model(folder / "best_model.json", model, None, {**config, "vecnormalize": {"norm_obs": False}})
    return folder


@pytest.fixture
def traps(tmp_path):
    """``(sentinel, {label: zip path})``: the two booby-trapped folders."""
    sentinel = tmp_path / "payload-ran"
    stats = _folder(tmp_path, "trap-stats")
    (stats / "best_model_vecnormalize.pkl").write_bytes(pickle.dumps(_Trap(sentinel)))
    data = _folder(tmp_path, "trap-data")
    import zipfile

    src = data / "best_model.zip"
    with zipfile.ZipFile(src) as z:
        files = {n: z.read(n) for n in z.namelist()}
    doc = json.loads(files["data"])
    doc["observation_space"][":serialized:"] = base64.b64encode(pickle.dumps(_Trap(sentinel))).decode()
    files["data"] = json.dumps(doc).encode()
    src.unlink()
    with zipfile.ZipFile(src, "w") as z:
        for n, b in files.items():
            z.writestr(n, b)
    return sentinel, {"stats": stats / "best_model.zip", "data": data / "best_model.zip"}


@pytest.mark.parametrize("which", ["stats", "data"])
def test_the_traps_are_real_they_run_when_trusted(traps, which):
    sentinel, paths = traps
    try:
        ModelPolicy.load(paths[which], trusted=True)
    except Exception:  # the payload replaced an object SB3 needs: it may fail after running
        pass
    assert sentinel.read_text() == "ran"


def _entry_points(path, tmp_path):
    from colregs_gym.agents.shield import Shielded
    from colregs_gym.evaluation import model_runner
    from colregs_gym.tools import datasets
    from colregs_gym.tools.cli import main

    sc = cg.scenarios.imazu(3)
    manifest = tmp_path / "ensemble.json"
    manifest.write_text(json.dumps({"members": [str(path)]}))

    def cli(*args):
        assert main(list(args)) == 2

    calls = {
        "evaluate": lambda: cg.evaluate(sc, str(path)),
        "evaluate model:": lambda: cg.evaluate(sc, f"model:{path}"),
        "evaluate path object": lambda: cg.evaluate(sc, path),
        "evaluate_many": lambda: cg.evaluate_many([sc], str(path)),
        "benchmark runner": lambda: model_runner(str(path)),
        "shield": lambda: Shielded(str(path)),
        "ensemble manifest": lambda: cg.evaluate(sc, str(manifest)),
        "dataset": lambda: datasets.generate(1, tmp_path / "d.jsonl", policy=str(path), suite="imazu", progress=False),
        "cli simulate": lambda: cli("simulate", "imazu:3", "--policy", str(path)),
        "cli compare": lambda: cli("compare", "imazu:3", "--policies", f"los,{path}"),
        "cli benchmark": lambda: cli("benchmark", "--suites", "thesis", "--methods", "los", "--model", str(path),
                                     "--out", str(tmp_path / "b"), "--no-plots", "--no-progress"),
        "cli generate": lambda: cli("generate", "--n", "1", "--policy", str(path), "--out", str(tmp_path / "g.jsonl"),
                                    "--no-progress"),
    }
    try:
        from colregs_gym.adapters.pettingzoo import evaluate_fleet, parallel_env, ring
    except ImportError:
        return calls
    calls["multi-agent driver"] = lambda: parallel_env(source=ring(2), drivers=["agent", f"model:{path}"])
    calls["evaluate_fleet"] = lambda: evaluate_fleet(str(path), {"type": "ring", "ships": 2}, [0])
    return calls


@pytest.mark.parametrize("which", ["stats", "data"])
def test_no_entry_point_runs_a_booby_trapped_model(traps, tmp_path, capsys, which):
    sentinel, paths = traps
    for name, call in _entry_points(paths[which], tmp_path).items():
        try:
            call()
        except UntrustedModelError as e:
            assert str(paths[which]) in str(e) and "trusted=True" in str(e), name
        else:  # the CLI reports the refusal and exits with 2 (asserted in the call)
            assert "refused to load" in capsys.readouterr().err, name
        assert not sentinel.exists(), f"{name} ran the payload"


def test_the_safe_format_beside_the_traps_loads_and_never_reads_them(traps):
    sentinel, paths = traps
    for path in paths.values():
        safe = path.with_suffix(".json")
        ep = cg.evaluate(cg.scenarios.imazu(3), str(safe))
        assert ep.colregs is not None
    assert not sentinel.exists()


def test_pickles_under_the_safe_format_names_are_refused_as_unparsable(traps, tmp_path):
    sentinel, paths = traps
    folder = tmp_path / "disguised"
    shutil.copytree(paths["stats"].parent, folder)
    (folder / "best_model.safetensors").write_bytes(pickle.dumps(_Trap(sentinel)))
    with pytest.raises(cg.ParseError, match=r"best_model\.safetensors.*not a safetensors file"):
        ModelPolicy.load(folder / "best_model.json")
    (folder / "best_model.json").write_bytes(pickle.dumps(_Trap(sentinel)))
    with pytest.raises(cg.ParseError, match=r"best_model\.json"):
        ModelPolicy.load(folder / "best_model.json")
    assert not sentinel.exists()


def test_the_multi_agent_drivers_load_an_sb3_zip_only_when_trusted(traps, tmp_path):
    pytest.importorskip("pettingzoo")
    import copy

    from colregs_gym.adapters.pettingzoo import evaluate_fleet, parallel_env, ring

    sentinel, paths = traps
    genuine = _folder(tmp_path, "genuine") / "best_model.zip"
    source, drivers = ring(2), ["agent", f"model:{genuine}"]
    with pytest.raises(UntrustedModelError, match="trusted=True"):
        parallel_env(source=source, drivers=drivers)
    env = parallel_env(source=source, drivers=drivers, trusted=True)
    assert env.possible_agents == ["ship_0"]
    (driver,) = env._model_slots.values()
    assert driver.obs_stats is not None  # the zip with its pickled statistics
    env.reset(seed=0)
    _, rew, *_ = env.step({"ship_0": np.zeros(2, np.float32)})
    assert np.isfinite(rew["ship_0"])
    assert copy.deepcopy(env).possible_agents == ["ship_0"]  # a copy keeps the flag
    with pytest.raises(UntrustedModelError, match="trusted=True"):
        evaluate_fleet(str(genuine), {"type": "ring", "ships": 2, "radius_m": 300.0}, [0])
    (ep,) = evaluate_fleet(str(genuine), {"type": "ring", "ships": 2, "radius_m": 300.0}, [0], trusted=True)
    assert ep["seed"] == 0 and ep["ships"] == 2
    # The flag reaches the loader: a trap given through it runs (which is why it is not the default).
    assert not sentinel.exists()
    try:
        parallel_env(source=source, drivers=["agent", f"model:{paths['stats']}"], trusted=True)
    except Exception:  # the payload replaced the statistics: loading may fail after running it
        pass
    assert sentinel.read_text() == "ran"
