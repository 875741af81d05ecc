"""Offline RL on a Minari dataset with d3rlpy: behaviour cloning of a baseline, then the learned policy
on ``colregs_gym/Encounter-v2`` itself, unchanged.

    colregs-gym generate --format minari --dataset-id colregs/encounter-vo-v0 --n 200 --policy vo
    python training/examples/d3rlpy_bc.py --dataset-id colregs/encounter-vo-v0 --steps 5000 --episodes 20

The dataset's actions are in the env's own action space (``Box(-1, 1, (2,), float32)``, one decision
every 0.5 s; ``generate --format minari``'s default), so BC needs no action scaler and the policy acts
on the id's env as it is. d3rlpy 2.8 pins gymnasium 1.0.0, older than the package needs (1.1): install
it, then ``pip install 'gymnasium>=1.1'`` (d3rlpy's offline algorithms run with it; docs/clients.md).
Prints the BC loss and, over ``--episodes`` evaluation episodes (seeds 10_000 + i), the mean return and
the shares that arrived and collided.
"""

from __future__ import annotations

import argparse
import json

import gymnasium as gym
import minari
import numpy as np

import colregs_gym  # noqa: F401  (registers the ids)


def to_mdp(ds):
    """The Minari episodes as a d3rlpy MDPDataset (each episode's last observation dropped)."""
    import d3rlpy

    obs, act, rew, term, trunc = [], [], [], [], []
    for ep in ds.iterate_episodes():
        obs.append(ep.observations[:-1])
        act.append(ep.actions)
        rew.append(ep.rewards)
        term.append(ep.terminations)
        trunc.append(ep.truncations)
    return d3rlpy.dataset.MDPDataset(np.concatenate(obs), np.concatenate(act), np.concatenate(rew),
                                     np.concatenate(term), np.concatenate(trunc),
                                     action_space=d3rlpy.constants.ActionSpace.CONTINUOUS)


def evaluate(policy, episodes: int, env_id: str = "colregs_gym/Encounter-v2") -> dict[str, float]:
    """The policy on the id's env as it is: mean return, arrival and collision shares."""
    env = gym.make(env_id)
    returns, goals, collisions = [], 0, 0
    for i in range(episodes):
        obs, _ = env.reset(seed=10_000 + i)
        total, done = 0.0, False
        while not done:
            obs, r, terminated, truncated, info = env.step(policy(obs))
            total += r
            done = terminated or truncated
        returns.append(total)
        goals += bool(info["goal"])
        collisions += bool(info["collision"])
    env.close()
    return {"return": float(np.mean(returns)), "arrival": goals / episodes, "collision": collisions / episodes}


def main(argv: list[str] | None = None) -> dict[str, float]:
    import d3rlpy
    import torch

    torch.set_num_threads(1)  # a small MLP: the thread pool only adds contention (as agents/models.py says)

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dataset-id", default="colregs/encounter-vo-v0")
    ap.add_argument("--steps", type=int, default=5000, help="BC gradient steps")
    ap.add_argument("--episodes", type=int, default=20, help="evaluation episodes on the env")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    ds = minari.load_dataset(args.dataset_id)
    env = ds.recover_environment()
    assert env.action_space == gym.make("colregs_gym/Encounter-v2").action_space, (
        "a dataset in the set-point form (--actions setpoint): record it with the default --actions env")
    d3rlpy.seed(args.seed)
    bc = d3rlpy.algos.BCConfig(batch_size=256).create(device="cpu:0")
    losses = []
    for _epoch, metrics in bc.fitter(to_mdp(ds), n_steps=args.steps, n_steps_per_epoch=min(args.steps, 1000),
                                     show_progress=False, save_interval=10**9, experiment_name="colregs-bc",
                                     with_timestamp=False, logger_adapter=d3rlpy.logging.NoopAdapterFactory()):
        losses.append(float(metrics["loss"]))
    out = {"loss_first_epoch": losses[0], "loss": losses[-1], "transitions": int(ds.total_steps)}
    out.update(evaluate(lambda obs: bc.predict(obs[None].astype(np.float32))[0], args.episodes))
    print(json.dumps(out))
    return out


if __name__ == "__main__":
    main()
