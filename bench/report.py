#!/usr/bin/env python3
"""Writes BENCHMARKS.md from the JSON files of one scripts/bench.sh run.

    python bench/report.py --dir target/bench [--notes-file F] > BENCHMARKS.md

Reads <dir>/helmsman.json (`helmsman bench --json`), <dir>/python_reference.json
(bench/python_reference.py) and <dir>/fmpy_peers.json (bench/fmpy_peers.py),
plus <dir>/machine.json (written by scripts/bench.sh: versions, load, other
builds seen). Only formats: every number comes from those files.
"""

import argparse
import json
import os
import platform
import sys


def load(d, name):
    with open(os.path.join(d, name)) as f:
        return json.load(f)


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def mem_total():
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemTotal:"):
                    kib = int(line.split()[1])
                    return f"{kib / 1024 / 1024:.1f} GiB"
    except OSError:
        pass
    return "unknown"


def us(s):
    return f"{s * 1e6:.3f} µs"


def ms(s):
    return f"{s * 1e3:.2f} ms"


def sec(s):
    return f"{s:.3f} s"


def ratio(x):
    return f"{x:.2f}×" if x < 100 else f"{x:.0f}×"


def status(ok):
    return "**met**" if ok else "**not met**"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dir", default="target/bench")
    args = ap.parse_args()
    h = load(args.dir, "helmsman.json")
    py = load(args.dir, "python_reference.json")
    fp = load(args.dir, "fmpy_peers.json")
    mach = load(args.dir, "machine.json")

    threads = h["threads"]
    pso_ratio = py["pso_20x20_s"] / h["tune_20x20_s"]
    master_ratio = fp["fmpy_master_closed_loop_s"] / h["fmi_closed_loop_s"]
    py_loop_ratio = py["closed_loop_s"] / h["inprocess_closed_loop_s"]
    py_loop_fmi_ratio = py["closed_loop_s"] / h["fmi_closed_loop_s"]
    step_ratio = fp["pythonfmu_over_rust_do_step"]
    full_step_ratio = fp["pythonfmu_over_rust_step"]
    py_pso_label = (f"{sec(py['pso_20x20_s'])} (**extrapolated** from {py['pso_evaluations_timed']} timed "
                    f"evaluations, {sec(py['pso_measured_s'])})" if py["pso_extrapolated"]
                    else f"{sec(py['pso_20x20_s'])} (all {py['pso_evaluations_timed']} evaluations timed)")

    out = []
    w = out.append
    w("# Benchmarks\n")
    w("Performance of helmsman against its peers (issue 7), all measured in one run of "
      "`scripts/bench.sh` on the machine below; regenerate with the same command. "
      "Benchmarks are not part of the test command and nothing asserts a timing.\n")
    w("## Machine and versions\n")
    w("| | |\n|---|---|")
    w(f"| CPU | {cpu_model()} |")
    w(f"| cores (`nproc`) | {mach['nproc']} |")
    w(f"| memory | {mem_total()} |")
    w(f"| OS | {platform.system()} {platform.release()} |")
    w(f"| rustc | {mach['rustc']} |")
    w(f"| Python | {py['python']} |")
    w(f"| fmpy | {fp['fmpy']} |")
    w(f"| pythonfmu | {fp['pythonfmu']} |")
    w(f"| date | {mach['date']} |")
    w("")
    w("## Commands\n")
    w("```")
    for c in mach["commands"]:
        w(c)
    w("```\n")
    w("Criterion versions of the Rust figures (not run by the script): "
      "`cargo bench --bench closed_loop`.\n")

    w("## Results\n")
    w("The paper scenario (SPEC §4) is 0–150 s at 0.01 s: 15 001 samples, 15 000 steps. "
      "Times are medians of repeated runs unless said otherwise; a ratio is the slower over the faster.\n")
    w("| measurement | ours (Rust) | peer | ratio | target (issue 7) | status |")
    w("|---|---|---|---|---|---|")
    w(f"| paper scenario, in-process (`models` crate, no FMI) | {ms(h['inprocess_closed_loop_s'])} | | | | |")
    w(f"| paper scenario through the 3 FMUs, Rust master, vs in-process | {ms(h['fmi_closed_loop_s'])} | "
      f"in-process {ms(h['inprocess_closed_loop_s'])} | {ratio(h['fmi_over_inprocess'])} | ≤ 1.25× | "
      f"{status(h['fmi_over_inprocess'] <= 1.25)} |")
    w(f"| fmi2DoStep NomotoShip (Rust importer) | {us(h['do_step_ship_s'])} | | | | |")
    w(f"| fmi2DoStep CourseController | {us(h['do_step_controller_s'])} | | | | |")
    w(f"| fmi2DoStep HeadingReference | {us(h['do_step_reference_s'])} | | | | |")
    w(f"| fmi2SetReal, 6 controller inputs in one call | {us(h['set_real_6_s'])} | | | | |")
    w(f"| fmi2GetReal, rudder_command | {us(h['get_real_1_s'])} | | | | |")
    w(f"| fmi2GetFMUstate + fmi2SetFMUstate | {us(h['get_set_state_s'])} | | | | |")
    w(f"| fmi2SerializeFMUstate + fmi2DeSerializeFMUstate | {us(h['serialize_state_s'])} | | | | |")
    w(f"| PSO 20×20 wall time (`helmsman tune`, 421 co-simulations through the FMUs, {threads} threads) | "
      f"{sec(h['tune_20x20_s'])} | | | ≤ 1 s | {status(h['tune_20x20_s'] <= 1.0)} |")
    w(f"| PSO 20×20: ours vs the pure-Python reference PSO (420 runs, 1 thread) | {sec(h['tune_20x20_s'])} | "
      f"{py_pso_label} | {ratio(pso_ratio)} | ≥ 100× | {status(pso_ratio >= 100)} |")
    w(f"| one paper-scenario run: Rust in-process vs pure Python | {ms(h['inprocess_closed_loop_s'])} | "
      f"{ms(py['closed_loop_s'])} | {ratio(py_loop_ratio)} | | |")
    w(f"| one paper-scenario run: Rust through the FMUs vs pure Python | {ms(h['fmi_closed_loop_s'])} | "
      f"{ms(py['closed_loop_s'])} | {ratio(py_loop_fmi_ratio)} | | |")
    w(f"| NomotoShip fmi2DoStep through fmpy FMU2Slave: our FMU vs pythonfmu | {us(fp['rust_fmu_do_step_s'])} | "
      f"{us(fp['pythonfmu_do_step_s'])} | {ratio(step_ratio)} | ≥ 3× | {status(step_ratio >= 3)} |")
    w(f"| NomotoShip master step through fmpy (SetReal + DoStep + GetReal ×3): ours vs pythonfmu | "
      f"{us(fp['rust_fmu_step_s'])} | {us(fp['pythonfmu_step_s'])} | {ratio(full_step_ratio)} | (≥ 3×) | "
      f"{status(full_step_ratio >= 3)} |")
    w(f"| paper scenario through our 3 FMUs: Rust master vs fmpy FMU2Slave master | {ms(h['fmi_closed_loop_s'])} | "
      f"{ms(fp['fmpy_master_closed_loop_s'])} | {ratio(master_ratio)} | | |")
    w("")

    w("## Checks made in the same run\n")
    rm = py["yaw_rate_rmse"]
    w(f"- The pure-Python reference reproduces the project's yaw-rate RMSE (SPEC §4, within 0.1 %): "
      f"law 1 {rm['1']:.9f}, law 2 {rm['2']:.9f}, law 3 {rm['3']:.9f} rad/s "
      f"(expected 0.003189 / 0.003215 / 0.003652) — "
      f"{'passed' if py['rmse_check_passed'] else 'FAILED'}.")
    w(f"- Its PSO found a best yaw-rate RMSE of {py['pso_best_fitness']:.9f} rad/s at "
      f"σ = {py['pso_best_position']['sigma']:.4f}, ε1 = {py['pso_best_position']['eps1']:.4f}, "
      f"ε2 = {py['pso_best_position']['eps2']:.4f} (the landscape is almost flat, README).")
    w(f"- pythonfmu and our NomotoShip, given the same {fp['steps']} rudder commands through fmpy, "
      f"differ by at most {fp['ship_trajectory_max_abs_diff']:.3e} in heading, yaw rate and rudder angle.")
    w(f"- The fmpy master's law-1 yaw-rate RMSE is {fp['fmpy_master_yaw_rate_rmse']:.9f} rad/s.")
    w("")

    w("## Notes\n")
    w(f"- **PSO ratio.** Ours runs the 20 particles of a round in parallel on {threads} threads "
      f"(all cores), the Python reference in one process on one thread, as a control engineer's script "
      f"would. Per thread the ratio is about {ratio(pso_ratio / threads)}. Ours makes one co-simulation "
      f"more (421: the incumbent's start value is evaluated first), and each of its co-simulations goes "
      f"through the FMI C ABI of the three FMUs, whereas the Python reference is a single in-process loop.")
    need = py["pso_20x20_s"] / 100.0
    w(f"- **What ≥ 100× would take.** Plain CPython runs this scalar loop at "
      f"{us(py['closed_loop_s'] / 15000)} per step; the Rust loop takes {us(h['inprocess_closed_loop_s'] / 15000)} "
      f"in-process and {us(h['fmi_closed_loop_s'] / 15000)} through the FMUs. A 100× faster PSO would have to finish "
      f"in {sec(need)}, i.e. {ms(need * threads / 421)} per co-simulation on {threads} threads "
      f"({us(need * threads / 421 / 15000)} per step), against {ms(h['fmi_closed_loop_s'])} measured.")
    w("- **pythonfmu per step.** The target row is fmi2DoStep, the FMU's own step as fmpy calls it "
      "(a ctypes call into the FMU). The master-step row adds one fmpy `setReal` and one `getReal` of "
      "three values; those are fmpy's ctypes marshalling, the same for both FMUs, and dominate our "
      "figure, so the ratio there is bounded by fmpy, not by the FMU.")
    w("- **fmpy master.** Instantiation and initialization are outside fmpy's timed part; the Rust "
      "figure includes its fmi2Reset and re-initialization, so the comparison favours fmpy slightly.")
    w(f"- **Load.** 1/5/15-minute load average before the run: {mach['load_before']}; after: "
      f"{mach['load_after']}. Before each measurement step, the 1-minute load and the other processes "
      f"using more than 20 % of a core:")
    for s in mach["steps"]:
        w(f"  - before {s['before']}: load {s['load1']:.2f}, {', '.join(s['busy']) or 'none'}")
    if any(s["busy"] for s in mach["steps"]):
        w("  Other developers' work (builds, tests, fuzzers) was running on this 2-core machine during "
          "the measurements, so the figures are pessimistic: noisier and slower than on a quiet machine, "
          "the 2-thread PSO most of all.")
    print("\n".join(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
