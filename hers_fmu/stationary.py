"""Exact stationary statistics of the linear quarter car on the Eq. 43 random road (numpy / scipy).

The reference that simulated random-road figures are checked against (docs/statistics.md).  The
plant is the quarter car of Eq. 1-2 (Table 1, `vehicle.QuarterCarParams`) in the sign convention of
docs/conventions.md, with a linear damper ``F = c vd`` [N] (positive in tension, as
`damper.linear_force`).  The road is Eq. 43 as `road` defines it,

    q' = -2 pi f0 q + b w(t),

with w unit-intensity white noise (E[w(t) w(s)] = delta(t - s)) and ``b = road.random_road_sigma``
(which carries the ``iso_psd`` switch).  With the road as the fifth state the whole system is

    x = (z2 [m], z2dot [m/s], z1 [m], z1dot [m/s], q [m]),    x' = A x + B w,

and its stationary covariance P solves the Lyapunov equation ``A P + P A^T + B B^T = 0``.  Every
output y = C x is linear in x, so its stationary RMS is ``sqrt(C P C^T)`` exactly (all means are 0).

Assumptions, each where it is used: the process is the continuous one (the generator of `road.Road`
samples it exactly on its grid but interpolates linearly between grid points and so lacks content
above 1 / (2 dt_grid); docs/statistics.md bounds the effect); f0 > 0 (f0 = 0 is a random walk with
no stationary state); c > 0 (c = 0 leaves the car undamped, with no stationary state either).

This is analysis after or beside a run, never on an FMU's step path.
"""
import math

import numpy as np
from scipy import linalg

from .errors import HersValueError, check_finite
from .road import RoadParams, random_road_sigma
from .vehicle import DEFAULT_CAR, state_space

__all__ = ["OUTPUTS", "system", "output_matrix", "stationary_covariance", "stationary_rms"]

#: Outputs of `stationary_rms`, named as the columns of `simulate.simulate`:
#: body acceleration z2'' [m/s^2], suspension deflection fd = z2 - z1 [m], dynamic tyre force
#: F_tire = k_t (z1 - q) [N], suspension velocity vd = z2dot - z1dot [m/s], road q [m].
OUTPUTS = ("z2ddot", "fd", "F_tire", "vd", "q")

#: The random road of Eq. 43 at its defaults (class C, 20 m/s, f0 = 0.1 Hz, Eq. 43 as printed).
DEFAULT_ROAD = RoadParams(profile="random")


def system(c, car=DEFAULT_CAR, road=DEFAULT_ROAD, gain=None):
    """The state-space model ``x' = A x + B w`` of the quarter car with a linear damper on the Eq. 43 road.

    The car rows are Eq. 2 (`vehicle.state_space`, state (z2, z2dot, z1, z1dot), inputs (F, q)) with
    the damper force ``F = c vd = c (z2dot - z1dot)`` fed back and the road q as a fifth state; the road
    row is Eq. 43, ``q' = -2 pi f0 q + b w``.

    Parameters
    ----------
    c : float
        Damper coefficient [N s/m], > 0 (e.g. `damper.DamperParams.c_lin`, 1500).
    car : vehicle.QuarterCarParams
        m_b [kg], m_w [kg], k_s [N/m], k_t [N/m] (Table 1).
    road : road.RoadParams
        Its f0 [Hz] (> 0), v0 [m/s], Gq [m^3], n0 [1/m] and iso_psd; the profile is not read.
    gain : float or None
        Noise gain b [m/s^0.5]; None (default) takes ``road.random_road_sigma(road)``.  Another value
        is for tests that must show a wrong road would be detected.

    Returns
    -------
    (ndarray, ndarray)
        A (5x5) [1/s and the units that make x' consistent], B (5x1) [m/s^0.5 in the q row].
    """
    c = check_finite("c", c, "N s/m")
    if not c > 0.0:
        raise HersValueError(f"c must be > 0 for a stationary state but was {c!r} (N s/m)")
    if not road.f0 > 0.0:
        raise HersValueError(f"f0 must be > 0 for a stationary road but was {road.f0!r} (Hz)")
    b = random_road_sigma(road) if gain is None else check_finite("gain", gain, "m/s^0.5")
    a_car, b_car, _, _ = (np.asarray(m, dtype=float) for m in state_space(car))
    dvd = np.array([0.0, 1.0, 0.0, -1.0])  # vd = z2dot - z1dot
    a = np.zeros((5, 5))
    a[:4, :4] = a_car + c * np.outer(b_car[:, 0], dvd)  # F = c vd into the force column of Eq. 2
    a[:4, 4] = b_car[:, 1]                                 # the road column of Eq. 2
    a[4, 4] = -2.0 * math.pi * road.f0                     # Eq. 43
    bw = np.zeros((5, 1))
    bw[4, 0] = b
    return a, bw


def output_matrix(c, car=DEFAULT_CAR):
    """Rows of C (one per name in `OUTPUTS`) with y = C x for x = (z2, z2dot, z1, z1dot, q).

    z2'' is Eq. 2's third output with F = c vd, ``m_b z2'' = -k_s fd - c vd``; F_tire = k_t (z1 - q)
    as docs/conventions.md and `simulate.simulate` define it.

    Parameters
    ----------
    c : float
        Damper coefficient [N s/m].
    car : vehicle.QuarterCarParams

    Returns
    -------
    ndarray, shape (5, 5)
    """
    _, _, c_car, d_car = (np.asarray(m, dtype=float) for m in state_space(car))
    dvd = np.array([0.0, 1.0, 0.0, -1.0])
    rows = np.zeros((len(OUTPUTS), 5))
    rows[0, :4] = c_car[2] + d_car[2, 0] * c * dvd
    rows[1, :4] = [1.0, 0.0, -1.0, 0.0]
    rows[2, :] = [0.0, 0.0, car.k_t, 0.0, -car.k_t]
    rows[3, :4] = dvd
    rows[4, 4] = 1.0
    return rows


def stationary_covariance(c, car=DEFAULT_CAR, road=DEFAULT_ROAD, gain=None):
    """Stationary covariance P of x = (z2, z2dot, z1, z1dot, q): ``A P + P A^T + B B^T = 0``.

    Solved with scipy.linalg.solve_continuous_lyapunov.  Parameters as in `system`.

    Returns
    -------
    ndarray, shape (5, 5)
        Symmetric, in the units of x x^T [m^2, m^2/s, ...].

    Raises
    ------
    HersValueError
        If A is not Hurwitz (no stationary state).
    """
    a, bw = system(c, car, road, gain)
    lam = np.linalg.eigvals(a)
    if not np.all(lam.real < 0.0):
        raise HersValueError(f"the system has no stationary state: eigenvalues {lam!r} (1/s)")
    p = linalg.solve_continuous_lyapunov(a, -bw @ bw.T)
    return 0.5 * (p + p.T)


def stationary_rms(c, car=DEFAULT_CAR, road=DEFAULT_ROAD, gain=None):
    """Exact stationary RMS of z2'' [m/s^2], fd [m], F_tire [N], vd [m/s] and q [m].

    ``rms(y) = sqrt(C P C^T)`` with P from `stationary_covariance` and C from `output_matrix`; every
    mean is 0, so this is also the standard deviation.  Parameters as in `system`.

    Returns
    -------
    dict of str -> float
        Keyed by `OUTPUTS` (the names of `simulate.simulate`'s columns).
    """
    p = stationary_covariance(c, car, road, gain)
    rows = output_matrix(c, car)
    var = np.einsum("ij,jk,ik->i", rows, p, rows)
    return {name: float(math.sqrt(v)) for name, v in zip(OUTPUTS, var)}
