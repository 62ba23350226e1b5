"""The Rust master (`helmsman simulate`, FMUs loaded through the C ABI) against
the fmpy-driven master of examples/paper_scenario_fmpy.py: same coupling
(Gauss-Seidel, SPEC §8), so the trajectories must agree to 1e-9."""

import csv
import subprocess

import pytest

from conftest import ROOT
from helpers import COLUMNS, fmu_dir, max_abs_diff, paper

HELMSMAN = ROOT / "target" / "release" / "helmsman"


def helmsman_csv(tmp_path, law):
    if not HELMSMAN.is_file():
        pytest.fail(f"{HELMSMAN} is missing: run `cargo build --release` first")
    out = tmp_path / f"helmsman_{law}.csv"
    p = subprocess.run([str(HELMSMAN), "simulate", "--law", law, "--out", str(out)], capture_output=True, text=True,
                       timeout=120)
    assert p.returncode == 0, p.stdout + p.stderr
    with open(out, newline="") as f:
        reader = csv.reader(f)
        assert next(reader) == COLUMNS
        return [tuple(float(x) for x in r) for r in reader]


@pytest.mark.parametrize("law, number", [("svm", 1), ("pd", 2), ("idc", 3)])
def test_helmsman_simulate_agrees_with_the_fmpy_master(tmp_path, law, number):
    rust = helmsman_csv(tmp_path, law)
    _, samples = paper.run(fmu_dir(), number)
    diff = max_abs_diff(rust, samples, columns=(1, 2, 3, 4, 5, 6))
    print(f"law {number}: max |helmsman - fmpy| = {diff:.3e}")
    assert diff <= 1e-9
    assert [r[0] for r in rust] == pytest.approx([s[0] for s in samples], abs=1e-12)
