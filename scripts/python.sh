# Sourced by run.sh and test.sh: sets PY, the Python the project installs into and runs with.
# * inside an activated virtual environment (or conda env): its python;
# * a Python whose packages are managed by the system (PEP 668, e.g. Debian's or Ubuntu's
#   /usr/bin/python3, which refuses `pip install`): a project virtual environment `.venv`, created on
#   first use (COLREGS_GYM_VENV=1 asks for it with any Python);
# * otherwise (pyenv, a python.org or Homebrew build, CI): python3 itself.
PY=python3
if [ -n "${VIRTUAL_ENV:-}" ] || [ -n "${CONDA_PREFIX:-}" ]; then
  PY=python
elif [ "${COLREGS_GYM_VENV:-0}" = 1 ] || python3 - <<'PYEOF'
import os, sys, sysconfig
sys.exit(0 if os.path.exists(os.path.join(sysconfig.get_path("stdlib"), "EXTERNALLY-MANAGED")) else 1)
PYEOF
then
  if [ ! -x .venv/bin/python ]; then
    echo "colregs-gym: this Python's packages are managed by the system; installing into ./.venv" >&2
    python3 -m venv .venv
  fi
  PY=.venv/bin/python
fi
export PY
