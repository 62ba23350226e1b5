"""The FMI 3.0 archives (target/fmu/fmi3/<Model>.fmu, the same libraries as the
FMI 2.0 ones) through fmpy's FMI 3.0 side: `fmpy validate` without a message,
`simulate_fmu` of each FMU alone giving exactly the FMI 2.0 result, the paper
closed loop through FMU3Slave bit-identical to the FMU2Slave run, FMU states
(serialized too) that replay a run exactly, and refusals logged through the
FMI 3.0 log callback."""

import ctypes
import math
import pathlib
import shutil
import subprocess
import sys

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Slave, fmi3LogMessageCallback

from conftest import ALL_MODELS, FMU_DIR, fmu_path
from helpers import paper

FMU3_DIR = FMU_DIR / "fmi3"
STATUS = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL"]


def fmu3_path(model):
    path = FMU3_DIR / f"{model}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run `cargo build --release` first")
    return path


class Log3:
    """An fmi3LogMessageCallback recording (status, category, message)."""

    def __init__(self):
        self.messages = []
        self.callback = fmi3LogMessageCallback(self._log)

    def _log(self, env, status, category, message):
        dec = lambda b: b.decode("utf-8", "replace") if b else ""  # noqa: E731
        self.messages.append((STATUS[status] if 0 <= status < 5 else str(status), dec(category), dec(message)))


@pytest.mark.parametrize("model", ALL_MODELS)
def test_fmpy_validate_fmi3(model):
    fmu = fmu3_path(model)
    fmpy = str(pathlib.Path(sys.executable).parent / "fmpy")
    p = subprocess.run([fmpy, "validate", str(fmu)], capture_output=True, text=True, timeout=120)
    out = p.stdout + p.stderr
    print(out)
    assert p.returncode == 0, f"fmpy validate {fmu} exited {p.returncode}:\n{out}"
    assert [x.strip() for x in out.splitlines() if x.strip()] == ["No problems found."], out
    md = read_model_description(str(fmu), validate=True, validate_variable_names=True, validate_model_structure=True)
    assert md.fmiVersion == "3.0" and md.coSimulation.modelIdentifier == model


@pytest.mark.parametrize("model", ALL_MODELS)
def test_simulate_fmu_alone_equals_fmi2(model):
    r3 = simulate_fmu(str(fmu3_path(model)), fmi_type="CoSimulation")
    r2 = simulate_fmu(str(fmu_path(model)), fmi_type="CoSimulation")
    assert r3.dtype.names == r2.dtype.names and len(r3) == len(r2) > 100
    for name in r3.dtype.names:
        a, b = np.asarray(r3[name], dtype=float), np.asarray(r2[name], dtype=float)
        assert np.all(np.isfinite(a)), f"{model}.{name}"
        assert np.array_equal(a, b), f"{model}.{name}: FMI 3.0 and 2.0 differ by {np.max(np.abs(a - b))}"
    print(f"{model}: {len(r3)} rows x {len(r3.dtype.names)} columns, identical")


@pytest.fixture(scope="module")
def unzipped3():
    dirs = {m: extract(str(fmu3_path(m))) for m in ("NomotoShip", "CourseController", "HeadingReference")}
    yield dirs
    for d in dirs.values():
        shutil.rmtree(d, ignore_errors=True)


@pytest.mark.parametrize("law", [1, 2, 3])
def test_closed_loop_fmi3_is_bit_identical_to_fmi2(law, unzipped3):
    log = Log3()
    m3, s3 = paper.run(str(FMU3_DIR), law, unzip_dirs=unzipped3, log_message=log.callback, names=f"f3law{law}-")
    m2, s2 = paper.run(str(FMU_DIR), law, names=f"f2law{law}-")
    assert len(s3) == len(s2) == 15001
    differing = sum(1 for a, b in zip(s3, s2) if a != b)
    print(f"law {law}: FMI 3.0 yaw-rate RMSE {m3['yaw_rate_rmse']:.9f}, FMI 2.0 {m2['yaw_rate_rmse']:.9f}, "
          f"{differing} of {len(s3)} samples differ")
    assert differing == 0 and m3 == m2
    assert not [m for m in log.messages if m[0] != "OK"], log.messages


def instance3(model, log, name="i3"):
    path = fmu3_path(model)
    md = read_model_description(str(path))
    d = extract(str(path))
    s = FMU3Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=model, instanceName=name)
    s.instantiate(logMessage=log.callback)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    return s, vr, d


def test_fmu_states_serialized_replay_identically():
    log = Log3()
    s, vr, d = instance3("NomotoShip", log)
    try:
        s.enterInitializationMode(startTime=0.0, stopTime=20.0)
        s.exitInitializationMode()
        out = [vr["heading"], vr["yaw_rate"], vr["rudder_angle"]]
        for k in range(500):
            s.setFloat64([vr["rudder_command"]], [0.1 * math.sin(0.01 * k)])
            s.doStep(k * 0.01, 0.01)
        state = s.getFMUState()
        blob = s.serializeFMUState(state)
        s.freeFMUState(state)

        def run():
            for k in range(500, 1000):
                s.setFloat64([vr["rudder_command"]], [0.1 * math.sin(0.01 * k)])
                s.doStep(k * 0.01, 0.01)
            return s.getFloat64(out)

        first = run()
        state = s.deserializeFMUState(blob)
        s.setFMUState(state)
        assert s.getFloat64(out) != first
        assert run() == first
        s.freeFMUState(state)
        assert len(blob) > 20 and blob[:8] == b"HLMSFMU2"
    finally:
        s.terminate()
        s.freeInstance()
        shutil.rmtree(d, ignore_errors=True)


def test_refusals_are_logged_through_the_fmi3_callback():
    from fmpy.fmi1 import FMICallException

    log = Log3()
    s, vr, d = instance3("NomotoShip", log)
    try:
        s.enterInitializationMode(startTime=0.0)
        s.exitInitializationMode()
        with pytest.raises(FMICallException):
            s.setFloat64([vr["K"]], [-1.0])  # a fixed parameter after initialization
        assert any(m[0] == "ERROR" and m[1] == "logStatusError" and "'K' is a fixed parameter" in m[2]
                   for m in log.messages), log.messages
        s.reset()
        with pytest.raises(FMICallException):
            s.setFloat64([vr["rudder_command"]], [float("nan")])
        assert "values must be finite" in log.messages[-1][2]
        s.reset()
        with pytest.raises(FMICallException):
            s.enterStepMode()
        assert "no Event Mode" in log.messages[-1][2], log.messages[-1]
    finally:
        s.freeInstance()
        shutil.rmtree(d, ignore_errors=True)


def test_model_exchange_is_refused_with_a_message():
    log = Log3()
    path = fmu3_path("NomotoShip")
    md = read_model_description(str(path))
    d = extract(str(path))
    try:
        lib = ctypes.CDLL(str(pathlib.Path(d) / "binaries" / "x86_64-linux" / "NomotoShip.so"))
        f = lib.fmi3InstantiateModelExchange
        f.restype = ctypes.c_void_p
        f.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p, ctypes.c_bool, ctypes.c_bool,
                      ctypes.c_void_p, fmi3LogMessageCallback]
        assert f(b"me", md.guid.encode(), None, False, False, None, log.callback) is None
        assert log.messages and "Co-Simulation FMU only" in log.messages[-1][2], log.messages
    finally:
        shutil.rmtree(d, ignore_errors=True)

