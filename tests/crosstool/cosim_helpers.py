"""Helpers of the libcosim and SSP tests: running an OSP/SSP system in libcosim
(libcosimpy) with a time-series observer, running the Rust master
(`helmsman simulate`), the paper scenario's connections, and the OSP-IS files.

Samples are tuples in the CSV column order of helpers.COLUMNS:
(time, heading, yaw_rate, rudder_angle, rudder_command, heading_desired,
yaw_rate_desired).

libcosim's conventions (libcosim 0.11.2 inside libcosimpy 0.0.6, its
fixed-step algorithm), which decide how it compares with our masters:

- Times are integer nanoseconds: 0.01 s is 10 000 000 ns, the run ends at
  150 000 000 000 ns, sample k is at k * 10 000 000 ns exactly.
- Initialisation: fmi2SetupExperiment and fmi2EnterInitializationMode for all
  FMUs, then N = (number of FMUs) sweeps of "set the pending inputs, read the
  outputs, pass every connection on", then fmi2ExitInitializationMode, one more
  read and pass. The connections are thus propagated to a fixed point at t0:
  the controller sees ψ(0), ψ_d(0), … and the ship's first step already uses
  δ_c(0) computed from them (what our Gauss-Seidel master does at t0).
- Stepping: every FMU steps from t_k with the inputs passed on after the
  previous step, then all outputs are read and passed on (Jacobi: one step of
  lag through the controller's direct feedthrough).
- The time-series observer records the outputs read after each step (and,
  as step 0, those read after initialisation), i.e. before the next inputs
  are set: like our Jacobi master's recording.

So libcosim equals our Jacobi master except at t0, where the Jacobi master
reads δ_c before any input was set (from the controller's input start values,
all 0, so δ_c = 0). Starting the controller's six inputs at the values their
sources have at t0 (`--set controller.heading=…`) makes the Jacobi master's
first δ_c the fixed point too; then the two agree to round-off.
"""

import csv
import ctypes
import itertools
import math
import pathlib
import subprocess
import tomllib
import xml.etree.ElementTree as ET
import zipfile

import pytest
from fmpy import read_model_description
from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy._internal import libcosimc

from conftest import FMU_DIR, ROOT, fmu_path
from helpers import COLUMNS

HELMSMAN = ROOT / "target" / "release" / "helmsman"
OSP_DIR = ROOT / "examples" / "osp"
OSP_CONFIG = OSP_DIR / "OspSystemStructure.xml"
SSP_PATH = FMU_DIR / "CourseKeeping.ssp"
MODELS = {"ship": "NomotoShip", "controller": "CourseController", "reference": "HeadingReference"}
NS_OSP_SYSTEM = "http://opensimulationplatform.com/MSMI/OSPSystemStructure"
NS_OSP_MODEL = "https://open-simulation-platform.com/OspModelDescription/1.0.0"

STEP_NS = 10_000_000
T_END_NS = 150_000_000_000
N_SAMPLES = 15001  # t = 0, 0.01, …, 150 s

# SPEC §4: law -> (yaw-rate RMSE [rad/s], max |δ_c| [deg]).
EXPECTED = {1: (0.003189, 18.07), 2: (0.003215, 18.58), 3: (0.003652, 25.93)}
LAW_NAMES = {1: "svm", 2: "pd", 3: "idc"}

# The six recorded signals as (instance, variable), in COLUMNS order.
SIGNALS = [(c.split(".")[0], c.split(".")[1]) for c in (
    "ship.heading", "ship.yaw_rate", "ship.rudder_angle", "controller.rudder_command",
    "reference.heading_desired", "reference.yaw_rate_desired")]

# libcosim logs to the console; keep it to errors. (Its FMI Library still logs
# one unfounded error per FMU: "Start attribute is required for this
# causality, variability and initial combination" for the `time` variable,
# whose causality="independent" forbids a start value in FMI 2.0; fixed in FMI
# Library PR #129, after the version libcosim 0.11.2 bundles.)
log_output_level(CosimLogLevel.ERROR)


def local(tag):
    """An element's tag without its namespace."""
    return tag.rsplit("}", 1)[-1]


# --------------------------------------------------------------------------- the paper scenario


def paper_connections():
    """The connections of Scenario::paper() (examples/paper.toml, which a Rust test
    keeps equal to it) as a set of ("instance.output", "instance.input")."""
    with open(ROOT / "examples" / "paper.toml", "rb") as f:
        scenario = tomllib.load(f)
    return {(c["from"], c["to"]) for c in scenario["connection"]}


def require_all_fmus():
    for model in MODELS.values():
        fmu_path(model)  # fails (never skips) when one is missing


# --------------------------------------------------------------------------- libcosim


def libcosim_version():
    """(major, minor, patch) of the libcosim inside libcosimpy."""

    class Version(ctypes.Structure):
        _fields_ = [("major", ctypes.c_int), ("minor", ctypes.c_int), ("patch", ctypes.c_int)]

    get = libcosimc().cosim_libcosim_version
    get.restype = Version
    v = get()
    return (v.major, v.minor, v.patch)


def _real_samples(observer, slave, vr, count):
    """All `count` samples of one Real variable from step 0 on.

    libcosimpy's `time_series_real_samples` trims its result by counting step
    numbers equal to 0, which also drops a sample when the initial one (step
    0) is among them; so the C function is called directly."""
    get = libcosimc().cosim_observer_slave_get_real_samples
    get.restype = ctypes.c_int64
    values = (ctypes.c_double * count)()
    steps = (ctypes.c_int64 * count)()
    times = (ctypes.c_int64 * count)()
    n = get(observer.ptr(), ctypes.c_int(slave), ctypes.c_uint32(vr), ctypes.c_int64(0), ctypes.c_size_t(count),
            values, steps, times)
    assert n == count, f"libcosim returned {n} of {count} samples"
    assert list(steps) == list(range(count)), "samples are not steps 0, 1, 2, …"
    return list(times), list(values)


def run_libcosim(execution, t_end_ns=T_END_NS):
    """Observes the six signals, simulates to `t_end_ns` and returns the samples
    (time in s from libcosim's integer nanoseconds)."""
    slaves = {s.name.decode(): s.index for s in execution.slave_infos()}
    assert set(slaves) == set(MODELS), slaves
    refs = {}
    for inst, var in SIGNALS:
        found = [v.reference for v in execution.slave_variables(slaves[inst]) if v.name.decode() == var]
        assert len(found) == 1, f"{inst}.{var}: {found}"
        refs[(inst, var)] = found[0]
    count = t_end_ns // STEP_NS + 1
    observer = CosimObserver.create_time_series(buffer_size=count + 10)
    assert execution.add_observer(observer)
    for inst, var in SIGNALS:
        assert observer.start_time_series(slaves[inst], refs[(inst, var)], CosimVariableType.REAL)
    assert execution.simulate_until(t_end_ns), "libcosim simulate_until failed"
    status = execution.status()
    assert status.current_time == t_end_ns and status.error_code == 0, (status.current_time, status.error_code)
    columns = []
    times = None
    for inst, var in SIGNALS:
        t, v = _real_samples(observer, slaves[inst], refs[(inst, var)], count)
        assert times is None or t == times
        times = t
        columns.append(v)
    assert times == [k * STEP_NS for k in range(count)], "libcosim's time grid is not k·10 ms"
    return [(t * 1e-9, *(c[k] for c in columns)) for k, t in enumerate(times)]


def run_osp(config):
    """libcosim on an OspSystemStructure.xml."""
    require_all_fmus()
    return run_libcosim(CosimExecution.from_osp_config_file(str(config)))


def run_ssp(path):
    """libcosim on an .ssp (step size from its OSP fixed-step annotation)."""
    return run_libcosim(CosimExecution.from_ssp_file(str(path)))


# --------------------------------------------------------------------------- the Rust master

_runs = itertools.count()


def helmsman(tmp_path, *args, extra=()):
    """`helmsman simulate ARGS --out X.csv`; returns the sample tuples (with the
    `extra` recorded columns appended)."""
    if not HELMSMAN.is_file():
        pytest.fail(f"{HELMSMAN} is missing: run `cargo build --release` first")
    out = pathlib.Path(tmp_path) / f"helmsman_{next(_runs)}.csv"
    cmd = [str(HELMSMAN), "simulate", *map(str, args), "--out", str(out)]
    for e in extra:
        cmd += ["--record", e]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, f"{cmd} failed ({p.returncode}): {p.stdout}{p.stderr}"
    with open(out, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        assert header == COLUMNS + list(extra), header
        return [tuple(float(x) for x in r) for r in reader]


def controller_inputs_at_t0(tmp_path, law=1):
    """{controller input: value of its connected source output at t0}, from the
    Rust master (its Jacobi CSV records the outputs before any input is set;
    the sources, ship and reference outputs, have no direct feedthrough)."""
    sources = sorted(src for src, dst in paper_connections() if dst.startswith("controller."))
    row0 = helmsman(tmp_path, "--law", LAW_NAMES[law], "--coupling", "jacobi", extra=sources)[0]
    values = dict(zip(sources, row0[len(COLUMNS):]))
    return {dst: values[src] for src, dst in paper_connections() if dst.startswith("controller.")}


def helmsman_like_libcosim(tmp_path, law=1):
    """The Rust master in Jacobi coupling, with the controller's inputs starting
    at their sources' t0 values: libcosim's initialisation (module docstring)."""
    sets = []
    for name, value in sorted(controller_inputs_at_t0(tmp_path, law).items()):
        sets += ["--set", f"{name}={value!r}"]
    return helmsman(tmp_path, "--law", LAW_NAMES[law], "--coupling", "jacobi", *sets)


# --------------------------------------------------------------------------- comparisons and metrics


def max_diff(a, b, columns=range(1, 7)):
    """Largest |a − b| over the signal columns, sample by sample, and where."""
    assert len(a) == len(b), (len(a), len(b))
    worst, where = 0.0, None
    for x, y in zip(a, b):
        for c in columns:
            d = abs(x[c] - y[c])
            if not d <= worst:  # NaN counts as worst
                worst, where = d, (x[0], COLUMNS[c])
    return worst, where


def max_time_diff(a, b):
    return max(abs(x[0] - y[0]) for x, y in zip(a, b))


def metrics(samples):
    """Yaw-rate RMSE [rad/s] and max |δ_c| [deg] (SPEC §4) of sample tuples."""
    n = len(samples)
    rmse = math.sqrt(sum((s[6] - s[2]) ** 2 for s in samples) / n)
    return rmse, math.degrees(max(abs(s[4]) for s in samples))


def assert_spec_metrics(samples, law=1, label=""):
    rmse, max_dc = metrics(samples)
    exp_rmse, exp_dc = EXPECTED[law]
    print(f"{label} law {law}: yaw-rate RMSE = {rmse:.6f} rad/s "
          f"(SPEC {exp_rmse}, {100 * (rmse / exp_rmse - 1):+.2f} %), "
          f"max|δc| = {max_dc:.3f} deg (SPEC {exp_dc}, {100 * (max_dc / exp_dc - 1):+.2f} %)")
    assert rmse == pytest.approx(exp_rmse, rel=0.03)
    assert max_dc == pytest.approx(exp_dc, rel=0.03)


# --------------------------------------------------------------------------- OSP files


def osp_model_description(model, folder=FMU_DIR):
    """The parsed <Model>_OspModelDescription.xml root (fails when missing)."""
    path = pathlib.Path(folder) / f"{model}_OspModelDescription.xml"
    if not path.is_file():
        pytest.fail(f"{path} is missing (build.rs copies it from examples/osp/)")
    return ET.parse(path).getroot()


def group_index(root):
    """{group name: element} of every variable group, nested ones included."""
    out = {}

    def walk(e):
        for g in e:
            if local(g.tag) != "Variable":
                out[g.get("name")] = g
                walk(g)

    walk(next(e for e in root if local(e.tag) == "VariableGroups"))
    return out


def group_variables(group):
    """The variables of a group, nested groups depth-first in document order."""
    out = []
    for e in group:
        out += [e.get("ref")] if local(e.tag) == "Variable" else group_variables(e)
    return out


def osp_connections(config):
    """The variable connections an OspSystemStructure.xml makes, groups expanded
    member by member, as a set of ("instance.output", "instance.input")."""
    root = ET.parse(config).getroot()
    base = pathlib.Path(config).parent
    models, causality = {}, {}
    for sim in root.iter(f"{{{NS_OSP_SYSTEM}}}Simulator"):
        fmu = (base / sim.get("source")).resolve()
        md = read_model_description(str(fmu))
        models[sim.get("name")] = md.modelName
        for v in md.modelVariables:
            causality[(sim.get("name"), v.name)] = v.causality
    pairs = []
    for conn in root.find(f"{{{NS_OSP_SYSTEM}}}Connections"):
        ends = list(conn)
        if local(conn.tag) == "VariableConnection":
            a, b = ((e.get("simulator"), e.get("name")) for e in ends)
            pairs.append((a, b))
        elif local(conn.tag) == "VariableGroupConnection":
            sides = []
            for e in ends:
                groups = group_index(osp_model_description(models[e.get("simulator")]))
                assert e.get("name") in groups, f"{e.get('simulator')} has no variable group {e.get('name')}"
                sides.append([(e.get("simulator"), v) for v in group_variables(groups[e.get("name")])])
            assert len(sides[0]) == len(sides[1]), f"groups of different size: {sides}"
            pairs += list(zip(*sides))
        else:
            raise AssertionError(f"unexpected connection element {conn.tag}")
    out = set()
    for a, b in pairs:
        if causality[a] != "output":
            a, b = b, a
        assert causality[a] == "output" and causality[b] == "input", (a, b)
        out.add((".".join(a), ".".join(b)))
    assert len(out) == len(pairs), "a connection is made twice"
    return out


# --------------------------------------------------------------------------- SSP files


def read_zip(path):
    with zipfile.ZipFile(path) as z:
        return {i.filename: z.read(i.filename) for i in z.infolist()}


def write_zip(path, files):
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in files.items():
            z.writestr(name, data)
