"""The pythonfmu FMUs in a host without Python: the guard loads the libpython that built them.

* hosts/platform_host.c (no libpython linked, no LD_PRELOAD) runs the three pythonfmu FMUs of
  HersSystem.ssp (1 s of the bump, Gauss-Seidel): every recorded output is bit for bit cosim's run of the same
  FMUs in fmpy.
* What is searched, in order: HERS_FMU_LIBPYTHON, the path recorded at build time, the soname on the loader's
  path; where none loads, fmi2Instantiate fails with ONE message naming each and its dlerror.  An override
  that does not load is reported (fmi2Warning) when a later candidate does.
* The embedded interpreter takes the standard library of the libpython it runs in, whatever `python3` is first
  on the host's PATH; PYTHONHOME, when set, is left to decide.
* In a Python host (fmpy) the guard loads nothing: the process keeps one libpython, the override is not read.
"""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import sysconfig
import textwrap
import zipfile
from pathlib import Path

import numpy as np
import pytest

from fmus.guard.guard import LIBPYTHON_ENV, BuildingPython, building_python, generate_header, guard_fmu
import hosts as M
from hosts.native_host import Model, compile_host, host_plan

if not sys.platform.startswith("linux") or shutil.which("gcc") is None:
    pytest.skip("the guard is linux64 only and needs gcc", allow_module_level=True)
if not sysconfig.get_config_var("Py_ENABLE_SHARED"):
    pytest.skip("this Python has no shared libpython to load", allow_module_level=True)

ROOT = Path(__file__).resolve().parents[2]
BUMP = {"Road": {"profile": 1}, "HersController": {"controller": 1}}
#: every output of the SSP but the 34 force-velocity table points
SIGNALS = ["QuarterCar.z2", "QuarterCar.z1", "QuarterCar.z2dot", "QuarterCar.z1dot", "QuarterCar.z2ddot",
           "QuarterCar.z1ddot", "QuarterCar.fd", "QuarterCar.vd", "QuarterCar.F_tire", "HersController.F",
           "HersController.I", "HersController.P_net", "HersController.P_mech", "HersController.P_elec",
           "HersController.dF_dvd", "HersController.F_0", "Road.q", "Road.qdot"]
PY = building_python()
XY = f"{sys.version_info.major}.{sys.version_info.minor}"
GONE = "libpython-hers-test-gone.so.1.0"  # a soname no loader finds


@pytest.fixture(scope="module")
def host(tmp_path_factory):
    return compile_host(tmp_path_factory.mktemp("host"))


def _env(**extra):
    """The test's environment without anything that would hand the host a libpython or a stdlib."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("LD_PRELOAD", "LD_LIBRARY_PATH", LIBPYTHON_ENV, "PYTHONHOME", "PYTHONPATH")}
    env.update(extra)
    return env


def _run(host, plan, cwd, **env):
    return subprocess.run([str(host), str(plan)], capture_output=True, text=True, timeout=120, cwd=cwd,
                          env=_env(**env))


def _road(fmu_dir, tmp_path, python=None, n=20):
    """Road.fmu (guarded again with `python` if given), unpacked, and a platform_host plan that runs it alone."""
    tmp_path.mkdir(parents=True, exist_ok=True)
    fmu = tmp_path / "Road.fmu"
    shutil.copy2(fmu_dir / "Road.fmu", fmu)
    if python is not None:
        guard_fmu(fmu, python)
    unz = tmp_path / "Road"
    with zipfile.ZipFile(fmu) as z:
        z.extractall(unz)
    m = Model(fmu)
    plan = tmp_path / "road.plan"
    plan.write_text(f"fmu Road {unz / 'binaries' / 'linux64' / 'Road.so'} {m.guid} {(unz / 'resources').as_uri()}\n"
                    f"int Road {m.by_name['profile']['vr']} 1\nrecord Road {m.by_name['q']['vr']}\n"
                    f"record Road {m.by_name['qdot']['vr']}\nrun 0.0 0.001 {n}\n")
    return plan


def _bogus(tmp_path, **kw):
    """A building Python whose libpython is nowhere: recorded path and soname do not exist."""
    args = dict(version=PY.version, executable="/opt/hers-test-gone-%s/bin/python3", shared=True,
                libpython=str(tmp_path / "gone" / "libpython-recorded.so.1.0"), soname=GONE)
    args.update(kw)
    return BuildingPython(**args)


def _messages(stderr):
    """(status, text) of each message platform_host's logger printed."""
    return [(int(s), t) for s, t in re.findall(r"^\[Road status (\d)\] (.*)$", stderr, re.M)]


# ------------------------------------------------------------------------------------------------ the run
def test_c_host_without_python_runs_the_pythonfmu_ssp_bit_for_bit_like_cosim(fmu_dir, host, tmp_path):
    needed = subprocess.run(["readelf", "-d", str(host)], capture_output=True, text=True, check=True).stdout
    ldd = subprocess.run(["ldd", str(host)], capture_output=True, text=True, check=True).stdout
    assert "libpython" not in needed and "libpython" not in ldd, "the host itself must not link Python"
    assert "NEEDED" in needed and "libc.so" in ldd  # the checks read what they should
    h, n = 1e-3, 1000
    work = tmp_path / "ssp"
    work.mkdir()
    shutil.copy2(fmu_dir / "HersSystem.ssp", work / "HersSystem.ssp")
    (tmp_path / "plan.txt").write_text(host_plan(work, BUMP, SIGNALS, h, n, resources=True))
    proc = _run(host, tmp_path / "plan.txt", tmp_path)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert proc.stderr == ""  # no warning either: the recorded libpython loaded and found its stdlib
    rows = np.loadtxt(proc.stdout.splitlines())
    assert rows.shape == (n + 1, 1 + len(SIGNALS))
    ref = M.run_cosim(fmu_dir / "HersSystem.ssp", h, n * h, BUMP, signals=SIGNALS, algorithm="gauss-seidel")
    assert rows[:, 0].tobytes() == np.asarray(ref["master_time"], dtype=float).tobytes()
    for j, s in enumerate(SIGNALS, 1):
        assert rows[:, j].tobytes() == np.asarray(ref[s], dtype=float).tobytes(), s
    assert float(np.max(np.abs(ref["QuarterCar.z2ddot"]))) > 1.0  # the bump really ran


def test_the_stdlib_is_the_libpython_s_whatever_python3_is_first_on_path(fmu_dir, host, tmp_path):
    """pythonfmu's bare Py_Initialize takes the stdlib from the first python3 on PATH: a decoy prefix there
    (its os.py and encodings raise) must not be used.  With PYTHONHOME pointing at the decoy the guard leaves
    the choice to the user, and the interpreter dies: the decoy is lethal when used."""
    plan = _road(fmu_dir, tmp_path)
    ref = _run(host, plan, tmp_path)
    assert ref.returncode == 0 and ref.stderr == "", ref.stderr[-2000:]
    decoy = tmp_path / "decoy"
    (decoy / "bin").mkdir(parents=True)
    (decoy / "bin" / "python3").write_text("#!/bin/sh\nexit 1\n")
    (decoy / "bin" / "python3").chmod(0o755)
    for rel in ("os.py", "encodings/__init__.py"):
        f = decoy / "lib" / f"python{XY}" / rel
        f.parent.mkdir(parents=True, exist_ok=True)
        f.write_text('raise ImportError("decoy standard library")\n')
    path = f"{decoy / 'bin'}:/usr/bin:/bin"
    proc = _run(host, plan, decoy / "bin", PATH=path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert proc.stdout == ref.stdout and proc.stderr == ""
    lethal = _run(host, plan, tmp_path, PATH=path, PYTHONHOME=str(decoy))
    assert lethal.returncode != 0 and lethal.stdout == ""


# ------------------------------------------------------------------------------------------------ search order
@pytest.mark.parametrize("override", [None, "missing"])
def test_nothing_loads_one_error_names_everything_tried(fmu_dir, host, tmp_path, override):
    plan = _road(fmu_dir, tmp_path, _bogus(tmp_path))
    env = {LIBPYTHON_ENV: str(tmp_path / "missing" / "libpython3.so")} if override else {}
    proc = _run(host, plan, tmp_path, **env)
    assert proc.returncode == 2 and "fmi2Instantiate failed: Road" in proc.stderr  # NULL returned
    msgs = _messages(proc.stderr)
    assert len(msgs) == 1 and msgs[0][0] == 3, proc.stderr  # ONE message, at fmi2Error
    text = msgs[0][1]
    tried = [f"{LIBPYTHON_ENV}={tmp_path / 'missing' / 'libpython3.so'} (" if override else
             f"{LIBPYTHON_ENV} (not set)",
             f"{tmp_path / 'gone' / 'libpython-recorded.so.1.0'}, recorded at build time (",
             f"{GONE} on the dynamic loader's search path ("]
    positions = [text.find(t) for t in tried]
    assert -1 not in positions and positions == sorted(positions), text  # each, in search order
    assert text.count("cannot open shared object file") == (3 if override else 2)
    # a '%' in a recorded path is text, not a format: the guard doubles it, the host's logger formats it back
    assert f"built by Python {PY.version} (/opt/hers-test-gone-%s/bin/python3)" in text
    assert f"the host machine needs the shared library of that Python version ({GONE})" in text
    assert f"set {LIBPYTHON_ENV} to its path" in text


def test_a_static_building_python_is_named_in_the_error(fmu_dir, host, tmp_path):
    plan = _road(fmu_dir, tmp_path, _bogus(tmp_path, shared=False, libpython=""))
    proc = _run(host, plan, tmp_path)
    msgs = _messages(proc.stderr)
    assert proc.returncode == 2 and len(msgs) == 1 and msgs[0][0] == 3, proc.stderr
    assert ("no path recorded at build time: the Python that built this FMU is not a shared build "
            "(Py_ENABLE_SHARED=0)") in msgs[0][1]
    assert msgs[0][1].count("cannot open shared object file") == 1  # the soname only


def test_the_override_loads_when_the_recorded_path_and_soname_do_not(fmu_dir, host, tmp_path):
    ref = _run(host, _road(fmu_dir, tmp_path / "ref"), tmp_path)
    assert ref.returncode == 0, ref.stderr
    plan = _road(fmu_dir, tmp_path, _bogus(tmp_path))
    proc = _run(host, plan, tmp_path, **{LIBPYTHON_ENV: PY.libpython})
    assert proc.returncode == 0 and proc.stderr == "", proc.stderr[-2000:]
    rows = [line for line in proc.stdout.splitlines() if not line.startswith("#")]  # "# end" closes a run
    assert proc.stdout == ref.stdout and len(rows) == 21


def test_an_override_that_does_not_load_is_reported(fmu_dir, host, tmp_path):
    plan = _road(fmu_dir, tmp_path)
    typo = str(tmp_path / "typo" / "libpython.so")
    proc = _run(host, plan, tmp_path, **{LIBPYTHON_ENV: typo})
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert _messages(proc.stderr) == [(1, f"fmi2Instantiate: {LIBPYTHON_ENV}={typo} does not load ({typo}: cannot "
                                          f"open shared object file: No such file or directory); loaded "
                                          f"{PY.libpython} instead")]


def test_an_override_that_is_not_a_libpython_is_refused(fmu_dir, host, tmp_path):
    libm = next(p for p in ("/lib/x86_64-linux-gnu/libm.so.6", "/usr/lib64/libm.so.6") if os.path.exists(p))
    proc = _run(host, _road(fmu_dir, tmp_path), tmp_path, **{LIBPYTHON_ENV: libm})
    msgs = _messages(proc.stderr)
    assert proc.returncode == 2 and len(msgs) == 1 and msgs[0][0] == 3, proc.stderr
    assert msgs[0][1].startswith(f"fmi2Instantiate: {libm} is not a libpython (it has no Py_IsInitialized)")


def test_the_soname_is_found_on_the_loader_path(fmu_dir, host, tmp_path):
    plan = _road(fmu_dir, tmp_path, _bogus(tmp_path, soname=Path(PY.libpython).name))
    proc = _run(host, plan, tmp_path, LD_LIBRARY_PATH=str(Path(PY.libpython).parent))
    assert proc.returncode == 0 and proc.stderr == "", proc.stderr[-2000:]


def test_another_python_version_is_reported(fmu_dir, host, tmp_path):
    other = BuildingPython(version="3.1", executable=PY.executable, shared=True, libpython=PY.libpython,
                           soname=PY.soname)
    proc = _run(host, _road(fmu_dir, tmp_path, other), tmp_path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert _messages(proc.stderr) == [(1, f"fmi2Instantiate: the libpython in the process is Python {PY.version}, "
                                          "this FMU was built by Python 3.1")]


# ------------------------------------------------------------------------------------------------ Python hosts
def test_a_python_host_loads_no_second_libpython(fmu_dir, tmp_path):
    """In fmpy the C API is there: the guard reads no override and loads nothing (a loadable copy of the
    libpython as the override stays unmapped), and logs nothing."""
    copy = tmp_path / "copy" / Path(PY.libpython).name
    copy.parent.mkdir()
    shutil.copy2(PY.libpython, copy)
    script = textwrap.dedent(f"""
        import os, sys
        sys.path.insert(0, {str(ROOT)!r})
        from cosim.master import defuse_pythonfmu_exit
        defuse_pythonfmu_exit()
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave
        msgs = []
        md = read_model_description({str(fmu_dir / 'Road.fmu')!r})
        s = FMU2Slave(guid=md.guid, unzipDirectory=extract({str(fmu_dir / 'Road.fmu')!r}), modelIdentifier="Road",
                      instanceName="r")
        s.instantiate()  # fmpy's default logger prints every message to stdout
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode(); s.exitInitializationMode(); s.doStep(0.0, 1e-3)
        s.terminate(); s.freeInstance()
        maps = {{line.split()[-1] for line in open("/proc/self/maps") if "libpython" in line}}
        print(sorted(os.path.realpath(p) for p in maps))
    """)
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120,
                          env=_env(**{LIBPYTHON_ENV: str(copy)}))
    assert proc.returncode == 0, proc.stderr[-3000:]
    *logged, mapped = proc.stdout.splitlines()
    assert mapped == repr([os.path.realpath(PY.libpython)])
    assert logged == [] and proc.stderr == ""


# ------------------------------------------------------------------------------------------------ the header
def test_the_header_records_the_building_python_only_when_asked(fmu_dir):
    text = zipfile.ZipFile(fmu_dir / "Road.fmu").read("modelDescription.xml")
    assert "GUARD_LIBPYTHON" not in generate_header(text)  # the native build and the fuzz stub load no Python
    hdr = generate_header(text, BuildingPython("3.11.7", "/x/bin/python", True, '/x/lib/"q"/libpython3.11.so.1.0',
                                               "libpython3.11.so.1.0"))
    assert '#define GUARD_LIBPYTHON_PATH "/x/lib/\\042q\\042/libpython3.11.so.1.0"' in hdr
    assert "#define GUARD_PYTHON_SHARED 1" in hdr and '#define GUARD_PYTHON_VERSION "3.11.7"' in hdr
    static = generate_header(text, BuildingPython("3.11.7", "/x/bin/python", False, "", "libpython3.11.so.1.0"))
    assert '#define GUARD_LIBPYTHON_PATH ""' in static and "#define GUARD_PYTHON_SHARED 0" in static
    with pytest.raises(ValueError, match=r"python: .*libpython='lib/libpython3.11.so.1.0'"):
        generate_header(text, BuildingPython("3.11.7", "/x/bin/python", True, "lib/libpython3.11.so.1.0",
                                             "libpython3.11.so.1.0"))
    with pytest.raises(ValueError, match=r"soname=''"):
        generate_header(text, BuildingPython("3.11.7", "/x/bin/python", False, "", ""))


def test_building_python_is_this_interpreter():
    assert PY.shared and PY.version == sys.version.split()[0]
    assert PY.libpython == os.path.join(sysconfig.get_config_var("LIBDIR"), sysconfig.get_config_var("INSTSONAME"))
    assert os.path.isfile(PY.libpython) and PY.soname == sysconfig.get_config_var("INSTSONAME")
