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


def _quick(command, report, native):
    """A session fixture: `report` of `hers-cosim COMMAND --quick` on the pythonfmu build, or with `--native`."""
    def quick_report(request, tmp_path_factory):
        if native:
            request.getfixturevalue("native_as_project_build")
            build = ["--native"]
        else:
            build = ["--fmus", str(request.getfixturevalue("fmu_dir"))]
        folder = tmp_path_factory.mktemp(f"{command}_quick" + ("_native" if native else ""))
        workers = ["--workers", "2"] if command == "benchmark" else []
        assert main([command, "--quick", "--out", str(folder), *workers, *build]) == 0
        return folder / report

    quick_report.__doc__ = f"{report} of `hers-cosim {command} --quick{' --native' if native else ''}`."
    return pytest.fixture(scope="session")(quick_report)


reproduction_quick = _quick("reproduce", "reproduction.md", native=False)
reproduction_quick_native = _quick("reproduce", "reproduction.md", native=True)
benchmark_quick = _quick("benchmark", "benchmark.md", native=False)
benchmark_quick_native = _quick("benchmark", "benchmark.md", native=True)
