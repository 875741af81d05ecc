"""The multi-agent env: PettingZoo's own API, seed and render tests; the sources; bad configs refused by
name; the SB3 batch of N worlds equal to N ParallelEnvs stepped one by one."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pettingzoo")

from pettingzoo.test import parallel_api_test, parallel_seed_test, render_test  # noqa: E402
from pettingzoo.utils.conversions import parallel_to_aec  # noqa: E402

from colregs_gym import ColregsError, _core  # noqa: E402
from colregs_gym.adapters import pettingzoo as multiagent  # noqa: E402
from colregs_gym.adapters.pettingzoo import imazu_fleet, parallel_env, random_fleet, ring  # noqa: E402

SMALL_RING = ring(4, radius_m=300.0)


@pytest.mark.parametrize(
    "config",
    [
        {"source": SMALL_RING},
        {"source": ring(4, radius_m=300.0), "drivers": ["agent", "vo", "agent", "sbg"]},
        {"source": imazu_fleet()},
        {"source": random_fleet(3)},
        {"source": SMALL_RING, "action": {"kind": "discrete"}},
    ],
    ids=["ring", "mixed", "imazu", "random", "discrete"],
)
def test_pettingzoo_parallel_api(config):
    parallel_api_test(parallel_env(**config), num_cycles=400)


def test_pettingzoo_seed():
    parallel_seed_test(lambda: parallel_env(source=ring(4, radius_m=300.0, jitter_deg=5.0, random_rotation=True)), num_cycles=200)


def test_pettingzoo_render():
    # render_test builds the env once with render_mode="human" to read its metadata; only the modes
    # it lists ("rgb_array") are rendered.
    def env_fn(render_mode=None):
        return parallel_to_aec(parallel_env(render_mode=None if render_mode == "human" else render_mode, source=SMALL_RING))

    render_test(env_fn)


def test_agents_spaces_state_and_infos():
    env = parallel_env(source=SMALL_RING)
    assert env.possible_agents == ["ship_0", "ship_1", "ship_2", "ship_3"]
    assert env.observation_space("ship_1") is env.observation_space("ship_1")
    assert env.action_space("ship_2") is env.action_space("ship_2")
    assert env.action_space("ship_1") is not env.action_space("ship_2")
    obs, infos = env.reset(seed=0)
    assert env.agents == env.possible_agents and set(obs) == set(env.agents)
    for o in obs.values():
        assert env.observation_space("ship_0").contains(o)
    s = env.state()
    assert s.shape == env.state_space.shape == (4 * 7,)
    # Ship 0 starts 300 m due south of the centre, heading north.
    assert s[0] == pytest.approx(-300.0) and abs(s[1]) < 1e-9 and s[6] == 1.0
    with pytest.raises(ColregsError, match="ship_9"):
        env.observation_space("ship_9")
    # Holding course, the ring meets in the middle: every agent ends with a collision, its report in
    # its info, and leaves.
    finished = {}
    while env.agents:
        obs, rew, term, trunc, infos = env.step({a: np.zeros(2, np.float32) for a in env.agents})
        for a, info in infos.items():
            assert set(info["rewards"]) == set(_core.reward_term_names())
            assert sum(info["rewards"].values()) == pytest.approx(rew[a])
            if term[a] or trunc[a]:
                finished[a] = info
    assert set(finished) == set(env.possible_agents)
    for info in finished.values():
        assert info["outcome"] == "collision"
        assert info["colregs"]["collision"] is True
        assert info["collided_with"].startswith("ship_")


def test_render_labels_every_ship():
    env = parallel_env(render_mode="rgb_array", source=SMALL_RING, render_config={"width": 320, "height": 240})
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (240, 320, 3) and frame.dtype == np.uint8
    plain = parallel_env(render_mode="rgb_array", source=SMALL_RING,
                         render_config={"width": 320, "height": 240, "show_labels": False})
    plain.reset(seed=0)
    # The labels (every ship's id) are what differs.
    assert (frame != plain.render()).any()


@pytest.mark.parametrize(
    ("config", "field"),
    [
        ({"source": ring(1)}, "source.ships"),
        ({"source": ring(40)}, "source.ships"),
        ({"source": random_fleet(33)}, "source.ships"),
        ({"source": ring(4), "drivers": ["agent", "agent", "vvo", "agent"]}, "drivers[2]"),
        ({"source": ring(4), "drivers": ["agent"]}, "drivers"),
        ({"source": ring(4), "drivers": ["vo", "vo", "sbg", "los"]}, "drivers"),
        ({"source": ring(32, radius_m=50.0)}, "overlapping"),
        ({"source": ring(4), "nonsense": 1}, "nonsense"),
    ],
)
def test_bad_configs_are_refused_by_name(config, field):
    with pytest.raises(ColregsError, match=field.replace("[", r"\[").replace("]", r"\]")):
        parallel_env(**config)


def test_overlapping_fixed_starts_are_refused():
    env = parallel_env(source=SMALL_RING)
    env.reset(seed=0)
    sc = env.scenario()
    sc["ships"][1]["position_m"] = [sc["ships"][0]["position_m"][0] + 3.0, sc["ships"][0]["position_m"][1]]
    with pytest.raises(ColregsError, match=r"ships\[1\]\.position_m.*overlapping"):
        parallel_env(source={"type": "fixed", "scenario": sc})


def test_imazu_case_option_and_agent_count():
    env = parallel_env(source=imazu_fleet())
    assert len(env.possible_agents) == 4
    obs, _ = env.reset(seed=0, options={"case": 1})
    assert env.agents == ["ship_0", "ship_1"]
    obs, _ = env.reset(seed=0, options={"case": 22})
    assert len(env.agents) == 4


def test_saved_model_drives_its_ship(tmp_path):
    sb3 = pytest.importorskip("stable_baselines3")
    from colregs_gym.adapters.sb3_multi import MultiAgentVecEnv
    from colregs_gym.agents.models import save_model

    venv = MultiAgentVecEnv(num_worlds=1, seed=0, source=SMALL_RING)
    model = sb3.PPO("MlpPolicy", venv, n_steps=16, batch_size=16, n_epochs=1, device="cpu", seed=0)
    path = tmp_path / "tiny.json"
    save_model(path, model, None, {})
    env = parallel_env(source=SMALL_RING, drivers=["agent", f"model:{path}", "vo", "agent"])
    assert env.possible_agents == ["ship_0", "ship_3"]
    env.reset(seed=0)
    for _ in range(5):
        env.step({a: np.zeros(2, np.float32) for a in env.agents})


def test_vec_env_equals_parallel_envs_one_by_one():
    from colregs_gym.adapters.sb3_multi import MultiAgentVecEnv

    cfg = {"source": ring(4, radius_m=250.0, jitter_deg=8.0, random_rotation=True), "drivers": ["agent", "agent", "vo", "agent"]}
    n = 3
    venv = MultiAgentVecEnv(num_worlds=n, seed=5, **cfg)
    m = venv.slots
    assert m == 3 and venv.num_envs == n * m
    envs = [parallel_env(**cfg) for _ in range(n)]
    obs = venv.reset()
    for w, e in enumerate(envs):
        first, _ = e.reset(seed=5 + w)
        for k, a in enumerate(e.possible_agents):
            np.testing.assert_array_equal(obs[w * m + k], first[a])
    rng = np.random.default_rng(0)
    world_resets = 0
    for _ in range(300):
        actions = rng.uniform(-1, 1, (n * m, 2)).astype(np.float32)
        obs, rew, dones, infos = venv.step(actions)
        for w, e in enumerate(envs):
            acting = list(e.agents)
            o, r, te, tr, _ = e.step({a: actions[w * m + k] for k, a in enumerate(e.possible_agents) if a in acting})
            for k, a in enumerate(e.possible_agents):
                i = w * m + k
                if a in acting:
                    assert rew[i] == np.float32(r[a])
                    assert dones[i] == (te[a] or tr[a])
                    if dones[i]:
                        np.testing.assert_array_equal(infos[i]["terminal_observation"], o[a])
                    elif e.agents:
                        np.testing.assert_array_equal(obs[i], o[a])
                elif e.agents:
                    assert rew[i] == 0.0 and not dones[i] and not obs[i].any()
            if not e.agents:
                world_resets += 1
                o, _ = e.reset()
                for k, a in enumerate(e.possible_agents):
                    np.testing.assert_array_equal(obs[w * m + k], o[a])
    assert world_resets >= n


def test_module_exports():
    assert set(multiagent.__all__) >= {"parallel_env", "ColregsParallelEnv"}
