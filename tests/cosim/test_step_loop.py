"""The C step loop and the Python step loop of the master (cosim.step_loop) give the same runs, bit for bit.

Both builds (pythonfmu and native), both algorithms, every output or a subset (several record runs),
in memory and streamed through a small block buffer (flushes between kernel calls), with table inputs,
and with failures mid-run: a fault-injection plant that fails in fmi2DoStep (discard, error) and a
table that makes fmi2SetReal fail.  A failure must give the same error (instance, function, time,
status, message) and the same partial rows on both loops.
"""
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "fixtures" / "faulty"))

from build_faulty import build_faulty  # noqa: E402
from cosim import step_loop_loader as loader  # noqa: E402
from cosim.master import CosimError, Master  # noqa: E402
from cosim.ssp import PLAIN_CONNECTIONS, System, read_ssp, write_system_ssp  # noqa: E402

H = 1e-3
VALUES = {"Road": {"profile": 2, "Gq": 256e-6, "v0": 20.0, "seed": 3}, "HersController": {"controller": 1}}
SUBSET = ["HersController.F", "QuarterCar.z2ddot", "QuarterCar.fd", "HersController.in_fit_range", "Road.q"]


def bits(a):
    return np.ascontiguousarray(np.asarray(a, dtype=np.float64)).view(np.uint64)


def same_result(a, b):
    assert a.names == b.names and a.units == b.units
    assert np.array_equal(bits(a.time), bits(b.time))
    assert np.array_equal(bits(a.data), bits(b.data))


def run_both(make):
    """(kernel run, Python-loop run) of the Master that make(kernel=...) returns; each as (Result or CosimError)."""
    out = []
    for use_kernel in (True, False):
        m = make(kernel=use_kernel)
        try:
            out.append((m.run(), m.stepper))
        except CosimError as e:
            out.append((e, m.stepper))
    (a, sa), (b, sb) = out
    assert (sa, sb) == ("c", "python")
    return a, b


def same_failure(a, b):
    assert isinstance(a, CosimError) and isinstance(b, CosimError)
    assert (a.instance, a.function, a.time, a.status, str(a)) == (b.instance, b.function, b.time, b.status, str(b))
    assert a.messages == b.messages
    same_result(a.result, b.result)
    assert not a.result.complete and a.result.error == b.result.error


def test_the_kernel_builds_here():
    """CI has gcc: the master must step in C there (a silent fallback would hide a broken kernel)."""
    assert loader.library() is not None, loader.reason()


@pytest.fixture(scope="module", params=["pythonfmu", "native"])
def ssp(request, fmu_dir, native_fmu_dir):
    return (fmu_dir if request.param == "pythonfmu" else native_fmu_dir) / "HersSystem.ssp"


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
@pytest.mark.parametrize("outputs", [None, SUBSET], ids=["all", "subset"])
def test_kernel_equals_python_loop(ssp, algorithm, outputs, tmp_path):
    stream = {"n": 0}

    def make(kernel):
        stream["n"] += 1  # the subset runs stream through a 64-row buffer: 7 flushes, the last partial
        where = tmp_path / f"run{stream['n']}.npy" if outputs else None
        return Master(read_ssp(ssp), H, 0.4, algorithm=algorithm, values=VALUES, outputs=outputs, kernel=kernel,
                      stream=where, block=64)
    a, b = run_both(make)
    same_result(a, b)
    assert len(a.time) == 401 and np.ptp(a["HersController.F"]) > 100.0  # it really ran


def test_kernel_with_table_inputs_and_a_set_real_failure(fmu_dir, native_fmu_dir):
    """A replayed table (inputs copied into the pool by the kernel), with a NaN that fmi2SetReal refuses."""
    t = np.linspace(0.0, 0.1, 101)
    for folder in (fmu_dir, native_fmu_dir):
        fmu = folder / "HersController.fmu"
        for bad in (False, True):
            vd = 0.4 * np.cos(40 * t)
            if bad:
                vd[30] = np.nan

            def make(kernel, vd=vd, fmu=fmu):
                return Master(System("HersController", {"HersController": fmu}, []), H, 0.1, algorithm="jacobi",
                              values={"HersController": {"controller": 1}}, kernel=kernel,
                              tables={"HersController": (t, {"fd": 0.01 * np.sin(40 * t), "vd": vd})})
            a, b = run_both(make)
            if bad:
                same_failure(a, b)
                assert (a.function, a.time, len(a.result.time)) == ("fmi2SetReal", 0.03, 31)
                assert "vd (vr 36) must be finite but was nan" in str(a)
            else:
                same_result(a, b)


@pytest.fixture(scope="module")
def faulty(tmp_path_factory, native_fmu_dir):
    """{mode: SSP}: the fault-injection plant between the native Road and HersController."""
    out = tmp_path_factory.mktemp("faulty_stepper")
    plants = build_faulty(out / "fmus")
    return {mode: write_system_ssp(out / f"Fault_{mode}.ssp", {
        "Road": native_fmu_dir / "Road.fmu", "QuarterCar": plant, "HersController": native_fmu_dir / "HersController.fmu"},
        PLAIN_CONNECTIONS) for mode, plant in plants.items() if mode in ("discard", "error")}


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
@pytest.mark.parametrize("mode", ["discard", "error"])
@pytest.mark.parametrize("streamed", [False, True])
def test_failure_mid_run_same_error_and_partial_rows(faulty, mode, algorithm, streamed, tmp_path):
    """The plant fails in fmi2DoStep from t = 0.05 s: 51 rows, the same error, on both loops."""
    n = {"i": 0}

    def make(kernel):
        n["i"] += 1
        return Master(read_ssp(faulty[mode]), H, 0.2, algorithm=algorithm, kernel=kernel, block=16,
                      stream=tmp_path / f"r{n['i']}.npy" if streamed else None,
                      values={"QuarterCar": {"t_fail": 0.05}, "HersController": {"controller": 1}})
    a, b = run_both(make)
    same_failure(a, b)
    assert (a.instance, a.function, len(a.result.time)) == ("QuarterCar", "fmi2DoStep", 51)
    assert a.time == pytest.approx(0.05, abs=1e-12)


def test_without_a_compiler_the_python_loop_runs(native_fmu_dir, monkeypatch, tmp_path):
    """No compiler: loader.library() is None with the reason, and the master steps in Python, same numbers."""
    ref = Master(read_ssp(native_fmu_dir / "HersSystem.ssp"), H, 0.1, values=VALUES).run()
    saved = dict(loader._STATE)
    try:
        loader._STATE.clear()
        monkeypatch.setenv("CC", str(tmp_path / "no-such-cc"))
        monkeypatch.setenv("HERS_COSIM_CACHE", str(tmp_path / "cache"))
        assert loader.library() is None and "no-such-cc" in loader.reason()
        m = Master(read_ssp(native_fmu_dir / "HersSystem.ssp"), H, 0.1, values=VALUES)
        same_result(m.run(), ref)
        assert m.stepper == "python"
    finally:
        loader._STATE.clear()
        loader._STATE.update(saved)


def test_kernel_is_compiled_once_into_its_cache(monkeypatch, tmp_path):
    saved = dict(loader._STATE)
    try:
        monkeypatch.setenv("HERS_COSIM_CACHE", str(tmp_path / "cache"))
        loader._STATE.clear()
        assert loader.library() is not None
        (lib,) = (tmp_path / "cache").glob("step_loop-*.so")
        stamp = lib.stat().st_mtime_ns
        loader._STATE.clear()
        assert loader.library() is not None and lib.stat().st_mtime_ns == stamp  # loaded, not rebuilt
        assert [p.name for p in (tmp_path / "cache").iterdir()] == [lib.name]  # no temporary file left
    finally:
        loader._STATE.clear()
        loader._STATE.update(saved)
