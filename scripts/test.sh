#!/usr/bin/env bash
# Every test and quality gate: formatting and lints (cargo fmt, clippy, ruff, mypy), the Rust crates
# (cargo test) and the Python package (pytest, warnings are errors).
# Installs what it needs: the package with its test extras (this builds the extension).
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m pip install --quiet ".[test]"
cargo fmt --all --check
cargo clippy --workspace --all-targets -- -D warnings
python3 -m ruff check .
python3 -m mypy
cargo test --workspace --exclude colregs-gym-py
python3 -m pytest tests/python -q
