"""cosim.master.replay: one FMU driven by an input table, on the master's own initialization and exchange."""
import numpy as np
import pytest

from cosim.contract import ContractError
from cosim.master import replay
from fmi_util import Instance

H = 1e-3


def _rig(t):
    return {"time": t, "fd": -0.03 * np.cos(2 * np.pi * 1.67 * t), "vd": 0.52 * np.sin(2 * np.pi * 1.67 * t)}


def test_replay_is_the_fmu_driven_by_hand(fmu_dir):
    """Inputs at t_k, doStep(t_k, h), outputs into row k + 1; row 0 after initialization: bit for bit."""
    fmu = fmu_dir / "HersController.fmu"
    t = np.arange(0, 201) * H
    table = _rig(t)
    r = replay(fmu, table, H, values={"controller": 1})
    inst = Instance(fmu, values={"controller": 1}, init=False)
    outputs = [n for n in r.names if inst.vr[n].type == "Real"]
    inst.s.enterInitializationMode()
    for name in ("fd", "vd"):
        inst.set(name, float(table[name][0]))
    inst.s.exitInitializationMode()
    rows = [[inst.get(n) for n in outputs]]
    for k in range(len(t) - 1):
        for name in ("fd", "vd"):
            inst.set(name, float(table[name][k]))
        inst.s.doStep(t[k], H)
        rows.append([inst.get(n) for n in outputs])
    inst.close()
    assert np.array_equal(np.array([r[n] for n in outputs]).T, np.array(rows))


def test_replay_refuses_a_law_whose_input_is_not_in_the_table(fmu_dir):
    t = np.arange(0, 11) * H
    with pytest.raises(ContractError, match="lqr law needs the input F_tire"):
        replay(fmu_dir / "HersController.fmu", _rig(t), H, values={"controller": "lqr"})
    table = dict(_rig(t), F_tire=np.zeros_like(t))
    r = replay(fmu_dir / "HersController.fmu", table, H, values={"controller": 8})
    assert len(r.time) == 11 and np.all(np.isfinite(r["F"]))
