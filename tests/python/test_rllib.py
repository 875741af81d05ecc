"""RLlib's new API stack: colregs_gym.adapters.rllib registers the env (the native vector env as the vector entry
point) and PPO trains two tiny iterations on a local Ray instance. RLlib pins its own gymnasium, so this
runs in a throwaway venv (scripts/test_rllib.sh); elsewhere it skips."""

import numpy as np
import pytest

pytest.importorskip("ray.rllib.algorithms.ppo", exc_type=ImportError)

import ray  # noqa: E402

import colregs_gym as cg  # noqa: E402
from colregs_gym.adapters import rllib  # noqa: E402


@pytest.fixture(scope="module")
def local_ray():
    ray.init(num_cpus=2, include_dashboard=False, logging_level="ERROR")
    yield ray
    ray.shutdown()


def test_the_creator_gives_the_env_and_with_num_envs_the_native_vector_env():
    env = rllib.env_creator({"env_id": "colregs_gym/Imazu-v2"})
    assert isinstance(env, cg.ColregsEnv) and env.config["source"]["type"] == "imazu"
    venv = rllib.env_creator({"num_envs": 3, "decision_steps": 2})
    assert isinstance(venv, cg.ColregsVectorEnv) and venv.num_envs == 3
    obs, _ = venv.reset(seed=0)
    assert obs.shape == (3, env.observation_space.shape[0])
    with pytest.raises(cg.UnknownNameError, match="env_id"):
        rllib.env_creator({"env_id": "colregs_gym/Nope-v0"})


def test_ppo_trains_two_iterations_on_the_native_vector_env(tmp_path, local_ray):
    settings = {
        "env": "colregs_gym/Encounter-v2",
        "seed": 0,
        "env_config": {"record_tracks": False},
        "env_runners": {"num_env_runners": 0, "num_envs_per_env_runner": 2},
        "training": {"train_batch_size_per_learner": 128, "minibatch_size": 64, "num_epochs": 1},
        "rl_module": {"model_config": {"fcnet_hiddens": [16, 16]}},
    }
    algo = rllib.ppo_config(settings).build_algo()
    try:
        assert isinstance(algo.env_runner.env.unwrapped, cg.ColregsVectorEnv)
        for _ in range(2):
            result = algo.train()
        assert result["num_env_steps_sampled_lifetime"] >= 256
        assert np.isfinite(result["learners"]["default_policy"]["total_loss"])
    finally:
        algo.stop()


def test_the_configs_toml_builds(local_ray):
    import os

    import tomllib

    path = os.path.join(os.path.dirname(__file__), "..", "..", "training", "configs", "rllib_ppo.toml")
    with open(path, "rb") as f:
        settings = tomllib.load(f)
    config = rllib.ppo_config(settings)
    assert config.num_envs_per_env_runner == settings["env_runners"]["num_envs_per_env_runner"]
    assert config.gym_env_vectorize_mode == "vector_entry_point"


def test_the_multi_agent_adapter_is_the_parallel_env():
    pytest.importorskip("pettingzoo")
    from colregs_gym.adapters.pettingzoo import parallel_env

    cfg = {"source": {"type": "ring", "ships": 4, "radius_m": 300.0}}
    env = rllib.multi_env_creator(cfg)
    par = parallel_env(**cfg)
    assert env.possible_agents == par.possible_agents
    obs, _ = env.reset(seed=3)
    pobs, _ = par.reset(seed=3)
    while env.agents:
        acts = {a: np.full(2, 0.1, np.float32) for a in env.agents}
        obs, rew, term, trunc, _ = env.step(acts)
        pobs, prew, pterm, ptrunc, _ = par.step(acts)
        assert rew == prew and all(np.array_equal(obs[a], pobs[a]) for a in obs)
    assert term["__all__"] or trunc["__all__"]
    assert rllib.shared_policy("ship_3") == rllib.shared_policy("ship_0") == "shared"


def test_shared_policy_ppo_trains_two_iterations(local_ray):
    pytest.importorskip("pettingzoo")
    settings = {
        "seed": 0,
        "env_config": {"source": {"type": "ring", "ships": 4, "radius_m": 300.0}},
        "env_runners": {"num_env_runners": 0},
        "training": {"train_batch_size_per_learner": 256, "minibatch_size": 64, "num_epochs": 1},
        "rl_module": {"model_config": {"fcnet_hiddens": [16, 16]}},
    }
    algo = rllib.multi_ppo_config(settings).build_algo()
    try:
        for _ in range(2):
            result = algo.train()
        assert result["num_env_steps_sampled_lifetime"] >= 256
        assert np.isfinite(result["learners"]["shared"]["total_loss"])
    finally:
        algo.stop()
