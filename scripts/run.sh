#!/usr/bin/env bash
# The main job: install the package, then benchmark pure path following, VO and SBG (thesis and
# improved presets) on the built-in suites (thesis situations, the 22 Imazu cases, 100 random
# encounters). Tables print here; CSV, JSON, Markdown tables and plots go to benchmark-results/.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m pip install --quiet ".[plot]"
colregs-gym benchmark --out benchmark-results "$@"
