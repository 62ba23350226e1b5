"""Every FMU passes the two independent checkers of SPEC §6 without a message:
`fmpy validate` (XSD and semantic rules) and fmu-manipulation-toolbox's
`fmutool -check`."""

import pathlib
import re
import subprocess
import sys

from conftest import fmu_path

BIN = pathlib.Path(sys.executable).parent


def tool(name):
    path = BIN / name
    assert path.is_file(), f"{path} is missing: the venv lacks {name} (tests/crosstool/requirements.txt)"
    return str(path)


def test_fmpy_validate(any_model):
    fmu = fmu_path(any_model)
    p = subprocess.run([tool("fmpy"), "validate", str(fmu)], capture_output=True, text=True, timeout=120)
    out = p.stdout + p.stderr
    print(out)
    assert p.returncode == 0, f"fmpy validate {fmu.name} exited {p.returncode}:\n{out}"
    lines = [line.strip() for line in out.splitlines() if line.strip()]
    assert lines == ["No problems found."], f"fmpy validate {fmu.name} reported:\n{out}"


def test_fmutool_check(any_model):
    fmu = fmu_path(any_model)
    p = subprocess.run([tool("fmutool"), "-input", str(fmu), "-check"], capture_output=True, text=True, timeout=120)
    out = p.stdout + p.stderr
    print(out)
    assert p.returncode == 0, f"fmutool -check {fmu.name} exited {p.returncode}:\n{out}"
    bad = [line for line in out.splitlines() if re.search(r"\b(ERROR|WARNING|CRITICAL)\b", line)]
    assert not bad, f"fmutool -check {fmu.name} complained:\n" + "\n".join(bad)
    assert re.search(r"compliant with FMI-2\.0", out), f"fmutool did not find {fmu.name} compliant:\n{out}"
    assert re.search(r"No semantic error", out), f"fmutool found semantic errors in {fmu.name}:\n{out}"
