#!/usr/bin/env bash
# Every test and quality gate: formatting and lints (cargo fmt, clippy, ruff, mypy), the Rust crates
# (cargo test), a smoke test with the oldest supported numpy and gymnasium (scripts/test_oldest.sh),
# the Python package (pytest, warnings are errors), and the fuzz targets for 15 s each
# (scripts/fuzz.sh: with the nightly toolchain and cargo-fuzz; it says so and skips without them).
# Installs what it needs (the package with its test extras; this builds the extension) into the Python
# that scripts/python.sh picks: an active virtual environment, else ./.venv for a system-managed
# Python, else python3.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/python.sh
"$PY" -m pip install --quiet ".[test]"

# Headless Chromium and its driver, from Debian's packages, for the HTML report's browser test (tests/python/test_html_report.py; it skips without them).
if ! command -v chromedriver >/dev/null && command -v apt-get >/dev/null && [ "$(id -u)" = 0 ]; then apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver >/dev/null; fi

cargo fmt --all --check
cargo clippy --workspace --all-targets -- -D warnings
"$PY" -m ruff check .
"$PY" -m mypy
cargo test --workspace --exclude colregs-gym-py
bash scripts/test_oldest.sh
bash scripts/test_rllib.sh  # RLlib smoke tests in a venv of their own (ray[rllib] pins gymnasium)
bash scripts/test_d3rlpy.sh  # d3rlpy BC on a Minari dataset, in a venv of its own (d3rlpy pins gymnasium 1.0.0)
bash scripts/test_commonocean.sh  # CommonOcean's own reader and writer, in a venv of its own (commonocean-io pins numpy 1.24)
"$PY" -m pytest tests/python -q
bash scripts/fuzz.sh "${FUZZ_SECONDS:-15}"
