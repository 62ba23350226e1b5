#!/usr/bin/env bash
# Performance comparison of issues 7 and 17, in ONE run: builds in release,
# runs `helmsman bench --json` (Rust in-process vs FMI closed loop, per-call
# costs, PSO 20×20) and the Python peers (pure-Python reference + its PSO,
# pythonfmu NomotoShip vs ours through fmpy, fmpy master vs Rust master, fmpy
# inside a Python PSO), and writes BENCHMARKS.md, keeping its hand-written
# sections. Not part of the test command; it asserts no timing.
#
#   scripts/bench.sh
#
# HELMSMAN_BENCH_PY_EVALUATIONS=N times only N of the pure-Python PSO's 420
# evaluations and extrapolates (labelled so in BENCHMARKS.md);
# HELMSMAN_BENCH_FMPY_PSO_EVALUATIONS=N (default 40, ~0.23 s each) does the
# same for fmpy inside a Python PSO (420 = all of them, ~100 s).
set -euo pipefail
cd "$(dirname "$0")/.."
out=target/bench
mkdir -p "$out"

scripts/setup.sh

# Before each step: the 1-minute load and the processes of anyone else that
# use CPU (none of ours runs while this is called): other builds, tests, fuzzers.
busy() { ps -eo pcpu=,comm= --sort=-pcpu | awk '$1 > 20 && $2 != "ps" {print $2}' | sort -u | paste -sd, -; }
seen=()
note_others() { seen+=("$1|$(cut -d' ' -f1 /proc/loadavg)|$(busy)"); }

load_before=$(cut -d' ' -f1-3 /proc/loadavg)
cargo build --release --locked --bins --example profile_paper

py_args=()
if [ -n "${HELMSMAN_BENCH_PY_EVALUATIONS:-}" ]; then
  py_args=(--evaluations "$HELMSMAN_BENCH_PY_EVALUATIONS")
fi
fmpy_pso_evaluations=${HELMSMAN_BENCH_FMPY_PSO_EVALUATIONS:-40}
commands=(
  "cargo build --release --locked --bins --example profile_paper"
  ".venv/bin/pythonfmu build -f bench/pythonfmu_ship/NomotoShip.py -d $out/pythonfmu"
  "target/release/helmsman bench --json > $out/helmsman.json"
  ".venv/bin/python bench/python_reference.py --json $out/python_reference.json ${py_args[*]}"
  ".venv/bin/python bench/fmpy_peers.py --json $out/fmpy_peers.json"
  "target/release/helmsman tune --seed 7 --out $out/tune.json   # untimed, for the agreement check"
  ".venv/bin/python bench/fmpy_pso.py --json $out/fmpy_pso.json --rust-tune $out/tune.json --pso-evaluations $fmpy_pso_evaluations"
  ".venv/bin/python bench/profile.py > $out/profile.md"
  ".venv/bin/python bench/report.py --dir $out --keep BENCHMARKS.md > $out/BENCHMARKS.md && mv $out/BENCHMARKS.md ."
)

.venv/bin/pythonfmu build -f bench/pythonfmu_ship/NomotoShip.py -d "$out/pythonfmu" > /dev/null

note_others "helmsman bench"
echo "== helmsman bench" >&2
target/release/helmsman bench --json > "$out/helmsman.json"
note_others "python_reference"
echo "== bench/python_reference.py" >&2
.venv/bin/python bench/python_reference.py --json "$out/python_reference.json" "${py_args[@]}" > /dev/null
note_others "fmpy_peers"
echo "== bench/fmpy_peers.py" >&2
.venv/bin/python bench/fmpy_peers.py --json "$out/fmpy_peers.json" > /dev/null
target/release/helmsman tune --seed 7 --out "$out/tune.json" > /dev/null
note_others "fmpy_pso"
echo "== bench/fmpy_pso.py ($fmpy_pso_evaluations of 420 evaluations)" >&2
.venv/bin/python bench/fmpy_pso.py --json "$out/fmpy_pso.json" --rust-tune "$out/tune.json" \
  --pso-evaluations "$fmpy_pso_evaluations" > /dev/null
note_others "profile"
echo "== bench/profile.py (callgrind)" >&2
.venv/bin/python bench/profile.py > "$out/profile.md"
note_others "end"
load_after=$(cut -d' ' -f1-3 /proc/loadavg)

RUSTC="$(rustc --version)" NPROC="$(nproc)" LOAD_BEFORE="$load_before" LOAD_AFTER="$load_after" \
SEEN="$(IFS=';'; echo "${seen[*]}")" \
  .venv/bin/python - "$out/machine.json" "${commands[@]}" <<'EOF'
import datetime, json, os, sys
seen = [s.split("|") for s in os.environ["SEEN"].split(";") if s.strip()]
with open(sys.argv[1], "w") as f:
    json.dump({
        "rustc": os.environ["RUSTC"],
        "nproc": int(os.environ["NPROC"]),
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "load_before": os.environ["LOAD_BEFORE"],
        "load_after": os.environ["LOAD_AFTER"],
        "steps": [{"before": step, "load1": float(load), "busy": [b for b in busy.split(",") if b]}
                  for step, load, busy in seen],
        "commands": ["scripts/bench.sh   # runs:"] + ["  " + c for c in sys.argv[2:]],
    }, f, indent=2)
EOF
# Written aside first: the shell would empty BENCHMARKS.md before --keep reads it.
.venv/bin/python bench/report.py --dir "$out" --keep BENCHMARKS.md > "$out/BENCHMARKS.md"
mv "$out/BENCHMARKS.md" BENCHMARKS.md
echo "wrote BENCHMARKS.md" >&2
