"""SuperSuit on the multi-agent env (docs/clients.md): concat_vec_envs_v1 pickles the ParallelEnv into
each copy (cloudpickle), which works since the env pickles (rebuilt from its arguments, its episode
replayed); black_death_v3 is not the path here (its end test needs an agent both terminated and
truncated, which never happens, so it steps past the end and the env refuses: use the native
MultiAgentVecEnv, whose black death is built in)."""

import numpy as np
import pytest

pytest.importorskip("pettingzoo")
ss = pytest.importorskip("supersuit")

import colregs_gym as cg  # noqa: E402
from colregs_gym.adapters.pettingzoo import parallel_env, random_fleet, ring  # noqa: E402


def test_concat_vec_envs_copies_the_parallel_env():
    env = parallel_env(source=ring(4, radius_m=300.0))
    venv = ss.concat_vec_envs_v1(ss.pettingzoo_env_to_vec_env_v1(env), 2, num_cpus=0, base_class="stable_baselines3")
    obs = venv.reset()
    assert obs.shape == (8, env.observation_space("ship_0").shape[0])
    ref = parallel_env(source=ring(4, radius_m=300.0)).reset(seed=None)[0]  # the copies start as a new env
    assert np.array_equal(obs[:4], np.stack([ref[a] for a in sorted(ref)]))
    ended = 0
    for _ in range(200):
        obs, rewards, dones, infos = venv.step(np.zeros((8, 2), np.float32))
        ended += int(dones.sum())
    # A 300 m ring at 8 m/s: every ship arrives across the centre within the 200 steps (100 s).
    assert ended >= 8
    venv.close()


def test_black_death_steps_past_the_end_and_the_env_says_so():
    env = ss.black_death_v3(parallel_env(source=random_fleet(3, duration_s=30.0)))
    env.reset(seed=0)
    with pytest.raises(cg.InvalidValueError, match="call reset"):
        for _ in range(100):  # 30 s at 0.5 s a step: the episode ends after 60 steps
            env.step({a: np.zeros(2, np.float32) for a in env.agents})
