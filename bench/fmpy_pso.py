#!/usr/bin/env python3
"""fmpy inside a Python PSO — the tuning peer a user would actually write (issue 17).

The project's three FMUs (target/fmu: NomotoShip, CourseController,
HeadingReference) driven by fmpy's FMU2Slave with the Gauss-Seidel master of
examples/paper_scenario_fmpy.py (SPEC §8), as the fitness of the PSO 20 × 20
of bench/python_reference.py (its `pso` function, SPEC §5: σ, ε1, ε2 of the
controller, yaw-rate RMSE of the paper scenario, seed 7, particle 0 at the
paper's point). As a careful user would: the FMUs are extracted and
instantiated once; every evaluation resets the three instances (fmi2Reset),
sets σ, ε1, ε2 in initialization mode, runs 0–150 s and terminates. A
candidate the FMUs refuse scores +∞ and its instances are re-created.

One evaluation costs ~0.2 s, so only `--pso-evaluations N` (default 40) of the
420 are timed and the time is extrapolated linearly to 420; the JSON then says
`"pso_extrapolated": true`. Extraction and instantiation are outside the timed
part (the Rust `tune_20x20_s` includes its own), which favours fmpy slightly.

Agreement with the Rust tune (`helmsman tune --seed 7 --out FILE`, read from
`--rust-tune FILE`, or run here when that is absent): this fitness evaluated at
the Rust tune's best position and at the paper's point must match its
`best_fitness` and `initial_fitness` within 1e-9 relative; when the timed PSO
reached the very same best position, its best fitness is compared too. The
exit status is 1 when a check fails. Timings are reported, never asserted.

    python bench/fmpy_pso.py [--pso-evaluations 40] [--fmu-dir target/fmu]
                             [--rust-tune tune.json] [--json OUT.json]
"""

import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

import fmpy
from fmpy import extract
from fmpy.fmi1 import FMICallException

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.join(ROOT, "examples"))
sys.path.insert(0, os.path.join(ROOT, "bench"))
import paper_scenario_fmpy  # noqa: E402  (the fmpy master of the paper scenario)
import python_reference  # noqa: E402  (its PSO and the SPEC §5 bounds)

MODELS = ("NomotoShip", "CourseController", "HeadingReference")
PARAMS = ("sigma", "eps1", "eps2")  # the controller's variables behind BOUNDS
T_END = 150.0
H = 0.01
AGREEMENT = 1e-9  # relative


class Tuner:
    """The paper closed loop through the three FMUs, instantiated once and
    reset for each evaluation."""

    def __init__(self, fmu_dir):
        self.fmu_dir = fmu_dir
        self.unzip_dirs = {m: extract(os.path.join(fmu_dir, m + ".fmu")) for m in MODELS}
        self.loop = None
        self.refused = 0
        self._instantiate()

    def _free(self):
        # Each run ends terminated, and a refused one in the error state: free
        # without fmi2Terminate, which neither state allows.
        if self.loop is not None:
            for u in self.loop.units.values():
                u.slave.freeInstance()
            self.loop.units = {}
        self.loop = None

    def _instantiate(self):
        self._free()
        # ClosedLoop initializes with the FMUs' defaults; every run resets first, this one too.
        self.loop = paper_scenario_fmpy.ClosedLoop(self.fmu_dir, 1, T_END, unzip_dirs=self.unzip_dirs,
                                                   names="pso_")

    def _initialize(self, position):
        units = self.loop.units.values()
        for u in units:
            u.slave.reset()
        for u in units:
            u.slave.setupExperiment(startTime=0.0, stopTime=T_END)
            u.slave.enterInitializationMode()
        for name, value in zip(PARAMS, position):
            self.loop.ctl.set(name, value)
        for u in units:
            u.slave.exitInitializationMode()

    def rmse(self, position):
        """Yaw-rate RMSE of one paper-scenario run at (σ, ε1, ε2); raises on a refused call."""
        self._initialize(position)
        loop = self.loop
        n = round(T_END / H)
        samples = []
        for k in range(n + 1):
            t = k * H
            samples.append(loop.sample(t))
            if k == n:
                break
            loop.step(t, H)
        for u in loop.units.values():
            u.slave.terminate()
        return paper_scenario_fmpy.metrics(samples, H)["yaw_rate_rmse"]

    def fitness(self, position):
        """The PSO's fitness: a refused or diverging candidate is +∞ (as in the Rust tune)."""
        try:
            value = self.rmse(position)
        except FMICallException:
            self.refused += 1
            self._instantiate()  # an instance in the error state cannot be reset
            return math.inf
        return value if math.isfinite(value) else math.inf

    def close(self):
        self._free()
        for d in self.unzip_dirs.values():
            shutil.rmtree(d, ignore_errors=True)


def rust_tune(path):
    """The Rust tune's JSON: from `path`, or from running `helmsman tune --seed 7` now."""
    if path:
        with open(path) as f:
            return json.load(f), path
    exe = os.path.join(ROOT, "target", "release", "helmsman")
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "tune.json")
        subprocess.run([exe, "tune", "--seed", "7", "--out", out], check=True, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL)
        with open(out) as f:
            return json.load(f), "helmsman tune --seed 7"


def rel_diff(a, b):
    return abs(a - b) / abs(b) if b != 0 else abs(a - b)


def main():
    evaluations = python_reference.EVALUATIONS
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fmu-dir", default=os.path.join(ROOT, "target", "fmu"))
    ap.add_argument("--pso-evaluations", type=int, default=40,
                    help=f"PSO evaluations to time (< {evaluations}: extrapolated to {evaluations})")
    ap.add_argument("--rust-tune", help="JSON of `helmsman tune --seed 7 --out FILE` (default: run it now)")
    ap.add_argument("--json", help="write the results to this JSON file")
    args = ap.parse_args()
    if not 1 <= args.pso_evaluations <= evaluations:
        ap.error(f"--pso-evaluations must be in 1..{evaluations}")

    rust, rust_source = rust_tune(args.rust_tune)
    if rust.get("fitness") != "yaw-rate-rmse" or rust.get("seed") != 7:
        print(f"fmpy_pso: {rust_source} is not the yaw-rate-RMSE tune of seed 7", file=sys.stderr)
        return 1
    rust_best = [rust["best_parameters"]["controller." + p] for p in PARAMS]

    t0 = time.perf_counter()
    tuner = Tuner(args.fmu_dir)
    setup_s = time.perf_counter() - t0
    try:
        t0, c0 = time.perf_counter(), time.process_time()
        best_fit, best_pos, done = python_reference.pso(
            tuner.fitness, python_reference.BOUNDS, initial=[python_reference.SIGMA, python_reference.EPS1,
                                                              python_reference.EPS2],
            max_evaluations=args.pso_evaluations)
        measured = time.perf_counter() - t0
        measured_cpu = time.process_time() - c0
        refused_in_pso = tuner.refused

        # Checks, outside the timed part.
        at_rust_best = tuner.fitness(rust_best)
        at_paper = tuner.fitness([python_reference.SIGMA, python_reference.EPS1, python_reference.EPS2])
    finally:
        tuner.close()

    per_eval = measured / done
    pso_s = per_eval * evaluations
    extrapolated = done < evaluations
    d_best = rel_diff(at_rust_best, rust["best_fitness"])
    d_initial = rel_diff(at_paper, rust["initial_fitness"])
    same_position = list(best_pos) == rust_best
    d_pso_best = rel_diff(best_fit, rust["best_fitness"]) if same_position else None
    checks = [d_best <= AGREEMENT, d_initial <= AGREEMENT] + ([d_pso_best <= AGREEMENT] if same_position else [])
    passed = all(checks)

    print(f"fmpy inside a Python PSO: {done} evaluations in {measured:.2f} s ({per_eval * 1e3:.1f} ms each, "
          f"CPU {measured_cpu:.2f} s)"
          + (f", extrapolated to {evaluations}: {pso_s:.1f} s" if extrapolated else "")
          + f"; setup (extract + instantiate) {setup_s * 1e3:.0f} ms", file=sys.stderr)
    print(f"  best so far {best_fit:.9f} at sigma={best_pos[0]:.4f} eps1={best_pos[1]:.4f} eps2={best_pos[2]:.4f}",
          file=sys.stderr)
    print(f"  at the Rust tune's best {rust_best}: fmpy {at_rust_best!r}, Rust {rust['best_fitness']!r} "
          f"(relative difference {d_best:.1e})", file=sys.stderr)
    print(f"  at the paper's point: fmpy {at_paper!r}, Rust {rust['initial_fitness']!r} "
          f"(relative difference {d_initial:.1e})", file=sys.stderr)
    print(f"  agreement within {AGREEMENT:g}: {'passed' if passed else 'FAILED'}", file=sys.stderr)

    result = {
        "fmpy": fmpy.__version__,
        "python": sys.version.split()[0],
        "pso_evaluations_timed": done,
        "pso_measured_s": measured,
        "pso_measured_cpu_s": measured_cpu,
        "pso_per_evaluation_s": per_eval,
        "pso_20x20_s": pso_s,
        "pso_extrapolated": extrapolated,
        "pso_refused": refused_in_pso,
        "setup_s": setup_s,
        "pso_best_fitness": best_fit,
        "pso_best_position": dict(zip(PARAMS, best_pos)),
        "rust_tune_source": rust_source,
        "rust_best_fitness": rust["best_fitness"],
        "rust_best_position": dict(zip(PARAMS, rust_best)),
        "rust_initial_fitness": rust["initial_fitness"],
        "fmpy_at_rust_best": at_rust_best,
        "fmpy_at_rust_best_rel_diff": d_best,
        "fmpy_at_paper_point": at_paper,
        "fmpy_at_paper_point_rel_diff": d_initial,
        "pso_reached_rust_best": same_position,
        "pso_best_rel_diff": d_pso_best,
        "agreement_tolerance": AGREEMENT,
        "agreement_passed": passed,
    }
    text = json.dumps(result, indent=2)
    if args.json:
        with open(args.json, "w") as f:
            f.write(text + "\n")
    print(text)
    return 0 if passed else 1


if __name__ == "__main__":
    sys.exit(main())
