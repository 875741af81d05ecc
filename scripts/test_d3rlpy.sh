#!/usr/bin/env bash
# Offline RL with d3rlpy (tests/python/test_d3rlpy.py): BC on a Minari dataset, the learned policy run
# on colregs_gym/Encounter-v2 unchanged. d3rlpy 2.8 pins gymnasium 1.0.0, older than the package needs
# (1.1), so it runs in a throwaway virtual environment that sees the main install through a .pth file
# after its own packages. First, with d3rlpy's gymnasium 1.0.0 in place, `import colregs_gym` must
# fail with the import check's message (the version needed and the fix); then the fix itself (the
# venv's gymnasium removed, so the main install's newer one is seen) and the BC smoke test.
# Called by scripts/test.sh after the package's main install; about a minute.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/python.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$PY" -m venv "$work/venv"
see_main_install "$work/venv"
"$work/venv/bin/python" -m pip install --quiet "d3rlpy>=2.8"
if msg=$(cd "$work" && "$work/venv/bin/python" -c 'import colregs_gym' 2>&1); then
  echo "d3rlpy smoke test: import colregs_gym succeeded under d3rlpy's gymnasium pin; the check should refuse it" >&2
  exit 1
fi
echo "$msg" | grep -q "colregs-gym needs gymnasium >= 1.1, but gymnasium 1.0.0 is installed" || { echo "$msg" >&2; exit 1; }
echo "d3rlpy smoke test: the import check names the old gymnasium and the fix"
"$work/venv/bin/python" -m pip uninstall --quiet -y gymnasium
"$work/venv/bin/python" -c 'import gymnasium, d3rlpy; print(f"d3rlpy smoke test: d3rlpy {d3rlpy.__version__}, gymnasium {gymnasium.__version__}")'
"$work/venv/bin/python" -m pytest tests/python/test_d3rlpy.py -q -p no:cacheprovider
