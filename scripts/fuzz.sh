#!/usr/bin/env bash
# Fuzzes the FMI export layer with cargo-fuzz (libFuzzer), in-process through
# the fuzzing driver of crates/fmi2-testkit.
#
#   scripts/fuzz.sh [seconds-per-target] [target ...]    (default: 60 s, every target)
#
# Targets are the files of fuzz/fuzz_targets/: fmi_calls (bytes as a sequence
# of FMI 2.0 calls on one instance; the first byte picks the model), fmi3_calls
# (the same for the FMI 3.0 functions) and deserialize (bytes fed to
# fmi2DeSerializeFMUstate). Each runs for the given time,
# starting from the committed seeds (fuzz/seeds/<target>/) plus what earlier
# runs found (fuzz/corpus/<target>/, not committed); crashes land in
# fuzz/artifacts/<target>/.
#
# A target fails (exit 1) when libFuzzer finds a crash, leak, timeout or
# out-of-memory, when it did not execute its whole seed corpus, or when the
# coverage after loading the seeds is below the target's floor (a harness that
# no longer reaches the code). scripts/test.sh runs `scripts/fuzz.sh 20` as a
# smoke test; longer runs: scripts/fuzz.sh 3600, or
# FUZZ_RUNS=100000000 scripts/fuzz.sh 86400 fmi_calls.
#
# Environment:
#   FUZZ_SANITIZER=none|address   default none: about 6x the executions of
#                                 address (ASan), which finds memory errors
#                                 that safe Rust cannot have
#   FUZZ_RUNS=N                   also stop a target after N executions
#   FUZZ_ARGS="..."               more libFuzzer flags (e.g. -jobs=2 -workers=2)
#   FUZZ_MIN_COV=N                coverage floor for every target (default: the table below)
set -euo pipefail
cd "$(dirname "$0")/.."

secs=${1:-60}
[ $# -gt 0 ] && shift
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in fuzz/fuzz_targets/*.rs; do targets+=("$(basename "$f" .rs)"); done
fi
sanitizer=${FUZZ_SANITIZER:-none}

# Coverage (libFuzzer's "cov", edges reached) once the seeds are loaded, with
# no sanitizer, on a fresh clone (seeds only): measured 1730 (fmi_calls) and
# 1321 (deserialize), 3732 (fmi3_calls); a harness that stops reaching the
# models falls far below.
declare -A floor=([fmi_calls]=1200 [deserialize]=900 [fmi3_calls]=2600)

# cargo-fuzz passes -Z flags (sanitizer coverage); RUSTC_BOOTSTRAP lets the
# stable toolchain of this project accept them, so no nightly is needed.
export RUSTC_BOOTSTRAP=1
command -v cargo-fuzz >/dev/null 2>&1 || cargo install cargo-fuzz --locked
for t in "${targets[@]}"; do
  [ -f "fuzz/fuzz_targets/$t.rs" ] || { echo "no fuzz target '$t' (fuzz/fuzz_targets/)"; exit 2; }
  if [ ! -d "fuzz/seeds/$t" ]; then
    # The seed writer is a plain example of the test kit: never instrumented.
    cargo run --release --locked -p fmi2-testkit --example make_seeds
  fi
done
for t in "${targets[@]}"; do
  cargo fuzz build -O -s "$sanitizer" --fuzz-dir fuzz "$t" >/dev/null
done

status=0
for t in "${targets[@]}"; do
  mkdir -p "fuzz/corpus/$t" "fuzz/artifacts/$t"
  log="fuzz/artifacts/$t.log"
  echo "== $t: ${secs} s, sanitizer $sanitizer (log: $log)"
  ok=1
  # shellcheck disable=SC2086
  if ! cargo fuzz run -O -s "$sanitizer" --fuzz-dir fuzz "$t" "fuzz/corpus/$t" "fuzz/seeds/$t" -- \
      -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      ${FUZZ_RUNS:+-runs=$FUZZ_RUNS} ${FUZZ_ARGS:-} >"$log" 2>&1; then
    ok=0
    echo "!! $t found a problem:"
    grep -E "panicked|ERROR|SUMMARY|Test unit written" "$log" | head -20 || tail -30 "$log"
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  time=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | tail -1)
  inited=$(sed -n 's/^#\([0-9]*\)[[:space:]]*INITED cov: \([0-9]*\).*/\1 \2/p' "$log" | tail -1)
  seeds=$(find "fuzz/seeds/$t" -type f | wc -l)
  min=${FUZZ_MIN_COV:-${floor[$t]:-100}}
  if [ $ok -eq 1 ]; then
    if [ -z "$inited" ]; then
      ok=0; echo "!! $t never finished loading its corpus (no INITED line)"
    else
      read -r loaded cov <<<"$inited"
      if [ "$loaded" -lt "$seeds" ]; then
        ok=0; echo "!! $t executed $loaded inputs while loading, fewer than its $seeds seeds"
      fi
      if [ "$cov" -lt "$min" ]; then
        ok=0; echo "!! $t reaches only $cov coverage points after loading its corpus (floor $min): the harness no longer reaches the code"
      fi
    fi
  fi
  [ $ok -eq 1 ] || status=1
  echo "$t: ${runs:-?} executions in ${time:-?} s (${rate:-?} exec/s), coverage after loading the corpus ${inited#* } (floor $min), corpus $(find "fuzz/corpus/$t" -type f | wc -l) inputs"
done
exit $status
