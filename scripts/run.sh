#!/usr/bin/env bash
# The main job: install the package, then simulate the thesis's combined encounter with pure path
# following and print the result.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m pip install --quiet .
colregs-gym simulate thesis:combined --policy los
