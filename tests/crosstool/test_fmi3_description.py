"""The FMI 3.0 modelDescription generated from the same declarations as the
FMI 2.0 one (written by `cargo test --test packaging` to
target/fmi3-model-descriptions/) validates against fmpy's copy of the FMI 3.0
schema and semantic rules, and carries the 2.0 interface: the same names,
value references, causalities, start values and units."""

import pathlib

import pytest
from fmpy import read_model_description

from conftest import ALL_MODELS, ROOT

FMI3_DIR = ROOT / "target" / "fmi3-model-descriptions"


@pytest.mark.parametrize("model", ALL_MODELS)
def test_fmi3_description_validates_and_matches_fmi2(model):
    path = FMI3_DIR / f"{model}.xml"
    if not path.is_file():
        pytest.fail(f"{path} is missing: `cargo test --release --test packaging` writes it")
    md3 = read_model_description(str(path), validate=True, validate_variable_names=True,
                                 validate_model_structure=True)
    assert md3.fmiVersion == "3.0"
    assert md3.coSimulation is not None and md3.coSimulation.modelIdentifier == model
    md2 = read_model_description(str(ROOT / "modelDescription" / f"{model}.xml"), validate=True)
    v2 = {v.name: v for v in md2.modelVariables}
    assert [v.name for v in md3.modelVariables] == [v.name for v in md2.modelVariables]
    types = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean"}
    for v in md3.modelVariables:
        w = v2[v.name]
        assert (v.valueReference, v.causality, v.variability) == (w.valueReference, w.causality, w.variability), v.name
        assert v.type == types[w.type], v.name
        assert v.start == w.start and v.unit == w.unit, v.name
    outputs3 = sorted(u.variable.name for u in md3.outputs)
    outputs2 = sorted(u.variable.name for u in md2.outputs)
    assert outputs3 == outputs2
