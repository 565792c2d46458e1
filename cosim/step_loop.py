"""The step loop of `cosim.master.Master`: one pool of values, run in Python or by the C kernel.

Every Real output of every unit lives in one contiguous ctypes array, the *pool*: each unit's
fmi2GetReal writes into its slice, its Booleans follow as doubles, and the table inputs (if any) come
last.  Links then copy runs of consecutive pool values into a unit's input buffer, and recording a row
is one copy per run of recorded columns (a single copy when every output is recorded).

`Stepper.run(k0, k1, rows)` performs the communication steps k0 .. k1-1 and writes row k + 1 of each
step at ``rows``; it returns ``(steps done, failure)``, where failure is None or ``(unit, FMI function,
t, status)`` of the first call that returned more than fmi2Warning.  Two implementations with the same
call order and arithmetic (t_k = t0 + k h):

* the C kernel (cosim/step_loop.c, compiled at first use by `cosim.step_loop_loader`), which calls the FMUs'
  functions through the pointers fmpy loaded, without returning to Python between steps;
* the Python loop below, the reference and the fallback when no C compiler is available
  (``HERS_COSIM_KERNEL=0`` forces it).

tests/cosim/test_step_loop.py checks that both give the same rows bit for bit, and the same partial
result when an FMU fails mid-run.
"""
import ctypes

from . import step_loop_loader
from .fmu import FMI_WARNING
from .step_calls import CALLS

__all__ = ["Pool", "Stepper"]

_D = ctypes.sizeof(ctypes.c_double)


class Pool:
    """Lay out the outputs of `units` (name -> FmuUnit, in recording order) and `n_table` table values."""

    def __init__(self, units, n_table=0):
        offsets, offset = [], 0
        for u in units.values():
            offsets.append(offset)
            offset += u.n_out + u.n_bout
        self.table_offset, self.size = offset, offset + n_table
        self.buf = (ctypes.c_double * max(self.size, 1))()
        self.addr = ctypes.addressof(self.buf)
        for u, off in zip(units.values(), offsets):
            u.place_outputs(self.buf, off)

    def source(self, unit, j):
        """Pool index of output `j` of `unit` (an index into ``unit.out_names``)."""
        return unit.out_offset + j


def runs(pairs):
    """[(dst, src), ...] -> [(dst, src, count), ...]: maximal runs where both advance by one."""
    out = []
    for d, s in pairs:
        if out and out[-1][0] + out[-1][2] == d and out[-1][1] + out[-1][2] == s:
            out[-1][2] += 1
        else:
            out.append([d, s, 1])
    return [tuple(r) for r in out]


class Stepper:
    """The step loop over `order` (FmuUnits in stepping order) on `pool`.

    Parameters
    ----------
    pool : Pool
    order : list of FmuUnit
        Stepping order; each unit's ``in_runs`` (input index, pool index, count) is set by the master.
    record : list of (column, pool index, count)
        Runs of recorded columns.
    row_len : int
        Columns per recorded row.
    t0, h : float
        Start time and step [s].
    gauss_seidel : bool
    table : ndarray or None
        Table values, one row per communication point, copied into the pool's table slice at t_k.
    kernel : bool
        Use the C kernel if it can be built here (`cosim.step_loop_loader`).
    """

    def __init__(self, pool, order, record, row_len, t0, h, gauss_seidel, table=None, kernel=True):
        self.pool, self.order, self.record = pool, order, record
        self.row_len, self.t0, self.h, self.gs = row_len, t0, h, gauss_seidel
        self.table = table
        self.name = "python"
        self._c = None
        if kernel:
            self._c = step_loop_loader.plan(self)
            if self._c is not None:
                self.name = "c"
        if self._c is None:
            self._prepare_python()

    def run(self, k0, k1, rows):
        """Steps k0 .. k1-1, row k + 1 at address `rows` + (k - k0) rows; (steps done, failure or None)."""
        if self._c is not None:
            return self._c.run(k0, k1, rows)
        return self._python(k0, k1, rows)

    # ------------------------------------------------------------------------------------ Python loop
    def _prepare_python(self):
        pool = self.pool.addr

        def moves(unit_runs, dst):
            return [(dst + _D * d, pool + _D * s, _D * n) for d, s, n in unit_runs]
        self._units = [(u, u.slave.component, u.f_set, u.f_do, u.f_get, u.f_getb, u.n_in,
                        u.in_vr if u.n_in else None, u.in_buf if u.n_in else None,
                        moves(u.in_runs, ctypes.addressof(u.in_buf)) if u.n_in else [],
                        u.out_vr, u.n_out, u.out_buf, u.n_bout, u.bout_vr, u.bout_buf,
                        [(j, slot) for j, slot in u.bool_slots]) for u in self.order]
        # exchange, step, get per group: unit by unit (Gauss-Seidel) or each for all units (Jacobi)
        self._groups = [[u] for u in self._units] if self.gs else [self._units]
        self._rec = [(_D * c, pool + _D * s, _D * n) for c, s, n in self.record]
        if self.table is not None and self.table.shape[1]:
            self._tab = (pool + _D * self.pool.table_offset, self.table.ctypes.data, _D * self.table.shape[1])
        else:
            self._tab = None

    def _python(self, k0, k1, rows):
        memmove, pool = ctypes.memmove, self.pool.buf
        t0, h, groups, rec, tab = self.t0, self.h, self._groups, self._rec, self._tab
        set_real, do_step, get_real, get_bool = CALLS
        row_bytes = _D * self.row_len
        for k in range(k0, k1):
            t = t0 + k * h
            if tab is not None:
                memmove(tab[0], tab[1] + k * tab[2], tab[2])
            for group in groups:  # Gauss-Seidel: one unit after the other; Jacobi: all units at once
                for u, c, f_set, f_do, f_get, f_getb, n_in, in_vr, in_buf, moves, *_ in group:
                    if n_in:
                        for m in moves:
                            memmove(*m)
                        st = f_set(c, in_vr, n_in, in_buf)
                        if st > FMI_WARNING:
                            return k - k0, (u, set_real, t, st)
                for u, c, f_set, f_do, *_ in group:
                    st = f_do(c, t, h, 1)
                    if st > FMI_WARNING:
                        return k - k0, (u, do_step, t, st)
                for u, c, f_set, f_do, f_get, f_getb, n_in, in_vr, in_buf, moves, out_vr, n_out, out_buf, \
                        n_bout, bout_vr, bout, slots in group:
                    st = f_get(c, out_vr, n_out, out_buf)
                    if st > FMI_WARNING:
                        return k - k0, (u, get_real, t, st)
                    if n_bout:
                        st = f_getb(c, bout_vr, n_bout, bout)
                        if st > FMI_WARNING:
                            return k - k0, (u, get_bool, t, st)
                        for j, slot in slots:
                            pool[slot] = bout[j]
            row = rows + (k - k0) * row_bytes
            for c, s, n in rec:
                memmove(row + c, s, n)
        return k1 - k0, None
