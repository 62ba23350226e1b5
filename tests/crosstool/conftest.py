"""Shared fixtures of the cross-tool tests: where the built FMUs are.

The FMUs are built by `cargo build --release` (build.rs); a missing FMU is a
failure, never a skip, so CI cannot pass without testing them.
"""

import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU_DIR = pathlib.Path(os.environ.get("HELMSMAN_FMU_DIR", ROOT / "target" / "fmu"))
MODELS = ["NomotoShip", "CourseController", "HeadingReference"]
# Every FMU of the project: one committed modelDescription each (tests/packaging.rs
# keeps that folder equal to the Rust registry, the one list of FMUs).
ALL_MODELS = sorted(p.stem for p in (ROOT / "modelDescription").glob("*.xml"))


def fmu_path(model: str) -> pathlib.Path:
    path = FMU_DIR / f"{model}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run `cargo build --release` first")
    return path


@pytest.fixture(params=MODELS)
def model(request):
    return request.param


@pytest.fixture(params=ALL_MODELS)
def any_model(request):
    return request.param
