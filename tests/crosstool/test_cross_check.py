"""FMI Cross-Check artefacts of every FMU (modelica/fmi-cross-check rules), as
written by `cargo run --release --example cross_check` into
target/cross-check/fmus/2.0/cs/linux64/helmsman/<version>/<Model>/:

- fmpy's own checker of exported FMUs (`fmpy.cross_check.validate_vendor_repo.
  validate_test_fmu`) reports no problem, and the files follow the rules' CSV
  appendix (quoted header, time first and monotonic, ≤ 1 MB, ≤ 10 variables,
  input names = the FMU's inputs, reference names = its outputs);
- fmpy re-simulates each FMU alone with `_in.csv` and the `_ref.opt` timing
  (communication step = StepSize) and `fmpy.cross_check.validate_result`
  accepts the result against our `_ref.csv` — and, stricter, the two agree
  sample by sample to round-off;
- as fmpy's cross-check runner (`python -m fmpy.cross_check --simulate`)
  drives an FMU — `simulate_fmu` given only StepSize and StopTime, so for
  Co-Simulation the communication step is the DefaultExperiment's stepSize
  doubled until at most 1000 steps remain — `validate_result` still accepts
  the result, except for the controller's tuning states, which belong to a law
  sampled at the communication step (its ReadMe.md says so).

Input semantics (the example's doc comment has the detail): the inputs at a
communication point t_k are the linear interpolation of `_in.csv` at t_k,
right-hand values at repeated time stamps, held over the step (the FMUs cannot
interpolate inputs); outputs are read after each doStep, before the next
inputs are set. That is what fmpy's `simulate_fmu` does, and the input files
put every break point and jump on the communication grid, so no importer has
to add communication points.

A missing artefact or FMU is a failure, never a skip.
"""

import math
import pathlib
import tomllib
import warnings

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.cross_check.validate_vendor_repo import read_csv as read_checked_csv
from fmpy.cross_check.validate_vendor_repo import validate_test_fmu
from fmpy.util import read_csv, read_ref_opt_file

from conftest import FMU_DIR, MODELS, ROOT, fmu_path

# fmpy 0.3.32 imports scipy.ndimage.filters, deprecated (not removed) in SciPy 1.x.
pytestmark = pytest.mark.filterwarnings("ignore:Please import:DeprecationWarning")

with warnings.catch_warnings():
    warnings.simplefilter("ignore", DeprecationWarning)
    from fmpy.cross_check import validate_result

VERSION = tomllib.loads((ROOT / "Cargo.toml").read_text())["workspace"]["package"]["version"]
XC_DIR = FMU_DIR.parent / "cross-check" / "fmus" / "2.0" / "cs" / "linux64" / "helmsman" / VERSION
MAX_BYTES = 1 << 20
# Strict agreement of fmpy's re-simulation with the reference: round-off only
# (fmpy passes step sizes (k+1)·h − k·h, which differ from h in the last bits).
REL_TOL = 1e-10
# Variables whose values depend on the communication step by design: the
# Lagrangian factors H1', H2' of the controller's tuning law (33), integrated
# once per sample with the sample time = the communication step.
SAMPLED_STATES = {"CourseController": ["alpha1", "alpha2", "beta1", "beta2"]}
# Every FMU of the project: the ones the suite always expects, plus any other built one.
ALL_MODELS = MODELS + sorted(p.stem for p in FMU_DIR.glob("*.fmu") if p.stem not in MODELS)


def model_dir(model):
    d = XC_DIR / model
    if not d.is_dir():
        pytest.fail(f"{d} is missing: run `cargo run --release --example cross_check`")
    return d


def files(model):
    d = model_dir(model)
    return {
        "fmu": d / f"{model}.fmu",
        "in": d / f"{model}_in.csv",
        "ref": d / f"{model}_ref.csv",
        "opt": d / f"{model}_ref.opt",
        "readme": d / "ReadMe.md",
    }


def causality(model, kind):
    md = read_model_description(str(fmu_path(model)))
    return [v.name for v in md.modelVariables if v.causality == kind]


def check_csv_text(path):
    """The CSV rules of the cross-check appendix that a reader does not enforce."""
    assert path.stat().st_size <= MAX_BYTES, f"{path} is larger than 1 MB"
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    assert all(len(h) > 2 and h.startswith('"') and h.endswith('"') for h in header), f"{path}: unquoted header"
    names = [h[1:-1] for h in header]
    assert names[0] == "time", f"{path}: the first column is {names[0]}, not time"
    rows = []
    for i, line in enumerate(lines[1:], start=2):
        cells = line.split(",")
        assert len(cells) == len(names), f"{path}:{i}: {len(cells)} cells, header has {len(names)}"
        assert all(c and not c.startswith('"') for c in cells), f"{path}:{i}: empty or quoted number"
        row = [float(c) for c in cells]
        assert all(math.isfinite(x) for x in row), f"{path}:{i}: non-finite number"
        rows.append(row)
    times = [r[0] for r in rows]
    assert all(b >= a for a, b in zip(times, times[1:])), f"{path}: time is not monotonic"
    return names, rows


def on_grid(t, start, step):
    k = (t - start) / step
    return abs(k - round(k)) < 1e-9 * max(1.0, abs(k))


def test_every_built_fmu_has_cross_check_artefacts():
    built = sorted(p.stem for p in FMU_DIR.glob("*.fmu"))
    for m in MODELS:
        fmu_path(m)  # fails when one is missing
    if not XC_DIR.is_dir():
        pytest.fail(f"{XC_DIR} is missing: run `cargo run --release --example cross_check`")
    written = sorted(p.name for p in XC_DIR.iterdir() if p.is_dir())
    assert written == built, f"cross-check folders {written} differ from the built FMUs {built}"


@pytest.mark.parametrize("model", ALL_MODELS)
def test_fmpy_validate_test_fmu_reports_no_problem(model):
    problems = validate_test_fmu(str(model_dir(model)))
    assert problems == [], "\n".join(problems)


@pytest.mark.parametrize("model", ALL_MODELS)
def test_artefacts_follow_the_rules(model):
    f = files(model)
    for key in ("fmu", "ref", "opt", "readme"):
        assert f[key].is_file(), f"{f[key]} is missing"
    assert f["fmu"].read_bytes() == fmu_path(model).read_bytes(), f"{f['fmu']} is stale: rerun the example"
    # What fmpy's cross-check runner checks before it simulates.
    read_model_description(str(f["fmu"]), validate=True, validate_variable_names=True)

    opts = read_ref_opt_file(str(f["opt"]))
    start, stop, step = opts["StartTime"], opts["StopTime"], opts["StepSize"]
    assert step > 0 and on_grid(stop, start, step), opts
    interval = opts["OutputIntervalLength"]
    assert on_grid(interval, 0.0, step), f"OutputIntervalLength {interval} is not a multiple of StepSize {step}"
    md = read_model_description(str(f["fmu"]))
    de = md.defaultExperiment
    assert (float(de.startTime), float(de.stopTime), float(de.stepSize)) == (start, stop, step), \
        "the _ref.opt timing is not the FMU's DefaultExperiment"

    inputs, outputs = causality(model, "input"), causality(model, "output")
    names, rows = check_csv_text(f["ref"])
    assert 1 <= len(names) - 1 <= 10, f"{len(names) - 1} reference variables (the rules recommend at most 10)"
    assert set(names[1:]) <= set(outputs), f"reference variables that are not outputs: {set(names[1:]) - set(outputs)}"
    assert len(rows) <= 1000, f"{len(rows)} reference rows: fmpy's cross-check report flags more than 1000"
    times = [r[0] for r in rows]
    assert times[0] == start and math.isclose(times[-1], stop), f"the reference spans {times[0]}..{times[-1]}"
    assert all(math.isclose(b - a, interval, rel_tol=1e-6) for a, b in zip(times, times[1:])), \
        "reference samples are not OutputIntervalLength apart"
    read_checked_csv(str(f["ref"]), variable_names=outputs)

    if inputs:
        assert f["in"].is_file(), f"{model} has inputs {inputs}: {f['in']} is missing"
        names, rows = check_csv_text(f["in"])
        assert sorted(names[1:]) == sorted(inputs), f"input columns {names[1:]} are not the inputs {inputs}"
        times = [r[0] for r in rows]
        assert times[0] <= start and times[-1] >= stop, f"the inputs span only {times[0]}..{times[-1]}"
        off = [t for t in times if not on_grid(t, start, step)]
        assert not off, f"input break points off the communication grid: {off[:5]}"
        read_checked_csv(str(f["in"]), variable_names=inputs)
    else:
        assert not f["in"].exists(), f"{model} has no inputs but {f['in']} exists"


def resimulate(model, **timing):
    f = files(model)
    reference = read_checked_csv(str(f["ref"]))
    inputs = read_csv(str(f["in"])) if f["in"].is_file() else None
    result = simulate_fmu(str(f["fmu"]), input=inputs, output=list(reference.dtype.names[1:]), **timing)
    return reference, result


@pytest.mark.parametrize("model", ALL_MODELS)
def test_fmpy_resimulation_with_ref_opt_matches_the_reference(model):
    opts = read_ref_opt_file(str(files(model)["opt"]))
    start, stop, step = opts["StartTime"], opts["StopTime"], opts["StepSize"]
    reference, result = resimulate(model, start_time=start, stop_time=stop, output_interval=step,
                                   relative_tolerance=opts["RelTol"])
    problem = validate_result(result=result, reference=reference, t_start=start, t_stop=stop)
    assert problem is None, f"{model}: {problem}"

    # Stricter: the result at every reference time, variable by variable.
    t = result["time"]
    assert len(t) == round((stop - start) / step) + 1, f"fmpy took {len(t) - 1} steps"
    worst = {}
    for row in reference:
        k = round((row["time"] - start) / step)
        assert math.isclose(t[k], row["time"], rel_tol=1e-12, abs_tol=1e-12), (t[k], row["time"])
        for name in reference.dtype.names[1:]:
            worst[name] = max(worst.get(name, 0.0), abs(float(result[name][k]) - float(row[name])))
    print(f"{model}: fmpy vs _ref.csv, max |difference| per variable: {worst}")
    for name, d in worst.items():
        scale = max(1.0, float(np.max(np.abs(reference[name]))))
        assert d <= REL_TOL * scale, f"{model}.{name}: fmpy and the reference differ by {d:e}"


@pytest.mark.parametrize("model", ALL_MODELS)
def test_fmpy_cross_check_runner_timing_still_validates(model):
    """fmpy's cross-check runner passes StepSize as `step_size`, which only the
    Model Exchange solver uses: the Co-Simulation run steps with the default
    output interval instead (0.16 s for 150 s at stepSize 0.01), adding
    communication points at input jumps. The reference must still pass the
    epsilon band of validate_result, but for the controller's tuning states
    (SAMPLED_STATES), whose sample time is the communication step."""
    opts = read_ref_opt_file(str(files(model)["opt"]))
    reference, result = resimulate(model, step_size=opts["StepSize"], stop_time=opts["StopTime"], validate=False)
    steps = len(result) - 1
    assert steps < round((opts["StopTime"] - opts["StartTime"]) / opts["StepSize"]), "expected coarser steps"
    keep = [n for n in reference.dtype.names if n not in SAMPLED_STATES.get(model, [])]
    assert len(keep) > 1
    problem = validate_result(result=result, reference=reference[keep], t_start=opts["StartTime"],
                              t_stop=opts["StopTime"])
    assert problem is None, f"{model} with fmpy's cross-check timing ({steps} steps): {problem}"


# --------------------------------------------------------------------------- the FMI 3.0 tree

XC3_DIR = FMU_DIR.parent / "cross-check" / "fmus" / "3.0" / "cs" / "x86_64-linux" / "helmsman" / VERSION


def model_dir3(model):
    d = XC3_DIR / model
    if not d.is_dir():
        pytest.fail(f"{d} is missing: run `cargo run --release --example cross_check`")
    return d


def test_fmi3_tree_has_every_built_fmu():
    built = sorted(p.stem for p in (FMU_DIR / "fmi3").glob("*.fmu"))
    assert built == sorted(ALL_MODELS), f"FMI 3.0 archives {built}"
    if not XC3_DIR.is_dir():
        pytest.fail(f"{XC3_DIR} is missing: run `cargo run --release --example cross_check`")
    assert sorted(p.name for p in XC3_DIR.iterdir() if p.is_dir()) == built


@pytest.mark.parametrize("model", ALL_MODELS)
def test_fmi3_fmpy_validate_test_fmu_reports_no_problem(model):
    d = model_dir3(model)
    assert (d / f"{model}.fmu").read_bytes() == (FMU_DIR / "fmi3" / f"{model}.fmu").read_bytes(), "stale FMU"
    md = read_model_description(str(d / f"{model}.fmu"), validate=True, validate_variable_names=True)
    assert md.fmiVersion == "3.0"
    problems = validate_test_fmu(str(d))
    assert problems == [], "\n".join(problems)


@pytest.mark.parametrize("model", ALL_MODELS)
def test_fmi3_resimulation_with_ref_opt_matches_the_reference(model):
    """fmpy re-simulates the FMI 3.0 FMU with the tree's inputs and timing:
    validate_result accepts it, and it equals the FMI 2.0 re-simulation
    exactly (the same library, driven through the other interface)."""
    d = model_dir3(model)
    opts = read_ref_opt_file(str(d / f"{model}_ref.opt"))
    start, stop, step = opts["StartTime"], opts["StopTime"], opts["StepSize"]
    reference = read_checked_csv(str(d / f"{model}_ref.csv"))
    in_csv = d / f"{model}_in.csv"
    inputs = read_csv(str(in_csv)) if in_csv.is_file() else None
    kw = dict(input=inputs, output=list(reference.dtype.names[1:]), start_time=start, stop_time=stop,
              output_interval=step, relative_tolerance=opts["RelTol"])
    result = simulate_fmu(str(d / f"{model}.fmu"), **kw)
    problem = validate_result(result=result, reference=reference, t_start=start, t_stop=stop)
    assert problem is None, f"{model}: {problem}"
    result2 = simulate_fmu(str(model_dir(model) / f"{model}.fmu"), **kw)
    for name in result.dtype.names:
        assert np.array_equal(result[name], result2[name]), f"{model}.{name}: FMI 3.0 and 2.0 runs differ"
