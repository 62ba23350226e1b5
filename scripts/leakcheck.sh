#!/usr/bin/env bash
# Runs examples/lifecycle.rs (whole FMU lifecycles through the FMI 2.0 and 3.0 C APIs, for every
# FMU) under valgrind memcheck and fails on any definitely lost byte or memory
# error. scripts/test.sh runs 300 cycles; the default takes a few minutes.
#
#   scripts/leakcheck.sh [cycles]     (default 10000)
set -euo pipefail
cd "$(dirname "$0")/.."
cycles=${1:-10000}
command -v valgrind >/dev/null 2>&1 || scripts/setup.sh
cargo build --release --example lifecycle
log=target/leakcheck.log
echo "valgrind: $cycles lifecycles of every FMU (log: $log)"
start=$(date +%s)
status=0
valgrind --tool=memcheck --leak-check=full --errors-for-leak-kinds=definite --error-exitcode=1 \
  target/release/examples/lifecycle "$cycles" >"$log" 2>&1 || status=$?
echo "took $(( $(date +%s) - start )) s"
grep -E "lifecycles of|definitely lost|indirectly lost|possibly lost|still reachable|ERROR SUMMARY|in use at exit|total heap usage" "$log" | sed 's/^==[0-9]*== */  /'
if [ "$status" -ne 0 ]; then
  echo "leak check FAILED (exit $status); see $log"
  exit 1
fi
echo "leak check passed: no definitely lost bytes, no memory errors"
