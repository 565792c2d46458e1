"""Fixed-step co-simulation master on fmpy's FMU2Slave (FMI 2.0 co-simulation).

Calling sequence (FMI 2.0 CS, never a get after a set without a doStep):

    instantiate -> setupExperiment -> set parameters and start values
    -> enterInitializationMode -> [exit in order, exchanging outputs to inputs]
    -> loop k: set inputs -> doStep(t_k, h) -> get outputs
    -> terminate -> freeInstance

Algorithms
    ``gauss-seidel`` (default): components step one after another in
    connection order; each takes its inputs from the newest outputs.  Source
    components (no connected inputs, e.g. the road) step last, so every
    component samples them at the step start.  In the HERS loop this means
    the plant steps with the force the controller computed from the plant's
    state at t_k, and the controller samples the plant at t_k+1.
    ``jacobi``: every component takes its inputs from the outputs at t_k,
    then all step.  This is what Ecos, libcosim and fmpy.simulate_ssp do.

Communication points are t_k = t0 + k h (never accumulated).  Row k of the
result holds the outputs at t_k: the state after the step that ended there.
The fmi2* functions are called through ctypes with preallocated buffers.
"""
import ctypes
import hashlib
import itertools
import math
import os
import shutil
import tempfile
import weakref
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
from fmpy.fmi2 import calloc, free  # fmpy's allocator shims

__all__ = ["CosimError", "FmuCache", "Master", "Result", "ALGORITHMS", "STATUS", "make_callbacks",
           "repair_fmpy_logger", "replay", "defuse_pythonfmu_exit"]

ALGORITHMS = ("gauss-seidel", "jacobi")
#: CosimError.function when an FMU file cannot be read (bad input rather than a failed run).
LOAD = "loading the FMU"
STATUS = {0: "fmi2OK", 1: "fmi2Warning", 2: "fmi2Discard", 3: "fmi2Error", 4: "fmi2Fatal", 5: "fmi2Pending"}


_SINKS = {}         # componentEnvironment id -> (list receiving that instance's messages, with_status)
_KEYS = itertools.count(1)
_PERMANENT = {}     # the one dispatcher trampoline and the structs registered with it, kept for life


def _dispatch(env, instance, status, category, message):
    text = message.decode("utf-8", "replace") if message else ""
    entry = _SINKS.get(env or 0)
    if entry is not None:
        sink, with_status = entry
        sink.append((status, text) if with_status else text)
    else:  # a struct of fmpy's own (defaultCallbacks): print as fmpy would
        from fmpy.fmi2 import printLogMessage
        printLogMessage(env, instance, status, category, message)


def _install(cb):
    """Route `cb`'s messages through fmpy's varargs-formatting proxy to the permanent dispatcher.

    fmpy.logging.addLoggerProxy keeps ONE process-global Python callback, the
    last one registered.  Every struct registered here carries the same
    permanent dispatcher, so that global never points at freed memory because
    of us; `repair_fmpy_logger` re-points it after third-party fmpy calls
    (simulate_fmu, simulate_ssp) that register a short-lived one.
    """
    from fmpy.logging import addLoggerProxy
    if "logger" not in _PERMANENT:
        _PERMANENT["logger"] = fmi2CallbackLoggerTYPE(_dispatch)
    cb.logger = _PERMANENT["logger"]
    addLoggerProxy(ctypes.byref(cb))


def make_callbacks(sink, with_status=False):
    """FMI 2.0 callbacks whose logger appends each formatted message to the list `sink`.

    With `with_status` each entry is ``(status, text)``.  Keep the returned
    struct alive as long as the instance.
    """
    cb = fmi2CallbackFunctions()
    key = next(_KEYS)
    _SINKS[key] = (sink, with_status)
    weakref.finalize(cb, _SINKS.pop, key, None)  # the sink lives as long as its instance's callbacks
    cb.componentEnvironment = key
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    _install(cb)
    return cb


def repair_fmpy_logger():
    """Re-point fmpy's process-global logger proxy at this module's permanent dispatcher.

    fmpy.simulate_fmu and simulate_ssp register a callback that is freed when
    they return; any later message through a proxied struct (fmpy's
    defaultCallbacks, or ours) then calls freed memory, which was measured as a
    heap corruption at exit.  Call this after using them in a long-lived
    process; the master calls it before every run.
    """
    _install(_PERMANENT.setdefault("repair", fmi2CallbackFunctions()))  # one struct, re-registered


class CosimError(RuntimeError):
    """An FMU call failed.  Carries instance, function, time, status, the FMU's
    log messages and the partial `result` (rows up to the failure)."""

    def __init__(self, instance, function, time, status, messages=(), result=None):
        self.instance, self.function, self.time, self.status = instance, function, time, status
        self.messages, self.result = list(messages), result
        why = f": {self.messages[-1]}" if self.messages else ""
        super().__init__(f"{instance}: {function} at t = {time:.6g} s returned {STATUS.get(status, status)}{why}")


class FmuCache:
    """Extracts each FMU file once and keeps its model description; `close` removes the folders."""

    def __init__(self):
        self._dirs, self._mds = {}, {}
        self._root = tempfile.mkdtemp(prefix="hers_fmus_")

    def get(self, path):
        """(model description, extracted folder) of an FMU file, extracted once per content.

        Keyed on the file's content, not its path: each read of an SSP extracts
        its FMUs anew, and a path key would load another copy of every FMU
        library per run (they are never unloaded).
        """
        path = Path(path).resolve()
        key = hashlib.sha256(path.read_bytes()).hexdigest()
        if key not in self._dirs:
            self._mds[key] = read_model_description(str(path), validate=False)
            self._dirs[key] = extract(str(path), unzipdir=tempfile.mkdtemp(dir=self._root))
        return self._mds[key], self._dirs[key]

    def close(self):
        shutil.rmtree(self._root, ignore_errors=True)
        self._dirs.clear()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class Result:
    """Recorded outputs: ``time`` [s] and one column per ``Component.variable``.

    Attributes
    ----------
    time : ndarray, shape (n,)
    data : ndarray, shape (n, m)
    names : list of str, m column names
    units : dict of str -> str
    complete : bool
        False if the run stopped early (see `error`).
    """

    def __init__(self, time, data, names, units, complete=True, error=None):
        self.time, self.data, self.names, self.units = time, data, names, units
        self.complete, self.error = complete, error

    def __getitem__(self, name):
        if name == "time":
            return self.time
        return self.data[:, self.names.index(name)]

    def columns(self):
        """Dict name -> column, time first."""
        out = {"time": self.time}
        out.update({n: self.data[:, i] for i, n in enumerate(self.names)})
        return out


_DEFUSED = []


class _PhdrInfo(ctypes.Structure):
    _fields_ = [("addr", ctypes.c_void_p), ("name", ctypes.c_char_p), ("phdr", ctypes.c_void_p),
                ("phnum", ctypes.c_uint16)]


_PHDR_CB = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.POINTER(_PhdrInfo), ctypes.c_size_t, ctypes.c_void_p)


def _loaded_libraries():
    """Names of every shared object loaded in this process (dl_iterate_phdr: deleted files included)."""
    names = []

    def cb(info, size, data):
        if info.contents.name:
            names.append(info.contents.name.decode(errors="replace"))
        return 0

    ctypes.CDLL(None).dl_iterate_phdr(_PHDR_CB(cb), None)
    return names


def _finalize_pythonfmu_libraries():
    for name in _loaded_libraries():
        try:
            lib = ctypes.CDLL(name, mode=os.RTLD_NOLOAD | os.RTLD_NOW)
            fn = lib.finalizePythonInterpreter
        except (OSError, AttributeError):
            continue
        fn.restype, fn.argtypes = None, []
        fn()


def defuse_pythonfmu_exit():
    """Work around pythonfmu 0.7.0's use-after-free at process exit (idempotent; Linux).

    Each loaded copy of a pythonfmu binary holds a global shared_ptr whose C++
    destructor runs among the exit handlers; the library's ELF destructor
    (finalizePythonInterpreter) then assigns to the destroyed pointer.  With a
    dozen copies loaded (every extraction is a copy) this aborted about one
    process in ten ("corrupted double-linked list", exit 134) after all the
    work was done.  Calling each copy's finalizePythonInterpreter from an
    atexit hook, while everything is alive, leaves nothing for the later
    destructors to release.
    """
    if not _DEFUSED and os.name == "posix":
        import atexit
        atexit.register(_finalize_pythonfmu_libraries)
        _DEFUSED.append(True)


#: Recordings larger than this stream to a temporary .npy file instead of memory [MB].
STREAM_ABOVE_MB = 64


def _unlink(path):
    try:
        os.unlink(path)
    except OSError:
        pass


class _Recorder:
    """Rows of outputs: one preallocated array, or a fixed block buffer streamed into a .npy file."""

    def __init__(self, rows, cols, t0, h, path=None, block=4096):
        self.rows, self.cols, self.t0, self.h, self.path = rows, cols, t0, h, path
        if path is None:
            self.data = np.empty((rows, cols))
            self.block = rows
        else:
            self.block = max(1, min(block, rows))
            self.data = np.empty((self.block, cols))
            self.f = open(path, "wb")
            np.lib.format.write_array_header_1_0(
                self.f, {"descr": "<f8", "fortran_order": False, "shape": (rows, cols + 1)})
            self.start = 0  # first row held in the buffer

    def row(self, k):
        if self.path is None:
            return self.data[k]
        if k - self.start >= self.block:
            self._flush(self.block)
            self.start += self.block
        return self.data[k - self.start]

    def _flush(self, n):
        t = self.t0 + self.h * np.arange(self.start, self.start + n)
        self.f.write(np.column_stack([t, self.data[:n]]).astype("<f8").tobytes())

    def finish(self, n_rows):
        """Return (time, data) for the first `n_rows` rows."""
        time = self.t0 + self.h * np.arange(n_rows)
        if self.path is None:
            return time, self.data[:n_rows]
        self._flush(n_rows - self.start)
        if n_rows < self.rows:  # a failed run: pad so that the header's shape stays true
            self.f.write(np.full((self.rows - n_rows, self.cols + 1), np.nan).tobytes())
        self.f.close()
        mm = np.load(self.path, mmap_mode="r")
        return time, mm[:n_rows, 1:]


class _Unit:
    """One FMU instance with ctypes handles and buffers."""

    def __init__(self, name, md, unzipdir, log_sink):
        defuse_pythonfmu_exit()
        self.name, self.md = name, md
        self.vars = {v.name: v for v in md.modelVariables}
        self.slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                               modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.messages = log_sink
        self._cb = make_callbacks(log_sink)
        f = self.slave._functions
        self.f_do, self.f_get, self.f_set = f["fmi2DoStep"], f["fmi2GetReal"], f["fmi2SetReal"]
        self.f_getb = f["fmi2GetBoolean"]
        self.real_out = [v for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
        self.bool_out = [v for v in md.modelVariables if v.causality == "output" and v.type == "Boolean"]
        self.out_names = [v.name for v in self.real_out] + [v.name for v in self.bool_out]
        n, nb = len(self.real_out), len(self.bool_out)
        self.out_vr = (ctypes.c_uint * n)(*[v.valueReference for v in self.real_out])
        self.out_buf = (ctypes.c_double * n)()
        self.out_np = np.frombuffer(self.out_buf, dtype=np.float64)
        self.bout_vr = (ctypes.c_uint * nb)(*[v.valueReference for v in self.bool_out])
        self.bout_buf = (ctypes.c_int * nb)()
        self.n_out, self.n_bout = n, nb
        self.links, self.n_in = [], 0
        self.instantiated = False

    def variable(self, name):
        if name not in self.vars:
            raise KeyError(f"{self.name} has no variable {name!r}")
        return self.vars[name]

    def set_inputs(self, inputs):
        """`inputs`: list of (input variable name, source unit, source output index)."""
        names = [i[0] for i in inputs]
        self.n_in = len(names)
        self.in_vr = (ctypes.c_uint * self.n_in)(*[self.variable(n).valueReference for n in names])
        self.in_buf = (ctypes.c_double * self.n_in)()
        self.links = [(k, src.out_buf, j) for k, (_, src, j) in enumerate(inputs)]

    def out_index(self, name):
        try:
            return self.out_names.index(name)
        except ValueError:
            raise KeyError(f"{self.name} has no output {name!r}") from None

    def set_value(self, name, value):
        v = self.variable(name)
        s = self.slave
        if v.type == "Real":
            s.setReal([v.valueReference], [float(value)])
        elif v.type == "Integer":
            s.setInteger([v.valueReference], [int(value)])
        elif v.type == "Boolean":
            s.setBoolean([v.valueReference], [bool(value)])
        else:
            s.setString([v.valueReference], [str(value)])


class Master:
    """Run a `System` with a fixed step.

    Parameters
    ----------
    system : cosim.ssp.System
    step : float
        Communication step h [s], > 0.
    stop_time : float
        End time [s]; the run has round((stop - start) / h) steps.
    start_time : float
    algorithm : {'gauss-seidel', 'jacobi'}
    values : dict of str -> dict of str -> value
        Component -> variable -> parameter or start value, set before
        initialization.
    outputs : list of str or None
        ``Component.variable`` columns to record; None records every output.
    cache : FmuCache or None
        Reuse extracted FMUs across runs.
    stream : path-like, None or "auto"
        Record into this .npy file (rows: time then the columns) through a
        fixed buffer of `block` rows instead of memory: memory stays flat
        however long the run.  The Result then maps the file read-only.
        "auto" (default) streams to a temporary file, removed with the
        Result, when the recording would exceed `STREAM_ABOVE_MB`.
    block : int
        Rows per buffer block when streaming.
    """

    def __init__(self, system, step, stop_time, start_time=0.0, algorithm="gauss-seidel", values=None,
                 outputs=None, cache=None, stream="auto", block=4096):
        if algorithm not in ALGORITHMS:
            raise ValueError(f"algorithm must be one of {', '.join(ALGORITHMS)} but was {algorithm!r}")
        if not (step > 0 and math.isfinite(step)):
            raise ValueError(f"step must be > 0 but was {step!r} (s)")
        if not (math.isfinite(stop_time) and stop_time > start_time):
            raise ValueError(f"stop_time must be > start_time ({start_time!r} s) but was {stop_time!r} (s)")
        self.system, self.h, self.t0, self.algorithm = system, float(step), float(start_time), algorithm
        self.n = int(round((stop_time - start_time) / step))
        self.values = values or {}
        self.outputs = outputs
        self._own_cache = cache is None
        self.cache = cache or FmuCache()
        self.messages = {}
        self.stream, self.block = stream, int(block)

    def run(self):
        """Run to the end and return a `Result`.

        Raises
        ------
        CosimError
            When an FMU call fails; ``error.result`` holds the rows up to the
            last completed communication point.
        """
        units = {}
        repair_fmpy_logger()  # a simulate_fmu call before this run may have left fmpy's proxy dangling
        try:
            for name in self.system.order():
                path = self.system.components[name]
                try:
                    md, unzipdir = self.cache.get(path)
                except Exception as e:  # missing, truncated or not an FMU: name the block and the file
                    raise CosimError(name, LOAD, self.t0, 3, [f"cannot read FMU {path}: {e}"]) from e
                units[name] = _Unit(name, md, unzipdir, self.messages.setdefault(name, []))
            return self._run(units)
        finally:
            for u in units.values():
                if u.instantiated:
                    try:
                        u.slave.terminate()
                    except Exception:
                        pass
                    try:
                        u.slave.freeInstance()
                    except Exception:
                        pass
            if self._own_cache:
                self.cache.close()

    def _wire(self, units):
        inputs = {n: [] for n in units}
        for c in self.system.connections:
            if c.start not in units or c.end not in units:
                raise KeyError(f"connection {c.start}.{c.start_connector} -> {c.end}.{c.end_connector}: "
                               f"unknown component")
            src = units[c.start]
            inputs[c.end].append((c.end_connector, src, src.out_index(c.start_connector)))
        for n, u in units.items():
            u.set_inputs(inputs[n])
        order = list(units)
        if self.algorithm == "gauss-seidel":  # sources last: everyone samples them at the step start
            order = [n for n in order if units[n].n_in] + [n for n in order if not units[n].n_in]
        return [units[n] for n in order]

    def _columns(self, units):
        cols = []
        for u in units.values():
            for i, name in enumerate(u.out_names):
                full = f"{u.name}.{name}"
                if self.outputs is None or full in self.outputs:
                    cols.append((full, u, i))
        if self.outputs is not None:
            missing = set(self.outputs) - {c[0] for c in cols}
            if missing:
                raise KeyError(f"unknown output(s): {', '.join(sorted(missing))}")
        return cols

    def _run(self, units):
        order = self._wire(units)
        cols = self._columns(units)
        names = [c[0] for c in cols]
        unit_of = {c[0]: c[1].vars[c[0].split(".", 1)[1]].unit or "1" for c in cols}
        # preallocated: memory does not grow per step (and not at all when streaming)
        stream, tmp = self.stream, None
        if stream == "auto":
            stream = None
            if (self.n + 1) * (len(cols) + 1) * 8 > STREAM_ABOVE_MB * 2 ** 20:
                fd, tmp = tempfile.mkstemp(prefix="hers_run_", suffix=".npy")
                os.close(fd)
                stream = tmp
        rec = _Recorder(self.n + 1, len(cols), self.t0, self.h, Path(stream) if stream else None, self.block)
        plan = [(u, [(k, j) for k, (full, uu, j) in enumerate(cols) if uu is u]) for u in units.values()]
        rec_real = [(u, [k for k, j in p if j < u.n_out], [j for k, j in p if j < u.n_out],
                     [k for k, j in p if j >= u.n_out], [j - u.n_out for k, j in p if j >= u.n_out])
                    for u, p in plan]
        self._initialize(units, order)

        def record(k):
            row = rec.row(k)
            for u, ks, js, kb, jb in rec_real:
                if ks:
                    row[ks] = u.out_np[js]
                for c, j in zip(kb, jb):
                    row[c] = u.bout_buf[j]

        record(0)
        h, t0, gs = self.h, self.t0, self.algorithm == "gauss-seidel"
        k = 0
        try:
            for k in range(self.n):
                t = t0 + k * h
                if gs:
                    for u in order:
                        self._exchange(u, t)
                        self._step(u, t, h)
                        self._get(u, t)
                else:
                    for u in order:
                        self._exchange(u, t)
                    for u in order:
                        self._step(u, t, h)
                    for u in order:
                        self._get(u, t)
                record(k + 1)
        except CosimError as e:
            time, data = rec.finish(k + 1)
            e.result = Result(time, data, names, unit_of, complete=False, error=str(e))
            if tmp:
                weakref.finalize(e.result, _unlink, tmp)
            raise
        time, data = rec.finish(self.n + 1)
        result = Result(time, data, names, unit_of)
        if tmp:
            weakref.finalize(result, _unlink, tmp)
        return result

    def _initialize(self, units, order):
        for u in units.values():
            s = u.slave
            s.instantiate(callbacks=u._cb, loggingOn=False)
            u.instantiated = True
            self._call(u, "fmi2SetupExperiment", self.t0,
                       lambda: s.setupExperiment(startTime=self.t0, stopTime=self.t0 + self.n * self.h))
            for var, value in self.values.get(u.name, {}).items():
                self._call(u, f"fmi2Set* ({var} = {value!r})", self.t0, lambda: u.set_value(var, value))
            self._call(u, "fmi2EnterInitializationMode", self.t0, s.enterInitializationMode)
        unknown = set(self.values) - set(units)
        if unknown:
            raise KeyError(f"values given for unknown component(s): {', '.join(sorted(unknown))}")
        for u in order:  # exit in stepping order, handing each its inputs' current values
            self._exchange(u, self.t0)
            self._call(u, "fmi2ExitInitializationMode", self.t0, u.slave.exitInitializationMode)
            self._get(u, self.t0)

    def _call(self, u, what, t, fn):
        try:
            fn()
        except Exception as e:
            raise CosimError(u.name, what, t, getattr(e, "status", 3), u.messages) from e

    def _exchange(self, u, t):
        if u.n_in:
            buf = u.in_buf
            for k, src, j in u.links:
                buf[k] = src[j]
            st = u.f_set(u.slave.component, u.in_vr, u.n_in, buf)
            if st > 1:
                raise CosimError(u.name, "fmi2SetReal", t, st, u.messages)

    def _step(self, u, t, h):
        st = u.f_do(u.slave.component, t, h, 1)
        if st > 1:
            raise CosimError(u.name, "fmi2DoStep", t, st, u.messages)

    def _get(self, u, t):
        st = u.f_get(u.slave.component, u.out_vr, u.n_out, u.out_buf)
        if st > 1:
            raise CosimError(u.name, "fmi2GetReal", t, st, u.messages)
        if u.n_bout:
            st = u.f_getb(u.slave.component, u.bout_vr, u.n_bout, u.bout_buf)
            if st > 1:
                raise CosimError(u.name, "fmi2GetBoolean", t, st, u.messages)


def replay(fmu, inputs, step, values=None, cache=None, name=None):
    """Run one FMU alone, its inputs sampled from a table at each communication point.

    Replaying measured rig signals (fd, vd) through HersController gives the
    current and force it would command.  At t_k the inputs are the table's
    values at t_k (linear interpolation), then doStep(t_k, h); row k + 1 of
    the result holds the outputs after that step.  Row 0 holds the outputs
    after initialization with the inputs at t_0.

    Parameters
    ----------
    fmu : path-like
    inputs : dict of str -> array
        ``time`` [s] (increasing) and one array per input variable.
    step : float
        Communication step [s].
    values : dict or None
        Parameters and start values.

    Returns
    -------
    Result
        Columns are the FMU's outputs (names without a component prefix).
    """
    import numpy as np
    own = cache is None
    cache = cache or FmuCache()
    repair_fmpy_logger()
    try:
        md, unzipdir = cache.get(fmu)
    except Exception as e:
        raise CosimError(name or Path(fmu).stem, LOAD, 0.0, 3, [f"cannot read FMU {fmu}: {e}"]) from e
    name = name or md.modelName
    messages = []
    u = _Unit(name, md, unzipdir, messages)
    t_tab = np.asarray(inputs["time"], dtype=float)
    names = [k for k in inputs if k != "time"]
    for n in names:
        u.variable(n)
    u.in_vr = (ctypes.c_uint * len(names))(*[u.vars[n].valueReference for n in names])
    u.in_buf = (ctypes.c_double * len(names))()
    n_steps = int(round((t_tab[-1] - t_tab[0]) / step))
    t0 = float(t_tab[0])
    time = t0 + step * np.arange(n_steps + 1)
    table = np.column_stack([np.interp(time, t_tab, np.asarray(inputs[n], dtype=float)) for n in names]) \
        if names else np.empty((n_steps + 1, 0))  # an FMU without inputs (a road) replays on time alone
    data = np.empty((n_steps + 1, u.n_out + u.n_bout))

    def put(k):
        for j in range(len(names)):
            u.in_buf[j] = table[k, j]
        st = u.f_set(u.slave.component, u.in_vr, len(names), u.in_buf)
        if st > 1:
            raise CosimError(name, "fmi2SetReal", time[k], st, messages)

    def get(k):
        st = u.f_get(u.slave.component, u.out_vr, u.n_out, u.out_buf)
        if st > 1:
            raise CosimError(name, "fmi2GetReal", time[k], st, messages)
        if u.n_bout:
            u.f_getb(u.slave.component, u.bout_vr, u.n_bout, u.bout_buf)
        data[k, :u.n_out] = u.out_np
        data[k, u.n_out:] = list(u.bout_buf)

    s = u.slave
    try:
        s.instantiate(callbacks=u._cb, loggingOn=False)
        u.instantiated = True
        s.setupExperiment(startTime=t0)
        for var, value in (values or {}).items():
            u.set_value(var, value)
        s.enterInitializationMode()
        put(0)
        s.exitInitializationMode()
        get(0)
        for k in range(n_steps):
            put(k)
            st = u.f_do(s.component, time[k], step, 1)
            if st > 1:
                raise CosimError(name, "fmi2DoStep", time[k], st, messages)
            get(k + 1)
    except CosimError:
        raise
    except Exception as e:
        raise CosimError(name, "setup", t0, getattr(e, "status", 3), messages) from e
    finally:
        if u.instantiated:
            try:
                s.terminate()
            except Exception:
                pass
            s.freeInstance()
        if own:
            cache.close()
    units = {v.name: v.unit or "1" for v in u.real_out + u.bool_out}
    return Result(time, data, list(u.out_names), units)
