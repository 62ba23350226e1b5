#!/usr/bin/env bash
# The one test command (README, CI): installs what the tests need on a fresh
# machine, builds the FMUs (release, once) and runs every test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo build --release --locked --all-targets
# Includes tests/windows.rs (win64 DLLs under Wine, helmsman.exe) and
# tests/reproducible.rs (a second clean build of the FMU crates, compared byte for byte).
cargo test --release --locked
# A CI-sized leak check (300 lifecycles of every FMU, through FMI 2.0 and 3.0, under valgrind).
scripts/leakcheck.sh 300
# Fuzz smoke test: every target of fuzz/ for 20 s from the committed seeds; fails on a
# crash or on a harness that no longer reaches the code (installs cargo-fuzz if missing).
scripts/fuzz.sh 20
# rust-fmi's `fmi` crate as an independent importer (needs libclang-dev, see setup.sh).
cargo test --release --locked -p crosscheck-rust-fmi
# FMI Cross-Check artefacts in target/cross-check/, checked by tests/crosstool/test_cross_check.py.
cargo run --release --locked --example cross_check
.venv/bin/python -m pytest -q tests/crosstool
