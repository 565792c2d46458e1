"""A fixed-step FMI 3.0 co-simulation of an SSP on fmpy's FMU3Slave: the native FMI 3.0 FMUs as a system.

cosim's master is FMI 2.0 only, and fmpy.ssp drives FMU2Slave only, so this small loop runs the FMI 3.0
build through a third-party importer (fmpy's FMI 3.0 layer), with exactly cosim's scheme: the same
initialization (enterInitializationMode, then exitInitializationMode in stepping order with each unit's
inputs set first), the same stepping order (Gauss-Seidel: units with inputs in connection order, sources
last; Jacobi: every input from the outputs at t_k), t_k = t0 + k h, row k = the outputs at t_k. So its
trace is comparable bit for bit with cosim's run of the FMI 2.0 build (tests/system/test_third_party.py).
It is a helper of the tests and benchmarks, not a master: no recording beyond Float64 outputs, no fault
handling but fmpy's exception on a failed call.
"""
import time

import numpy as np

from .masters import Trace

__all__ = ["run_fmi3"]

_SETTERS = {"Float64": "setFloat64", "Int32": "setInt32", "Enumeration": "setInt32", "Boolean": "setBoolean",
            "String": "setString"}
_CAST = {"Float64": float, "Int32": int, "Enumeration": int, "Boolean": bool, "String": str}


class _Unit:
    def __init__(self, name, fmu):
        from fmpy import extract, read_model_description
        from fmpy.fmi3 import FMU3Slave
        self.name = name
        self.md = read_model_description(str(fmu))
        assert self.md.fmiVersion.startswith("3."), f"{fmu} is FMI {self.md.fmiVersion}, not 3.0"
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.dir = extract(str(fmu))
        self.slave = FMU3Slave(guid=self.md.guid, unzipDirectory=self.dir,
                               modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.outputs = [v.name for v in self.md.modelVariables if v.causality == "output" and v.type == "Float64"]
        self.out_vr = [self.vars[n].valueReference for n in self.outputs]
        self.values = dict.fromkeys(self.outputs, 0.0)
        self.links = []  # (input name, source unit, source output)

    def exchange(self):
        if self.links:
            self.slave.setFloat64([self.vars[i].valueReference for i, _, _ in self.links],
                                  [src.values[o] for _, src, o in self.links])

    def get(self):
        self.values = dict(zip(self.outputs, self.slave.getFloat64(self.out_vr)))


def run_fmi3(ssp, step, stop_time, values=None, signals=None, algorithm="jacobi", start_time=0.0):
    """Run the SSP `ssp` (its FMUs FMI 3.0 co-simulation) and return a `Trace` of `signals` (default: every
    Float64 output), rows k = 0..n."""
    import shutil

    from cosim.ssp import read_ssp
    system = read_ssp(ssp)
    n = int(round((stop_time - start_time) / step))
    units = {name: _Unit(name, system.components[name]) for name in system.order()}
    for c in system.connections:
        units[c.end].links.append((c.end_connector, units[c.start], c.start_connector))
    order = list(units.values())
    if algorithm == "gauss-seidel":
        order = [u for u in order if u.links] + [u for u in order if not u.links]
    signals = [f"{u.name}.{o}" for u in units.values() for o in u.outputs] if signals is None else list(signals)
    rows = np.empty((n + 1, len(signals)))
    pick = [(units[s.split(".", 1)[0]], s.split(".", 1)[1]) for s in signals]

    def record(k):
        rows[k] = [u.values[o] for u, o in pick]

    w0, c0 = time.perf_counter(), time.process_time()
    try:
        for u in units.values():
            u.slave.instantiate(loggingOn=False)
            for var, value in (values or {}).get(u.name, {}).items():
                v = u.vars[var]
                getattr(u.slave, _SETTERS[v.type])([v.valueReference], [_CAST[v.type](value)])
            u.slave.enterInitializationMode(startTime=start_time, stopTime=start_time + n * step)
        for u in order:
            u.exchange()
            u.slave.exitInitializationMode()
            u.get()
        record(0)
        for k in range(n):
            t = start_time + k * step
            if algorithm == "gauss-seidel":
                for u in order:
                    u.exchange()
                    u.slave.doStep(t, step, noSetFMUStatePriorToCurrentPoint=True)
                    u.get()
            else:
                for u in order:
                    u.exchange()
                for u in order:
                    u.slave.doStep(t, step, noSetFMUStatePriorToCurrentPoint=True)
                for u in order:
                    u.get()
            record(k + 1)
        wall, cpu = time.perf_counter() - w0, time.process_time() - c0
        for u in units.values():
            u.slave.terminate()
    finally:
        for u in units.values():
            try:
                u.slave.freeInstance()
            except Exception:
                pass
            shutil.rmtree(u.dir, ignore_errors=True)
    tr = Trace({"step": np.arange(n + 1), "time": start_time + step * np.arange(n + 1),
                "master_time": start_time + step * np.arange(n + 1)})
    tr.update({s: rows[:, j] for j, s in enumerate(signals)})
    tr.master, tr.us_per_step, tr.wall_s, tr.cpu_us_per_step = f"fmpy-fmi3-{algorithm}", wall / n * 1e6, wall, \
        cpu / n * 1e6
    return tr
