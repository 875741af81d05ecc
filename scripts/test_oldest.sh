#!/usr/bin/env bash
# The oldest supported versions: installs the package with the floors of pyproject.toml's dependencies
# (numpy and gymnasium at exactly their minimum versions) into a throwaway virtual environment, and
# runs a smoke test there (import, the Gymnasium env checker on every id, the vector env, evaluate).
# Then the oldest stable-baselines3 of the train extra, with gymnasium still at its floor: SB3's env
# checker on every id, a few PPO steps on the SB3 VecEnv, the saved model evaluated. SB3's own
# dependencies (torch, pandas, matplotlib, and numpy: matplotlib needs a newer one than numpy's floor)
# come from the main install through a .pth file placed after the venv's own packages.
# Called by scripts/test.sh; the wheel reuses the build of the package's main install.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/python.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
floors=$(pyproject_list dependencies | sed 's/>=/==/g')
sb3_floor=$(pyproject_list train | tr ' ' '\n' | grep '^stable-baselines3' | sed 's/>=/==/')
"$PY" -m venv "$work/venv"
"$work/venv/bin/python" -m pip install --quiet $floors
"$PY" -m pip wheel --quiet --no-deps -w "$work/wheel" .
"$work/venv/bin/python" -m pip install --quiet --no-deps "$work"/wheel/*.whl
echo "oldest supported: $floors"
(cd "$work" && "$work/venv/bin/python" - <<'PYEOF'
import numpy as np
import gymnasium as gym
from gymnasium.utils.env_checker import check_env
import colregs_gym as cg

for env_id in cg.ENV_IDS:
    check_env(gym.make(env_id).unwrapped)
v = cg.make_vec("colregs_gym/Encounter-v2", 4)
v.reset(seed=0)
for _ in range(20):
    v.step(np.zeros((4, 2), np.float32))
sc = cg.scenarios.imazu(5)
assert cg.evaluate(sc, "vo:improved").colregs == cg.simulate(sc, "vo:improved").colregs
print(f"oldest-supported smoke test passed (numpy {np.__version__}, gymnasium {gym.__version__})")
PYEOF
)

# The oldest stable-baselines3, on the oldest gymnasium.
"$work/venv/bin/python" -m pip uninstall --quiet -y numpy
see_main_install "$work/venv"
"$work/venv/bin/python" -m pip install --quiet --no-deps "$sb3_floor"
echo "oldest supported: $sb3_floor"
(cd "$work" && "$work/venv/bin/python" -W error - <<'PYEOF'
import gymnasium as gym
import stable_baselines3 as sb3
from stable_baselines3.common.env_checker import check_env
import colregs_gym as cg
from colregs_gym.adapters.sb3 import ColregsVecEnv

assert gym.__file__.startswith(cg.__file__.rsplit("/colregs_gym/", 1)[0]), "gymnasium at its floor, from this venv"
for env_id in cg.ENV_IDS:
    check_env(gym.make(env_id).unwrapped)
model = sb3.PPO("MlpPolicy", ColregsVecEnv("colregs_gym/Encounter-v2", num_envs=2, seed=0), n_steps=32, batch_size=32,
                n_epochs=1, device="cpu", seed=0)
model.learn(64)
import json, pathlib
from colregs_gym.agents.models import save_model
model.save("tiny.zip")  # SB3's format (trusted only), trained on raw observations as its config.json says
pathlib.Path("config.json").write_text(json.dumps({"vecnormalize": {"norm_obs": False}}))
save_model("tiny.json", model, None, {})  # the safe format
eps = [cg.evaluate(cg.scenarios.imazu(5), "tiny.json"), cg.evaluate(cg.scenarios.imazu(5), "tiny.zip", trusted=True)]
assert all(ep.policy == "model:tiny" and ep.colregs is not None for ep in eps)
assert (eps[0].own == eps[1].own).all()
print(f"oldest-supported SB3 smoke test passed (stable-baselines3 {sb3.__version__}, gymnasium {gym.__version__})")
PYEOF
)
