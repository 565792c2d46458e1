"""The ideal semi-active damper (HersController damper = 2): physics, bad input, FMU equality, state, coupling.

The law's demand is realised as a force within [c_min, c_max] abs(vd) with the sign of vd; the damper holds its
coefficient over the step (hers_fmu.damper.ideal_force, docs/controllers.md).
"""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from fmi_util import Instance
from hers_fmu import HersValueError
from hers_fmu.constants import N_TABLE
from hers_fmu.control import (CURRENT, FORCE, IDEAL_AS, LAW_IDS, LAWS, SWITCH, ControllerParams, Demand, Measurement,
                              demand)
from hers_fmu.damper import DAMPERS, IdealDamperParams, ideal_force
from hers_fmu.hesa import table_breakpoints
from hers_fmu.road import Road, RoadParams
from hers_fmu.vehicle import DEFAULT_CAR, step as car_step

C = ControllerParams()
sig = st.floats(-5.0, 5.0, allow_nan=False)
coef = st.floats(0.0, 1e5, allow_nan=False)


def realise(law, m, c=C, p=IdealDamperParams()):
    return ideal_force(demand(IDEAL_AS.get(law, law), m, c), m.vd, c.I_max, p)


# ---- physics of the realisation --------------------------------------------------------------
@pytest.mark.parametrize("law", sorted(LAWS))
@settings(max_examples=120)
@given(fd=st.floats(-0.3, 0.3), vd=sig, z2dot=sig, z1dot=sig, z2ddot=st.floats(-50, 50), tire=st.floats(-0.1, 0.1),
       lo=coef, span=coef, i_max=st.floats(0.0, 20.0), frac=st.floats(0.0, 1.0))
def test_force_within_bounds_and_dissipative(law, fd, vd, z2dot, z1dot, z2ddot, tire, lo, span, i_max, frac):
    c = ControllerParams(I_max=i_max, I_passive=frac * i_max)
    p = IdealDamperParams(c_min=lo, c_max=lo + span)
    f, held = realise(law, Measurement(fd, vd, z2dot, z1dot, z2ddot, tire), c, p)
    eps = 1e-12 * (1.0 + abs(f))
    assert f * vd >= 0.0                                          # F vd >= 0: it only dissipates
    assert p.c_min * abs(vd) - eps <= abs(f) <= p.c_max * abs(vd) + eps
    assert p.c_min * (1 - 1e-12) <= held <= p.c_max * (1 + 1e-12)
    assert f == pytest.approx(held * vd, rel=1e-12, abs=1e-300)  # the held coefficient gives the force


@given(fd=st.floats(-0.3, 0.3), vd=st.floats(-3.0, 3.0), lo=coef, span=coef)
def test_npc_zeroes_net_power_where_reachable_and_minimises_it_elsewhere(fd, vd, lo, span):
    p = IdealDamperParams(c_min=lo, c_max=lo + span)
    f, _ = realise("npc", Measurement(fd, vd), C, p)
    p_net = (C.k_s * fd + f) * vd
    if fd * vd < 0.0 and p.c_min * abs(vd) < C.k_s * abs(fd) < p.c_max * abs(vd):
        assert p_net == 0.0                                       # Eq. 27: exactly, F = -k_s fd
    others = [(C.k_s * fd + x * vd) * vd for x in np.linspace(p.c_min, p.c_max, 41)]
    assert abs(p_net) <= min(abs(x) for x in others) * (1 + 1e-9) + 1e-9


def test_hand_cases():
    p = IdealDamperParams(c_min=300.0, c_max=3000.0)
    # NPC, spring compressed while extending: F* = 15000 * 0.01 = 150 N; the range is [300, 3000] abs(vd)
    assert realise("npc", Measurement(fd=-0.01, vd=0.01), C, p) == (30.0, 3000.0)      # clipped at c_max
    assert realise("npc", Measurement(fd=-0.01, vd=0.1), C, p) == (150.0, 1500.0)      # exactly -k_s fd
    assert realise("npc", Measurement(fd=0.01, vd=0.1), C, p) == (30.0, 300.0)         # fd vd > 0: least force
    assert realise("npc", Measurement(fd=-0.01, vd=0.0), C, p) == (0.0, 300.0)         # at rest: no force
    # skyhook, Eq. 39-41: F* = 2100 (0.3 - 0.45 0.1) = 535.5 N at vd = 0.2 m/s (the HESA could not: F_d = 2000 N)
    f, held = realise("skyhook", Measurement(vd=0.2, z2dot=0.3, z1dot=0.1), C, p)
    assert f == pytest.approx(535.5, rel=1e-12) and held == pytest.approx(535.5 / 0.2, rel=1e-12)
    assert realise("skyhook", Measurement(vd=-0.1, z2dot=0.2, z1dot=0.3), C, p) == (-30.0, 300.0)  # wrong sign
    # two-state ADD: on is c_max, off c_min
    assert realise("add", Measurement(vd=0.1, z2ddot=1.0), C, p) == (300.0, 3000.0)
    assert realise("add", Measurement(vd=0.1, z2ddot=-1.0), C, p) == (30.0, 300.0)
    # passive: the fraction I_passive / I_max of the range
    assert realise("passive", Measurement(vd=0.1), ControllerParams(I_passive=2.0), p) == pytest.approx(
        (0.1 * (300.0 + 0.4 * 2700.0), 300.0 + 0.4 * 2700.0))
    assert realise("passive", Measurement(vd=0.1), ControllerParams(I_max=0.0), p) == pytest.approx((30.0, 300.0))


def test_npc_harvest_is_npc_on_the_ideal_damper():
    assert IDEAL_AS == {"npc_harvest": "npc"}
    rng = np.random.default_rng(3)
    c = ControllerParams(w_harvest=0.7)
    for _ in range(200):
        m = Measurement(*rng.normal(0, [0.02, 0.2, 0.3, 0.3]))
        assert realise("npc_harvest", m, c) == realise("npc", m, c)


@given(d=st.sampled_from([Demand(FORCE, 1e308), Demand(FORCE, -1e308), Demand(FORCE, math.inf), Demand(SWITCH, 1.0),
                          Demand(CURRENT, 1e300)]), vd=st.sampled_from([5e-324, -5e-324, 1e-300, 1e300]))
def test_extreme_demands_stay_in_range(d, vd):
    p = IdealDamperParams(c_min=10.0, c_max=20.0)
    f, held = ideal_force(d, vd, 5.0, p)
    assert held in (10.0, 20.0) and f * vd >= 0.0 and f == held * vd


@given(c=st.floats(0.0, 1e5), law=st.sampled_from(sorted(LAWS)), fd=st.floats(-0.3, 0.3), vd=sig, z2dot=sig,
       z1dot=sig, z2ddot=st.floats(-50, 50))
def test_equal_bounds_are_the_linear_damper_bit_for_bit(c, law, fd, vd, z2dot, z1dot, z2ddot):
    f, held = realise(law, Measurement(fd, vd, z2dot, z1dot, z2ddot), C, IdealDamperParams(c_min=c, c_max=c))
    assert held == c and f == c * vd


# ---- bad input --------------------------------------------------------------------------------
@pytest.mark.parametrize("kw,match", [
    (dict(c_min=2000.0, c_max=1000.0), r"^c_min must be <= c_max \(1000.0 N s/m\) but was 2000.0"),
    (dict(c_min=-1.0), r"^c_min must be >= 0.0 but was -1.0 \(N.s/m\)"),
    (dict(c_max=math.nan), r"^c_max must be finite but was nan"),
    (dict(c_max=math.inf), r"^c_max must be finite")])
def test_bad_parameters_are_named(kw, match):
    with pytest.raises(HersValueError, match=match):
        IdealDamperParams(**kw)


def test_ideal_is_damper_2():
    assert DAMPERS == {"hesa": 0, "linear": 1, "ideal": 2}


# ---- the FMU ------------------------------------------------------------------------------------
IDEAL = {"damper": 2, "c_min": 400.0, "c_max": 6000.0}


@pytest.mark.parametrize("law", sorted(LAWS, key=LAW_IDS.get))
def test_fmu_matches_library(fmu_dir, law):
    inst = Instance(fmu_dir / "HersController.fmu", values={"controller": LAW_IDS[law], **IDEAL})
    p = IdealDamperParams(c_min=IDEAL["c_min"], c_max=IDEAL["c_max"])
    vs = table_breakpoints()
    rng = np.random.default_rng(LAW_IDS[law])
    try:
        for k in range(120):
            fd, vd, z2dot, z1dot, z2ddot, f_tire = (float(x) for x in rng.normal(0, [0.02, 0.2, 0.2, 0.3, 3, 600]))
            for n, v in zip(("fd", "vd", "z2dot", "z1dot", "z2ddot", "F_tire"), (fd, vd, z2dot, z1dot, z2ddot, f_tire)):
                inst.set(n, v)
            inst.s.doStep(k * 1e-3, 1e-3)
            f, held = realise(law, Measurement(fd, vd, z2dot, z1dot, z2ddot, f_tire / 1e5), C, p)
            assert inst.get("F") == f and inst.get("dF_dvd") == held and inst.get("F_0") == f - held * vd
            assert (inst.get("I"), inst.get("P_elec")) == (0.0, 0.0)
            assert inst.get("P_mech") == f * vd >= 0.0 and inst.get("P_net") == (C.k_s * fd + f) * vd
            assert inst.get("current_feasible") and inst.get("in_fit_range")
            assert [inst.get(f"fv_F_{j}") for j in range(1, N_TABLE + 1)] == [held * v for v in vs]
    finally:
        inst.close()


def test_fmu_declares_the_parameters_after_every_other_variable(fmu_dir):
    from fmpy import read_model_description
    md = read_model_description(str(fmu_dir / "HersController.fmu"))
    names = [v.name for v in md.modelVariables]
    assert names[-2:] == ["c_min", "c_max"]
    by = {v.name: v for v in md.modelVariables}
    assert by["c_min"].unit == by["c_max"].unit == "N.s/m" and by["c_min"].min == "0.0"
    assert "2 = ideal" in by["damper"].description and by["damper"].max == "2"


def test_fmu_refuses_crossed_bounds_and_negative_values(fmu_dir):
    inst = Instance(fmu_dir / "HersController.fmu", values={"damper": 2, "c_min": 5000.0, "c_max": 1000.0}, init=False)
    inst.s.enterInitializationMode()
    assert inst.status_of(inst.s.exitInitializationMode) == 3
    assert any("c_min must be <= c_max" in m for _, m in inst.messages), inst.messages
    assert inst.status_of(inst.s.doStep, 0.0, 1e-3) >= 2
    inst.close()
    inst = Instance(fmu_dir / "HersController.fmu", init=False)
    assert inst.status_of(inst.s.setReal, [inst.vr["c_min"].valueReference], [-1.0]) == 3
    assert any("c_min must be >= 0.0 but was -1.0" in m for _, m in inst.messages)
    inst.close()


def test_fmu_state_rollback_in_ideal_mode(fmu_dir):
    from test_fmus import SIGNALS, _run
    inst = Instance(fmu_dir / "HersController.fmu", values={"controller": 2, **IDEAL})
    try:
        _run(inst, 100, inputs=SIGNALS["HersController"])
        state = inst.s.getFMUstate()
        first = _run(inst, 100, t0=0.1, inputs=SIGNALS["HersController"])
        blob = inst.s.serializeFMUstate(state)
        inst.s.setFMUstate(state)
        again = _run(inst, 100, t0=0.1, inputs=SIGNALS["HersController"])
        inst.s.freeFMUstate(state)
        restored = inst.s.deSerializeFMUstate(blob)
        inst.s.setFMUstate(restored)
        third = _run(inst, 100, t0=0.1, inputs=SIGNALS["HersController"])
        inst.s.freeFMUstate(restored)
        assert again == first and third == first
        assert any(row != first[0] for row in first)
    finally:
        inst.close()


# ---- the co-simulation: power, coupling -------------------------------------------------------
def _cosim(fmu_dir, controller, profile=2, t_end=2.0, **ctrl):
    from cosim.master import Master
    from cosim.ssp import read_ssp
    return Master(read_ssp(fmu_dir / "HersSystem.ssp"), 1e-3, t_end,
                  values={"Road": {"profile": profile, "seed": 5}, "HersController": {"controller": controller,
                                                                                        **ctrl}}).run()


@pytest.mark.parametrize("law", sorted(LAWS, key=LAW_IDS.get))
def test_cosim_power_check(fmu_dir, law):
    """Every law on the ideal damper over a random road: F vd >= 0 and P_elec = 0 <= P_mech at every sample."""
    r = _cosim(fmu_dir, LAW_IDS[law], **IDEAL)
    f, vd = r["HersController.F"], r["QuarterCar.vd"]
    assert np.all(r["HersController.P_mech"] >= 0.0) and np.all(r["HersController.P_elec"] == 0.0)
    assert np.all(f * vd >= 0.0)
    held = r["HersController.dF_dvd"]
    assert np.all((held >= IDEAL["c_min"] * (1 - 1e-12)) & (held <= IDEAL["c_max"] * (1 + 1e-12)))


def test_cosim_with_equal_bounds_is_the_linear_damper(fmu_dir):
    lin = _cosim(fmu_dir, LAW_IDS["skyhook"], damper=1, c_lin=1500.0)
    for law in ("npc", "skyhook", "add", "passive"):
        r = _cosim(fmu_dir, LAW_IDS[law], damper=2, c_min=1500.0, c_max=1500.0)
        for col in ("QuarterCar.z2", "QuarterCar.z1", "QuarterCar.z2ddot", "HersController.F"):
            assert np.array_equal(r[col], lin[col]), (law, col)


def test_cosim_holds_the_coefficient_over_the_step(fmu_dir):
    """Gauss-Seidel rebuilt from hers_fmu: the law samples the plant at t_k, the plant integrates F = c_held vd(t)
    (the published table) over [t_k, t_k + h].  The co-simulation's states agree to rounding."""
    r = _cosim(fmu_dir, LAW_IDS["npc"], profile=1, t_end=0.6, **IDEAL)
    p, road, vs = IdealDamperParams(c_min=IDEAL["c_min"], c_max=IDEAL["c_max"]), Road(RoadParams(profile="bump")), \
        table_breakpoints()
    x, h = (0.0, 0.0, 0.0, 0.0), 1e-3
    states = [x]
    for k in range(600):
        t = k * h
        m = Measurement(x[0] - x[2], x[1] - x[3], x[1], x[3])
        f, held = ideal_force(demand("npc", m, C), m.vd, C.I_max, p)
        q = road.value(t)
        x, _, _ = car_step(x, f, q, h, DEFAULT_CAR, dfdv=held, f0=f - held * m.vd, qdot=road.slope(t, h),
                           table=(vs, [held * v for v in vs]))
        states.append(x)
    ref = np.array(states)
    got = np.column_stack([r[f"QuarterCar.{n}"] for n in ("z2", "z2dot", "z1", "z1dot")])
    assert got.shape == ref.shape
    assert np.max(np.abs(got - ref) / np.max(np.abs(ref), axis=0)) < 1e-9
    # and where NPC's force was reachable, the net power it reports is zero
    p_net, f = r["HersController.P_net"], r["HersController.F"]
    fd, vd = r["QuarterCar.fd"], r["QuarterCar.vd"]
    reach = (fd * vd < 0) & (IDEAL["c_min"] * abs(vd) < C.k_s * abs(fd)) & (C.k_s * abs(fd) < IDEAL["c_max"] * abs(vd))
    assert reach.sum() > 50 and np.all(p_net[reach] == 0.0)
