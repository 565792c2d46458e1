"""cosim's master, both algorithms, on the native SSP and on the pythonfmu SSP: the same numbers.

The third-party masters are compared with cosim on each build in tests/system/test_third_party.py; this closes the
square: cosim (Gauss-Seidel and Jacobi, the C step kernel) on the native build against cosim on the pythonfmu
build, 0.5 s of the bump and of the random road at h = 1 ms, every Real output within 1e-9 of its peak.
"""
import pytest

import hosts as M
from tests.system.test_third_party import H, SCENARIOS, T, assert_same


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
@pytest.mark.parametrize("scenario", list(SCENARIOS))
def test_cosim_native_matches_cosim_pythonfmu(fmu_dir, native_fmu_dir, cache, algorithm, scenario):
    nat, py = native_fmu_dir / "HersSystem.ssp", fmu_dir / "HersSystem.ssp"
    signals = M.output_signals(nat)
    assert signals == M.output_signals(py)
    a = M.run_cosim(nat, H, T, SCENARIOS[scenario], signals=signals, algorithm=algorithm, cache=cache)
    b = M.run_cosim(py, H, T, SCENARIOS[scenario], signals=signals, algorithm=algorithm, cache=cache)
    diffs = assert_same(a, b, what=f"cosim {algorithm} on the native build")
    assert diffs["HersController.F"][1] > 100.0  # it really ran
