"""Which damper HersController drives: the HESA of Eq. 20, or a linear viscous damper as a baseline.

With the HESA (`hesa.damper_force`) the control law picks the generator
current.  The linear damper ``F = c_lin vd`` is the conventional passive
damper the paper's "without control" results can be set against
(docs/reproduction.md): the law and the generator are bypassed.

Only the standard library is used: this runs in the HersController FMU.
"""
from dataclasses import dataclass

from .quantity import check_fields, param

__all__ = ["DAMPERS", "DamperParams", "linear_force"]

#: Damper model name -> integer id (HersController's `damper` parameter).
DAMPERS = {"hesa": 0, "linear": 1}


@dataclass(frozen=True)
class DamperParams:
    """The damper model and the coefficient of the linear one.

    Attributes
    ----------
    damper : str
        One of `DAMPERS`.
    c_lin : float
        Coefficient of the linear damper [N s/m]; 1500 is assumed (a body
        damping ratio of 1500 / (2 sqrt(k_s m_b)) = 0.31 on the Table 1 car).
    """

    damper: str = param("hesa", "", "Damper model: 0 = hesa (the HESA of Eq. 20), 1 = linear (viscous, F = c_lin vd; "
                        "a conventional damper for comparison: the law and the generator are bypassed)",
                        choices={v: k for k, v in DAMPERS.items()})
    c_lin: float = param(1500.0, "N.s/m", "Coefficient of the linear damper (assumed: 1500 N s/m, body damping "
                         "ratio 0.31)", lo=0.0)

    def __post_init__(self):
        check_fields(self)


def linear_force(vd, p):
    """Force of the linear damper, ``F = c_lin vd`` [N] (positive in tension)."""
    return p.c_lin * vd
