"""An ensemble of saved models acts as one policy: the mean of its members' actions
(colregs_gym.agents.models.EnsemblePolicy), loaded from a manifest wherever a model is."""

import json

import numpy as np
import pytest

sb3 = pytest.importorskip("stable_baselines3")

import colregs_gym as cg  # noqa: E402
from colregs_gym.agents.models import EnsemblePolicy, ModelPolicy, is_model_path, save_model, write_ensemble  # noqa: E402
from colregs_gym.evaluation import model_runner  # noqa: E402
from colregs_gym.registration import ENV_IDS  # noqa: E402

_MODELS: dict = {}


def _saved(tmp_path, name, seed, env_config=None):
    """An untrained PPO model saved as training/train.py saves one, in the safe format (raw
    observations; its env config only if given)."""
    folder = tmp_path / name
    folder.mkdir()
    model = sb3.PPO("MlpPolicy", cg.ColregsEnv(), n_steps=16, batch_size=16, device="cpu", seed=seed,
                    policy_kwargs={"net_arch": [16, 16]})
    config = {"env_config": env_config} if env_config is not None else {}
    if env_config is not None:
        (folder / "config.json").write_text(json.dumps(config))
    path = folder / "best_model.json"
    save_model(path, model, None, config)
    _MODELS[path] = model
    return path


@pytest.mark.filterwarnings("ignore:.*no observation statistics:UserWarning")  # an untrained bare model
def test_the_ensemble_action_is_the_mean_of_its_members_actions(tmp_path):
    a, b = _saved(tmp_path, "a", 0), _saved(tmp_path, "b", 1)
    path = write_ensemble(tmp_path / "ens" / "ensemble.json", [a, b])
    # The manifest stores the members relative to its folder, so the folder can move.
    assert json.loads((tmp_path / "ens" / "ensemble.json").read_text()) == {"members": ["../a/best_model.json", "../b/best_model.json"]}
    ens = ModelPolicy.load(path)
    assert isinstance(ens, EnsemblePolicy) and ens.name == "model:ensemble" and len(ens.members) == 2
    obs, _ = cg.ColregsEnv().reset(seed=3)
    ma, _ = _MODELS[a].predict(obs, deterministic=True)
    mb, _ = _MODELS[b].predict(obs, deterministic=True)
    assert not np.allclose(ma, mb)  # two different members, so the mean is a test
    np.testing.assert_allclose(ens(obs), (ma + mb) / 2, rtol=0, atol=1e-7)


@pytest.mark.filterwarnings("ignore:.*no observation statistics:UserWarning")  # an untrained bare model
def test_a_one_member_ensemble_gives_the_members_episode(tmp_path):
    a = _saved(tmp_path, "a", 0)
    path = write_ensemble(tmp_path / "one.json", [a])
    sc = cg.scenarios.thesis("head_on")
    alone, ens = cg.evaluate(sc, str(a)), cg.evaluate(sc, path)
    assert np.array_equal(alone.own, ens.own) and alone.colregs == ens.colregs
    # The benchmark's runner and the policy given by path load it the same way.
    assert np.array_equal(model_runner(path)(sc).own, ens.own)
    assert is_model_path(path) and is_model_path("x.zip") and not is_model_path("vo:improved")


def test_members_trained_with_different_env_configs_are_refused_by_name(tmp_path):
    v2 = dict(ENV_IDS["colregs_gym/Encounter-v2"])
    a = _saved(tmp_path, "a", 0, v2)
    b = _saved(tmp_path, "b", 1, dict(v2, decision_steps=v2.get("decision_steps", 5) + 1))
    with pytest.raises(cg.InvalidValueError, match=r"members\[1\]"):
        write_ensemble(tmp_path / "bad.json", [a, b])
    assert not (tmp_path / "bad.json").exists()  # nothing written


def test_a_bad_manifest_is_refused_with_the_field_and_path(tmp_path):
    with pytest.raises(OSError, match="no such model file or ensemble manifest"):
        ModelPolicy.load(tmp_path / "none.json")
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"members": []}))
    with pytest.raises(cg.InvalidValueError, match="members"):
        ModelPolicy.load(bad)
    bad.write_text(json.dumps({"members": ["missing/best_model.json"]}))
    with pytest.raises(OSError, match="missing"):
        ModelPolicy.load(bad)
    with pytest.raises(cg.InvalidValueError, match="path"):
        write_ensemble(tmp_path / "ens.txt", [])


def test_make_ensemble_copies_its_members_into_a_folder_that_stands_alone(tmp_path):
    import os
    import shutil
    import subprocess
    import sys

    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    v2 = dict(ENV_IDS["colregs_gym/Encounter-v2"])
    a, b = _saved(tmp_path, "a", 0, v2), _saved(tmp_path, "b", 1, v2)
    out = tmp_path / "ens"
    r = subprocess.run([sys.executable, os.path.join(root, "training", "make_ensemble.py"), str(a.parent), str(b.parent),
                        "--out", str(out), "--copy"], capture_output=True, text=True, check=False, timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    assert "the mean action of 2 models" in r.stdout
    assert (out / "member-1" / "config.json").exists()
    shutil.rmtree(a.parent)
    shutil.rmtree(b.parent)  # the originals gone: the copies are what it loads
    ens = ModelPolicy.load(out / "ensemble.json")
    assert len(ens.members) == 2 and ens.env_config == v2
