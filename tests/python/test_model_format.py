"""The safe model format (colregs_gym.agents.model_format): an SB3 model converted to it acts as the
SB3 model did, bit for bit; a bad file is refused by the field that is wrong; the shipped models load
and give the figures docs/results.md quotes for them."""

import json

import numpy as np
import pytest

sb3 = pytest.importorskip("stable_baselines3")
torch = pytest.importorskip("torch")
pytest.importorskip("safetensors")

import colregs_gym as cg  # noqa: E402
from colregs_gym.agents.models import ModelPolicy, ObsStats, convert_model, save_model  # noqa: E402
from colregs_gym.metrics import episode_metrics  # noqa: E402


def _observations(n_random: int = 2000) -> np.ndarray:
    """Observations the env gives (random actions over a few episodes), and wide random ones."""
    env, rng = cg.ColregsEnv(), np.random.default_rng(0)
    env.action_space.seed(0)
    obs = []
    for s in range(5):
        o, _ = env.reset(seed=s)
        for _ in range(60):
            obs.append(o)
            o, _, term, trunc, _ = env.step(env.action_space.sample())
            if term or trunc:
                break
    wide = rng.normal(0.0, 5.0, (n_random, len(obs[0]))).astype(np.float32)
    return np.concatenate([np.array(obs, dtype=np.float32), wide])


def _sb3_folder(tmp_path, algo: str, norm_obs: bool = True):
    """An SB3 model saved as training/train.py saves one: MODEL.zip, its VecNormalize statistics (a few
    hundred steps of them) and config.json. Returns (zip path, model, VecNormalize)."""
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    venv = VecNormalize(DummyVecEnv([cg.ColregsEnv]), norm_obs=norm_obs, norm_reward=False, clip_obs=10.0)
    venv.seed(0)
    venv.reset()
    for _ in range(300):
        venv.step(np.array([venv.action_space.sample()]))
    cls = sb3.PPO if algo == "ppo" else sb3.SAC
    kw = {"n_steps": 16, "batch_size": 16} if algo == "ppo" else {"learning_starts": 10**9}
    model = cls("MlpPolicy", venv, seed=0, device="cpu", policy_kwargs={"net_arch": [32, 24]}, **kw)
    model.save(tmp_path / "best_model.zip")
    venv.save(str(tmp_path / "best_model_vecnormalize.pkl"))
    (tmp_path / "config.json").write_text(json.dumps({"algo": algo, "env_config": {},
                                                       "vecnormalize": {"norm_obs": norm_obs}}))
    return tmp_path / "best_model.zip", model, venv


@pytest.mark.parametrize("algo", ["ppo", "sac"])
def test_a_converted_model_acts_as_the_sb3_model_bit_for_bit(tmp_path, algo):
    path, model, venv = _sb3_folder(tmp_path, algo)
    out = convert_model(path, tmp_path / "safe", trusted=True)
    assert out.endswith("best_model.json")
    safe = ModelPolicy.load(out)
    obs = _observations()
    # The reference: SB3's own predict on VecNormalize's own normalisation (not our ObsStats).
    for o in obs:
        want, _ = model.predict(venv.normalize_obs(o[None, :])[0].astype(np.float32), deterministic=True)
        assert np.array_equal(safe(o), want)
    # Stochastic actions: the same draws from torch's generator as SB3's.
    safe.deterministic = False
    for s in range(20):
        o = obs[s]
        torch.manual_seed(s)
        want, _ = model.predict(venv.normalize_obs(o[None, :])[0].astype(np.float32), deterministic=False)
        torch.manual_seed(s)
        assert np.array_equal(safe(o), want)


def test_train_py_saves_the_safe_format_and_the_zip_they_agree(tmp_path):
    path, model, venv = _sb3_folder(tmp_path, "ppo")
    save_model(tmp_path / "direct.json", model, ObsStats.of(venv), {"env_config": {}})
    a, b = ModelPolicy.load(tmp_path / "direct.json"), ModelPolicy.load(path, trusted=True)
    sc = cg.scenarios.imazu(7)
    ea, eb = cg.evaluate(sc, a), cg.evaluate(sc, b)
    assert np.array_equal(ea.own, eb.own) and ea.colregs == eb.colregs


def test_a_model_without_its_statistics_is_refused_by_name(tmp_path):
    path, _, _ = _sb3_folder(tmp_path, "ppo")
    (tmp_path / "best_model_vecnormalize.pkl").unlink()
    with pytest.raises(cg.InvalidValueError, match=r"observation statistics.*best_model_vecnormalize\.pkl.*norm_obs = true"):
        ModelPolicy.load(path, trusted=True)
    # Trained on raw observations (its config says so): it loads without them.
    (tmp_path / "config.json").write_text(json.dumps({"algo": "ppo", "vecnormalize": {"norm_obs": False}}))
    assert ModelPolicy.load(path, trusted=True).obs_stats is None


def _rewrite(path, **changes):
    doc = json.loads(path.read_text())
    for k, v in changes.items():
        if v is ...:
            doc.pop(k)
        else:
            doc[k] = v
    path.write_text(json.dumps(doc))


@pytest.mark.parametrize("field, value, match", [
    ("format", "pickle", "format"),
    ("version", 2, "version"),
    ("algo", "dqn", "algo"),
    ("normalization", ..., "normalization"),
    ("observation_size", 87, r"network\[0\]"),
    ("action", {"low": [-1.0, -1.0], "high": [1.0, -2.0]}, "action"),
    ("network", [{"type": "lambda"}], r"network\[0\]\.type"),
    ("network", [{"type": "linear", "weight": "nope", "bias": "action_net.bias"}], r"network\[0\]"),
    ("log_std", "mlp_extractor.policy_net.0.bias", "log_std"),
])
def test_a_bad_model_file_is_refused_by_its_field(tmp_path, field, value, match):
    model = sb3.PPO("MlpPolicy", cg.ColregsEnv(), n_steps=16, batch_size=16, device="cpu", seed=0)
    path = tmp_path / "m.json"
    save_model(path, model, None, {})
    ModelPolicy.load(path)  # the good file loads
    _rewrite(path, **{field: value})
    with pytest.raises(cg.ColregsError, match=match):
        ModelPolicy.load(path)


def test_bad_weights_are_refused_by_file(tmp_path):
    from safetensors.torch import save_file

    model = sb3.PPO("MlpPolicy", cg.ColregsEnv(), n_steps=16, batch_size=16, device="cpu", seed=0)
    path = tmp_path / "m.json"
    save_model(path, model, None, {})
    weights = tmp_path / "m.safetensors"
    good = weights.read_bytes()
    weights.write_bytes(b"\x80\x04not safetensors")
    with pytest.raises(cg.ParseError, match=r"m\.safetensors.*not a safetensors file"):
        ModelPolicy.load(path)
    from safetensors.torch import load_file

    weights.write_bytes(good)
    t = load_file(str(weights))
    t["action_net.bias"] = torch.tensor([float("nan"), 0.0])
    save_file(t, str(weights))
    with pytest.raises(cg.InvalidValueError, match=r"action_net\.bias.*non-finite"):
        ModelPolicy.load(path)
    t["action_net.bias"] = torch.zeros(2, dtype=torch.float64)
    save_file(t, str(weights))
    with pytest.raises(cg.InvalidValueError, match=r"action_net\.bias.*float32"):
        ModelPolicy.load(path)
    weights.unlink()
    with pytest.raises(OSError, match=r"m\.safetensors"):
        ModelPolicy.load(path)


def _imazu_figures(policy: str) -> dict:
    ms = [episode_metrics(ep) for ep in cg.evaluate_many([cg.scenarios.imazu(c) for c in range(1, 23)], policy)]
    return {"collision": np.mean([m["collision"] for m in ms]), "arrived": np.mean([m["arrived"] for m in ms]),
            "overall": np.mean([m["overall"] for m in ms]), "d_min_median": float(np.median([m["min_range_m"] for m in ms])),
            "max_xt_median": float(np.median([m["max_cross_track_m"] for m in ms]))}


def test_the_shipped_ppo_model_gives_the_imazu_row_docs_results_quotes():
    # docs/results.md, "Benchmark of the shipped model and the baselines", imazu, model:ppo-v2: 22
    # encounters, collision rate 0.000, d_min median 212 m, COLREGs overall mean 0.506, arrived 0.500.
    # (Its largest |cross-track| median, 316 m, is 316.8 m today: the table predates a later change.)
    f = _imazu_figures("training/models/ppo-encounter-v2/best_model.json")
    assert f["collision"] == 0.0 and f["arrived"] == 0.5
    assert round(f["overall"], 3) == 0.506
    assert round(f["d_min_median"]) == 212


def test_the_shipped_ensemble_gives_the_imazu_figures_docs_results_quotes():
    # docs/results.md, "An ensemble of clones": on Imazu "no collision, ..., 73 % arrived, COLREGs
    # 0.358, largest |xt| 133 m".
    f = _imazu_figures("training/models/bc-ensemble/ensemble.json")
    assert f["collision"] == 0.0 and round(100 * f["arrived"]) == 73
    assert round(f["overall"], 3) == 0.358 and round(f["max_xt_median"]) == 133
