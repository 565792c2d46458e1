"""Either block of HersSystem swaps for a foreign FMU by changing one SSP attribute.

The foreign FMUs are C source FMUs built with fmpy's CMake support (tests/fixtures/vendor):

* ``VendorQuarterCar`` replaces ``QuarterCar``. Same equations and I/O names, classic RK4 with
  0.25 ms sub-steps (ours: 0.5 ms). It has no ``qdot``, ``dF_dvd`` or ``F_0`` input.
* ``LinearDamper`` replaces ``HersController``: F = c vd, zero-order hold, c = 1500 N s/m.

Connections. The vendor blocks lack the optional implicit-coupling signals (Road.qdot,
HersController.dF_dvd, F_0, docs/performance.md), so every system here, ours included, uses
``PLAIN_CONNECTIONS``. With IMPLICIT_CONNECTIONS the swapped SSP would name connectors the foreign
FMUs do not have. Our QuarterCar, seeing those inputs at their start value 0, behaves exactly like
the plain contract. So "our system" and "the swapped system" differ in the component's ``source``
only (test_swap_changes_one_attribute).

Tolerances, and why:

* Plant swap, same sub-step: our plant with ``h_sub_max = 0.25 ms`` runs the same RK4 as the vendor.
  Only the float operation order differs, so 1e-12 of each signal's peak (measured: <= 4e-15).
* Plant swap, our default 0.5 ms sub-step: the difference is integrator error. We measure our plant's
  integrator error in the same closed loop, e_py = max |ours(0.5 ms) - ours(0.01 ms)| (the 10 us plant
  is converged: RK4 error ~ h^4, (0.01/0.5)^4 = 2e-7). The tolerance is 2 e_py. The vendor's error is
  e_py / 16 (RK4 with half the sub-step, checked here as 12..20), so |ours - vendor| <= 17/16 e_py.
  The factor 2 leaves room for the loop's nonlinearity (the NPC law switches). This is derived from
  the measured integrator error, not from the vendor result. Measured: |ours - vendor| = 0.94 e_py,
  and e_py <= 6e-8 of the peak for every signal. That is five orders below the 1 ms coupling error
  (~1e-2, test_vendor_damper_loop_converges_to_monolithic).
* Damper swap: LinearDamper and HersController(damper=1, c_lin=1500) are both a zero-order-hold
  c vd. 1e-12 of the peak (measured: identical).
* Third-party masters on the swapped SSPs: the same 1e-9 as tests/system/test_third_party.py.
"""
import zipfile
from xml.etree import ElementTree as ET

import numpy as np
import pytest

import hosts as M
from cosim.ssp import PLAIN_CONNECTIONS, SSD_NS, write_system_ssp
from fmpy.validation import validate_fmu
from tests.fixtures.vendor.build_vendor import build_vendor_fmus

M.defuse_pythonfmu_exit()

H, T = 1e-3, 0.5
ROADS = {"bump": 1, "random": 2}
ALGORITHMS = ["jacobi", "gauss-seidel"]
PLANT_OUT = ["z2", "z1", "z2dot", "z1dot", "z2ddot", "z1ddot", "fd", "vd", "F_tire"]
PLANT_SIGNALS = [f"QuarterCar.{n}" for n in PLANT_OUT]
LOOP_SIGNALS = PLANT_SIGNALS + ["HersController.F"]


@pytest.fixture(scope="module")
def vendor_fmus(tmp_path_factory):
    return build_vendor_fmus(tmp_path_factory.mktemp("vendor"))


@pytest.fixture(scope="module")
def systems(fmu_dir, vendor_fmus, tmp_path_factory):
    """SSP archives, all with PLAIN_CONNECTIONS: ours, vendor plant, vendor damper, both vendor."""
    d = tmp_path_factory.mktemp("swap_ssp")
    ours = {n: fmu_dir / f"{n}.fmu" for n in ("Road", "QuarterCar", "HersController")}
    variants = {
        "ours": ours,
        "vendor_plant": dict(ours, QuarterCar=vendor_fmus["VendorQuarterCar"]),
        "vendor_damper": dict(ours, HersController=vendor_fmus["LinearDamper"]),
        "both_vendor": dict(ours, QuarterCar=vendor_fmus["VendorQuarterCar"],
                            HersController=vendor_fmus["LinearDamper"]),
    }
    return {k: write_system_ssp(d / f"{k}.ssp", fmus, PLAIN_CONNECTIONS) for k, fmus in variants.items()}


def cosim(ssp, values, algorithm, cache, signals=LOOP_SIGNALS, h=H, t=T):
    return M.run_cosim(ssp, h, t, values, signals=signals, algorithm=algorithm, cache=cache)


def rel_diffs(a, b, signals):
    """max |a - b| / peak(b) per signal; a signal that is 0 throughout must match exactly (0 or inf)."""
    return {s: d / sc if sc > 0 else (0.0 if d == 0 else float("inf"))
            for s, (d, sc) in M.compare(a, b, signals).items()}


def _ssd(ssp):
    with zipfile.ZipFile(ssp) as z:
        return ET.fromstring(z.read("SystemStructure.ssd"))


def test_swap_changes_one_attribute(systems):
    """The swapped SSD equals ours except for QuarterCar's ``source`` (and the FMU in resources/)."""
    ours, theirs = _ssd(systems["ours"]), _ssd(systems["vendor_plant"])
    a, b = list(ours.iter()), list(theirs.iter())
    assert len(a) == len(b)
    diffs = []
    for x, y in zip(a, b):
        assert x.tag == y.tag
        for k in set(x.attrib) | set(y.attrib):
            if x.get(k) != y.get(k):
                diffs.append((x.get("name"), k, x.get(k), y.get(k)))
    assert diffs == [("QuarterCar", "source", "resources/QuarterCar.fmu", "resources/VendorQuarterCar.fmu")]
    comps = {c.get("name") for c in theirs.iter(f"{{{SSD_NS}}}Component")}
    assert comps == {"Road", "QuarterCar", "HersController"}


@pytest.mark.parametrize("name", ["VendorQuarterCar", "LinearDamper"])
def test_vendor_fmus_conform(vendor_fmus, tmp_path, name):
    assert validate_fmu(str(vendor_fmus[name])) == []
    rc, out = M.fmutool_check(vendor_fmus[name], tmp_path)
    assert rc == 0, out
    assert "This FMU seems to be compliant with FMI-2.0" in out and "No semantic error" in out, out


def test_vendor_fmus_honour_the_contract(vendor_fmus):
    """The timing and error contract of tests/fixtures/vendor/README.md, on the FMUs alone.

    LinearDamper: zero-order hold. After doStep, F = c vd(set before the doStep), and a later set
    does not change it. VendorQuarterCar: outputs frozen after doStep, FMU state round trip bitwise.
    Both: NaN/inf and h <= 0 give fmi2Error (3) and a message logged at status fmi2Error. (Its text
    is passed printf-style as ("%s", text). tests.support.fmi's logger does not format, so only the status is
    checked here.)
    """
    from tests.support.fmi import Instance

    d = Instance(vendor_fmus["LinearDamper"], "ld", values={"vd": 0.2})
    try:
        assert d.get("F") == 1500.0 * 0.2  # after exitInitializationMode: from the inputs at that time
        d.set("vd", 0.5)
        assert d.get("F") == 1500.0 * 0.2  # held until the next doStep
        d.s.doStep(0.0, H)
        assert d.get("F") == 1500.0 * 0.5
        d.set("vd", 0.7)
        assert d.get("F") == 1500.0 * 0.5
        assert d.status_of(d.s.setReal, [d.vr["vd"].valueReference], [float("inf")]) == 3
        assert any(st == 3 for st, _ in d.messages)
        for bad in (0.0, -H):
            assert d.status_of(d.s.doStep, H, bad) == 3
    finally:
        d.close()

    q = Instance(vendor_fmus["VendorQuarterCar"], "qc", values={"z2_0": 0.01})
    try:
        q.set("F", 100.0)
        q.s.doStep(0.0, H)
        frozen = [q.get(n) for n in PLANT_OUT]
        q.set("F", 5000.0)
        q.set("q", 0.01)
        assert [q.get(n) for n in PLANT_OUT] == frozen  # outputs stay those of the last doStep
        q.set("F", 100.0)
        q.set("q", 0.0)
        state = q.s.getFMUstate()
        run = []
        for _ in range(3):
            for k in range(1, 11):
                q.s.doStep(k * H, H)
            run.append(q.get("z2"))
            q.s.setFMUstate(q.s.deSerializeFMUstate(q.s.serializeFMUstate(state)) if run[1:] else state)
        assert run[0] == run[1] == run[2]
        q.s.freeFMUstate(state)
        assert q.status_of(q.s.setReal, [q.vr["q"].valueReference], [float("nan")]) == 3
        assert any(st == 3 for st, _ in q.messages)
        assert q.status_of(q.s.doStep, 11 * H, 0.0) == 3
    finally:
        q.close()


# ------------------------------------------------------------------------------------------------
# plant swap
# ------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("algorithm", ALGORITHMS)
@pytest.mark.parametrize("road", list(ROADS))
def test_vendor_plant_is_the_same_integrator(systems, cache, algorithm, road):
    """With our plant at the vendor's 0.25 ms sub-step the two loops agree to round-off."""
    v = {"Road": {"profile": ROADS[road]}, "HersController": {"controller": 1}}
    ours = cosim(systems["ours"], dict(v, QuarterCar={"h_sub_max": 2.5e-4}), algorithm, cache)
    theirs = cosim(systems["vendor_plant"], v, algorithm, cache)
    r = rel_diffs(theirs, ours, LOOP_SIGNALS)
    assert max(r.values()) <= 1e-12, r


@pytest.mark.parametrize("algorithm", ALGORITHMS)
@pytest.mark.parametrize("road", list(ROADS))
def test_vendor_plant_within_integrator_error(systems, cache, algorithm, road):
    """Vendor plant vs ours at our default 0.5 ms sub-step: within 2 x our measured integrator error."""
    v = {"Road": {"profile": ROADS[road]}, "HersController": {"controller": 1}}
    ours = cosim(systems["ours"], v, algorithm, cache)
    converged = cosim(systems["ours"], dict(v, QuarterCar={"h_sub_max": 1e-5}), algorithm, cache)
    theirs = cosim(systems["vendor_plant"], v, algorithm, cache)
    e_py = M.compare(ours, converged)
    e_v = M.compare(theirs, converged)
    diff = M.compare(theirs, ours)
    for s in LOOP_SIGNALS:
        (ep, peak), (ev, _), (d, _) = e_py[s], e_v[s], diff[s]
        assert ep <= 1e-6 * peak, f"{s}: our integrator error {ep:.2e} is not small against the peak {peak:.2e}"
        assert 12 <= ep / ev <= 20, f"{s}: error ratio {ep / ev:.1f} is not that of RK4 with half the sub-step"
        assert d <= 2 * ep, f"{s}: |ours - vendor| = {d:.3e} > 2 x integrator error {ep:.3e}"


# ------------------------------------------------------------------------------------------------
# damper swap
# ------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("algorithm", ALGORITHMS)
@pytest.mark.parametrize("road", list(ROADS))
def test_vendor_damper_equals_linear_mode(systems, cache, algorithm, road):
    """LinearDamper (c = 1500) in place of HersController == HersController(damper=1, c_lin=1500)."""
    signals = LOOP_SIGNALS + ["HersController.P_net"]
    road_v = {"profile": ROADS[road]}
    ours = cosim(systems["ours"], {"Road": road_v, "HersController": {"damper": 1, "c_lin": 1500.0}}, algorithm,
                 cache, signals)
    theirs = cosim(systems["vendor_damper"], {"Road": road_v, "HersController": {"c": 1500.0}}, algorithm, cache,
                   signals)
    r = rel_diffs(theirs, ours, signals)
    assert max(r.values()) <= 1e-12, r
    assert ours["HersController.F"].max() > 100.0  # the damper did work


@pytest.mark.parametrize("plant", ["ours", "vendor"])
@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_vendor_damper_loop_converges_to_monolithic(systems, cache, plant, algorithm):
    """The vendor-damper loop minus the monolithic closed loop with the same damper
    (`hers_fmu.simulate.simulate(..., damper=lambda vd: 1500 vd)`, force continuous in vd, 10 us RK4)
    is the coupling error: a few 1e-3 of the peak at 1 ms, halving with h (first order). Measured at
    1 ms, z2: 0.86 % (Jacobi), 0.57 % (Gauss-Seidel); ratio e(1 ms) / e(0.5 ms) = 2.00."""
    from hers_fmu.road import Road, RoadParams
    from hers_fmu.simulate import simulate

    ssp = systems["vendor_damper" if plant == "ours" else "both_vendor"]
    err = {}
    for h in (1e-3, 5e-4):
        tr = cosim(ssp, {"Road": {"profile": 1}}, algorithm, cache, h=h, t=1.0)
        mono = simulate(Road(RoadParams(profile="bump")), 1.0, h, damper=lambda vd: 1500.0 * vd, mode="sampled",
                        h_int=1e-5)
        err[h] = {}
        for s in ("z2", "z1", "fd", "vd", "F"):
            col = tr["HersController.F" if s == "F" else f"QuarterCar.{s}"]
            err[h][s] = np.max(np.abs(col - mono[s])) / np.max(np.abs(mono[s]))
    for s, e in err[1e-3].items():
        assert e < 0.03, f"{s}: {e:.2%} of the peak away from the monolithic loop at 1 ms"
        assert 1.8 <= e / err[5e-4][s] <= 2.2, f"{s}: error ratio {e / err[5e-4][s]:.2f}, not first order"


# ------------------------------------------------------------------------------------------------
# the swaps in third-party masters
# ------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("variant", ["vendor_plant", "vendor_damper"])
@pytest.mark.parametrize("master", ["ecos", "libcosim", "simulate_ssp"])
def test_swapped_system_in_third_party_master(sandbox, systems, cache, variant, master):
    """The swapped SSPs run unchanged in Ecos, libcosim and simulate_ssp, and match cosim's Jacobi run
    of the same SSP to 1e-9 of the peak. With PLAIN_CONNECTIONS and zero initial outputs (q(0) = 0,
    F(0) = 0), simulate_ssp's zero start values are exact, so it runs unmodified."""
    ssp = systems[variant]
    values = {"Road": {"profile": 2}}
    if variant == "vendor_plant":
        values["HersController"] = {"controller": 1}
    signals = M.output_signals(ssp)
    run = {"ecos": M.run_ecos, "libcosim": M.run_libcosim, "simulate_ssp": M.run_simulate_ssp}[master]
    tr = run(ssp, H, T, values, signals=signals)
    ref = cosim(ssp, values, "jacobi", cache, signals)
    r = rel_diffs(tr, ref, signals)
    assert max(r.values()) <= 1e-9, r


def test_both_vendor_blocks_in_ecos_vs_our_linear_loop(sandbox, systems, cache):
    """Both blocks foreign (VendorQuarterCar + LinearDamper) in Ecos against our FMUs in cosim, with
    our plant at the vendor's sub-step and our controller in linear mode: the same loop to 1e-9."""
    ours = cosim(systems["ours"], {"Road": {"profile": 2}, "QuarterCar": {"h_sub_max": 2.5e-4},
                                   "HersController": {"damper": 1, "c_lin": 1500.0}}, "jacobi", cache)
    theirs = M.run_ecos(systems["both_vendor"], H, T, {"Road": {"profile": 2}}, signals=LOOP_SIGNALS)
    r = rel_diffs(theirs, ours, LOOP_SIGNALS)
    assert max(r.values()) <= 1e-9, r


# ------------------------------------------------------------------------------------------------
# the shipped example scenarios
# ------------------------------------------------------------------------------------------------

def test_shipped_swap_scenarios_run(fmu_dir, vendor_fmus, tmp_path):
    """tests/fixtures/vendor/vendor_{plant,damper}.toml load with cosim.scenario, swap their block
    through ``[system.components]`` and agree with our blocks: the plant within 1e-6 of each peak
    (integrator error, see above), the damper exactly like HersController's linear mode."""
    import shutil

    from tests.fixtures.vendor import swap_example

    (tmp_path / "build").mkdir()
    for p in vendor_fmus.values():  # already built: build_vendor's hash check skips the rebuild
        shutil.copy2(p, tmp_path / "build" / p.name)
    for name in swap_example.SCENARIOS:
        shutil.copy2(swap_example.HERE / name, tmp_path / name)
    swap_example.prepare(tmp_path, fmu_dir=fmu_dir)
    plant = swap_example.run_side_by_side(tmp_path / "vendor_plant.toml", stop_time=0.5)
    assert set(plant) == {"passive", "skyhook", "npc"}
    for variant, diffs in plant.items():
        bad = {s: d for s, (d, peak) in diffs.items() if not d <= 1e-6 * peak + 1e-300}
        assert not bad, (variant, bad)
    damper = swap_example.run_side_by_side(tmp_path / "vendor_damper.toml", stop_time=0.5)
    for variant, diffs in damper.items():
        bad = {s: d for s, (d, peak) in diffs.items() if not d <= 1e-12 * peak + 1e-300}
        assert not bad, (variant, bad)
