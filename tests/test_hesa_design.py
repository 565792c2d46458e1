"""HESA design parameters: fd_scale on F_d, the gain through k_gen; the published HESA bit for bit at scale 1, gain 1."""
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, strategies as st

from hers_fmu import HersValueError, hesa
from hers_fmu.control import LAWS, ControllerParams, Measurement, command_current
from hers_fmu.hesa import DEFAULT_HESA, HesaParams, damper_force, force_slope, uncontrolled_force
from hers_fmu.road import Road, RoadParams
from hers_fmu.simulate import simulate

from fmi_util import Instance

RANDOM_C_20 = Path(__file__).resolve().parent.parent / "cosim" / "scenarios" / "random_C_20.toml"
PUBLISHED_K_GEN = 0.2014
#: The published design given explicitly: scale 1, gain 1 (k_gen at its calibrated value).
EXPLICIT = HesaParams(fd_scale=1.0, k_gen=PUBLISHED_K_GEN)
speeds = st.floats(-10.0, 10.0, allow_nan=False)
currents = st.floats(0.0, 5.0, allow_nan=False)
scales = st.floats(1e-3, 10.0, allow_nan=False)


@pytest.mark.parametrize("bad,why", [(0.0, "fd_scale must be > 0 but was 0.0"), (-0.5, "fd_scale must be > 0"),
                                     (10.5, "fd_scale must be <= 10.0 but was 10.5"),
                                     (math.nan, "fd_scale must be finite"), (math.inf, "fd_scale must be finite"),
                                     ("soft", "fd_scale must be a real number")])
def test_fd_scale_is_validated_like_the_other_parameters(bad, why):
    with pytest.raises(HersValueError, match=f"^{why}"):
        HesaParams(fd_scale=bad)


def test_published_design_is_the_default():
    assert DEFAULT_HESA.fd_scale == 1.0 and DEFAULT_HESA.k_gen == PUBLISHED_K_GEN
    assert EXPLICIT == DEFAULT_HESA


@given(speeds, currents)
def test_scale_1_gain_1_is_bit_identical_pointwise(vd, current):
    assert damper_force(vd, current, EXPLICIT) == damper_force(vd, current)
    assert force_slope(vd, current, EXPLICIT) == force_slope(vd, current)
    assert hesa.generator(vd, current, EXPLICIT) == hesa.generator(vd, current)
    assert hesa.current_for_force(1234.5 * math.copysign(1.0, vd), vd, 5.0, EXPLICIT) == \
        hesa.current_for_force(1234.5 * math.copysign(1.0, vd), vd, 5.0)


@pytest.mark.parametrize("law", sorted(LAWS))
def test_scale_1_gain_1_closed_loop_is_bit_identical(law):
    road = RoadParams(profile="random", Gq=256e-6, v0=20.0, seed=3)
    a = simulate(Road(road), 0.5, 1e-3, law=law, mode="sampled", h_int=5e-4)
    b = simulate(Road(road), 0.5, 1e-3, law=law, hesa=EXPLICIT, mode="sampled", h_int=5e-4)
    for col in a:
        assert np.array_equal(a[col], b[col]), f"{law}: column {col} differs"


@given(speeds, scales)
def test_fd_scale_scales_only_the_uncontrolled_part(vd, s):
    p = HesaParams(fd_scale=s)
    assert uncontrolled_force(vd, p) == s * uncontrolled_force(vd)
    # the current part K(vd) I is the published one at every scale
    assert damper_force(vd, 3.0, p) - uncontrolled_force(vd, p) == pytest.approx(
        damper_force(vd, 3.0) - uncontrolled_force(vd), rel=1e-9, abs=1e-6)


@given(speeds, currents, scales)
def test_scaled_hesa_stays_dissipative_and_monotonic(vd, current, s):
    p = HesaParams(fd_scale=s)
    assert damper_force(vd, current, p) * vd >= 0.0
    assert damper_force(vd + 1e-3, current, p) >= damper_force(vd, current, p)
    assert force_slope(vd, current, p) > 0.0


@pytest.mark.parametrize("vd", [-1.2, -0.3, -0.03, 0.02, 0.3, 1.5])
@pytest.mark.parametrize("s", [0.02, 0.3, 4.0])
def test_scaled_slope_is_the_derivative(vd, s):
    p, eps = HesaParams(fd_scale=s), 1e-7
    fd = (damper_force(vd + eps, 2.0, p) - damper_force(vd - eps, 2.0, p)) / (2 * eps)
    assert force_slope(vd, 2.0, p) == pytest.approx(fd, rel=1e-5)


def test_gain_scales_force_per_ampere_and_emf():
    """g = k_gen / 0.2014: the current part and the EMF scale with g; the same g through 1 / q_m gives the same."""
    for g in (0.5, 2.0, 4.0):
        pk = HesaParams(k_gen=g * PUBLISHED_K_GEN)
        pq = HesaParams(q_m=DEFAULT_HESA.q_m / g)
        for vd in (-0.3, -0.02, 0.04, 0.4):
            kp = damper_force(vd, 1.0) - uncontrolled_force(vd)
            assert damper_force(vd, 1.0, pk) - uncontrolled_force(vd, pk) == pytest.approx(g * kp, rel=1e-12)
            assert hesa.generator(vd, 1.0, pk).emf == pytest.approx(g * hesa.generator(vd, 1.0).emf, rel=1e-12)
            for name in ("emf", "p_elec", "p_shaft"):
                assert getattr(hesa.generator(vd, 1.0, pq), name) == pytest.approx(
                    getattr(hesa.generator(vd, 1.0, pk), name), rel=1e-12)
            assert damper_force(vd, 1.0, pq) == pytest.approx(damper_force(vd, 1.0, pk), rel=1e-12)


def test_controller_fmu_matches_library_on_a_soft_design(fmu_dir):
    soft = HesaParams(fd_scale=0.05, k_gen=4 * PUBLISHED_K_GEN)
    inst = Instance(fmu_dir / "HersController.fmu", values={"controller": 1, "fd_scale": 0.05,
                                                           "k_gen": 4 * PUBLISHED_K_GEN})
    rng = np.random.default_rng(7)
    c = ControllerParams()
    try:
        for k in range(100):
            fd, vd, z2dot, z1dot = (float(x) for x in rng.normal(0, [0.03, 0.3, 0.3, 0.5]))
            for n, v in zip(("fd", "vd", "z2dot", "z1dot"), (fd, vd, z2dot, z1dot)):
                inst.set(n, v)
            inst.s.doStep(k * 1e-3, 1e-3)
            i = command_current("npc", Measurement(fd, vd, z2dot, z1dot), c, soft)
            assert inst.get("I") == i
            assert inst.get("F") == damper_force(vd, i, soft)
            assert inst.get("dF_dvd") == force_slope(vd, i, soft)
    finally:
        inst.close()


def test_fd_scale_is_appended_after_every_other_variable(fmu_dir):
    """New variables go last: every value reference of the published interface stays where it was."""
    from fmpy import read_model_description
    md = read_model_description(str(fmu_dir / "HersController.fmu"))
    names = [v.name for v in md.modelVariables]
    assert names[-1] == "fd_scale" and names[-2] == "current_feasible"
    v = md.modelVariables[-1]
    assert (v.causality, v.variability, v.unit, float(v.start), float(v.max)) == \
        ("parameter", "fixed", "1", 1.0, 10.0)


def test_cosim_with_scale_1_gain_1_is_bit_identical_to_the_default(fmu_dir):
    from cosim.run import run_variant
    from cosim.scenario import load_scenario
    base = {"scenario": {"stop_time": 0.4, "t_metrics_from": 0.0}}
    explicit = dict(base, controller={"fd_scale": 1.0, "k_gen": PUBLISHED_K_GEN})
    path = RANDOM_C_20
    for law in ("npc", "sh_add"):
        a = run_variant(load_scenario(path, fmu_dir=fmu_dir, overrides=base), law, plots=False)
        b = run_variant(load_scenario(path, fmu_dir=fmu_dir, overrides=explicit), law, plots=False)
        assert a.metrics == b.metrics
        for name in a.result.names:
            assert np.array_equal(a.result[name], b.result[name]), f"{law}: {name} differs"


def test_scenario_refuses_fd_scale_out_of_range(fmu_dir):
    from cosim.scenario import ScenarioError, load_scenario
    with pytest.raises(ScenarioError, match=r"controller\.fd_scale: must be in \[1e-09, 10\.0\]"):
        load_scenario(RANDOM_C_20, fmu_dir=fmu_dir, overrides={"controller": {"fd_scale": 0.0}})
