#!/usr/bin/env bash
# The oldest supported versions: installs the package with the floors of pyproject.toml's dependencies
# (numpy and gymnasium at exactly their minimum versions) into a throwaway virtual environment, and
# runs a smoke test there (import, the Gymnasium env checker on every id, the vector env, evaluate).
# Called by scripts/test.sh; the wheel reuses the build of the package's main install.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/python.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
floors=$("$PY" - <<'PYEOF'
import re
# The [project] dependencies line (tomllib is Python 3.11+ only; the project supports 3.10).
line = re.search(r"^dependencies = \[(.*)\]$", open("pyproject.toml").read(), re.M).group(1)
print(" ".join(d.replace(">=", "==") for d in re.findall(r'"([^"]+)"', line)))
PYEOF
)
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
v = cg.make_vec("colregs_gym/Encounter-v1", 4)
v.reset(seed=0)
for _ in range(20):
    v.step(np.zeros((4, 2), np.float32))
sc = cg.scenarios.imazu(5)
assert cg.evaluate(sc, "vo:improved").colregs == cg.simulate(sc, "vo:improved").colregs
print(f"oldest-supported smoke test passed (numpy {np.__version__}, gymnasium {gym.__version__})")
PYEOF
)
