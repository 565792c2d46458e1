import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

import subprocess
from pathlib import Path

import pytest


def _build_fmus(folder, *options):
    """`python build_fmu.py OPTIONS --out FOLDER`, which must succeed: the folder."""
    proc = subprocess.run([sys.executable, os.path.join(ROOT, "build_fmu.py"), *options, "--out", str(folder)],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    return Path(folder)


@pytest.fixture(scope="session")
def fmu_dir(tmp_path_factory):
    """The three FMUs and HersSystem.ssp, built once per test session by `python build_fmu.py --out`."""
    from cosim.master import defuse_pythonfmu_exit
    defuse_pythonfmu_exit()  # any test may load FMUs through fmpy directly
    return _build_fmus(tmp_path_factory.mktemp("fmus"))


@pytest.fixture(scope="session")
def native_fmu_dir(tmp_path_factory):
    """The native FMI 2.0 FMUs and their HersSystem.ssp, built once per session by `build_fmu.py --native`."""
    return _build_fmus(tmp_path_factory.mktemp("native_fmus"), "--native")


@pytest.fixture(scope="session")
def native3_fmu_dir(tmp_path_factory):
    """The native FMI 3.0 FMUs, built once per session by `build_fmu.py --native --fmi 3`."""
    return _build_fmus(tmp_path_factory.mktemp("native3_fmus"), "--native", "--fmi", "3")


@pytest.fixture(scope="session")
def wine(tmp_path_factory):
    """The session's own WINEPREFIX (tests/support/platform_host.py): started at the first Windows run, which takes
    about 10 s, then reused by every test that runs a Windows program; closed at the end."""
    from tests.support.platform_host import Wine
    w = Wine(tmp_path_factory.mktemp("wine") / "prefix")
    yield w
    w.close()


@pytest.fixture(scope="session")
def platform_hosts(wine, tmp_path_factory):
    """{platform: the C host hosts/platform_host.c built for it, or why it cannot be built or run here}
    for x86_64-linux, aarch64-linux, x86_64-windows and x86-windows."""
    from fmus.native import platforms as P
    from tests.support.platform_host import Host
    d = tmp_path_factory.mktemp("platform_hosts")
    out = {}
    for name in ("x86_64-linux", "aarch64-linux", "x86_64-windows", "x86-windows"):
        try:
            out[name] = Host.build(P.by_name(name), d, wine)
        except LookupError as e:
            out[name] = f"cannot run the {name} host here: install {e}"
    return out


@pytest.fixture(autouse=True)
def _fmpy_logger_proxy_repaired():
    """fmpy.simulate_fmu / simulate_ssp leave fmpy's global logger proxy dangling (cosim.master.repair_fmpy_logger)."""
    yield
    from cosim.master import repair_fmpy_logger
    repair_fmpy_logger()
