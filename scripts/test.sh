#!/usr/bin/env bash
# The one test command (README, CI): installs what the tests need on a fresh
# machine, builds the FMUs (release, once) and runs every test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo build --release --locked --all-targets
cargo test --release --locked
.venv/bin/python -m pytest -q tests/crosstool
