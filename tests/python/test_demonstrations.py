"""Expert demonstrations for a warm start (colregs_gym.agents.demonstrations): shapes, that the labels are
the expert's own actions in the visited states, the route gate, DAgger's mixture, determinism, and
behaviour cloning."""

import numpy as np
import pytest

from colregs_gym import _core
from colregs_gym.agents.demonstrations import PATH_FOLLOWING, Demonstrator, collect
from colregs_gym.env import ColregsEnv

# The thesis head-on situation: short episodes (the own ship meets one target and arrives).
HEAD_ON = {"source": {"type": "thesis", "name": "head_on"}}
RANDOM = {"source": {"type": "random"}}


def _steps_per_episode(env_config, n, seed, policy_name):
    """Episode lengths of `policy_name` acting alone through the env, counted independently."""
    env = ColregsEnv(**env_config)
    lengths = []
    for k in range(n):
        env.reset(seed=seed) if k == 0 else env.reset()
        pilot = _core.PilotCore(policy_name, None)
        steps = 0
        while True:
            a = env.core.pilot_action(pilot).astype(np.float32)
            _, _, term, trunc, _ = env.step(a)
            steps += 1
            if term or trunc:
                break
        lengths.append(steps)
    return lengths


def test_shapes_and_rows_per_episode():
    data = collect(RANDOM, Demonstrator("vo:improved", route_gate=False), n_episodes=2, seed=10_000_000)
    obs_dim = ColregsEnv(**RANDOM).observation_space.shape[0]
    n = len(data["obs"])
    assert data["obs"].shape == (n, obs_dim) and data["obs"].dtype == np.float32
    assert data["actions"].shape == (n, 2) and data["actions"].dtype == np.float32
    assert data["episode"].shape == (n,) and data["expert_acted"].all()
    assert data["collision"].shape == data["goal"].shape == (2,)
    # One row per decision step: as many as the expert's own episodes through the env have steps.
    lengths = _steps_per_episode(RANDOM, 2, 10_000_000, "vo:improved")
    assert np.bincount(data["episode"]).tolist() == lengths
    assert np.all(np.abs(data["actions"]) <= 1.0)
    assert data["expert_share"] == 1.0


def test_labels_are_the_experts_actions_in_the_visited_states():
    """Replaying the episode with an independent pilot of the same name gives the same labels, and
    the observations are the env's at each step."""
    data = collect(HEAD_ON, Demonstrator("sbmpc:improved", route_gate=False), n_episodes=1, seed=3)
    env = ColregsEnv(**HEAD_ON)
    obs, _ = env.reset(seed=3)
    pilot = _core.PilotCore("sbmpc:improved", None)
    for i in range(len(data["obs"])):
        np.testing.assert_array_equal(obs, data["obs"][i])
        a = env.core.pilot_action(pilot).astype(np.float32)
        np.testing.assert_array_equal(a, data["actions"][i])
        obs, *_ = env.step(a)
    # SB-MPC alters course in a head-on encounter: some label is not path following.
    assert np.abs(data["actions"][:, 0]).max() > 0.05


def test_route_gate_labels_path_following_while_the_route_is_due():
    gated = collect(RANDOM, Demonstrator("sbmpc:improved", route_gate=True), n_episodes=2, seed=10_000_000,
                    policy=lambda o: np.zeros(2, np.float32), beta=0.0)
    plain = collect(RANDOM, Demonstrator("sbmpc:improved", route_gate=False), n_episodes=2, seed=10_000_000,
                    policy=lambda o: np.zeros(2, np.float32), beta=0.0)
    # The same states (the learner, path following, acts in both), so the labels differ only where gated.
    np.testing.assert_array_equal(gated["obs"], plain["obs"])
    names = ColregsEnv(**RANDOM).core.obs_names()
    due = gated["obs"][:, names.index("route_due")] > 0.5
    assert due.any() and (~due).any()
    np.testing.assert_array_equal(gated["actions"][due], np.broadcast_to(PATH_FOLLOWING, (int(due.sum()), 2)))
    np.testing.assert_array_equal(gated["actions"][~due], plain["actions"][~due])
    assert gated["expert_share"] == pytest.approx(float((~due).mean()))


def test_dagger_mixture_applies_the_learners_actions_and_keeps_the_experts_labels():
    hard_port = np.array([-1.0, 0.0], np.float32)
    data = collect(HEAD_ON, Demonstrator("sbmpc:improved", route_gate=False), n_episodes=1, seed=0,
                   policy=lambda o: hard_port, beta=0.0)
    assert not data["expert_acted"].any()
    # The labels are still the expert's, in the states the learner led to.
    env = ColregsEnv(**HEAD_ON)
    obs, _ = env.reset(seed=0)
    pilot = _core.PilotCore("sbmpc:improved", None)
    for i in range(len(data["obs"])):
        np.testing.assert_array_equal(env.core.pilot_action(pilot).astype(np.float32), data["actions"][i])
        obs, *_ = env.step(hard_port)
    # beta = 1: the expert always acts, whatever the learner: the plain demonstrations.
    mixed = collect(HEAD_ON, Demonstrator("sbmpc:improved", route_gate=False), n_episodes=1, seed=0,
                    policy=lambda o: hard_port, beta=1.0)
    plain = collect(HEAD_ON, Demonstrator("sbmpc:improved", route_gate=False), n_episodes=1, seed=0)
    np.testing.assert_array_equal(mixed["obs"], plain["obs"])
    np.testing.assert_array_equal(mixed["actions"], plain["actions"])
    # beta = 0.5: both act, drawn from the seed.
    half = collect(HEAD_ON, Demonstrator("sbmpc:improved", route_gate=False), n_episodes=1, seed=0,
                   policy=lambda o: hard_port, beta=0.5)
    assert 0.3 < half["expert_acted"].mean() < 0.7


def test_same_seed_same_data_and_another_seed_other_data():
    def run(seed):
        return collect(RANDOM, Demonstrator("sbmpc:improved"), n_episodes=1, seed=seed,
                       policy=lambda o: np.array([0.3, -0.2], np.float32), beta=0.5)

    a, b, c = run(10_000_000), run(10_000_000), run(10_000_001)
    for k in ("obs", "actions", "episode", "expert_acted"):
        np.testing.assert_array_equal(a[k], b[k])
    assert a["obs"].shape != c["obs"].shape or not np.array_equal(a["obs"], c["obs"])


def test_bad_arguments_are_refused_by_name():
    with pytest.raises(ValueError, match="n_episodes"):
        collect(HEAD_ON, Demonstrator("vo"), n_episodes=0, seed=0)
    with pytest.raises(ValueError, match="beta"):
        collect(HEAD_ON, Demonstrator("vo"), n_episodes=1, seed=0, beta=1.5)
    with pytest.raises(ValueError, match="seed"):
        collect(HEAD_ON, Demonstrator("vo"), n_episodes=1, seed=-1)
    with pytest.raises(ValueError, match="action.kind"):
        collect({**HEAD_ON, "action": {"kind": "discrete"}}, Demonstrator("vo"), n_episodes=1, seed=0)
    with pytest.raises(ValueError, match="nope"):
        Demonstrator("nope")


def test_clone_fits_the_mean_action_to_the_labels():
    pytest.importorskip("stable_baselines3")
    import gymnasium as gym
    from stable_baselines3 import PPO

    from colregs_gym.agents.demonstrations import clone

    env = ColregsEnv(**HEAD_ON)
    rng = np.random.default_rng(1)
    d = env.observation_space.shape[0]
    x = rng.normal(size=(2000, d)).astype(np.float32)
    # Labels a smooth function of the observation, inside the box: 0.5 tanh of two features.
    y = np.stack([0.5 * np.tanh(x[:, 0]), 0.5 * np.tanh(x[:, 1] - x[:, 2])], axis=1).astype(np.float32)
    assert isinstance(env.action_space, gym.spaces.Box)

    def fitted(seed):
        model = PPO("MlpPolicy", env, seed=0, device="cpu", policy_kwargs={"net_arch": [64, 64]})
        log_std = model.policy.log_std.detach().clone()
        vf = [p.detach().clone() for p in model.policy.value_net.parameters()]
        losses = clone(model.policy, x, y, epochs=40, lr=3e-3, batch_size=128, seed=seed)
        # Only the actor moves: the critic's head and the log-std are as they were.
        assert np.array_equal(model.policy.log_std.detach().numpy(), log_std.numpy())
        assert all(np.array_equal(a.numpy(), b.detach().numpy()) for a, b in zip(vf, model.policy.value_net.parameters(), strict=True))
        return model, losses

    model, losses = fitted(5)
    # The labels' variance is ~0.05 per component: the fit must explain nearly all of it.
    assert losses[0] > 5 * losses[-1] and losses[-1] < 0.005
    pred, _ = model.policy.predict(x[:200], deterministic=True)
    assert np.mean((pred - y[:200]) ** 2) < 0.01
    # Same seed, same fit.
    _, again = fitted(5)
    assert losses == again


def test_cloner_steps_take_batches_and_lower_the_error():
    pytest.importorskip("stable_baselines3")
    from stable_baselines3 import PPO

    from colregs_gym.agents.demonstrations import Cloner

    env = ColregsEnv(**HEAD_ON)
    rng = np.random.default_rng(2)
    x = rng.normal(size=(1000, env.observation_space.shape[0])).astype(np.float32)
    y = np.stack([0.4 * np.tanh(x[:, 3]), -0.3 * np.ones(len(x))], axis=1).astype(np.float32)
    model = PPO("MlpPolicy", env, seed=0, device="cpu", policy_kwargs={"net_arch": [32, 32]})
    c = Cloner(model.policy, x, y, lr=3e-3, batch_size=64, seed=0)
    assert c.steps(0) == 0.0
    first = c.steps(5)
    for _ in range(40):
        last = c.steps(10)
    assert last < 0.2 * first
    with pytest.raises(ValueError, match="actions"):
        Cloner(model.policy, x, y[:10], lr=1e-3, batch_size=64, seed=0)


def test_fixed_statistics_do_not_move_under_vecnormalize_and_pickle():
    pytest.importorskip("stable_baselines3")
    import pickle

    from stable_baselines3.common.vec_env import VecNormalize

    from colregs_gym.adapters.sb3 import ColregsVecEnv, FixedRunningMeanStd

    venv = VecNormalize(ColregsVecEnv("colregs_gym/Encounter-v2", num_envs=2, seed=0))
    d = venv.observation_space.shape[0]
    mean, var = np.full(d, 0.5), np.full(d, 4.0)
    venv.obs_rms = FixedRunningMeanStd(mean, var, 1000.0)
    venv.reset()
    for _ in range(5):
        obs = venv.step(np.zeros((2, 2), np.float32))[0]
    assert np.array_equal(venv.obs_rms.mean, mean) and np.array_equal(venv.obs_rms.var, var)
    assert venv.obs_rms.count == 1000.0
    # What the policy saw: (obs − 0.5) / √(4 + ε), clipped at 10.
    np.testing.assert_allclose(obs, np.clip((venv.get_original_obs() - 0.5) / 2.0, -10, 10), rtol=1e-5, atol=1e-5)
    back = pickle.loads(pickle.dumps(venv.obs_rms))
    assert isinstance(back, FixedRunningMeanStd) and np.array_equal(back.mean, mean)
    venv.close()


def test_the_episodes_scenarios_are_named_and_drawn_from_the_stream():
    data = collect(RANDOM, Demonstrator("vo:improved"), n_episodes=3, seed=10_000_000)
    assert len(data["scenarios"]) == 3 and len(set(data["scenarios"])) == 3
    # The names are the env's own, episode by episode, from the reset seed's stream.
    env = ColregsEnv(**RANDOM)
    env.reset(seed=10_000_000)
    first = env.core.scenario()["name"]
    assert data["scenarios"][0] == first and first.startswith("random/")
