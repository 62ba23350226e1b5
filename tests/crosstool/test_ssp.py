"""target/fmu/CourseKeeping.ssp (written by build.rs, build/ssp.rs): an SSP 1.0
archive of the paper scenario. Its SystemStructure.ssd validates against the
SSP 1.0 schemas (pyssp-standard, and fmpy's copy when it reads it), describes
exactly the paper scenario, and runs in two SSP importers:

- fmpy's `simulate_ssp`: Jacobi coupling (every FMU steps with the inputs
  passed on after the previous step) whose connector values all start at 0.0
  and are not read after initialisation, so the first step sees 0 on every
  connected input; each result row holds the values after the step, stamped
  with the step's start time (15 000 rows for 0–150 s, the t = 0 values are not
  in it). It ignores the SSD's parameter bindings unless given a parameter set.
- libcosim's `CosimExecution.from_ssp_file`: the same fixed-step algorithm as
  for OspSystemStructure.xml (Jacobi after a fixed-point initialisation,
  cosim_helpers), base step 0.01 s from the SSD's OSP annotation, parameter
  bindings applied as initial values; its run equals the OSP run exactly.
"""

import math
import re
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import ParameterSet, read_ssd
from pyssp_standard.ssd import SSD

from conftest import FMU_DIR, fmu_path
from cosim_helpers import (
    MODELS,
    N_SAMPLES,
    OSP_CONFIG,
    SSP_PATH,
    assert_spec_metrics,
    max_diff,
    paper_connections,
    read_zip,
    run_osp,
    run_ssp,
    write_zip,
)

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}


def ssp_path():
    if not SSP_PATH.is_file():
        pytest.fail(f"{SSP_PATH} is missing: run `cargo build --release` first (build.rs writes it)")
    return SSP_PATH


def ssd_text(path=None):
    return read_zip(path or ssp_path())["SystemStructure.ssd"].decode("utf-8")


def with_law(tmp_path, law):
    """A copy of the archive whose controller parameter set says `law`."""
    files = read_zip(ssp_path())
    text = files["SystemStructure.ssd"].decode("utf-8")
    pattern = r'(<ssv:Parameter name="law"[^>]*>\s*<ssv:Integer value=")1("/>)'
    assert len(re.findall(pattern, text)) == 1
    files["SystemStructure.ssd"] = re.sub(pattern, rf"\g<1>{law}\g<2>", text).encode("utf-8")
    path = tmp_path / f"CourseKeeping_law{law}.ssp"
    write_zip(path, files)
    return path


@pytest.fixture(scope="module")
def osp_run():
    return run_osp(OSP_CONFIG)


@pytest.fixture(scope="module")
def libcosim_ssp_run():
    return run_ssp(ssp_path())


# --------------------------------------------------------------------------- the archive


def test_archive_layout():
    with zipfile.ZipFile(ssp_path()) as z:
        infos = z.infolist()
        names = [i.filename for i in infos]
        assert names == ["SystemStructure.ssd"] + [f"resources/{m}.fmu" for m in MODELS.values()]
        # Deterministic: fixed timestamps, and the FMUs are the packaged ones.
        assert {i.date_time for i in infos} == {(1980, 1, 1, 0, 0, 0)}
        for m in MODELS.values():
            assert z.read(f"resources/{m}.fmu") == fmu_path(m).read_bytes(), f"resources/{m}.fmu is stale"


def test_ssd_validates_against_the_ssp_1_0_schema(tmp_path):
    ssd = tmp_path / "SystemStructure.ssd"
    ssd.write_text(ssd_text())
    with SSD(ssd) as s:
        s.__check_compliance__()  # raises on any schema violation (XSD 1.1 form of SSP 1.0, with ssv:ParameterSet)
        assert (s.name, s.version) == ("CourseKeeping", "1.0")
    read_ssd(str(ssp_path()))  # fmpy validates against its own copy of the SSP 1.0 XSD
    # The check is live: a Component without its required source, or a
    # non-numeric Real in an inline parameter set, fails it.
    for i, (old, new) in enumerate([('source="resources/NomotoShip.fmu"', ""),
                                    ('<ssv:Real value="-0.95"', '<ssv:Real value="minus one"')]):
        assert old in ssd_text()
        broken = tmp_path / f"broken{i}.ssd"
        broken.write_text(ssd_text().replace(old, new, 1))
        with pytest.raises(Exception):
            with SSD(broken) as s:
                s.__check_compliance__()


def test_ssd_is_the_paper_scenario():
    root = ET.fromstring(ssd_text())
    system = root.find("ssd:System", NS)
    comps = {c.get("name"): c for c in system.findall("ssd:Elements/ssd:Component", NS)}
    assert list(comps) == list(MODELS)
    declared_units = {u.get("name") for u in root.findall("ssd:Units/ssc:Unit", NS)}
    for inst, model in MODELS.items():
        comp = comps[inst]
        assert comp.get("source") == f"resources/{model}.fmu"
        md = read_model_description(str(fmu_path(model)))
        variables = {v.name: v for v in md.modelVariables}
        # One connector per output and per connected input, typed and with the
        # FMU's unit (an unconnected input keeps its start value).
        connectors = {c.get("name"): c for c in comp.findall("ssd:Connectors/ssd:Connector", NS)}
        connected = {c.get("endConnector") for c in system.findall("ssd:Connections/ssd:Connection", NS)
                     if c.get("endElement") == inst}
        interface = {v.name for v in md.modelVariables
                     if v.causality == "output" or (v.causality == "input" and v.name in connected)}
        assert set(connectors) == interface, (inst, set(connectors) ^ interface)
        for name, c in connectors.items():
            v = variables[name]
            (typed,) = list(c)
            assert c.get("kind") == v.causality and typed.tag == f"{{{NS['ssc']}}}{v.type}", (inst, name)
            assert typed.get("unit") == v.unit, (inst, name, typed.get("unit"), v.unit)
            assert v.unit is None or v.unit in declared_units
        # One parameter set: every parameter at its start value (the paper scenario).
        sets = comp.findall("ssd:ParameterBindings/ssd:ParameterBinding/ssd:ParameterValues/ssv:ParameterSet", NS)
        assert len(sets) == 1 and sets[0].get("name") == "paper-scenario"
        params = {p.get("name"): p[0] for p in sets[0].findall("ssv:Parameters/ssv:Parameter", NS)}
        expected = {v.name for v in md.modelVariables if v.causality == "parameter"}
        assert set(params) == expected, (inst, set(params) ^ expected)
        set_units = {u.get("name") for u in sets[0].findall("ssv:Units/ssc:Unit", NS)}
        for name, typed in params.items():
            v = variables[name]
            assert typed.tag == f"{{{NS['ssv']}}}{v.type}", (inst, name)
            value = typed.get("value")
            if v.type == "Real":
                assert float(value) == float(v.start), (inst, name, value, v.start)
                assert typed.get("unit") == v.unit and (v.unit is None or v.unit in set_units), (inst, name)
            elif v.type == "Integer":
                assert int(value) == int(v.start), (inst, name, value, v.start)
            else:
                assert value == v.start, (inst, name, value, v.start)
    connections = {(f"{c.get('startElement')}.{c.get('startConnector')}",
                    f"{c.get('endElement')}.{c.get('endConnector')}")
                   for c in system.findall("ssd:Connections/ssd:Connection", NS)}
    assert connections == paper_connections()
    de = root.find("ssd:DefaultExperiment", NS)
    assert (float(de.get("startTime")), float(de.get("stopTime"))) == (0.0, 150.0)
    (fixed,) = de.findall("ssd:Annotations/ssc:Annotation[@type='com.opensimulationplatform']"
                          "/osp:Algorithm/osp:FixedStepAlgorithm", NS)
    assert float(fixed.get("baseStepSize")) == 0.01


# --------------------------------------------------------------------------- fmpy


def fmpy_parameter_set(path):
    """The SSD's component parameter sets as the one set fmpy's simulate_ssp
    takes (names prefixed with the component). fmpy sets a Boolean as
    `value != 0.0`, which is True for the text "false": pass 0.0 / 1.0."""
    ssd = read_ssd(str(path))
    out = ParameterSet(name="paper-scenario")
    for comp in ssd.system.elements:
        for binding in comp.parameterBindings:
            for ps in binding.parameterValues:
                for p in ps.parameters:
                    if p.type == "Boolean":
                        p.value = {"true": 1.0, "false": 0.0}[p.value]
                    p.name = f"{comp.name}.{p.name}"
                    out.parameters.append(p)
    return out


def fmpy_run(path):
    result = simulate_ssp(str(path), start_time=0.0, stop_time=150.0, step_size=0.01,
                          parameter_set=fmpy_parameter_set(path))
    columns = ["ship.heading", "ship.yaw_rate", "ship.rudder_angle", "controller.rudder_command",
               "reference.heading_desired", "reference.yaw_rate_desired"]
    return result, [tuple(float(x) for x in row) for row in zip(result["time"], *(result[c] for c in columns))]


def test_fmpy_simulate_ssp(libcosim_ssp_run):
    result, samples = fmpy_run(ssp_path())
    assert len(samples) == N_SAMPLES - 1 and samples[0][0] == 0.0 and samples[-1][0] == pytest.approx(149.99)
    assert all(math.isfinite(x) for s in samples for x in s)
    # Row k holds the values at t_(k+1): the open-loop reference shows it exactly.
    ref = np.array([s[5] for s in samples])
    exact = np.array([s[5] for s in libcosim_ssp_run[1:]])
    assert np.max(np.abs(ref - exact)) < 1e-12
    shifted = [(libcosim_ssp_run[k + 1][0], *s[1:]) for k, s in enumerate(samples)]
    diff, where = max_diff(shifted, libcosim_ssp_run[1:])
    print(f"fmpy simulate_ssp: {len(samples)} rows; max |fmpy − libcosim| = {diff:.3e} at {where} "
          f"(zero initial exchange, see the module docstring)")
    assert_spec_metrics(samples, 1, "fmpy simulate_ssp")


def test_fmpy_applies_the_ssd_parameter_set(tmp_path):
    _, law1 = fmpy_run(ssp_path())
    _, law2 = fmpy_run(with_law(tmp_path, 2))
    assert max_diff(law1, law2)[0] > 1e-3, "the changed law did not reach the controller"
    assert_spec_metrics(law2, 2, "fmpy simulate_ssp")


# --------------------------------------------------------------------------- libcosim


def test_libcosim_ssp_run_equals_its_osp_run(libcosim_ssp_run, osp_run):
    assert len(libcosim_ssp_run) == N_SAMPLES
    diff, where = max_diff(libcosim_ssp_run, osp_run)
    print(f"max |libcosim SSP − libcosim OSP| = {diff:.3e}")
    assert libcosim_ssp_run == osp_run
    assert_spec_metrics(libcosim_ssp_run, 1, "libcosim SSP")


@pytest.mark.parametrize("law", [2, 3])
def test_libcosim_applies_the_ssd_parameter_set(tmp_path, law):
    """A copy with `law` changed in the controller's parameter set equals the
    OSP system structure with that law."""
    text = OSP_CONFIG.read_text()
    old = '<InitialValue variable="law"><Integer value="1"/></InitialValue>'
    text = text.replace(old, old.replace('value="1"', f'value="{law}"'))
    for m in MODELS.values():
        text = text.replace(f"../../target/fmu/{m}.fmu", (FMU_DIR / f"{m}.fmu").resolve().as_uri())
    config = tmp_path / "OspSystemStructure.xml"
    config.write_text(text)
    cosim_ssp = run_ssp(with_law(tmp_path, law))
    assert cosim_ssp == run_osp(config)
    assert_spec_metrics(cosim_ssp, law, "libcosim SSP")
