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


def fmu_path(model: str) -> pathlib.Path:
    path = FMU_DIR / f"{model}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run `cargo build --release` first")
    return path


@pytest.fixture(params=MODELS)
def model(request):
    return request.param
