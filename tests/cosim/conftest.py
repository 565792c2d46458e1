"""The quick paper reproduction and the quick benchmark, run once per session on each build and shared by the
tests that read their reports (tests/cosim/test_cli.py, test_ranking.py, test_cli_native.py)."""
import pytest

from cosim.cli import main


@pytest.fixture(scope="session")
def native_as_project_build(native_fmu_dir):
    """`--native` takes the FMUs from cosim.build_choice.NATIVE_DIR: point it at this session's native build."""
    from cosim import build_choice
    saved = build_choice.NATIVE_DIR
    build_choice.NATIVE_DIR = native_fmu_dir
    yield native_fmu_dir
    build_choice.NATIVE_DIR = saved


def _reproduce(folder, *options):
    assert main(["reproduce", "--quick", "--out", str(folder), *options]) == 0
    return folder / "reproduction.md"


@pytest.fixture(scope="session")
def reproduction_quick(fmu_dir, tmp_path_factory):
    """reproduction.md of `hers-cosim reproduce --quick` on the pythonfmu build."""
    return _reproduce(tmp_path_factory.mktemp("reproduce_quick"), "--fmus", str(fmu_dir))


@pytest.fixture(scope="session")
def reproduction_quick_native(native_as_project_build, tmp_path_factory):
    """reproduction.md of `hers-cosim reproduce --quick --native`."""
    return _reproduce(tmp_path_factory.mktemp("reproduce_quick_native"), "--native")


def _benchmark(folder, *options):
    assert main(["benchmark", "--quick", "--out", str(folder), "--workers", "2", *options]) == 0
    return folder / "benchmark.md"


@pytest.fixture(scope="session")
def benchmark_quick(fmu_dir, tmp_path_factory):
    """benchmark.md of `hers-cosim benchmark --quick` on the pythonfmu build."""
    return _benchmark(tmp_path_factory.mktemp("benchmark_quick"), "--fmus", str(fmu_dir))


@pytest.fixture(scope="session")
def benchmark_quick_native(native_as_project_build, tmp_path_factory):
    """benchmark.md of `hers-cosim benchmark --quick --native`."""
    return _benchmark(tmp_path_factory.mktemp("benchmark_quick_native"), "--native")
