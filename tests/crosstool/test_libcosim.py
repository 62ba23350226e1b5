"""The three FMUs in OSP libcosim (libcosimpy 0.0.6, libcosim 0.11.2), the
maritime industry's co-simulation engine: examples/osp/OspSystemStructure.xml
(OSP-IS variable-group connections) against the Rust master in Jacobi
coupling, sample by sample, and against SPEC §4; the OSP-IS model descriptions
beside the FMUs.

libcosim's coupling is Jacobi after a fixed-point initialisation (see
cosim_helpers): it equals `helmsman simulate --coupling jacobi` (to 8e-14) once
the controller's inputs start at the t0 values of their sources. Without that,
the Jacobi master differs at t0 in δ_c(0) only (0, read before any input is
set, against libcosim's 0.3154 rad computed from ψ(0) = 10°); that one
different first rudder step then leaves differences of up to 6.5e-3 rad in
δ_c, 4.4e-3 rad in δ and 6e-5 rad in ψ.
"""

import importlib.metadata
import math
import xml.etree.ElementTree as ET

import pytest
from fmpy import read_model_description

from conftest import FMU_DIR, fmu_path
from cosim_helpers import (
    LAW_NAMES,
    MODELS,
    N_SAMPLES,
    NS_OSP_MODEL,
    NS_OSP_SYSTEM,
    OSP_CONFIG,
    OSP_DIR,
    assert_spec_metrics,
    controller_inputs_at_t0,
    helmsman,
    helmsman_like_libcosim,
    libcosim_version,
    local,
    max_diff,
    max_time_diff,
    osp_connections,
    osp_model_description,
    paper_connections,
    run_osp,
)

# OSP-IS 1.0 variable-group types used here, in the order the OSP-IS schema's
# sequences prescribe (VariableGroups and Generic alike).
OSP_IS_ORDER = ["Generic", "Force", "Torque", "Voltage", "Pressure", "LinearVelocity", "AngularVelocity", "Current",
                "VolumeFlowRate", "LinearDisplacement", "AngularDisplacement", "Charge", "Volume",
                "LinearAcceleration", "AngularAcceleration"]
# The physical quantity of each group type, as the unit of its variables.
OSP_IS_UNIT = {"AngularDisplacement": "rad", "AngularVelocity": "rad/s", "AngularAcceleration": "rad/s2"}


@pytest.fixture(scope="module")
def osp_run():
    """The committed OspSystemStructure.xml in libcosim (law 1)."""
    return run_osp(OSP_CONFIG)


def test_libcosim_versions():
    v = libcosim_version()
    print(f"libcosimpy {importlib.metadata.version('libcosimpy')}, libcosim {v}")
    assert importlib.metadata.version("libcosimpy") == "0.0.6"
    assert v >= (0, 11, 0)


# --------------------------------------------------------------------------- the system structure


def test_osp_system_structure_is_the_paper_scenario():
    root = ET.parse(OSP_CONFIG).getroot()
    assert root.tag == f"{{{NS_OSP_SYSTEM}}}OspSystemStructure" and root.get("version") == "0.1"
    q = lambda name: f"{{{NS_OSP_SYSTEM}}}{name}"  # noqa: E731
    assert float(root.findtext(q("StartTime"))) == 0.0
    assert float(root.findtext(q("BaseStepSize"))) == 0.01  # 10 000 000 ns in libcosim
    assert root.findtext(q("Algorithm")) == "fixedStep"
    sims = {s.get("name"): s for s in root.iter(q("Simulator"))}
    assert set(sims) == set(MODELS)
    for name, sim in sims.items():
        source = (OSP_DIR / sim.get("source")).resolve()
        assert source == fmu_path(MODELS[name]).resolve(), f"{name}: {sim.get('source')}"
        assert float(sim.get("stepSize")) == 0.01
        # Every stated initial value is the FMU's start value: the paper scenario.
        md = read_model_description(str(source))
        variables = {v.name: v for v in md.modelVariables}
        for iv in sim.iter(q("InitialValue")):
            var = variables[iv.get("variable")]
            (typed,) = list(iv)
            assert local(typed.tag) == var.type, (name, var.name, typed.tag, var.type)
            assert var.causality == "parameter", (name, var.name)
            value, start = typed.get("value"), var.start
            if var.type == "Real":
                assert float(value) == float(start), (name, var.name, value, start)
            elif var.type == "Integer":
                assert int(value) == int(start), (name, var.name, value, start)
            else:
                assert value == start, (name, var.name, value, start)
    initial = {(s, iv.get("variable")) for s, sim in sims.items() for iv in sim.iter(q("InitialValue"))}
    for key in [("ship", "heading_start"), ("ship", "modeling_error_yaw_rate"), ("ship", "disturbance_amplitude"),
                ("controller", "law"), ("reference", "amplitude"), ("reference", "period")]:
        assert key in initial, f"{key} is not stated in OspSystemStructure.xml"
    # Only variable-group connections, which expand into exactly the paper's.
    kinds = {local(c.tag) for c in root.find(q("Connections"))}
    assert kinds == {"VariableGroupConnection"}, kinds
    assert osp_connections(OSP_CONFIG) == paper_connections()


# --------------------------------------------------------------------------- OSP-IS


@pytest.mark.parametrize("model", list(MODELS.values()))
def test_osp_model_description(model):
    """<Model>_OspModelDescription.xml beside the FMU is the committed source and
    follows OSP-IS 1.0: known group types in schema order, unique names,
    variables that exist with the group's unit, one causality per group, and
    every connected input and output in exactly one physical group."""
    path = FMU_DIR / f"{model}_OspModelDescription.xml"
    root = osp_model_description(model)
    assert path.read_bytes() == (OSP_DIR / path.name).read_bytes(), f"{path} is not the copy of examples/osp/"
    assert root.tag == f"{{{NS_OSP_MODEL}}}OspModelDescription" and root.get("version") == "1.0"
    assert [local(e.tag) for e in root] == ["VariableGroups"]
    md = read_model_description(str(fmu_path(model)))
    variables = {v.name: v for v in md.modelVariables}
    names = []
    covered = []

    def check(group):
        kind = local(group.tag)
        assert group.tag == f"{{{NS_OSP_MODEL}}}{kind}" and kind in OSP_IS_ORDER, group.tag
        names.append(group.get("name"))
        children = [local(e.tag) for e in group]
        if kind == "Generic":
            order = ["Variable"] + OSP_IS_ORDER
            assert children == sorted(children, key=order.index), f"{group.get('name')}: {children} out of order"
            causalities = set()
            for sub in group:
                causalities |= check(sub) if local(sub.tag) != "Variable" else {variables[sub.get("ref")].causality}
        else:
            assert set(children) == {"Variable"} and 1 <= len(children) <= 3, f"{group.get('name')}: {children}"
            causalities = set()
            for v in group:
                var = variables.get(v.get("ref"))
                assert var is not None, f"{model} has no variable {v.get('ref')}"
                assert var.type == "Real" and var.unit == OSP_IS_UNIT[kind] == v.get("unit"), (kind, var.name)
                causalities.add(var.causality)
                covered.append(var.name)
        assert len(causalities) == 1 and causalities <= {"input", "output"}, (group.get("name"), causalities)
        return causalities

    top = [local(g.tag) for g in root[0]]
    assert top == sorted(top, key=OSP_IS_ORDER.index), f"{model}: groups {top} out of schema order"
    for group in root[0]:
        check(group)
    assert len(names) == len(set(names)), f"{model}: group names not unique: {names}"
    assert len(covered) == len(set(covered)), f"{model}: a variable is in two physical groups: {covered}"
    instance = next(i for i, m in MODELS.items() if m == model)
    connected = {end.split(".")[1] for c in paper_connections() for end in c if end.startswith(instance + ".")}
    assert connected <= set(covered), f"{model}: connected variables without a group: {connected - set(covered)}"
    print(f"{model}: groups {names}")


def test_libcosim_reads_the_model_descriptions_beside_the_fmus(tmp_path, osp_run):
    """A copy of the system structure elsewhere, with absolute FMU paths, can
    only find the OSP-IS files in target/fmu/: it gives the same run."""
    text = OSP_CONFIG.read_text()
    for model in MODELS.values():
        text = text.replace(f"../../target/fmu/{model}.fmu", (FMU_DIR / f"{model}.fmu").resolve().as_uri())
    config = tmp_path / "OspSystemStructure.xml"
    config.write_text(text)
    assert not list(tmp_path.glob("*_OspModelDescription.xml"))
    assert run_osp(config) == osp_run


def test_group_connections_equal_plain_variable_connections(tmp_path, osp_run):
    """The same system with the seven plain <VariableConnection>s (our own
    expansion of the groups) gives bit-identical samples."""
    ET.register_namespace("", NS_OSP_SYSTEM)
    tree = ET.parse(OSP_CONFIG)
    root = tree.getroot()
    for sim in root.iter(f"{{{NS_OSP_SYSTEM}}}Simulator"):
        sim.set("source", (OSP_DIR / sim.get("source")).resolve().as_uri())
    conns = root.find(f"{{{NS_OSP_SYSTEM}}}Connections")
    for c in list(conns):
        conns.remove(c)
    for src, dst in sorted(paper_connections()):
        vc = ET.SubElement(conns, f"{{{NS_OSP_SYSTEM}}}VariableConnection")
        for end in (src, dst):
            inst, var = end.split(".")
            ET.SubElement(vc, f"{{{NS_OSP_SYSTEM}}}Variable", simulator=inst, name=var)
    config = tmp_path / "plain" / "OspSystemStructure.xml"
    config.parent.mkdir()
    tree.write(config, xml_declaration=True, encoding="utf-8")
    assert run_osp(config) == osp_run


# --------------------------------------------------------------------------- against the Rust master


def test_libcosim_agrees_with_the_rust_jacobi_master(tmp_path, osp_run):
    rust = helmsman_like_libcosim(tmp_path)
    assert len(osp_run) == len(rust) == N_SAMPLES
    assert max_time_diff(osp_run, rust) < 1e-12
    diff, where = max_diff(osp_run, rust)
    print(f"max |libcosim − helmsman jacobi (controller inputs started at t0 values)| = {diff:.3e} at {where}")
    assert diff <= 1e-9

    # The plain Jacobi master (no --set) differs, if at all, by its first δ_c
    # only: δ_c read before any input is set, from the input start values (0).
    plain = helmsman(tmp_path, "--coupling", "jacobi")
    dplain, where_plain = max_diff(osp_run, plain)
    dafter, where_after = max_diff(osp_run[1:], plain[1:])
    print(f"plain helmsman jacobi: δc(0) = {plain[0][4]!r} vs libcosim {osp_run[0][4]!r}; "
          f"max difference {dplain:.3e} at {where_plain}, after t0 {dafter:.3e} at {where_after}")
    if dplain > 1e-9:
        assert max_diff(osp_run[:1], plain[:1], columns=(1, 2, 3, 5, 6))[0] == 0.0
        assert plain[0][4] == 0.0
        assert plain[1][4] == osp_run[1][4], "same controller state and inputs at t1: same δ_c(t1)"
    # libcosim's first δ_c is the Gauss-Seidel master's δ_c(t0): a fixed point at t0.
    gauss_seidel = helmsman(tmp_path)
    assert osp_run[0][4] == gauss_seidel[0][4] != 0.0
    inputs = controller_inputs_at_t0(tmp_path)
    print(f"controller inputs at t0: {inputs}")


@pytest.mark.parametrize("law", [2, 3])
def test_initial_values_reach_the_fmus(tmp_path, law):
    """A copy with `law` changed in <InitialValues> equals the Rust master run
    with that law (same convention as above)."""
    text = OSP_CONFIG.read_text()
    old = '<InitialValue variable="law"><Integer value="1"/></InitialValue>'
    assert old in text
    text = text.replace(old, old.replace('value="1"', f'value="{law}"'))
    for model in MODELS.values():
        text = text.replace(f"../../target/fmu/{model}.fmu", (FMU_DIR / f"{model}.fmu").resolve().as_uri())
    config = tmp_path / "OspSystemStructure.xml"
    config.write_text(text)
    cosim = run_osp(config)
    rust = helmsman_like_libcosim(tmp_path, law)
    diff, where = max_diff(cosim, rust)
    print(f"law {law} ({LAW_NAMES[law]}): max |libcosim − helmsman jacobi| = {diff:.3e} at {where}")
    assert diff <= 1e-9
    assert_spec_metrics(cosim, law, "libcosim")


def test_libcosim_paper_metrics(osp_run):
    assert len(osp_run) == N_SAMPLES and osp_run[-1][0] == pytest.approx(150.0, abs=1e-12)
    assert all(math.isfinite(x) for s in osp_run for x in s)
    assert_spec_metrics(osp_run, 1, "libcosim")
