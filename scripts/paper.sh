#!/usr/bin/env bash
# The main job: builds the FMUs and runs the paper scenario (Luo & Cong 2016,
# SPEC §4) for the three control laws through them, printing the metrics.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo build --release --locked
.venv/bin/python examples/paper_scenario_fmpy.py "$@"
