#!/usr/bin/env python3
"""The paper scenario (SPEC §4) through the three FMUs, stepped by fmpy's FMU2Slave
(or, with --fmi 3, through their FMI 3.0 twins in target/fmu/fmi3 by fmpy's FMU3Slave).

A hand-written master in the Gauss-Seidel order of SPEC §8: at every t_k read the
reference and plant outputs, set the controller inputs, read δ_c(t_k) (direct
feedthrough), set the plant input, then step all three. No start value is set:
every FMU's defaults are the paper scenario.

    python examples/paper_scenario_fmpy.py [--fmi 2|3] [--fmu-dir target/fmu] [--law 1|2|3|4] [--csv out.csv]

As a module: `run(fmu_dir, law, t_end, step, params, on_sample)` returns
(metrics, samples); `ClosedLoop` exposes the single steps (sample, step, FMU
states) for tests that need more control.
"""

import argparse
import math
import os
import shutil
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

LAWS = {1: "SVM + L2-gain", 2: "PD", 3: "SVM + inverse dynamics", 4: "SVM + L2-gain, command-filtered"}

# Columns of a sample, as in the CSV and the Rust example's CSV.
COLUMNS = ("time", "heading", "yaw_rate", "rudder_angle", "rudder_command", "heading_desired", "yaw_rate_desired")


class Slave3:
    """An FMU3Slave behind the FMU2Slave methods this master calls, so one
    master drives both versions: setupExperiment's times go to
    fmi3EnterInitializationMode, getReal/setReal are fmi3Get/SetFloat64,
    setInteger is fmi3SetInt32, the FMU-state functions are the fmi3 ones."""

    def __init__(self, slave):
        self.s = slave
        self.start, self.stop = 0.0, None

    def setupExperiment(self, startTime=0.0, stopTime=None, **_):
        self.start, self.stop = startTime, stopTime

    def enterInitializationMode(self):
        self.s.enterInitializationMode(startTime=self.start, stopTime=self.stop)

    def exitInitializationMode(self):
        self.s.exitInitializationMode()

    def getReal(self, vr):
        return self.s.getFloat64(vr)

    def setReal(self, vr, values):
        self.s.setFloat64(vr, values)

    def getInteger(self, vr):
        return self.s.getInt32(vr)

    def setInteger(self, vr, values):
        self.s.setInt32(vr, values)

    def getBoolean(self, vr):
        return self.s.getBoolean(vr)

    def setBoolean(self, vr, values):
        self.s.setBoolean(vr, values)

    def doStep(self, currentCommunicationPoint, communicationStepSize):
        event, terminate, early, last = self.s.doStep(currentCommunicationPoint, communicationStepSize)
        if event or terminate or early or last != currentCommunicationPoint + communicationStepSize:
            raise RuntimeError(f"fmi3DoStep out-arguments {event, terminate, early, last}")

    def getFMUstate(self):
        return self.s.getFMUState()

    def setFMUstate(self, state):
        self.s.setFMUState(state)

    def freeFMUstate(self, state):
        self.s.freeFMUState(state)

    def terminate(self):
        self.s.terminate()

    def freeInstance(self):
        self.s.freeInstance()


class Unit:
    """One FMU instance with its value references looked up by name.

    `unzip_dir` reuses an extracted FMU (otherwise the FMU is extracted here and
    removed on close); `callbacks` is passed to fmi2Instantiate (fmpy's default
    logger prints to the console), `log_message` to fmi3InstantiateCoSimulation
    for an FMI 3.0 FMU (whose `slave` is then a `Slave3`)."""

    def __init__(self, path, name, unzip_dir=None, callbacks=None, log_message=None):
        self.md = read_model_description(path)
        self.owns_dir = unzip_dir is None
        self.dir = extract(path) if unzip_dir is None else unzip_dir
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.vr = {n: v.valueReference for n, v in self.vars.items()}
        args = dict(guid=self.md.guid, unzipDirectory=self.dir, modelIdentifier=self.md.coSimulation.modelIdentifier,
                    instanceName=name)
        if self.md.fmiVersion == "3.0":
            slave = FMU3Slave(**args)
            slave.instantiate(logMessage=log_message)
            self.slave = Slave3(slave)
        else:
            self.slave = FMU2Slave(**args)
            self.slave.instantiate(callbacks=callbacks)

    def refs(self, *names):
        return [self.vr[n] for n in names]

    def set(self, name, value):
        """Sets one variable by name with the setter of its type."""
        var = self.vars[name]
        if var.type == "Boolean":
            self.slave.setBoolean([var.valueReference], [bool(value)])
        elif var.type in ("Integer", "Int32"):
            self.slave.setInteger([var.valueReference], [int(value)])
        else:
            self.slave.setReal([var.valueReference], [float(value)])

    def close(self):
        try:
            self.slave.terminate()
        except Exception:
            pass  # an instance in the error state cannot terminate; free it anyway
        self.slave.freeInstance()
        if self.owns_dir:
            shutil.rmtree(self.dir, ignore_errors=True)


class ClosedLoop:
    """The three FMUs, initialized, with the master's two operations per step:
    `sample(t)` (read outputs at t, feed the controller, read δ_c, feed the ship;
    returns the sample tuple of COLUMNS) and `step(t, h)` (doStep all three).

    `params` maps (unit, name) to a start value, unit one of "ship",
    "controller", "reference"; `unzip_dirs` maps a model identifier to an
    extracted FMU to reuse; `names` prefixes the instance names; `log_message`
    is the logger of FMI 3.0 FMUs (the FMUs in `fmu_dir` may be of either version)."""

    def __init__(self, fmu_dir, law=1, t_end=150.0, params=None, callbacks=None, unzip_dirs=None, names="",
                 log_message=None):
        unzip_dirs = unzip_dirs or {}
        self.units = {}
        try:
            for key, model in (("ship", "NomotoShip"), ("controller", "CourseController"),
                               ("reference", "HeadingReference")):
                self.units[key] = Unit(os.path.join(fmu_dir, model + ".fmu"), names + key,
                                       unzip_dir=unzip_dirs.get(model), callbacks=callbacks,
                                       log_message=log_message)
            self.ship, self.ctl, self.ref = (self.units[k] for k in ("ship", "controller", "reference"))
            for u in self.units.values():
                u.slave.setupExperiment(startTime=0.0, stopTime=t_end)
                u.slave.enterInitializationMode()
            if law != 1:
                self.ctl.set("law", law)
            for (unit, name), value in (params or {}).items():
                self.units[unit].set(name, value)
            for u in self.units.values():
                u.slave.exitInitializationMode()
        except BaseException:
            self.close()
            raise
        self.ref_out = self.ref.refs("heading_desired", "yaw_rate_desired", "yaw_accel_desired")
        self.ship_out = self.ship.refs("heading", "yaw_rate", "rudder_angle")
        self.ctl_in = self.ctl.refs("heading_desired", "yaw_rate_desired", "yaw_accel_desired", "heading",
                                    "yaw_rate", "rudder_angle")
        self.ctl_out = self.ctl.refs("rudder_command")
        self.ship_in = self.ship.refs("rudder_command")

    def sample(self, t):
        psi_d, r_d, a_d = self.ref.slave.getReal(self.ref_out)
        psi, r, delta = self.ship.slave.getReal(self.ship_out)
        self.ctl.slave.setReal(self.ctl_in, [psi_d, r_d, a_d, psi, r, delta])
        (dc,) = self.ctl.slave.getReal(self.ctl_out)
        self.ship.slave.setReal(self.ship_in, [dc])
        return (t, psi, r, delta, dc, psi_d, r_d)

    def step(self, t, h):
        for u in (self.ship, self.ctl, self.ref):
            u.slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def get_states(self):
        """fmi2GetFMUstate of all three, as a dict by unit."""
        return {k: u.slave.getFMUstate() for k, u in self.units.items()}

    def set_states(self, states):
        for k, s in states.items():
            self.units[k].slave.setFMUstate(s)

    def free_states(self, states):
        for k, s in states.items():
            self.units[k].slave.freeFMUstate(s)

    def close(self):
        for u in self.units.values():
            u.close()
        self.units = {}

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def metrics(samples, step):
    """The SPEC §4 metrics of a list of samples (tuples of COLUMNS)."""
    sq_r = sq_e = iae = max_dc = max_d = tv = 0.0
    prev_dc = None
    for (_, psi, r, delta, dc, psi_d, r_d) in samples:
        e = psi_d - psi
        sq_r += (r_d - r) ** 2
        sq_e += e * e
        iae += abs(e) * step
        max_dc = max(max_dc, abs(dc))
        max_d = max(max_d, abs(delta))
        if prev_dc is not None:
            tv += abs(dc - prev_dc)
        prev_dc = dc
    n = len(samples)
    return {
        "yaw_rate_rmse": math.sqrt(sq_r / n),
        "heading_rmse": math.sqrt(sq_e / n),
        "heading_iae": iae,
        "max_abs_rudder_command": max_dc,
        "max_abs_rudder_angle": max_d,
        "rudder_command_total_variation": tv,
    }


def run(fmu_dir, law=1, t_end=150.0, step=0.01, params=None, on_sample=None, **loop_options):
    """Runs the closed loop; returns the SPEC §4 metrics and the samples.

    Samples are taken at t_k = k·step, k = 0..round(t_end/step); `on_sample` is
    called with each one (it may raise to stop the run early). `loop_options`
    go to ClosedLoop (callbacks, unzip_dirs, names, log_message)."""
    with ClosedLoop(fmu_dir, law, t_end, params, **loop_options) as loop:
        n = round(t_end / step)
        samples = []
        for k in range(n + 1):
            t = k * step
            sample = loop.sample(t)
            samples.append(sample)
            if on_sample:
                on_sample(sample)
            if k == n:
                break
            loop.step(t, step)
    return metrics(samples, step), samples


def write_csv(path, samples):
    with open(path, "w") as f:
        f.write(",".join(COLUMNS) + "\n")
        for s in samples:
            f.write(",".join(repr(x) for x in s) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fmi", type=int, choices=[2, 3], default=2,
                    help="FMI version of the FMUs (default dir: target/fmu or target/fmu/fmi3)")
    ap.add_argument("--fmu-dir")
    ap.add_argument("--law", type=int, choices=[1, 2, 3, 4], action="append")
    ap.add_argument("--csv", help="write the samples of the (last) law to this CSV file")
    args = ap.parse_args()
    if args.fmu_dir is None:
        args.fmu_dir = os.path.join(os.path.dirname(__file__), "..", "target", "fmu", *(["fmi3"] if args.fmi == 3 else []))
    print(f"{'law':<26} {'yaw-rate RMSE':>14} {'heading RMSE':>13} {'IAE':>9} {'max|δc|':>9} {'TV(δc)':>9}")
    print(f"{'':<26} {'[rad/s]':>14} {'[rad]':>13} {'[rad·s]':>9} {'[deg]':>9} {'[rad]':>9}")
    for law in args.law or [1, 2, 3]:
        m, samples = run(args.fmu_dir, law)
        print(f"{law} {LAWS[law]:<24} {m['yaw_rate_rmse']:>14.6f} {m['heading_rmse']:>13.6f} {m['heading_iae']:>9.4f} "
              f"{math.degrees(m['max_abs_rudder_command']):>9.2f} {m['rudder_command_total_variation']:>9.4f}")
        if args.csv:
            write_csv(args.csv, samples)


if __name__ == "__main__":
    sys.exit(main())
