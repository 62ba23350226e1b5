#!/usr/bin/env python3
"""fmpy-side performance peers of the project's FMUs.

1. pythonfmu vs Rust plant: the NomotoShip plant exported with pythonfmu
   (bench/pythonfmu_ship/NomotoShip.py, built into target/bench/pythonfmu/)
   and the project's NomotoShip.fmu, each stepped through fmpy's FMU2Slave
   for 15 000 steps of 0.01 s with the same rudder command sequence. Per step
   two figures: a full master step (fmi2SetReal of rudder_command, fmi2DoStep,
   fmi2GetReal of heading, yaw_rate, rudder_angle) and fmi2DoStep alone. The
   two trajectories are compared, so both FMUs demonstrably compute the same.
2. fmpy master vs Rust master: the paper scenario through the project's three
   FMUs, stepped by the fmpy FMU2Slave master of examples/paper_scenario_fmpy.py
   (Gauss-Seidel, SPEC §8). Timed per run: the 15 001 samples and 15 000
   steps plus the metrics; instantiation and initialization are outside the
   timed part (the Rust figure, fmi_closed_loop_s of `helmsman bench`,
   includes its reset and initialization, so this favours fmpy slightly).

    python bench/fmpy_peers.py [--fmu-dir target/fmu] [--out-dir target/bench] [--json OUT.json]

Prints JSON (per-step seconds, per-run seconds, the RMSE check).
"""

import argparse
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import time

import fmpy
import pythonfmu
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.join(ROOT, "examples"))
import paper_scenario_fmpy  # noqa: E402  (the fmpy master of the paper scenario)

STEPS = 15_000
H = 0.01
SHIP_SOURCE = os.path.join(ROOT, "bench", "pythonfmu_ship", "NomotoShip.py")


def build_pythonfmu(out_dir):
    """Builds the pythonfmu NomotoShip into out_dir/pythonfmu/NomotoShip.fmu (when stale)."""
    dest = os.path.join(out_dir, "pythonfmu")
    fmu = os.path.join(dest, "NomotoShip.fmu")
    if not os.path.exists(fmu) or os.path.getmtime(fmu) < os.path.getmtime(SHIP_SOURCE):
        os.makedirs(dest, exist_ok=True)
        subprocess.run([sys.executable, "-m", "pythonfmu", "build", "-f", SHIP_SOURCE, "-d", dest],
                       check=True, stdout=subprocess.DEVNULL)
    return fmu


class Slave:
    """An FMU instance through fmpy's FMU2Slave, initialized at t = 0."""

    def __init__(self, path, name):
        self.md = read_model_description(path)
        self.dir = extract(path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.slave = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                               modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.slave.instantiate()
        self.slave.setupExperiment(startTime=0.0)
        self.slave.enterInitializationMode()
        self.slave.exitInitializationMode()

    def close(self):
        self.slave.terminate()
        self.slave.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def commands():
    """The rudder command sequence: 10° amplitude, 30 s period."""
    return [10.0 * math.pi / 180.0 * math.sin(2.0 * math.pi * k * H / 30.0) for k in range(STEPS)]


def step_ship(path, name, repeats):
    """Median per-step seconds of (set, doStep, get) and of doStep alone; the last trajectory."""
    cmds = commands()
    full, bare = [], []
    trajectory = None
    for _ in range(repeats):
        s = Slave(path, name)
        try:
            slave = s.slave
            vr_in = [s.vr["rudder_command"]]
            vr_out = [s.vr["heading"], s.vr["yaw_rate"], s.vr["rudder_angle"]]
            out = []
            t0 = time.perf_counter()
            for k in range(STEPS):
                slave.setReal(vr_in, [cmds[k]])
                slave.doStep(k * H, H)
                out.append(slave.getReal(vr_out))
            full.append((time.perf_counter() - t0) / STEPS)
            trajectory = out
        finally:
            s.close()
        s = Slave(path, name)
        try:
            slave = s.slave
            t0 = time.perf_counter()
            for k in range(STEPS):
                slave.doStep(k * H, H)
            bare.append((time.perf_counter() - t0) / STEPS)
        finally:
            s.close()
    return statistics.median(full), statistics.median(bare), trajectory


def fmpy_master(fmu_dir, runs):
    """Median seconds per paper-scenario run with the fmpy master, and the law-1 metrics."""
    unzip_dirs = {m: extract(os.path.join(fmu_dir, m + ".fmu"))
                  for m in ("NomotoShip", "CourseController", "HeadingReference")}
    n = round(150.0 / H)
    times, metrics = [], None
    try:
        for i in range(runs + 1):  # the first run is a warm-up
            with paper_scenario_fmpy.ClosedLoop(fmu_dir, 1, unzip_dirs=unzip_dirs, names=f"run{i}_") as loop:
                t0 = time.perf_counter()
                samples = []
                for k in range(n + 1):
                    t = k * H
                    samples.append(loop.sample(t))
                    if k == n:
                        break
                    loop.step(t, H)
                metrics = paper_scenario_fmpy.metrics(samples, H)
                elapsed = time.perf_counter() - t0
            if i > 0:
                times.append(elapsed)
    finally:
        for d in unzip_dirs.values():
            shutil.rmtree(d, ignore_errors=True)
    return statistics.median(times), metrics


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fmu-dir", default=os.path.join(ROOT, "target", "fmu"))
    ap.add_argument("--out-dir", default=os.path.join(ROOT, "target", "bench"))
    ap.add_argument("--json", help="write the results to this JSON file")
    ap.add_argument("--repeats", type=int, default=3, help="15 000-step runs per FMU (median reported)")
    ap.add_argument("--runs", type=int, default=5, help="timed paper-scenario runs of the fmpy master")
    args = ap.parse_args()

    py_fmu = build_pythonfmu(args.out_dir)
    rust_fmu = os.path.join(args.fmu_dir, "NomotoShip.fmu")
    py_full, py_bare, py_traj = step_ship(py_fmu, "pythonfmu_ship", args.repeats)
    rs_full, rs_bare, rs_traj = step_ship(rust_fmu, "rust_ship", args.repeats)
    max_diff = max(abs(a - b) for pa, pr in zip(py_traj, rs_traj) for a, b in zip(pa, pr))
    print(f"pythonfmu NomotoShip: {py_full * 1e6:.2f} us/step (set+doStep+get), {py_bare * 1e6:.2f} us/doStep",
          file=sys.stderr)
    print(f"Rust NomotoShip:      {rs_full * 1e6:.2f} us/step (set+doStep+get), {rs_bare * 1e6:.2f} us/doStep",
          file=sys.stderr)
    print(f"max |difference| of the trajectories: {max_diff:.3e}", file=sys.stderr)

    master_s, m = fmpy_master(args.fmu_dir, args.runs)
    print(f"fmpy master, paper scenario: {master_s * 1e3:.1f} ms per run, yaw-rate RMSE {m['yaw_rate_rmse']:.6f}",
          file=sys.stderr)

    result = {
        "fmpy": fmpy.__version__,
        "pythonfmu": pythonfmu.__version__,
        "steps": STEPS,
        "pythonfmu_step_s": py_full,
        "rust_fmu_step_s": rs_full,
        "pythonfmu_over_rust_step": py_full / rs_full,
        "pythonfmu_do_step_s": py_bare,
        "rust_fmu_do_step_s": rs_bare,
        "pythonfmu_over_rust_do_step": py_bare / rs_bare,
        "ship_trajectory_max_abs_diff": max_diff,
        "fmpy_master_closed_loop_s": master_s,
        "fmpy_master_runs": args.runs,
        "fmpy_master_yaw_rate_rmse": m["yaw_rate_rmse"],
    }
    text = json.dumps(result, indent=2)
    if args.json:
        with open(args.json, "w") as f:
            f.write(text + "\n")
    print(text)
    return 0 if max_diff < 1e-9 else 1


if __name__ == "__main__":
    sys.exit(main())
