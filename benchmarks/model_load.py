"""Load time of a saved model: the safe format (NAME.json + NAME.safetensors) against the SB3 zip
with its pickled VecNormalize statistics it was converted from. Prints the figures; asserts nothing.

    python benchmarks/model_load.py [--repeat 20]

The model has the shipped PPO model's shape (MLP 128x128 on the Encounter-v2 observation, with
observation statistics); both formats are loaded through ``ModelPolicy.load``, torch already imported.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import tempfile
import time


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=20)
    args = ap.parse_args()
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    import colregs_gym as cg
    from colregs_gym.agents.models import ModelPolicy, convert_model

    with tempfile.TemporaryDirectory() as d:
        venv = VecNormalize(DummyVecEnv([cg.ColregsEnv]))
        model = PPO("MlpPolicy", venv, n_steps=16, batch_size=16, device="cpu", seed=0, policy_kwargs={"net_arch": [128, 128]})
        model.save(os.path.join(d, "best_model.zip"))
        venv.save(os.path.join(d, "best_model_vecnormalize.pkl"))
        with open(os.path.join(d, "config.json"), "w", encoding="utf-8") as f:
            json.dump({"algo": "ppo", "env_config": {}}, f)
        safe = convert_model(os.path.join(d, "best_model.zip"), d, trusted=True)
        loads = {"safe format (json + safetensors)": lambda: ModelPolicy.load(safe),
                 "SB3 zip + vecnormalize.pkl (trusted)": lambda: ModelPolicy.load(os.path.join(d, "best_model.zip"), trusted=True)}
        for load in loads.values():
            load()  # warm: imports, caches
        for name, load in loads.items():
            times = []
            for _ in range(args.repeat):
                t0 = time.perf_counter()
                load()
                times.append(time.perf_counter() - t0)
            print(f"{name:40s} median {1000 * statistics.median(times):7.1f} ms  min {1000 * min(times):7.1f} ms "
                  f"({args.repeat} loads)")
        sizes = {n: os.path.getsize(os.path.join(d, n)) for n in sorted(os.listdir(d))}
        print("files: " + ", ".join(f"{n} {s / 1024:.0f} KiB" for n, s in sizes.items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
