"""hers_fmu: physics and control of a hydraulic-electric regenerative suspension.

Reference: Gong, Guo, Xu, Fang, "The net power control of hydraulic-electricity
energy regenerative suspension" (J. Vibroengineering, 2017).  Equation numbers
in the docstrings are the paper's.  Sign conventions: docs/conventions.md.

Modules (one concept each; none of them knows about FMI):

- `hesa`: HESA damping force, Eq. 11-20, and the generator's energy flow.
- `control`: the current-selecting laws: passive, NPC (Eq. 26-36), skyhook (Eq. 39-41),
  groundhook, hybrid, ADD, SH-ADD, PDD, clipped LQR, harvest-aware NPC (docs/controllers.md).
- `vehicle`: the quarter car, Eq. 1-2, and its communication step.
- `road`: bump Eq. 42, random road Eq. 43, sine, sweep, impulse.
- `metrics`: RMS, peaks, ISO 2631-1 Wk, tyre load, power (numpy/scipy).
- `simulate`: the monolithic closed loop without FMI, the reference.
- `stationary`: exact stationary RMS of the linear quarter car on the Eq. 43 road (Lyapunov; numpy/scipy).
- `seeds`: the mean over seeds and paired differences with Student t intervals (numpy/scipy).

`hesa`, `control`, `vehicle` and `road` use only the standard library, so they
run inside an FMU with nothing but a Python interpreter.
"""
__version__ = "0.1.0"

from .errors import HersValueError  # noqa: F401

__all__ = ["HersValueError", "__version__"]
