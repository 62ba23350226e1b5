"""Issue 15 item 5: the tools we test, on the FMI 3.0 archives
(target/fmu/fmi3/<Model>.fmu), where they support FMI 3.0 -- and a pinned
record of where they do not (the README's compatibility table says the same):

- fmu-manipulation-toolbox's `fmutool -check` accepts FMI 3.0: every 3.0
  archive is compliant with no error or warning;
- the Rust master runs a system of 3.0 FMUs (`helmsman simulate --fmi 3`)
  giving exactly the 2.0 CSV;
- fmpy 0.3.32's SSP runner (`simulate_ssp`) is FMI 1.0/2.0 only: it opens
  every non-1.0 component with FMU2Slave and so looks for `binaries/linux64/`,
  which a 3.0 archive does not have; the SSP keeps the 2.0 FMUs;
- libcosim (libcosimpy 0.0.6) is FMI 2.0 only: loading a 3.0 archive kills
  the process. It runs in a child process here.

If a tool gains FMI 3.0 support, the pinned test fails and the README row
and the test are to be updated together.
"""

import pathlib
import re
import subprocess
import sys

import pytest

from conftest import ALL_MODELS, FMU_DIR, MODELS
from cosim_helpers import SSP_PATH, read_zip, write_zip

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = pathlib.Path(sys.executable).parent
HELMSMAN = ROOT / "target" / "release" / ("helmsman.exe" if sys.platform == "win32" else "helmsman")


def fmu3_path(model):
    path = FMU_DIR / "fmi3" / f"{model}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run `cargo build --release` first")
    return path


def tool(name):
    path = BIN / name
    assert path.is_file(), f"{path} is missing: the venv lacks {name} (tests/crosstool/requirements.txt)"
    return str(path)


@pytest.mark.parametrize("model", ALL_MODELS)
def test_fmutool_check_accepts_the_fmi3_archives(model):
    fmu = fmu3_path(model)
    p = subprocess.run([tool("fmutool"), "-input", str(fmu), "-check"], capture_output=True, text=True, timeout=120)
    out = p.stdout + p.stderr
    assert p.returncode == 0, f"fmutool -check {fmu} exited {p.returncode}:\n{out}"
    bad = [line for line in out.splitlines() if re.search(r"\b(ERROR|WARNING|CRITICAL)\b", line)]
    assert not bad, f"fmutool -check {fmu} complained:\n" + "\n".join(bad)
    assert re.search(r"compliant with FMI-3\.0", out), f"fmutool did not take {fmu} as FMI 3.0:\n{out}"
    assert re.search(r"No semantic error against the FMI-3 standard", out), out


def test_helmsman_simulate_fmi3_equals_fmi2(tmp_path):
    if not HELMSMAN.is_file():
        pytest.fail(f"{HELMSMAN} is missing: run `cargo build --release` first")
    csv = {}
    for version in ("2", "3"):
        out = tmp_path / f"fmi{version}.csv"
        p = subprocess.run(
            [str(HELMSMAN), "--fmu-dir", str(FMU_DIR), "simulate", "--fmi", version, "--out", str(out)],
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert p.returncode == 0, p.stdout + p.stderr
        csv[version] = out.read_bytes()
    assert csv["3"] == csv["2"]
    assert csv["3"].count(b"\n") == 15_002  # header + 15 001 samples


def test_fmpy_ssp_runner_is_fmi2_only(tmp_path):
    from fmpy.ssp.simulation import simulate_ssp

    if not SSP_PATH.is_file():
        pytest.fail(f"{SSP_PATH} is missing: run `cargo build --release` first")
    files = read_zip(SSP_PATH)
    for m in MODELS:
        assert f"resources/{m}.fmu" in files
        files[f"resources/{m}.fmu"] = fmu3_path(m).read_bytes()
    ssp3 = tmp_path / "CourseKeeping-fmi3.ssp"
    write_zip(ssp3, files)
    with pytest.raises(Exception, match=r"binaries[/\\]linux64"):
        simulate_ssp(str(ssp3), stop_time=0.1, step_size=0.01)


LIBCOSIM_LOAD = """
import sys
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimSlave import CosimLocalSlave
ex = CosimExecution.from_step_size(step_size=10_000_000)
slave = CosimLocalSlave(fmu_path=sys.argv[1], instance_name="controller")
index = ex.add_local_slave(local_slave=slave)
assert index >= 0, index
print("loaded")
"""


@pytest.mark.parametrize("version", ["2", "3"])
def test_libcosim_loads_fmi2_only(version):
    fmu = FMU_DIR / "CourseController.fmu" if version == "2" else fmu3_path("CourseController")
    assert fmu.is_file(), f"{fmu} is missing: run `cargo build --release` first"
    p = subprocess.run([sys.executable, "-c", LIBCOSIM_LOAD, str(fmu)], capture_output=True, text=True, timeout=120)
    if version == "2":
        assert p.returncode == 0 and "loaded" in p.stdout, p.stdout + p.stderr
    else:
        assert p.returncode != 0 and "loaded" not in p.stdout, "libcosim loaded an FMI 3.0 FMU: update the README"
