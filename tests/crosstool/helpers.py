"""Helpers of the cross-tool tests: FMU instances through fmpy with their log
messages captured, the closed-loop master of examples/paper_scenario_fmpy.py,
and the prebuilt Rust closed-loop example.

Log capture: fmpy's `addLoggerProxy` (the native shim that formats the
variadic `fmi2CallbackLogger` arguments, which ctypes cannot receive) keeps
the Python logger it forwards to in one process-wide slot, so the last
installed logger receives the messages of every instance. We therefore
install one logger once per process and file each message under its
instance name; tests give every instance a unique name.
"""

import atexit
import csv
import importlib.util
import itertools
import math
import pathlib
import shutil
from ctypes import byref

import pytest
from fmpy import calloc, extract, free, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.logging import addLoggerProxy

from conftest import FMU_DIR, ROOT, fmu_path

EXAMPLE_BINARY = ROOT / "target" / "release" / "examples" / "closed_loop"
STATUS = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING"]


# --------------------------------------------------------------------------- log capture


class LogCapture:
    """Every message the FMUs logged, as (instance, status, category, message)."""

    def __init__(self):
        self.messages = []
        self._callbacks = None

    def _log(self, env, instance, status, category, message):
        dec = lambda b: b.decode("utf-8", "replace") if b else ""  # noqa: E731
        self.messages.append((dec(instance), STATUS[status] if 0 <= status < 6 else str(status), dec(category),
                              dec(message)))

    def callbacks(self):
        """The one fmi2CallbackFunctions struct whose logger records into this capture."""
        if self._callbacks is None:
            cb = fmi2CallbackFunctions()
            # The struct keeps the ctypes function objects alive (its _objects).
            cb.logger = fmi2CallbackLoggerTYPE(self._log)
            cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
            cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
            # Once only: a second call on the same struct would make the proxy forward to itself.
            addLoggerProxy(byref(cb))
            self._callbacks = cb
        return self._callbacks

    def of(self, instance):
        """Messages of one instance."""
        return [m for m in self.messages if m[0] == instance]


LOG = LogCapture()
_names = itertools.count()


def unique_name(prefix):
    return f"{prefix}-{next(_names)}"


# --------------------------------------------------------------------------- one FMU instance


_extracted = {}


def unzipped(model):
    """The FMU extracted once per test session (removed at exit by `cleanup_extracted`)."""
    if model not in _extracted:
        path = fmu_path(model)
        _extracted[model] = (read_model_description(path), extract(path))
    return _extracted[model]


def cleanup_extracted():
    for _, d in _extracted.values():
        shutil.rmtree(d, ignore_errors=True)
    _extracted.clear()


atexit.register(cleanup_extracted)


class Fmu:
    """One FMU2Slave instance with typed get/set by variable name and its log."""

    def __init__(self, model, name=None, guid=None, logging_on=False):
        self.md, self.dir = unzipped(model)
        self.model = model
        self.name = name or unique_name(model)
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.slave = FMU2Slave(guid=guid or self.md.guid, unzipDirectory=self.dir,
                               modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=self.name)
        self.freed = False
        try:
            self.slave.instantiate(callbacks=LOG.callbacks(), loggingOn=logging_on)
        except Exception:
            self.slave.freeLibrary()
            self.freed = True
            raise

    def vr(self, name):
        return self.vars[name].valueReference

    def get(self, name):
        v = self.vars[name]
        if v.type == "Real":
            return self.slave.getReal([v.valueReference])[0]
        if v.type == "Integer":
            return self.slave.getInteger([v.valueReference])[0]
        if v.type == "Boolean":
            return bool(self.slave.getBoolean([v.valueReference])[0])
        raise TypeError(v.type)

    def set(self, name, value):
        v = self.vars[name]
        if v.type == "Real":
            self.slave.setReal([v.valueReference], [float(value)])
        elif v.type == "Integer":
            self.slave.setInteger([v.valueReference], [int(value)])
        elif v.type == "Boolean":
            self.slave.setBoolean([v.valueReference], [bool(value)])
        else:
            raise TypeError(v.type)

    def get_reals(self, names):
        return self.slave.getReal([self.vr(n) for n in names])

    def init(self, start=0.0, stop=None, **params):
        """setupExperiment, initialization mode with `params` set, exit."""
        self.slave.setupExperiment(startTime=start, stopTime=stop)
        self.slave.enterInitializationMode()
        for k, v in params.items():
            self.set(k, v)
        self.slave.exitInitializationMode()

    def log(self):
        return LOG.of(self.name)

    def close(self):
        if not self.freed:
            self.freed = True
            self.slave.freeInstance()


def assert_logged_error(fmu, *words):
    """The instance logged an ERROR message containing every one of `words`."""
    errors = [m for (_, status, _, m) in fmu.log() if status == "ERROR"]
    assert errors, f"{fmu.name}: no error was logged (log: {fmu.log()})"
    assert any(all(w in m for w in words) for m in errors), f"{fmu.name}: no error names {words}: {errors}"
    return errors


# --------------------------------------------------------------------------- the fmpy closed loop


def load_example():
    """examples/paper_scenario_fmpy.py as a module."""
    path = ROOT / "examples" / "paper_scenario_fmpy.py"
    spec = importlib.util.spec_from_file_location("paper_scenario_fmpy", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


paper = load_example()


def fmu_dir():
    for m in ("NomotoShip", "CourseController", "HeadingReference"):
        fmu_path(m)  # fails (never skips) when one is missing
    return str(FMU_DIR)


# --------------------------------------------------------------------------- the Rust example


COLUMNS = ["time", "heading", "yaw_rate", "rudder_angle", "rudder_command", "heading_desired", "yaw_rate_desired"]


def run_rust_example(tmp_path, *args):
    """Runs target/release/examples/closed_loop with `args` and `--csv`; returns (stdout, rows)."""
    import subprocess

    if not EXAMPLE_BINARY.is_file():
        pytest.fail(f"{EXAMPLE_BINARY} is missing: run `cargo build --release --all-targets` first")
    out = pathlib.Path(tmp_path) / f"closed_loop_{next(_names)}.csv"
    p = subprocess.run([str(EXAMPLE_BINARY), *map(str, args), "--csv", str(out)], capture_output=True, text=True,
                       timeout=120)
    assert p.returncode == 0, f"closed_loop {args} failed ({p.returncode}): {p.stdout}{p.stderr}"
    with open(out, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        assert header == COLUMNS, header
        rows = [tuple(float(x) for x in r) for r in reader]
    return p.stdout, rows


def max_abs_diff(a, b, columns=(1, 2, 3, 4)):
    """Largest |a − b| over the given sample columns (NaN-safe: NaN counts as infinite)."""
    assert len(a) == len(b), (len(a), len(b))
    worst = 0.0
    for x, y in zip(a, b):
        for c in columns:
            d = abs(x[c] - y[c])
            worst = max(worst, d if not math.isnan(d) else math.inf)
    return worst
