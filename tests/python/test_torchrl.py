"""TorchRL on the env (docs/clients.md): GymEnv by id (it probes the constructor with frameskip and drops
it on the TypeError an unknown keyword argument raises) and GymWrapper around a made env; TorchRL's own
spec check and a rollout."""

import pytest

pytest.importorskip("torchrl")

import gymnasium as gym  # noqa: E402
from torchrl.envs import GymEnv, GymWrapper  # noqa: E402
from torchrl.envs.utils import check_env_specs  # noqa: E402

import colregs_gym  # noqa: E402, F401  (registers the ids)


@pytest.mark.parametrize("make", [lambda: GymEnv("colregs_gym/Encounter-v2"),
                                  lambda: GymWrapper(gym.make("colregs_gym/Imazu-v2"))], ids=["GymEnv", "GymWrapper"])
def test_torchrl_checks_and_rolls_out_the_env(make):
    env = make()
    check_env_specs(env)
    td = env.rollout(40)
    # The env's own spaces: an 88-feature observation (README: 4 target slots) and Box(-1, 1, (2,)).
    assert td["observation"].shape == (40, 88) and td["action"].shape == (40, 2)
    assert float(td["action"].abs().max()) <= 1.0
