"""The recipes of docs/fmi-tools.md that no other test runs: fmpy's command line, what the conformance
checks look at, and what the win64 binary needs.

* fmpy's CLI, with the commands exactly as the page gives them.
* fmpy's validation and ``fmutool -check`` read modelDescription.xml only: an FMU whose binaries are
  garbage passes both, and only a simulation finds out.
* The win64 DLL (pythonfmu's, unguarded) imports python3.dll and the Microsoft C/C++ runtime, read from
  its PE import table with objdump; nothing here runs it on Windows.
"""
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

import hosts as M

FMPY = [sys.executable, "-m", "fmpy.cli"]


def _fmpy(*args, cwd=None):
    return subprocess.run(FMPY + [str(a) for a in args], capture_output=True, text=True, cwd=cwd, timeout=300)


def _rows(path):
    data = np.genfromtxt(path, delimiter=",", names=True)
    return data


def test_fmpy_command_line_recipes(fmu_dir, tmp_path):
    info = _fmpy("info", fmu_dir / "QuarterCar.fmu")
    assert info.returncode == 0 and "Co-Simulation" in info.stdout and "linux64, win64" in info.stdout
    validate = _fmpy("validate", fmu_dir / "QuarterCar.fmu")
    assert validate.returncode == 0 and "No problems found." in validate.stdout
    road = _fmpy("simulate", fmu_dir / "Road.fmu", "--stop-time", 1, "--step-size", 0.001, "--start-values",
                 "profile", 2, "--output-variables", "q", "qdot", "--output-file", tmp_path / "road.csv")
    assert road.returncode == 0, road.stderr
    r = _rows(tmp_path / "road.csv")
    assert r.dtype.names == ("time", "q", "qdot") and len(r) == 1001 and np.max(np.abs(r["q"])) > 1e-3
    (tmp_path / "in.csv").write_text("time,F,q\n0,0,0\n1,100,0.01\n")
    qc = _fmpy("simulate", fmu_dir / "QuarterCar.fmu", "--stop-time", 1, "--step-size", 0.001, "--input-file",
               tmp_path / "in.csv", "--output-variables", "z2", "z1", "--output-file", tmp_path / "qc.csv")
    assert qc.returncode == 0, qc.stderr
    q = _rows(tmp_path / "qc.csv")
    assert len(q) == 1001 and q["z1"][-1] > 0.0  # the road rose 10 mm: the wheel follows
    ssp = _fmpy("simulate", fmu_dir / "HersSystem.ssp")
    assert "cannot be simulated on the current platform" in ssp.stderr


def test_fmpy_command_line_steps_by_the_output_interval(fmu_dir, tmp_path):
    """For a co-simulation FMU fmpy ignores --step-size: the communication step is --output-interval,
    by default the FMU's default step (1 ms) doubled until the run has at most 1000 steps."""
    two = _fmpy("simulate", fmu_dir / "Road.fmu", "--stop-time", 2, "--step-size", 0.001,
                "--output-variables", "q", "--output-file", tmp_path / "a.csv")
    assert two.returncode == 0, two.stderr
    a = _rows(tmp_path / "a.csv")
    assert len(a) == 1001 and np.allclose(np.diff(a["time"]), 0.002)
    one = _fmpy("simulate", fmu_dir / "Road.fmu", "--stop-time", 2, "--output-interval", 0.001,
                "--output-variables", "q", "--output-file", tmp_path / "b.csv")
    assert one.returncode == 0, one.stderr
    assert len(_rows(tmp_path / "b.csv")) == 2001


def _broken_copy(fmu, dest):
    """`fmu` with every binary replaced by garbage bytes; modelDescription.xml untouched."""
    with zipfile.ZipFile(fmu) as zin, zipfile.ZipFile(dest, "w", zipfile.ZIP_DEFLATED) as zout:
        for i in zin.infolist():
            data = zin.read(i)
            zout.writestr(i, b"not a shared library\n" if i.filename.startswith("binaries/") else data)
    return dest


def test_conformance_checks_read_the_model_description_only(fmu_dir, tmp_path):
    from fmpy import simulate_fmu
    from fmpy.validation import validate_fmu

    broken = _broken_copy(fmu_dir / "Road.fmu", tmp_path / "Road.fmu")
    assert validate_fmu(str(broken)) == []
    work = tmp_path / "fmutool"
    work.mkdir()
    rc, out = M.fmutool_check(broken, work)
    assert rc == 0 and "This FMU seems to be compliant with FMI-2.0" in out, out
    with pytest.raises(Exception):  # only running it shows the FMU is broken
        simulate_fmu(str(broken), stop_time=0.01)


@pytest.mark.parametrize("name", ["HersController", "QuarterCar", "Road"])
def test_win64_binary_needs_python3_dll_and_the_msvc_runtime(fmu_dir, tmp_path, name):
    objdump = shutil.which("objdump") or shutil.which("x86_64-w64-mingw32-objdump")
    if objdump is None:
        pytest.skip("objdump not found (binutils): cannot read the DLL's import table")
    with zipfile.ZipFile(fmu_dir / f"{name}.fmu") as z:
        dll = tmp_path / f"{name}.dll"
        dll.write_bytes(z.read(f"binaries/win64/{name}.dll"))
    out = subprocess.run([objdump, "-p", str(dll)], capture_output=True, text=True, check=True).stdout
    imports = set(re.findall(r"DLL Name: (\S+)", out))
    assert "file format pei-x86-64" in out
    assert {"python3.dll", "MSVCP140.dll", "VCRUNTIME140.dll", "VCRUNTIME140_1.dll", "KERNEL32.dll"} <= imports
    assert {i for i in imports if i.startswith("api-ms-win-crt-")}  # the Universal C runtime
    assert not [i for i in imports if re.fullmatch(r"python3\d+\.dll", i, re.I)]  # the stable ABI only


def _doc_block(lang, containing):
    text = (M.ROOT / "docs" / "fmi-tools.md").read_text()
    blocks = [b for b in re.findall(rf"```{lang}\n(.*?)```", text, re.S) if containing in b]
    assert len(blocks) == 1, f"docs/fmi-tools.md: {len(blocks)} {lang} blocks with {containing!r}"
    return blocks[0]


def test_cmake_recipe_rebuilds_the_native_fmus(native_fmu_dir, native3_fmu_dir, tmp_path):
    """The shipped sources/CMakeLists.txt with the two cmake commands of docs/fmi-tools.md, as printed there, on
    the unzipped native HersController: FMI 2.0 gives the shipped numbers bit for bit (the FMU with its binary
    replaced); FMI 3.0 gives a library that exports the FMI 3.0 functions, natively and for aarch64 with the
    cross gcc as CMAKE_C_COMPILER (what an embedded toolchain does)."""
    import os

    from fmpy import extract
    from tests.fmus.test_native_fmus import _run_sequence, _sequence
    from tests.support.native import Model
    commands = _doc_block("bash", "cmake -S").strip().splitlines()
    headers = os.path.join(os.path.dirname(__import__("fmpy").__file__), "c-code")
    cross = shutil.which("aarch64-linux-gnu-gcc")
    if cross is None and os.environ.get("CI"):
        pytest.fail("aarch64-linux-gnu-gcc (Debian gcc-aarch64-linux-gnu) is missing")
    runs = [(2, native_fmu_dir, None), (3, native3_fmu_dir, None)] + ([(3, native3_fmu_dir, cross)] if cross else [])
    for version, folder, compiler in runs:
        tag = f"{version}{'-cross' if compiler else ''}"
        src = Path(extract(str(folder / "HersController.fmu"), unzipdir=str(tmp_path / f"fmu{tag}")))
        assert (src / "sources" / "CMakeLists.txt").is_file()
        build = tmp_path / f"build{tag}"
        for line in commands:
            cmd = line.split("#")[0].replace("HersController/sources -B build", f"{src / 'sources'} -B {build}")
            cmd = cmd.replace("<fmi headers>", headers).replace("--build build", f"--build {build}").split()
            if compiler and cmd[1] == "-S":
                cmd += [f"-DCMAKE_C_COMPILER={compiler}", "-DCMAKE_SYSTEM_NAME=Linux", "-DCMAKE_SYSTEM_PROCESSOR=aarch64"]
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
            assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
        lib = build / "HersController.so"
        if compiler:
            header = subprocess.run(["readelf", "-h", str(lib)], capture_output=True, text=True).stdout
            assert "AArch64" in header, header
            symbols = subprocess.run(["readelf", "--dyn-syms", "-W", str(lib)], capture_output=True, text=True).stdout
            assert " fmi3DoStep" in symbols and "fmi2DoStep" not in symbols
            continue
        symbols = subprocess.run(["nm", "-D", "--defined-only", str(lib)], capture_output=True, text=True).stdout
        assert f"fmi{version}DoStep" in symbols and f"fmi{5 - version}DoStep" not in symbols
        if version == 2:
            fmu = tmp_path / "HersController.fmu"
            with zipfile.ZipFile(folder / "HersController.fmu") as zin, zipfile.ZipFile(fmu, "w") as zout:
                for item in zin.infolist():
                    data = lib.read_bytes() if item.filename == "binaries/linux64/HersController.so" else zin.read(item)
                    zout.writestr(item, data)
            shipped, rebuilt = Model(folder / "HersController.fmu"), Model(fmu)
            seq = _sequence(shipped)
            assert _run_sequence(shipped, seq) == _run_sequence(rebuilt, seq)
