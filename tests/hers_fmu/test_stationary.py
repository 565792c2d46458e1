"""Exact stationary references (hers_fmu.stationary) and the simulator measured against them.

Two checks of different kinds:

* the Lyapunov RMS against an independent route to the same number: the frequency response of the
  equations of motion (written out here from docs/conventions.md, not from the state space) times
  the road PSD `random_road_psd`, integrated over frequency;
* the monolithic simulator (`simulate`, linear damper, the random road generator, `metrics.rms`)
  over many seeds: the exact value must lie in the 95 % interval of the seeds' mean, and a road
  with a 10 % wrong noise gain must not.  This is the check on road generator, integrator and
  metrics together.
"""
import math
import time

import numpy as np
import pytest
from scipy import integrate

from hers_fmu import HersValueError
from hers_fmu.metrics import rms
from hers_fmu.road import Road, RoadParams, random_road_psd, random_road_sigma
from hers_fmu.seeds import mean_interval
from hers_fmu.simulate import simulate
from hers_fmu.stationary import OUTPUTS, stationary_covariance, stationary_rms, system
from hers_fmu.vehicle import DEFAULT_CAR, QuarterCarParams

C_LIN = 1500.0  # damper.DamperParams' default linear damper [N s/m]


def _response(f, c, car):
    """Frequency response from q to each of OUTPUTS at f [Hz], from Eq. 1 in the conventions' sign.

    m_b z2'' = -k_s (z2 - z1) - c (z2' - z1'),  m_w z1'' = k_s (z2 - z1) + c (z2' - z1') - k_t (z1 - q).
    """
    s = 2j * math.pi * f
    k = c * s + car.k_s
    m = np.array([[car.m_b * s * s + k, -k], [-k, car.m_w * s * s + k + car.k_t]])
    z2, z1 = np.linalg.solve(m, np.array([0.0, car.k_t]))
    return {"z2ddot": s * s * z2, "fd": z2 - z1, "F_tire": car.k_t * (z1 - 1.0), "vd": s * (z2 - z1), "q": 1.0}


def _spectral_rms(name, c, car, road):
    """sqrt of the integral over f in [0, inf) of |H(f)|^2 random_road_psd(f) [unit of the output]."""
    def g(f):
        return abs(_response(f, c, car)[name]) ** 2 * random_road_psd(f, road)
    edges = [0.0, 0.05, 0.3, 0.7, 1.0, 1.5, 3.0, 6.0, 8.0, 12.0, 30.0, 100.0, 1000.0]
    total = sum(integrate.quad(g, lo, hi, epsabs=0.0, epsrel=1e-12, limit=400)[0] for lo, hi in zip(edges, edges[1:]))
    total += integrate.quad(g, edges[-1], np.inf, epsabs=0.0, epsrel=1e-12, limit=400)[0]
    return math.sqrt(total)


CASES = [
    (C_LIN, DEFAULT_CAR, RoadParams(profile="random")),
    (C_LIN, DEFAULT_CAR, RoadParams(profile="random", iso_psd=True)),
    (800.0, QuarterCarParams(m_b=300.0, m_w=40.0, k_s=20000.0, k_t=180000.0),
     RoadParams(profile="random", Gq=64e-6, v0=12.0, f0=0.05, n0=0.1)),
    (4000.0, DEFAULT_CAR, RoadParams(profile="random", f0=0.3, v0=30.0)),
]


@pytest.mark.parametrize("c,car,road", CASES)
@pytest.mark.parametrize("name", OUTPUTS)
def test_lyapunov_rms_equals_the_integral_of_the_response_times_the_road_psd(name, c, car, road):
    assert stationary_rms(c, car, road)[name] == pytest.approx(_spectral_rms(name, c, car, road), rel=1e-6)


def test_road_variance_is_the_ou_variance():
    road = RoadParams(profile="random")
    b, a = random_road_sigma(road), 2.0 * math.pi * road.f0
    assert stationary_rms(C_LIN, road=road)["q"] == pytest.approx(b / math.sqrt(2.0 * a), rel=1e-12)


def test_the_covariance_solves_the_lyapunov_equation():
    a, bw = system(C_LIN)
    p = stationary_covariance(C_LIN)
    assert np.allclose(a @ p + p @ a.T + bw @ bw.T, 0.0, atol=1e-12 * np.abs(p).max())
    assert np.all(np.linalg.eigvalsh(p) > 0.0)


def test_rms_scales_with_the_road_gain():
    road = RoadParams(profile="random")
    r1, r2 = stationary_rms(C_LIN, road=road), stationary_rms(C_LIN, road=road, gain=1.1 * random_road_sigma(road))
    assert all(r2[k] == pytest.approx(1.1 * r1[k], rel=1e-12) for k in OUTPUTS)
    # the ISO switch is the gain divided by sqrt(2)
    iso = stationary_rms(C_LIN, road=RoadParams(profile="random", iso_psd=True))
    assert all(iso[k] == pytest.approx(r1[k] / math.sqrt(2.0), rel=1e-12) for k in OUTPUTS)


@pytest.mark.parametrize("kw,match", [(dict(c=0.0), "^c must be > 0"), (dict(c=-1.0), "^c must be > 0"),
                                      (dict(c=float("nan")), "^c must be finite"),
                                      (dict(c=C_LIN, road=RoadParams(profile="random", f0=0.0)), "^f0 must be > 0")])
def test_no_stationary_state_is_refused(kw, match):
    with pytest.raises(HersValueError, match=match):
        stationary_rms(**kw)


# --- the simulator against the exact value -------------------------------------------------------------------------

N_SEEDS = 20       # independent roads (seeds 1..20)
T_SKIP = 10.0      # discarded start [s]: the road starts at q = 0 and its variance settles with 1 / (4 pi f0) = 0.8 s;
                   # the body's slowest mode decays with 1 / (zeta w_n) = 0.53 s; 10 s is > 12 of the slower one
T_WINDOW = 60.0    # measured window [s] after T_SKIP
CHECKED = ("z2ddot", "fd", "F_tire")


@pytest.fixture(scope="module")
def per_seed():
    """RMS of each CHECKED column over [T_SKIP, T_SKIP + T_WINDOW] for seeds 1..N_SEEDS, and the run time [s]."""
    t0 = time.perf_counter()
    out = {k: [] for k in CHECKED}
    for seed in range(1, N_SEEDS + 1):
        r = simulate(Road(RoadParams(profile="random", seed=seed)), T_SKIP + T_WINDOW, 1e-3,
                     damper=lambda vd: C_LIN * vd, h_int=1e-3)
        sel = r["time"] >= T_SKIP
        for k in CHECKED:
            out[k].append(rms(r[k][sel]))
    return out, time.perf_counter() - t0


@pytest.mark.parametrize("name", CHECKED)
def test_simulated_mean_over_seeds_contains_the_lyapunov_value(per_seed, name):
    iv = mean_interval(per_seed[0][name])
    exact = stationary_rms(C_LIN)[name]
    assert iv.contains(exact), f"{name}: exact {exact!r} outside {iv.mean!r} +- {iv.half_width!r} ({iv.n} seeds)"
    # the interval is narrow enough to mean something: under 3 % of the value
    assert iv.half_width < 0.03 * exact


@pytest.mark.parametrize("name", CHECKED)
def test_a_road_gain_ten_percent_off_would_be_caught(per_seed, name):
    road = RoadParams(profile="random")
    wrong = stationary_rms(C_LIN, road=road, gain=1.1 * random_road_sigma(road))[name]
    low = stationary_rms(C_LIN, road=road, gain=random_road_sigma(road) / 1.1)[name]
    iv = mean_interval(per_seed[0][name])
    assert not iv.contains(wrong) and not iv.contains(low)
