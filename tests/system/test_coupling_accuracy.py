"""The implicit damper coupling: the FMU pair stays accurate and stable under Jacobi coupling at 5-20 ms.

The reference is the continuous monolithic closed loop (hers_fmu.simulate, RK4 at
1e-5 s, the law and the HESA evaluated at every stage).  The co-simulation uses the
system's default coupling: the damper's force-velocity table for the held current
and the road ramp (docs/fmi-tools.md, "Connecting for accuracy").  The random road
is generated on a 10 ms grid so that every compared step sees the same excitation;
finer road content cannot pass any sampled interface (docs/performance.md).
"""
import numpy as np
import pytest

from cosim.master import Master
import hosts as masters
from cosim.ssp import PLAIN_CONNECTIONS, read_ssp
from hers_fmu.road import Road, RoadParams
from hers_fmu.simulate import simulate

LAWS = {"passive": 0, "npc": 1, "skyhook": 2}
CASES = {"bump": ({"profile": 1}, dict(profile="bump"), 0.6),
         "random": ({"profile": 2, "dt_grid": 0.01}, dict(profile="random", dt_grid=0.01), 2.0)}
GOAL = {5e-3: 1.0, 1e-2: 2.0}   # % for both peak and RMS z2''
_REF = {}


def reference(profile, law):
    if (profile, law) not in _REF:
        _, road, t_end = CASES[profile]
        _REF[profile, law] = simulate(Road(RoadParams(**road)), t_end, 5e-4, law=law, mode="continuous", h_int=1e-5)
    return _REF[profile, law]


def errors(time, z2ddot, ref):
    a = np.interp(time, ref["time"], ref["z2ddot"])
    peak = 100 * (np.abs(z2ddot).max() / np.abs(a).max() - 1)
    rms = 100 * (np.sqrt(np.mean(z2ddot ** 2)) / np.sqrt(np.mean(a ** 2)) - 1)
    return peak, rms


def _run(fmu_dir, profile, law, h, connections=None):
    system = read_ssp(fmu_dir / "HersSystem.ssp")
    if connections is not None:
        system.connections = connections
    road, _, t_end = CASES[profile]
    r = Master(system, h, t_end, algorithm="jacobi", values={"Road": road, "HersController": {"controller": LAWS[law]}})
    res = r.run()
    return res.time, res["QuarterCar.z2ddot"]


@pytest.mark.parametrize("h", sorted(GOAL))
@pytest.mark.parametrize("law", sorted(LAWS))
@pytest.mark.parametrize("profile", sorted(CASES))
def test_jacobi_within_goal(fmu_dir, profile, law, h):
    peak, rms = errors(*_run(fmu_dir, profile, law, h), reference(profile, law))
    assert abs(peak) <= GOAL[h] and abs(rms) <= GOAL[h], (peak, rms)


@pytest.mark.parametrize("profile", sorted(CASES))
def test_no_divergence_at_20_ms(fmu_dir, profile):
    t, a = _run(fmu_dir, profile, "passive", 2e-2)
    peak, rms = errors(t, a, reference(profile, "passive"))
    assert np.all(np.isfinite(a)) and abs(peak) < 10 and abs(rms) < 10, (peak, rms)


def test_plain_coupling_diverges_where_the_implicit_one_holds(fmu_dir):
    """The F-only contract still runs (backward compatible) but goes unstable at 10 ms: the reason for the table."""
    t, a = _run(fmu_dir, "bump", "passive", 1e-2, connections=PLAIN_CONNECTIONS)
    peak, _ = errors(t, a, reference("bump", "passive"))
    assert peak > 50
    t, a = _run(fmu_dir, "bump", "passive", 1e-3, connections=PLAIN_CONNECTIONS)
    peak, rms = errors(t, a, reference("bump", "passive"))
    assert abs(peak) < 1 and abs(rms) < 1


@pytest.mark.parametrize("h", sorted(GOAL))
def test_third_party_master_libcosim(fmu_dir, tmp_path, h):
    """The same SSP, unchanged, in libcosim (fixed-step Jacobi): within the goal too."""
    road, _, t_end = CASES["random"]
    values = {"Road": road, "HersController": {"controller": 1}}
    tr = masters.run_libcosim(fmu_dir / "HersSystem.ssp", h, t_end, values, signals=["QuarterCar.z2ddot"],
                              workers=0)
    peak, rms = errors(tr["time"], tr["QuarterCar.z2ddot"], reference("random", "npc"))
    assert abs(peak) <= GOAL[h] and abs(rms) <= GOAL[h], (peak, rms)
