#!/usr/bin/env bash
# Fuzzes the FMI export layer with cargo-fuzz (libFuzzer), in-process through
# fmi2's `fuzzing` feature. Not part of scripts/test.sh (too slow for CI).
#
#   scripts/fuzz.sh [seconds-per-target] [target ...]    (default: 60 s, all targets)
#
# Targets (fuzz/fuzz_targets/): fmi_calls (bytes as a sequence of FMI calls on
# one instance; the first byte picks the model) and deserialize (bytes fed to
# fmi2DeSerializeFMUstate). Each runs for the given time, starting from the
# committed seeds (fuzz/seeds/<target>/) plus what earlier runs found
# (fuzz/corpus/<target>/, not committed); crashes land in fuzz/artifacts/<target>/.
#
# Environment:
#   FUZZ_SANITIZER=none|address   default none: about 6x the executions of
#                                 address (ASan), which finds memory errors
#                                 that safe Rust cannot have
#   FUZZ_RUNS=N                   also stop a target after N executions
#   FUZZ_ARGS="..."               more libFuzzer flags (e.g. -jobs=2 -workers=2)
# Longer runs: scripts/fuzz.sh 3600, or FUZZ_RUNS=100000000 scripts/fuzz.sh 86400.
set -euo pipefail
cd "$(dirname "$0")/.."

secs=${1:-60}
[ $# -gt 0 ] && shift
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fmi_calls deserialize)
sanitizer=${FUZZ_SANITIZER:-none}

# cargo-fuzz passes -Z flags (sanitizer coverage); RUSTC_BOOTSTRAP lets the
# stable toolchain of this project accept them, so no nightly is needed.
export RUSTC_BOOTSTRAP=1
command -v cargo-fuzz >/dev/null 2>&1 || cargo install cargo-fuzz --locked
if [ ! -d fuzz/seeds/deserialize ] || [ ! -d fuzz/seeds/fmi_calls ]; then
  (cd fuzz && cargo run --release --bin make_seeds)
fi
cargo fuzz build -O -s "$sanitizer" --fuzz-dir fuzz "${targets[@]:0:1}" >/dev/null
[ ${#targets[@]} -gt 1 ] && cargo fuzz build -O -s "$sanitizer" --fuzz-dir fuzz >/dev/null

status=0
for t in "${targets[@]}"; do
  mkdir -p "fuzz/corpus/$t" "fuzz/artifacts/$t"
  log="fuzz/artifacts/$t.log"
  echo "== $t: ${secs} s, sanitizer $sanitizer (log: $log)"
  # shellcheck disable=SC2086
  if ! cargo fuzz run -O -s "$sanitizer" --fuzz-dir fuzz "$t" "fuzz/corpus/$t" "fuzz/seeds/$t" -- \
      -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      ${FUZZ_RUNS:+-runs=$FUZZ_RUNS} ${FUZZ_ARGS:-} >"$log" 2>&1; then
    status=1
    echo "!! $t found a problem:"
    grep -E "panicked|ERROR|SUMMARY|Test unit written" "$log" | head -20 || tail -30 "$log"
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  time=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | tail -1)
  echo "$t: ${runs:-?} executions in ${time:-?} s (${rate:-?} exec/s), corpus $(ls "fuzz/corpus/$t" | wc -l) inputs"
done
exit $status
