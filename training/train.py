#!/usr/bin/env python3
"""Train a collision-avoidance agent with stable-baselines3 (PPO or SAC) on the native vector env.

    python training/train.py --config training/configs/ppo.toml --out runs/ppo
    python training/train.py --config training/configs/ppo.toml --set total_timesteps=200000 --set ppo.learning_rate=1e-4
    python training/train.py --config training/configs/ppo-multi.toml --out runs/multi   # one policy, every ship

With ``multiagent = true`` one shared policy is trained for every agent of the multi-agent env (the
``[multi]`` table is its core config, ``num_envs`` the number of worlds: ``num_envs × agents`` rows of
``colregs_gym.adapters.sb3_multi.MultiAgentVecEnv``), and evaluated on the ``[multi]`` source's fleets
(``eval.n_random`` seeds from ``eval.seed``) with ``colregs_gym.adapters.pettingzoo.evaluate_fleet``.

Writes into ``--out``: ``config.json`` (the resolved config), TensorBoard logs (``tb/``, when
tensorboard is installed), checkpoints (``checkpoints/``), the evaluation history on the Imazu suite
(``eval.csv``), the training progress (``progress.csv`` under the log folder), the best model by that
evaluation and the final one, each twice: in the safe format (``best_model.json`` +
``best_model.safetensors``: it cannot run code, share and evaluate this one) and as SB3 saves it
(``best_model.zip`` + ``best_model_vecnormalize.pkl``: pickles, to continue training; they load only
with ``trusted=True``, docs/security.md). Evaluate or benchmark a saved model with
``colregs-gym benchmark --model runs/ppo/best_model.json``.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import sys
import time
from typing import Any

if __package__ in (None, ""):  # run as `python training/NAME.py`: the repository root on the path
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from training.configs import load_config  # noqa: E402


def eval_scenarios(cfg: dict):
    from colregs_gym.tools import benchmark

    e = cfg["eval"]
    if e["suite"] == "random":
        return benchmark.suite_scenarios("random", n_random=max(1, e["n_random"]), seed=e["seed"])
    return benchmark.suite_scenarios(e["suite"])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", help="a TOML config file (training/configs/*.toml)")
    ap.add_argument("--set", action="append", default=[], help="override a config key: key=value (dotted keys)")
    ap.add_argument("--out", default="runs/latest", help="output directory")
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args(argv)
    cfg = load_config(args.config, args.set)
    xt_limit = cfg["eval"]["cross_track_limit_m"]
    if isinstance(xt_limit, bool) or not isinstance(xt_limit, (int, float)) or not math.isfinite(xt_limit) or xt_limit < 0:
        raise SystemExit(f"train.py: eval.cross_track_limit_m = {xt_limit!r}: a distance in metres >= 0, e.g. 150 "
                         "(0 leaves the route out of the checkpoint selection)")
    if xt_limit > 0 and cfg["multiagent"]:
        raise SystemExit(f"train.py: eval.cross_track_limit_m = {xt_limit!r} with multiagent = true: the fleet's "
                         "evaluation has no route figure to select by; set it to 0 (the default) for a multi-agent run")
    if cfg["scenarios"]["from"]:
        cfg["env"] = dict(cfg["env"], source=hard_cases_source(cfg))

    import numpy as np
    import torch
    from stable_baselines3 import PPO, SAC
    from stable_baselines3.common.callbacks import BaseCallback, CallbackList, CheckpointCallback
    from stable_baselines3.common.logger import configure
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    from colregs_gym.adapters.sb3 import ColregsVecEnv
    from colregs_gym.agents.models import ObsStats, save_model
    from colregs_gym.evaluation import run_episode
    from colregs_gym.metrics import episode_metrics, validation_row

    torch.set_num_threads(int(cfg["torch_threads"]))
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "config.json"), "w", encoding="utf-8") as f:
        # The complete env config in force (every default filled in), so that the model is evaluated
        # on the task it was trained on even if a later version changes a default.
        from colregs_gym.env import ColregsEnv

        if cfg["multiagent"]:
            from colregs_gym import _core

            full = _core.MultiCore(cfg["multi"]).config()
        else:
            full = ColregsEnv(**{**_registered_kwargs(cfg["env_id"]), **cfg["env"]}).config
        json.dump({**cfg, "env_config": full}, f, indent=1)

    # The periodic evaluation scores episodes itself; training episodes need no report.
    if cfg["multiagent"]:
        from colregs_gym.adapters.sb3_multi import MultiAgentVecEnv

        venv = MultiAgentVecEnv(num_worlds=int(cfg["num_envs"]), seed=int(cfg["seed"]), **cfg["multi"])
    else:
        venv = ColregsVecEnv(cfg["env_id"], num_envs=int(cfg["num_envs"]), seed=int(cfg["seed"]), colregs_info=False,
                             term_infos=False, **cfg["env"])
    venv = VecMonitor(venv)
    vn = cfg["vecnormalize"]
    venv = VecNormalize(venv, norm_obs=vn["norm_obs"], norm_reward=vn["norm_reward"], clip_obs=vn["clip_obs"], gamma=vn["gamma"])

    try:
        import tensorboard  # noqa: F401

        tb = os.path.join(args.out, "tb")
    except ImportError:
        tb = None
        print("train.py: tensorboard not installed, no TensorBoard logs", file=sys.stderr)

    def save(m: Any, vnorm: VecNormalize, name: str) -> None:
        """``name.json`` + ``name.safetensors`` (the safe format, to share and evaluate), and
        ``name.zip`` + ``name_vecnormalize.pkl`` (SB3's, to continue training: pickles, trusted only)."""
        save_model(os.path.join(args.out, f"{name}.json"), m, ObsStats.of(vnorm), {**cfg, "env_config": full})
        m.save(os.path.join(args.out, name))
        vnorm.save(os.path.join(args.out, f"{name}_vecnormalize.pkl"))

    algo = cfg["algo"]
    hp = dict(cfg[algo])
    net_arch = hp.pop("net_arch")
    policy_kwargs: dict[str, Any] = {"net_arch": net_arch}
    if "log_std_init" in hp:  # PPO: the initial exploration noise, log of the Gaussian's std
        policy_kwargs["log_std_init"] = float(hp.pop("log_std_init"))
    common = dict(policy="MlpPolicy", env=venv, seed=int(cfg["seed"]), device="cpu", verbose=0 if args.quiet else 1,
                  tensorboard_log=tb, policy_kwargs=policy_kwargs)
    model = PPO(**common, **hp) if algo == "ppo" else SAC(**common, **hp)
    pre = cfg["pretrain"]
    demos = None
    if int(pre["episodes"]) > 0:
        if algo != "ppo" or cfg["multiagent"]:
            raise SystemExit("train.py: `pretrain` is for single-agent PPO only (set pretrain.episodes = 0)")
        demos = warm_start(model, venv, cfg, args.out, quiet=args.quiet)
        save(model, venv, "pretrained_model")
    formats = (["stdout"] if not args.quiet else []) + ["csv"] + (["tensorboard"] if tb else [])
    model.set_logger(configure(os.path.join(args.out, "logs") if tb is None else tb, formats))

    scenarios = [] if cfg["multiagent"] else eval_scenarios(cfg)
    env_config = {**_registered_kwargs(cfg["env_id"]), **cfg["env"]}
    eval_path = os.path.join(args.out, "eval.csv")

    class EvalCallback(BaseCallback):
        """Every ``eval.every_steps``: the deterministic policy on the evaluation suite."""

        def __init__(self):
            super().__init__()
            self.next_eval = 0
            self.best = (-math.inf, -math.inf)
            self.rows: list[dict] = []

        def _on_step(self) -> bool:
            if self.num_timesteps >= self.next_eval:
                self.next_eval += int(cfg["eval"]["every_steps"])
                self.evaluate()
            return True

        def _on_training_end(self) -> None:
            self.evaluate()

        def evaluate(self) -> None:
            vnorm: VecNormalize = self.model.get_env()

            def act(obs, env):
                o = vnorm.normalize_obs(obs[None, :])[0].astype(np.float32)
                a, _ = self.model.predict(o, deterministic=True)
                return a

            t0 = time.monotonic()
            if cfg["multiagent"]:
                from colregs_gym.adapters.pettingzoo import evaluate_fleet

                def shared(obs):
                    a, _ = self.model.predict(vnorm.normalize_obs(obs).astype(np.float32), deterministic=True)
                    return a

                e = cfg["eval"]
                eps = evaluate_fleet(shared, cfg["multi"].get("source", {"type": "ring"}),
                                     range(int(e["seed"]), int(e["seed"]) + max(1, int(e["n_random"]))), cfg["multi"])
                row = {"timesteps": self.num_timesteps}
                for k in ("collision_rate", "arrival_rate", "timeout_rate", "colregs_overall", "min_range_m"):
                    row[k] = float(np.mean([ep[k] for ep in eps]))
                row["goal_rate"] = row["arrival_rate"]
                row["seconds"] = time.monotonic() - t0
                self._record(row, vnorm)
                return
            ms = [episode_metrics(run_episode(act, s, env_config)) for s in scenarios]
            row = {"timesteps": self.num_timesteps, **validation_row(ms)}
            if xt_limit > 0:
                row["cross_track_over_limit_share"] = float(np.mean([m["max_cross_track_m"] > xt_limit for m in ms]))
            row["seconds"] = time.monotonic() - t0
            self._record(row, vnorm)

        def _record(self, row: dict, vnorm: VecNormalize) -> None:
            self.rows.append(row)
            for k in ("collision_rate", "goal_rate", "arrival_rate", "colregs_overall", "min_range_median_m",
                      "max_cross_track_median_m"):
                if k in row:
                    self.logger.record(f"eval/{k}", row[k])
            with open(eval_path, "w", newline="", encoding="utf-8") as f:
                w = csv.DictWriter(f, fieldnames=list(row))
                w.writeheader()
                w.writerows(self.rows)
            # Selection: fewest collisions, then the COLREGs score and the arrival rate together (a
            # model that scores by leaving its route does not arrive), less, with
            # `eval.cross_track_limit_m`, the share of episodes that left the route by more.
            key = (-row["collision_rate"],
                   row["colregs_overall"] + row["arrival_rate"] - row.get("cross_track_over_limit_share", 0.0))
            if key > self.best:
                self.best = key
                save(self.model, vnorm, "best_model")
            if not args.quiet:
                print(f"[eval @ {row['timesteps']}] " + ", ".join(f"{k}={v:.3f}" for k, v in row.items() if k != "timesteps"), flush=True)

    class CriticWarmup(BaseCallback):
        """The actor (policy net, action head, log-std) frozen until `pretrain.critic_warmup_steps`;
        then `pretrain.bc_batches` BC batches after each PPO update, decaying to 0 at `bc_until_steps`."""

        def __init__(self, steps: int):
            super().__init__()
            self.steps = steps
            self.cloner = None
            if demos is not None and int(pre["bc_batches"]) > 0:
                import torch

                from colregs_gym.agents.demonstrations import Cloner

                bc_seed = int(pre["seed"]) + 1000 * int(cfg["seed"]) + 999
                torch.manual_seed(bc_seed)  # as the Cloner once did (see warm_start)
                self.cloner = Cloner(model.policy, demos[0], demos[1], lr=float(pre["learning_rate"]),
                                     batch_size=int(pre["batch_size"]), seed=bc_seed)

        def _set(self, trainable: bool) -> None:
            for name, p in self.model.policy.named_parameters():
                if name.startswith(("mlp_extractor.policy_net", "action_net", "log_std")):
                    p.requires_grad_(trainable)

        def _on_training_start(self) -> None:
            if self.steps > 0:
                self._set(False)

        def _on_rollout_start(self) -> None:
            if self.steps > 0 and self.num_timesteps >= self.steps:
                self._set(True)
                self.steps = 0
                if not args.quiet:
                    print(f"[pretrain] actor unfrozen at {self.num_timesteps} steps", flush=True)
            if self.cloner is not None and self.steps == 0 and self.num_timesteps > 0:
                until = max(1, int(pre["bc_until_steps"]))
                n = round(int(pre["bc_batches"]) * max(0.0, 1.0 - self.num_timesteps / until))
                if n > 0:
                    self.logger.record("pretrain/bc_loss", self.cloner.steps(n))
                    self.logger.record("pretrain/bc_batches", n)

        def _on_step(self) -> bool:
            return True

    warmup = int(pre["critic_warmup_steps"]) if int(pre["episodes"]) > 0 else 0
    callbacks = CallbackList([
        CriticWarmup(warmup),
        CheckpointCallback(save_freq=max(1, int(cfg["checkpoint_every_steps"]) // int(cfg["num_envs"])),
                           save_path=os.path.join(args.out, "checkpoints"), save_vecnormalize=True),
        EvalCallback(),
    ])
    t0 = time.monotonic()
    model.learn(total_timesteps=int(cfg["total_timesteps"]), callback=callbacks, progress_bar=False)
    save(model, venv, "final_model")
    print(f"trained {cfg['total_timesteps']} steps in {time.monotonic() - t0:.0f} s; outputs in {args.out}")
    return 0


def warm_start(model: Any, venv: Any, cfg: dict, out: str, quiet: bool = False) -> tuple[Any, Any]:
    """Behaviour cloning (and DAgger) of `pretrain.expert` into `model`'s actor, from episodes of the
    training env's scenario stream (reset seed `pretrain.seed` + 1000 × seed; the drawn encounters
    are checked to be neither the benchmark's random seeds 0-199 nor the validation seeds); sets `venv`'s observation statistics to the demonstrations' so that the
    cloned policy sees what it was fitted on. Writes `pretrain.csv` (per round: rows, losses, the
    rollouts' collisions and goals) into `out`. Returns the (normalised) demonstrations and labels."""
    import numpy as np
    import torch

    from colregs_gym.adapters.sb3 import FixedRunningMeanStd
    from colregs_gym.agents.demonstrations import Demonstrator, clone, collect

    pre = cfg["pretrain"]
    env_config = {**_registered_kwargs(cfg["env_id"]), **cfg["env"]}
    seed = int(pre["seed"]) + 1000 * int(cfg["seed"])
    e = cfg["eval"]
    held_out = [(0, 200), (int(e["seed"]), int(e["seed"]) + max(1, int(e["n_random"])))]
    used = range(seed, seed + int(pre["dagger_rounds"]) + 1)  # the demonstrations', then each DAgger round's
    if any(lo <= s < hi for lo, hi in held_out for s in used):
        raise SystemExit(f"train.py: pretrain.seed {seed} (+ DAgger rounds: {used.start}..{used.stop - 1}) "
                         f"meets a held-out seed range {held_out} (the benchmark's random seeds, the validation seeds)")

    def check_held_out(d: dict) -> None:
        # The env's stream draws each random encounter's 64-bit generator seed: none may be a
        # benchmark or validation encounter (a chance of ~2^-57 per episode, checked all the same).
        for name in d["scenarios"]:
            kind, _, tail = name.partition("/")
            if kind == "random" and tail.isdigit() and any(lo <= int(tail) < hi for lo, hi in held_out):
                raise SystemExit(f"train.py: a demonstration drew the held-out encounter {name}; change pretrain.seed")
    expert = Demonstrator(str(pre["expert"]), route_gate=bool(pre["route_gate"]), params=pre["expert_params"])
    t0 = time.monotonic()
    data = collect(env_config, expert, int(pre["episodes"]), seed)
    check_held_out(data)
    obs, actions = data["obs"], data["actions"]
    # The demonstrations' statistics become the env's before anything is fitted, and the actor is
    # fitted on what VecNormalize then feeds it: normalised observations, or the raw ones with
    # vecnormalize.norm_obs = false.
    mean, var = obs.mean(axis=0).astype(np.float64), obs.var(axis=0).astype(np.float64)
    if pre["fix_obs_stats"]:
        venv.obs_rms = FixedRunningMeanStd(mean, var, float(len(obs)))
    else:
        venv.obs_rms.mean, venv.obs_rms.var, venv.obs_rms.count = mean, var, float(len(obs))
    prep = venv.normalize_obs
    rows = []

    def fit(round_: int, d: dict) -> None:
        # DAgger's rounds continue from the fitted actor: a few passes over the aggregate suffice.
        epochs = int(pre["epochs"] if round_ == 0 else pre["dagger_epochs"])
        # torch's global generator is seeded here as the Cloner once did itself (the cloning draws
        # nothing from it; PPO's sampling after the warm start does), which keeps the shipped
        # configs' runs as they were, bit for bit.
        torch.manual_seed(seed + round_)
        losses = clone(model.policy, prep(obs), actions, epochs=epochs,
                       lr=float(pre["learning_rate"]), batch_size=int(pre["batch_size"]), seed=seed + round_)
        row = {"round": round_, "rows": len(obs), "episodes": len(d["collision"]),
               "collision_rate": float(np.mean(d["collision"])), "goal_rate": float(np.mean(d["goal"])),
               "expert_share": d["expert_share"], "loss_first": losses[0], "loss_last": losses[-1],
               "seconds": time.monotonic() - t0}
        rows.append(row)
        if not quiet:
            print("[pretrain] " + ", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in row.items()),
                  flush=True)

    fit(0, data)
    for r in range(1, int(pre["dagger_rounds"]) + 1):

        def learner(o: np.ndarray) -> np.ndarray:
            a, _ = model.policy.predict(prep(o[None, :]), deterministic=True)
            return a[0]

        d = collect(env_config, expert, int(pre["dagger_episodes"]), seed + r, policy=learner,
                    beta=float(pre["dagger_beta"]) ** r)
        check_held_out(d)
        obs = np.concatenate([obs, d["obs"]])
        actions = np.concatenate([actions, d["actions"]])
        fit(r, d)
    with open(os.path.join(out, "pretrain.csv"), "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    return prep(obs), actions


def hard_cases_source(cfg: dict) -> dict:
    """The env's ``list`` source of ``[scenarios]``: the folder's scenarios, and with ``random_share``
    encounters of the env's random source (its settings) beside them."""
    from colregs_gym.scenarios import list_source

    if cfg["multiagent"]:
        raise SystemExit("train.py: `scenarios.from` is for single-agent training (the fleets have sources of their own)")
    share = float(cfg["scenarios"]["random_share"])
    source = {**_registered_kwargs(cfg["env_id"]), **cfg["env"]}.get("source", {"type": "random"})
    random = None
    if share > 0:
        if source.get("type") != "random":
            raise SystemExit(f"train.py: scenarios.random_share = {share} needs the env's random source, not "
                             f"{source.get('type')!r}: set env.source.type = 'random' or random_share = 0")
        random = {k: v for k, v in source.items() if k != "type"}
    return list_source(cfg["scenarios"]["from"], random_share=share, random=random)


def _registered_kwargs(env_id: str) -> dict:
    from colregs_gym.registration import ENV_IDS

    return dict(ENV_IDS[env_id])


if __name__ == "__main__":
    sys.exit(main())
