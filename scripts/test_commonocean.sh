#!/usr/bin/env bash
# CommonOcean's own reader and writer against colregs-gym's converter (tests/python/test_commonocean_io.py).
# commonocean-io pins numpy 1.24 (and matplotlib 3.6), older than the package supports, so it lives in a
# throwaway virtual environment of its own that does NOT see the main install; the test runs in the main
# install and calls that venv's Python (scripts/commonocean_io_check.py) to read the XML written here and
# to write XML for the converter to read. Called by scripts/test.sh after the main install; a minute or two.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/python.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$PY" -m venv "$work/venv"
"$work/venv/bin/python" -m pip install --quiet "commonocean-io==2025.1"
"$work/venv/bin/python" -c 'import numpy, commonocean; print(f"commonocean-io check: numpy {numpy.__version__}")'
COMMONOCEAN_PYTHON="$work/venv/bin/python" "$PY" -m pytest tests/python/test_commonocean_io.py -q -p no:cacheprovider
