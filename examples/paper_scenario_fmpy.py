#!/usr/bin/env python3
"""The paper scenario (SPEC §4) through the three FMUs, stepped by fmpy's FMU2Slave.

A hand-written master in the Gauss-Seidel order of SPEC §8: at every t_k read the
reference and plant outputs, set the controller inputs, read δ_c(t_k) (direct
feedthrough), set the plant input, then step all three. No start value is set:
every FMU's defaults are the paper scenario.

    python examples/paper_scenario_fmpy.py [--fmu-dir target/fmu] [--law 1|2|3] [--csv out.csv]
"""

import argparse
import math
import os
import shutil
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

LAWS = {1: "SVM + L2-gain", 2: "PD", 3: "SVM + inverse dynamics"}


class Unit:
    """One FMU instance with its value references looked up by name."""

    def __init__(self, path, name):
        self.md = read_model_description(path)
        self.dir = extract(path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.slave = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                               modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.slave.instantiate()

    def refs(self, *names):
        return [self.vr[n] for n in names]

    def close(self):
        self.slave.terminate()
        self.slave.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def run(fmu_dir, law=1, t_end=150.0, step=0.01, params=None, on_sample=None):
    """Runs the closed loop; returns the SPEC §4 metrics and the samples."""
    ship = Unit(os.path.join(fmu_dir, "NomotoShip.fmu"), "ship")
    ctl = Unit(os.path.join(fmu_dir, "CourseController.fmu"), "controller")
    ref = Unit(os.path.join(fmu_dir, "HeadingReference.fmu"), "reference")
    units = (ship, ctl, ref)
    try:
        for u in units:
            u.slave.setupExperiment(startTime=0.0, stopTime=t_end)
            u.slave.enterInitializationMode()
        if law != 1:
            ctl.slave.setInteger(ctl.refs("law"), [law])
        for (unit, name), value in (params or {}).items():
            u = {"ship": ship, "controller": ctl, "reference": ref}[unit]
            var = next(v for v in u.md.modelVariables if v.name == name)
            if var.type == "Boolean":
                u.slave.setBoolean([var.valueReference], [bool(value)])
            elif var.type == "Integer":
                u.slave.setInteger([var.valueReference], [int(value)])
            else:
                u.slave.setReal([var.valueReference], [float(value)])
        for u in units:
            u.slave.exitInitializationMode()

        ref_out = ref.refs("heading_desired", "yaw_rate_desired", "yaw_accel_desired")
        ship_out = ship.refs("heading", "yaw_rate", "rudder_angle")
        ctl_in = ctl.refs("heading_desired", "yaw_rate_desired", "yaw_accel_desired", "heading", "yaw_rate", "rudder_angle")
        ctl_out = ctl.refs("rudder_command")
        ship_in = ship.refs("rudder_command")

        n = round(t_end / step)
        sq_r = sq_e = iae = max_dc = max_d = tv = 0.0
        prev_dc = None
        samples = []
        for k in range(n + 1):
            t = k * step
            psi_d, r_d, a_d = ref.slave.getReal(ref_out)
            psi, r, delta = ship.slave.getReal(ship_out)
            ctl.slave.setReal(ctl_in, [psi_d, r_d, a_d, psi, r, delta])
            (dc,) = ctl.slave.getReal(ctl_out)
            ship.slave.setReal(ship_in, [dc])
            e = psi_d - psi
            sq_r += (r_d - r) ** 2
            sq_e += e * e
            iae += abs(e) * step
            max_dc = max(max_dc, abs(dc))
            max_d = max(max_d, abs(delta))
            if prev_dc is not None:
                tv += abs(dc - prev_dc)
            prev_dc = dc
            sample = (t, psi, r, delta, dc, psi_d, r_d)
            samples.append(sample)
            if on_sample:
                on_sample(sample)
            if k == n:
                break
            for u in units:
                u.slave.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        metrics = {
            "yaw_rate_rmse": math.sqrt(sq_r / (n + 1)),
            "heading_rmse": math.sqrt(sq_e / (n + 1)),
            "heading_iae": iae,
            "max_abs_rudder_command": max_dc,
            "max_abs_rudder_angle": max_d,
            "rudder_command_total_variation": tv,
        }
        return metrics, samples
    finally:
        for u in units:
            u.close()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fmu-dir", default=os.path.join(os.path.dirname(__file__), "..", "target", "fmu"))
    ap.add_argument("--law", type=int, choices=[1, 2, 3], action="append")
    ap.add_argument("--csv", help="write the samples of the (last) law to this CSV file")
    args = ap.parse_args()
    print(f"{'law':<26} {'yaw-rate RMSE':>14} {'heading RMSE':>13} {'IAE':>9} {'max|δc|':>9} {'TV(δc)':>9}")
    print(f"{'':<26} {'[rad/s]':>14} {'[rad]':>13} {'[rad·s]':>9} {'[deg]':>9} {'[rad]':>9}")
    for law in args.law or [1, 2, 3]:
        m, samples = run(args.fmu_dir, law)
        print(f"{law} {LAWS[law]:<24} {m['yaw_rate_rmse']:>14.6f} {m['heading_rmse']:>13.6f} {m['heading_iae']:>9.4f} "
              f"{math.degrees(m['max_abs_rudder_command']):>9.2f} {m['rudder_command_total_variation']:>9.4f}")
        if args.csv:
            with open(args.csv, "w") as f:
                f.write("time,heading,yaw_rate,rudder_angle,rudder_command,heading_desired,yaw_rate_desired\n")
                for s in samples:
                    f.write(",".join(repr(x) for x in s) + "\n")


if __name__ == "__main__":
    sys.exit(main())
