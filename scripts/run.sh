#!/usr/bin/env bash
# The main job: install the package, then benchmark pure path following, VO and SBG (thesis and
# improved presets) on the built-in suites (thesis situations, the 22 Imazu cases, 100 random
# encounters). Tables print here; CSV, JSON, Markdown tables and plots go to benchmark-results/.
# Installs into the Python that scripts/python.sh picks (see test.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/python.sh
"$PY" -m pip install --quiet ".[plot]"
"$PY" -m colregs_gym benchmark --out benchmark-results "$@"
