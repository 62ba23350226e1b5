#!/usr/bin/env bash
# The floor of the FMI boundary (BENCHMARKS.md, "The floor of the boundary"):
# builds the FMUs once more from a copy of HEAD with bench/checkless.patch
# applied — every check of the export layer removed: the instance tag, the
# state machine, the pointers, the value references, ranges and finiteness,
# the step's time arguments, the call trace — and times the paper scenario
# in-process, through the shipped FMUs and through the check-free ones, each
# with the master and with a bare loop (examples/boundary_floor.rs), all in
# one interleaved run. The check-free FMUs are a measurement, never shipped:
# they accept anything. Not part of the test command; it asserts no timing.
#
#   bench/floor.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-6}
# The copy lives outside the repository (git apply in a subfolder of one
# would skip the paths outside it); its build keeps to target/floor.
tree=$(mktemp -d)
trap 'rm -rf "$tree"' EXIT
git archive HEAD | tar -x -C "$tree"
(cd "$tree" && git apply --whitespace=nowarn -) < bench/checkless.patch || {
    echo "floor.sh: bench/checkless.patch no longer applies to the export layer; update it" >&2
    exit 1
}
grep -q "let stepping = true;" "$tree/crates/fmi2/src/export/instance.rs" || {
    echo "floor.sh: the patch did not take" >&2
    exit 1
}
target=$PWD/target/floor # absolute: the build runs in the copy
# Linux binaries only: the floor is measured here, not under Wine.
(cd "$tree" && HELMSMAN_SKIP_WIN64=1 CARGO_TARGET_DIR="$target" cargo build --release --locked --lib)
cargo build --release --locked --example boundary_floor
target/release/examples/boundary_floor "$seconds" target/floor/fmu
