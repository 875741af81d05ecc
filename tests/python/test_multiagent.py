"""The multi-agent env: PettingZoo's own API, seed and render tests; the sources; bad configs refused by
name; the SB3 batch of N worlds equal to N ParallelEnvs stepped one by one."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pettingzoo")

from pettingzoo.test import parallel_api_test, parallel_seed_test, render_test  # noqa: E402
from pettingzoo.utils.conversions import parallel_to_aec  # noqa: E402

import colregs_gym as cg  # noqa: E402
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


@pytest.mark.filterwarnings("ignore:.*no observation statistics:UserWarning")  # an untrained bare model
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


@pytest.mark.parametrize("name", cg.scenarios.coastal_names())
def test_a_fleet_among_land_grounds_the_ships_steered_onto_it(name):
    # Every ship turning hard to starboard at full speed in a coastal preset runs onto its land (the
    # preset's waters are narrower than the turning circle's drift off the route); each ship's part
    # ends once, so the shares add up to 1. Path following in the same fleet grounds no ship.
    def hard_starboard(obs):
        return np.tile([1.0, 1.0], (len(obs), 1))

    src = {"type": "coastal", "name": name}
    turned = multiagent.evaluate_fleet(hard_starboard, src, seeds=[0])[0]
    straight = multiagent.evaluate_fleet(lambda obs: np.zeros((len(obs), 2)), src, seeds=[0])[0]
    for r in (turned, straight):
        assert r["collision_rate"] + r["arrival_rate"] + r["grounding_rate"] + r["timeout_rate"] == pytest.approx(1.0)
    assert turned["grounding_rate"] > 0.0
    assert straight["grounding_rate"] == 0.0
    # The batch reports the same groundings per agent row.
    core = _core.MultiBatchCore({"source": src}, 1)
    m, d = core.rows, core.obs_dim
    obs, rew = np.zeros((m, d), np.float32), np.zeros(m, np.float64)
    te, tr = np.zeros(m, bool), np.zeros(m, bool)
    core.bind(obs, rew, te, tr, np.zeros((m, _core.N_REWARD_TERMS), np.float64))
    core.reset(0)
    grounded = np.zeros(m, bool)
    for _ in range(2000):
        core.step(np.tile(np.float32([1.0, 1.0]), (m, 1)))
        grounded |= core.groundings()
        if core.reset_mask().all():
            break
    assert grounded.mean() == pytest.approx(turned["grounding_rate"])


def test_an_open_sea_fleet_never_grounds():
    r = multiagent.evaluate_fleet("los", ring(4), seeds=[0])[0]
    assert r["grounding_rate"] == 0.0


def _play(env, steps, seed=None):
    """``steps`` steps of a fixed action pattern (each agent its own), returning what the env gave."""
    out = []
    for k in range(steps):
        if not env.agents:
            break
        acts = {a: np.array([0.3 * np.sin(0.1 * k + i), 0.1], np.float32) for i, a in enumerate(env.agents)}
        obs, rew, term, trunc, _ = env.step(acts)
        out.append((sorted(obs), [obs[a].tobytes() for a in sorted(obs)], rew, term, trunc))
    return out


@pytest.mark.parametrize("how", ["pickle", "deepcopy"])
def test_the_parallel_env_copies_mid_episode_and_continues_identically(how):
    import copy
    import pickle

    env = parallel_env(source=ring(4, radius_m=300.0, jitter_deg=5.0, random_rotation=True),
                       drivers=["agent", "vo", "agent", "agent"])
    env.reset(seed=3)
    env.action_space("ship_0").seed(11)
    _play(env, 20)
    env.reset()  # an unseeded reset draws from the stream the seeded one started
    _play(env, 15)
    clone = pickle.loads(pickle.dumps(env)) if how == "pickle" else copy.deepcopy(env)
    assert clone.agents == env.agents and np.array_equal(clone.state(), env.state())
    assert _play(clone, 400) == _play(env, 400)  # to the episode's end: the same steps bit for bit
    a, b = env.action_space("ship_0"), clone.action_space("ship_0")
    assert a is not b and np.array_equal(a.sample(), b.sample())  # the spaces' random state copied too
    fresh = copy.deepcopy(parallel_env(source=SMALL_RING))  # before any reset: a new env
    assert fresh.agents == [] and fresh.reset(seed=0)[0].keys() == parallel_env(source=SMALL_RING).reset(seed=0)[0].keys()


def test_the_vector_envs_pickle_as_their_arguments():
    import copy
    import pickle

    from colregs_gym.adapters.sb3_multi import MultiAgentVecEnv

    venv = MultiAgentVecEnv(num_worlds=2, seed=5, source=SMALL_RING)
    first = venv.reset()
    clone = pickle.loads(pickle.dumps(venv))
    assert np.array_equal(clone.reset(), first)
    acts = np.full((venv.num_envs, 2), 0.2, np.float32)
    for _ in range(30):
        venv.step_async(acts)
        clone.step_async(acts)
        (o1, r1, d1, _), (o2, r2, d2, _) = venv.step_wait(), clone.step_wait()
        assert np.array_equal(o1, o2) and np.array_equal(r1, r2) and np.array_equal(d1, d2)
    assert copy.deepcopy(venv).num_envs == venv.num_envs
