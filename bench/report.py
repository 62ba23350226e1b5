#!/usr/bin/env python3
"""Writes BENCHMARKS.md from the JSON files of one scripts/bench.sh run.

    python bench/report.py --dir target/bench [--keep OLD_BENCHMARKS.md] > BENCHMARKS.md

Reads <dir>/helmsman.json (`helmsman bench --json`), <dir>/python_reference.json
(bench/python_reference.py), <dir>/fmpy_peers.json (bench/fmpy_peers.py),
<dir>/fmpy_pso.json (bench/fmpy_pso.py; its rows are left out when the file is
absent) and <dir>/machine.json (written by scripts/bench.sh: versions, load,
other builds seen). Only formats: every number comes from those files.

`helmsman bench --json` may carry, besides its keys: `spread` (per timed key
{min, median, max, runs}; the key's own value is then the minimum), `busy`
(warnings that the spread says the machine was busy), `fmi3_closed_loop_s` /
`fmi3_over_fmi2`, `isolated_closed_loop_s` / `isolated_over_inprocess`; each
is shown when present, and any other number it reports is listed as is.

`--keep` carries over the hand-written `## ` sections of an earlier
BENCHMARKS.md (those this script does not generate, e.g. before/after studies),
appended after the generated ones in their order.
"""

import argparse
import json
import os
import platform
import sys


def load(d, name, optional=False):
    path = os.path.join(d, name)
    if optional and not os.path.exists(path):
        return None
    with open(path) as f:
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


# Headings this script writes; any other `## ` section of a kept file is hand-written.
GENERATED = ("# Benchmarks", "## Machine and versions", "## Commands", "## Results",
             "## Profile: instructions of one paper-scenario run (callgrind)",
             "## Checks made in the same run", "## Notes")

# Keys of `helmsman bench --json` with a row of their own (the rest go to "other figures").
KNOWN = {"inprocess_closed_loop_s", "fmi_closed_loop_s", "fmi_over_inprocess", "do_step_ship_s",
         "do_step_controller_s", "do_step_reference_s", "set_real_6_s", "get_real_1_s", "get_set_state_s",
         "serialize_state_s", "tune_20x20_s", "threads", "spread", "busy", "fmi3_closed_loop_s",
         "fmi3_over_fmi2", "isolated_closed_loop_s", "isolated_over_inprocess"}


def kept_sections(path):
    """The `## ` sections of an earlier BENCHMARKS.md that this script does not write."""
    if not path or not os.path.exists(path):
        return []
    sections, current, fenced = [], None, False
    with open(path) as f:
        for line in f.read().splitlines():
            if line.startswith("```"):
                fenced = not fenced
            if not fenced and (line.startswith("## ") or line.startswith("# ")):
                current = None if line.strip() in GENERATED else [line]
                if current is not None:
                    sections.append(current)
            elif current is not None:
                current.append(line)
    return ["\n".join(lines).rstrip() + "\n" for lines in sections]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dir", default="target/bench")
    ap.add_argument("--keep", help="an earlier BENCHMARKS.md whose hand-written sections to carry over")
    args = ap.parse_args()
    h = load(args.dir, "helmsman.json")
    py = load(args.dir, "python_reference.json")
    fp = load(args.dir, "fmpy_peers.json")
    fpso = load(args.dir, "fmpy_pso.json", optional=True)
    mach = load(args.dir, "machine.json")
    keep = kept_sections(args.keep)

    spread = h.get("spread") or {}
    busy = h.get("busy")
    if isinstance(busy, str):
        busy = [busy]

    def timed(key, fmt):
        """The figure of `key` (the minimum over repeats when a spread is given), with its spread."""
        value = fmt(h[key])
        sp = spread.get(key)
        if not isinstance(sp, dict) or "median" not in sp or "max" not in sp:
            return value
        runs = f", {sp['runs']} runs" if "runs" in sp else ""
        return f"{value} (median {fmt(sp['median'])}, max {fmt(sp['max'])}{runs})"

    threads = h["threads"]
    pso_ratio = py["pso_20x20_s"] / h["tune_20x20_s"]
    master_ratio = fp["fmpy_master_closed_loop_s"] / h["fmi_closed_loop_s"]
    py_loop_ratio = py["closed_loop_s"] / h["inprocess_closed_loop_s"]
    py_loop_fmi_ratio = py["closed_loop_s"] / h["fmi_closed_loop_s"]
    step_ratio = fp["pythonfmu_over_rust_do_step"]
    full_step_ratio = fp["pythonfmu_over_rust_step"]

    def pso_label(p):
        if p["pso_extrapolated"]:
            return (f"{sec(p['pso_20x20_s'])} (**extrapolated** from {p['pso_evaluations_timed']} timed "
                    f"evaluations, {sec(p['pso_measured_s'])})")
        return f"{sec(p['pso_20x20_s'])} (all {p['pso_evaluations_timed']} evaluations timed)"

    out = []
    w = out.append
    w("# Benchmarks\n")
    w("Performance of helmsman against its peers (issues 7 and 17), all measured in one run of "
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
    if spread:
        how = ("Each `helmsman bench` figure is the **minimum** over repeated runs (its median, maximum and "
               "number of runs follow in parentheses); the Python peers' figures are "
               "medians unless said otherwise.")
    else:
        how = "Times are medians of repeated runs unless said otherwise."
    w("The paper scenario (SPEC §4) is 0–150 s at 0.01 s: 15 001 samples, 15 000 steps. "
      f"{how} A ratio is the slower over the faster.\n")
    if busy:
        w("**Warning — `helmsman bench` says the machine was busy during its measurements:**\n")
        for b in busy:
            w(f"- {b}")
        w("")
    elif busy is not None:
        w("`helmsman bench` saw no sign of a busy machine in the spread of its repeats.\n")

    w("| measurement | ours (Rust) | peer | ratio | target (issue) | status |")
    w("|---|---|---|---|---|---|")
    w(f"| paper scenario, in-process (`models` crate, no FMI) | {timed('inprocess_closed_loop_s', ms)} | | | | |")
    w(f"| paper scenario through the 3 FMUs, Rust master, vs in-process | {timed('fmi_closed_loop_s', ms)} | "
      f"in-process {ms(h['inprocess_closed_loop_s'])} | {ratio(h['fmi_over_inprocess'])} | ≤ 1.25× (#17) | "
      f"{status(h['fmi_over_inprocess'] <= 1.25)} |")
    if "fmi3_closed_loop_s" in h:
        r3 = h.get("fmi3_over_fmi2")
        w(f"| paper scenario through the 3 FMI 3.0 FMUs, Rust master, vs FMI 2.0 | {timed('fmi3_closed_loop_s', ms)} | "
          f"FMI 2.0 {ms(h['fmi_closed_loop_s'])} | {ratio(r3) if r3 is not None else ''} | | |")
    if "isolated_closed_loop_s" in h:
        ri = h.get("isolated_over_inprocess")
        w(f"| paper scenario, isolated FMU instances (`isolated_closed_loop_s`) | "
          f"{timed('isolated_closed_loop_s', ms)} | | "
          f"{'`isolated_over_inprocess` ' + ratio(ri) if ri is not None else ''} | | |")
    w(f"| fmi2DoStep NomotoShip (Rust importer) | {timed('do_step_ship_s', us)} | | | | |")
    w(f"| fmi2DoStep CourseController | {timed('do_step_controller_s', us)} | | | | |")
    w(f"| fmi2DoStep HeadingReference | {timed('do_step_reference_s', us)} | | | | |")
    w(f"| fmi2SetReal, 6 controller inputs in one call | {timed('set_real_6_s', us)} | | | | |")
    w(f"| fmi2GetReal, rudder_command | {timed('get_real_1_s', us)} | | | | |")
    w(f"| fmi2GetFMUstate + fmi2SetFMUstate | {timed('get_set_state_s', us)} | | | | |")
    w(f"| fmi2SerializeFMUstate + fmi2DeSerializeFMUstate | {timed('serialize_state_s', us)} | | | | |")
    w(f"| PSO 20×20 wall time (`helmsman tune`, 421 co-simulations through the FMUs, {threads} threads) | "
      f"{timed('tune_20x20_s', sec)} | | | ≤ 0.65 s (#17) | {status(h['tune_20x20_s'] <= 0.65)} |")
    if fpso is not None:
        fpso_ratio = fpso["pso_20x20_s"] / h["tune_20x20_s"]
        w(f"| PSO 20×20: helmsman tune vs fmpy inside a Python PSO (our 3 FMUs, 420 runs, 1 thread) | "
          f"{sec(h['tune_20x20_s'])} | {pso_label(fpso)} | {ratio(fpso_ratio)} | | |")
    w(f"| PSO 20×20: ours vs the pure-Python reference PSO (420 runs, 1 thread) | {sec(h['tune_20x20_s'])} | "
      f"{pso_label(py)} | {ratio(pso_ratio)} | ≥ 100× (#7) | {status(pso_ratio >= 100)} |")
    w(f"| one paper-scenario run: Rust in-process vs pure Python | {ms(h['inprocess_closed_loop_s'])} | "
      f"{ms(py['closed_loop_s'])} | {ratio(py_loop_ratio)} | | |")
    w(f"| one paper-scenario run: Rust through the FMUs vs pure Python | {ms(h['fmi_closed_loop_s'])} | "
      f"{ms(py['closed_loop_s'])} | {ratio(py_loop_fmi_ratio)} | | |")
    w(f"| NomotoShip fmi2DoStep through fmpy FMU2Slave: our FMU vs pythonfmu | {us(fp['rust_fmu_do_step_s'])} | "
      f"{us(fp['pythonfmu_do_step_s'])} | {ratio(step_ratio)} | ≥ 3× (#7) | {status(step_ratio >= 3)} |")
    w(f"| NomotoShip master step through fmpy (SetReal + DoStep + GetReal ×3): ours vs pythonfmu | "
      f"{us(fp['rust_fmu_step_s'])} | {us(fp['pythonfmu_step_s'])} | {ratio(full_step_ratio)} | (≥ 3×) (#7) | "
      f"{status(full_step_ratio >= 3)} |")
    w(f"| paper scenario through our 3 FMUs: Rust master vs fmpy FMU2Slave master | {ms(h['fmi_closed_loop_s'])} | "
      f"{ms(fp['fmpy_master_closed_loop_s'])} | {ratio(master_ratio)} | | |")
    w("")

    other = {k: v for k, v in h.items()
             if k not in KNOWN and isinstance(v, (int, float)) and not isinstance(v, bool)}
    if other:
        w("Other figures reported by `helmsman bench --json`:\n")
        w("| key | value |\n|---|---|")
        for k, v in sorted(other.items()):
            w(f"| `{k}` | {timed(k, sec) if k.endswith('_s') else f'{v:g}'} |")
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
    if fpso is not None:
        rb = fpso["rust_best_position"]
        w(f"- fmpy inside a Python PSO agrees with `helmsman tune --seed 7` (relative tolerance "
          f"{fpso['agreement_tolerance']:g}): at the tune's best σ = {rb['sigma']:g}, ε1 = {rb['eps1']:g}, "
          f"ε2 = {rb['eps2']:g} its fitness is {fpso['fmpy_at_rust_best']:.12g} rad/s against the tune's "
          f"{fpso['rust_best_fitness']:.12g} (relative difference {fpso['fmpy_at_rust_best_rel_diff']:.1e}), and at "
          f"the paper's point {fpso['fmpy_at_paper_point']:.12g} against {fpso['rust_initial_fitness']:.12g} "
          f"({fpso['fmpy_at_paper_point_rel_diff']:.1e}) — {'passed' if fpso['agreement_passed'] else 'FAILED'}.")
        bp = fpso["pso_best_position"]
        if fpso["pso_reached_rust_best"]:
            reached = (f"the tune's best position, with best fitness {fpso['pso_best_fitness']:.12g} "
                       f"(relative difference {fpso['pso_best_rel_diff']:.1e})")
        else:
            reached = (f"a best of {fpso['pso_best_fitness']:.9f} rad/s at σ = {bp['sigma']:.4f}, "
                       f"ε1 = {bp['eps1']:.4f}, ε2 = {bp['eps2']:.4f}, not the tune's best position (it made "
                       f"{fpso['pso_evaluations_timed']} of 420 evaluations, and its random numbers are Python's, "
                       f"not the tune's ChaCha8 stream, so the swarms differ)")
        w(f"- In its {fpso['pso_evaluations_timed']} timed evaluations the fmpy PSO reached {reached}; "
          f"{fpso['pso_refused']} candidates were refused by the FMUs.")
    w(f"- pythonfmu and our NomotoShip, given the same {fp['steps']} rudder commands through fmpy, "
      f"differ by at most {fp['ship_trajectory_max_abs_diff']:.3e} in heading, yaw rate and rudder angle.")
    w(f"- The fmpy master's law-1 yaw-rate RMSE is {fp['fmpy_master_yaw_rate_rmse']:.9f} rad/s.")
    w("")

    w("## Notes\n")
    if fpso is not None:
        how = ("Its 420-run figure is a linear extrapolation of the timed evaluations" if fpso["pso_extrapolated"]
               else "All 420 evaluations were timed")
        w(f"- **fmpy inside a Python PSO** is the tuning peer a user would write: the same PSO as the "
          f"pure-Python reference, whose fitness runs our three FMUs through fmpy's FMU2Slave with the master of "
          f"`examples/paper_scenario_fmpy.py`, the instances made once and reset for every evaluation. "
          f"{how} "
          f"({ms(fpso['pso_per_evaluation_s'])} each, {sec(fpso['pso_measured_cpu_s'])} CPU for "
          f"{sec(fpso['pso_measured_s'])} wall); extracting and instantiating the FMUs "
          f"({ms(fpso['setup_s'])}) is outside it, whereas `tune_20x20_s` includes ours. "
          f"Per thread the ratio is about {ratio(fpso['pso_20x20_s'] / h['tune_20x20_s'] / threads)}.")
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
    profile = os.path.join(args.dir, "profile.md")
    if os.path.exists(profile):
        with open(profile) as f:
            w("")
            w(f.read().rstrip())
    for section in keep:
        w("")
        w(section.rstrip())
    print("\n".join(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
