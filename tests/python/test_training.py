"""The training pipeline: a smoke run of a few thousand PPO steps, and model evaluation."""

import csv
import json
import os
import subprocess
import sys

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

import colregs_gym as cg  # noqa: E402
from colregs_gym.agents.models import ModelPolicy  # noqa: E402
from colregs_gym.evaluation import model_runner  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_smoke_training_run_writes_models_and_evaluations(tmp_path):
    out = tmp_path / "run"
    r = subprocess.run(
        [sys.executable, "-W", "error", os.path.join(ROOT, "training", "train.py"),
         "--config", os.path.join(ROOT, "training", "configs", "smoke.toml"), "--out", str(out), "--quiet"],
        capture_output=True, text=True, check=False, timeout=600,
    )
    assert r.returncode == 0, r.stderr[-2000:]
    for name in ("config.json", "best_model.json", "best_model.safetensors", "best_model.zip", "best_model_vecnormalize.pkl",
                 "final_model.json", "final_model.zip", "eval.csv"):
        assert (out / name).exists(), name
    with open(out / "eval.csv", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    # smoke.toml: 4 envs, 2048 steps, eval.every_steps 100,000: evaluated after the first step of
    # the 4 envs and when training ends.
    assert [int(r["timesteps"]) for r in rows] == [4, 2048]
    # The last row is the final policy's evaluation on the thesis suite (train.py evaluates once
    # training ends, then saves final_model): evaluated again here from the saved file, the same
    # figures, so eval.csv reports what the model does.
    from colregs_gym.metrics import episode_metrics, validation_row
    from colregs_gym.tools import benchmark

    final = ModelPolicy.load(out / "final_model.json")
    again = validation_row([episode_metrics(cg.evaluate(s, final)) for s in benchmark.suite_scenarios("thesis")])
    for k in ("collision_rate", "arrival_rate", "colregs_overall"):
        assert float(rows[-1][k]) == again[k], k
    # The saved model runs through the benchmark's runner on a thesis scenario.
    ep = model_runner(str(out / "best_model.json"))(cg.scenarios.thesis("head_on"))
    assert ep.colregs is not None and ep.own.shape[1] == 6
    # ... and through evaluate, by path or loaded: one record at the simulation step, the same episode.
    sc = cg.scenarios.thesis("head_on")
    by_path = cg.evaluate(sc, str(out / "best_model.json"))
    loaded = cg.evaluate(sc, ModelPolicy.load(out / "best_model.json"))
    assert np.array_equal(by_path.own, loaded.own) and by_path.colregs == loaded.colregs
    # The SB3 zip it saved beside (trusted: our own file) gives the same episode.
    sb3_zip = cg.evaluate(sc, str(out / "best_model.zip"), trusted=True)
    assert np.array_equal(by_path.own, sb3_zip.own) and by_path.colregs == sb3_zip.colregs
    assert np.allclose(np.diff(by_path.t), sc.data["dt_s"])
    assert by_path.effort_s is not None and by_path.effort_s > 0


def test_bad_config_keys_are_refused(tmp_path):
    r = subprocess.run(
        [sys.executable, os.path.join(ROOT, "training", "train.py"), "--set", "ppo.learning_rat=1", "--out", str(tmp_path)],
        capture_output=True, text=True, check=False,
    )
    assert r.returncode != 0 and "learning_rat" in r.stderr


def test_the_route_enters_the_checkpoint_selection_only_when_asked(tmp_path):
    """``eval.cross_track_limit_m`` > 0: eval.csv gets the share of the suite's episodes whose largest
    |cross-track| exceeds the limit (recomputed here from the saved final model), and the selection
    subtracts it; a limit that is not a distance >= 0 is refused by name before training."""
    from colregs_gym.metrics import episode_metrics
    from colregs_gym.tools import benchmark

    train = os.path.join(ROOT, "training", "train.py")
    smoke = os.path.join(ROOT, "training", "configs", "smoke.toml")
    out = tmp_path / "run"
    limit = 0.5  # the smoke model hardly leaves its route on the thesis suite: a limit some episodes exceed
    r = subprocess.run([sys.executable, train, "--config", smoke, "--out", str(out), "--quiet",
                        "--set", f"eval.cross_track_limit_m={limit}"], capture_output=True, text=True, check=False, timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    with open(out / "eval.csv", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    final = ModelPolicy.load(out / "final_model.json")
    xts = [episode_metrics(cg.evaluate(s, final))["max_cross_track_m"] for s in benchmark.suite_scenarios("thesis")]
    assert float(rows[-1]["cross_track_over_limit_share"]) == np.mean([x > limit for x in xts])
    for bad in ("-1", '"150"', "nan"):
        r = subprocess.run([sys.executable, train, "--config", smoke, "--out", str(tmp_path / "bad"), "--quiet",
                            "--set", f"eval.cross_track_limit_m={bad}"], capture_output=True, text=True, check=False, timeout=120)
        assert r.returncode != 0 and "eval.cross_track_limit_m" in r.stderr and "metres >= 0" in r.stderr, (bad, r.stderr)
        assert not (tmp_path / "bad" / "config.json").exists()
    # The fleet's evaluation has no route figure: the limit is refused there rather than ignored.
    r = subprocess.run([sys.executable, train, "--config", os.path.join(ROOT, "training", "configs", "ppo-multi.toml"),
                        "--out", str(tmp_path / "multi"), "--quiet", "--set", "eval.cross_track_limit_m=150"],
                       capture_output=True, text=True, check=False, timeout=120)
    assert r.returncode != 0 and "multiagent = true" in r.stderr, r.stderr
    assert not (tmp_path / "multi" / "config.json").exists()


def test_smoke_training_with_a_warm_start_clones_then_freezes_the_actor(tmp_path):
    """`[pretrain]`: behaviour cloning and a DAgger round before PPO, then the actor frozen while the
    critic warms up (PPO's KL to the old policy is exactly 0 while nothing of the actor moves)."""
    out = tmp_path / "run"
    r = subprocess.run(
        [sys.executable, "-W", "error", os.path.join(ROOT, "training", "train.py"),
         "--config", os.path.join(ROOT, "training", "configs", "smoke.toml"), "--out", str(out), "--quiet",
         "--set", "pretrain.episodes=2", "--set", "pretrain.dagger_rounds=1", "--set", "pretrain.dagger_episodes=1",
         "--set", "pretrain.epochs=2", "--set", "pretrain.critic_warmup_steps=1024"],
        capture_output=True, text=True, check=False, timeout=600,
    )
    assert r.returncode == 0, r.stderr[-2000:]
    with open(out / "pretrain.csv", encoding="utf-8") as f:
        rounds = list(csv.DictReader(f))
    assert [int(x["round"]) for x in rounds] == [0, 1] and [int(x["episodes"]) for x in rounds] == [2, 1]
    assert int(rounds[1]["rows"]) > int(rounds[0]["rows"]) > 0  # DAgger aggregates
    assert float(rounds[0]["loss_last"]) < float(rounds[0]["loss_first"])
    prog = out / "tb" / "progress.csv" if (out / "tb").exists() else out / "logs" / "progress.csv"
    with open(prog, encoding="utf-8") as f:
        kl = [(int(x["time/total_timesteps"]), float(x["train/approx_kl"])) for x in csv.DictReader(f)
              if x.get("train/approx_kl")]
    # Rows log the previous update: the updates after rollouts 1-2 (≤ 1024 steps) are frozen.
    frozen = [k for t, k in kl if t <= 1536]
    assert frozen and all(k == 0.0 for k in frozen)
    assert any(k > 0.0 for t, k in kl if t > 1536)


def test_warm_start_refuses_held_out_seeds(tmp_path):
    r = subprocess.run(
        [sys.executable, os.path.join(ROOT, "training", "train.py"),
         "--config", os.path.join(ROOT, "training", "configs", "smoke.toml"), "--out", str(tmp_path), "--quiet",
         "--set", "pretrain.episodes=1", "--set", "pretrain.seed=150"],
        capture_output=True, text=True, check=False, timeout=600,
    )
    assert r.returncode != 0 and "pretrain.seed" in r.stderr


def test_demonstrator_scoring_takes_a_suite_and_checks_the_expert_parameters():
    """training/evaluate_demonstrator.py scores a demonstrator on a named suite; a bad expert parameter
    is refused by name."""
    script = os.path.join(ROOT, "training", "evaluate_demonstrator.py")
    r = subprocess.run([sys.executable, script, "--suite", "thesis", "--params", '{"d_safe_m": 150}'],
                       capture_output=True, text=True, check=False, timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    assert "5 thesis encounters" in r.stdout and "'d_safe_m': 150" in r.stdout
    fields = dict(kv.split("=") for kv in r.stdout.strip().split("encounters: ", 1)[1].split(", "))
    assert float(fields["effort_mean_s"]) > 0.0
    # The chosen demonstrator of docs/results.md ("... on Imazu (`--suite imazu`) 0 collisions, 86 %
    # arrived, 0.484"), with the parameters it quotes.
    chosen = ('{"d_safe_m":140,"course_offsets_deg":[-45,-30,-15,0,15,30,45],"decision_period_s":15,'
              '"reference_lookahead_m":300,"stand_on_range_m":250}')
    r = subprocess.run([sys.executable, script, "--suite", "imazu", "--params", chosen],
                       capture_output=True, text=True, check=False, timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    fields = dict(kv.split("=") for kv in r.stdout.strip().split("encounters: ", 1)[1].split(", "))
    assert fields["collision_rate"] == "0.000" and round(100 * float(fields["arrival_rate"])) == 86
    assert fields["colregs_overall"] == "0.484"
    bad = subprocess.run([sys.executable, script, "--suite", "thesis", "--params", '{"d_safe_m": -1}'],
                         capture_output=True, text=True, check=False, timeout=600)
    assert bad.returncode != 0 and "d_safe_m" in bad.stderr


def _train_module():
    from training import train

    return train


@pytest.mark.parametrize("norm_obs", [True, False])
def test_the_warm_start_fits_the_actor_on_what_vecnormalize_feeds_it(tmp_path, norm_obs):
    """The clone's inputs are the demonstrations as VecNormalize passes them to the policy: with
    norm_obs, clip((obs - mean) / sqrt(var + 1e-8), -clip_obs, clip_obs) with the demonstrations'
    own mean and variance (SB3's VecNormalize.normalize_obs, epsilon 1e-8); without, the raw ones."""
    pytest.importorskip("stable_baselines3")
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    from colregs_gym.adapters.sb3 import ColregsVecEnv
    from colregs_gym.agents.demonstrations import Demonstrator, collect

    train = _train_module()
    sets = ["pretrain.episodes=2", "pretrain.dagger_rounds=0", "pretrain.epochs=1", f"vecnormalize.norm_obs={str(norm_obs).lower()}"]
    cfg = train.load_config(os.path.join(ROOT, "training", "configs", "smoke.toml"), sets)
    venv = VecNormalize(ColregsVecEnv(cfg["env_id"], num_envs=1, seed=0), norm_obs=norm_obs, clip_obs=cfg["vecnormalize"]["clip_obs"])
    model = PPO("MlpPolicy", venv, n_steps=64, batch_size=64, seed=0, device="cpu")
    fitted, labels = train.warm_start(model, venv, cfg, str(tmp_path), quiet=True)
    # The same demonstrations, collected again from the same seed.
    env_config = {**train._registered_kwargs(cfg["env_id"]), **cfg["env"]}
    raw = collect(env_config, Demonstrator(cfg["pretrain"]["expert"]), 2, int(cfg["pretrain"]["seed"]) + 1000 * int(cfg["seed"]))
    np.testing.assert_array_equal(labels, raw["actions"])
    obs = raw["obs"].astype(np.float64)
    normalised = np.clip((obs - obs.mean(0)) / np.sqrt(obs.var(0) + 1e-8), -10.0, 10.0)
    np.testing.assert_allclose(fitted, normalised if norm_obs else obs, rtol=1e-5, atol=1e-5)
    assert np.abs(normalised - obs).max() > 0.5  # the two cases differ


def test_every_single_agent_config_is_valid():
    """The shipped configs load with no unknown key (the warm start's `[pretrain]` table included)."""
    train = _train_module()
    cfg = train.load_config(os.path.join(ROOT, "training", "configs", "ppo-bc.toml"), [])
    assert cfg["pretrain"]["episodes"] > 0 and cfg["pretrain"]["expert"] == "sbmpc:improved"
    assert cfg["pretrain"]["fix_obs_stats"] is True
    for name in ("ppo.toml", "sac.toml", "smoke.toml"):
        assert train.load_config(os.path.join(ROOT, "training", "configs", name), [])["pretrain"]["episodes"] == 0
    # bc.toml `extends` ppo-bc.toml: the same config but for the steps (its one frozen rollout).
    bc = train.load_config(os.path.join(ROOT, "training", "configs", "bc.toml"), [])
    assert bc["total_timesteps"] == 4096 and bc["total_timesteps"] < bc["pretrain"]["critic_warmup_steps"]
    assert {**bc, "total_timesteps": cfg["total_timesteps"]} == cfg
    # bc-share.toml `extends` bc.toml: its teacher's one parameter differs.
    share = train.load_config(os.path.join(ROOT, "training", "configs", "bc-share.toml"), [])
    assert share["pretrain"]["expert_params"] == {"stand_on_speed_share": pytest.approx(1 / 6, abs=1e-4)}
    assert {**share, "pretrain": {**share["pretrain"], "expert_params": {}}} == bc


def test_scenarios_from_a_folder_become_the_envs_list_source():
    """``[scenarios] from = DIR`` trains on a folder's scenarios (a stress run's failures), with
    ``random_share`` of the env's random encounters beside them; a share without a random source is
    refused by name."""
    train = _train_module()
    folder = os.path.join(ROOT, "docs", "stress", "vo-thesis-s0")
    cfg = train.load_config(os.path.join(ROOT, "training", "configs", "smoke.toml"),
                            [f"scenarios.from={json.dumps(folder)}", "scenarios.random_share=0.25"])
    src = train.hard_cases_source(cfg)
    files = sorted(f for f in os.listdir(folder) if f.endswith(".json"))
    assert src["type"] == "list" and src["random_share"] == 0.25 and src["random"] == {}
    assert [s["name"] for s in src["scenarios"]] == [cg.Scenario(os.path.join(folder, f)).name for f in files]
    env = cg.ColregsEnv(source=src)  # the core takes it
    env.reset(seed=0)
    cfg["env"] = {"source": {"type": "imazu"}}
    with pytest.raises(SystemExit, match="random_share"):
        train.hard_cases_source(cfg)


def test_a_dotted_set_below_env_sets_that_key_alone():
    # A config file's [env.*] tables stay; only the dotted key changes (the whole table still
    # replaces with --set env={...}).
    train = _train_module()
    path = os.path.join(ROOT, "training", "configs", "ppo-residual-scale.toml")
    base = train.load_config(path, [])["env"]
    cfg = train.load_config(path, ["env.reward.weights.collision=30", "seed=3"])
    assert cfg["seed"] == 3
    assert cfg["env"]["residual"] == base["residual"] and cfg["env"]["observation"] == base["observation"]
    assert cfg["env"]["reward"] == base["reward"] | {"weights": {"collision": 30}}
    assert train.load_config(path, ['env={"reward": {"progress": 1}}'])["env"] == {"reward": {"progress": 1}}
    with pytest.raises(SystemExit, match="env.residual.base.x"):
        train.load_config(path, ["env.residual.base.x=1"])
