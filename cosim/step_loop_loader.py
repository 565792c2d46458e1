"""The loader of the C step loop (cosim/step_loop.c): built with the host's C compiler at first use, cached, loaded.

The shared library goes to ``$HERS_COSIM_CACHE`` (default ``$XDG_CACHE_HOME/hers-fmu``, else
``~/.cache/hers-fmu``), named by a hash of the source, the compiler's version and the platform, so a
changed source or compiler builds a new one and concurrent processes (sweep workers) never see a
half-written file.  Without a working compiler `library()` returns None, `reason()` says why, and
`cosim.step_loop.Stepper` runs its Python loop instead: the same calls, the same numbers.
``HERS_COSIM_KERNEL=0`` forces the Python loop.  ``CC`` names the compiler (default: cc, else gcc).
"""
import ctypes
import hashlib
import os
import platform
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from .step_calls import CALLS

__all__ = ["library", "reason", "plan", "SOURCE", "cache_dir"]

SOURCE = Path(__file__).with_name("step_loop.c")
FLAGS = ["-std=c99", "-O2", "-shared", "-fPIC", "-ffp-contract=off", "-fno-fast-math"]
_STATE = {}
_D = ctypes.sizeof(ctypes.c_double)


class _Unit(ctypes.Structure):
    _fields_ = [("component", ctypes.c_void_p), ("set_real", ctypes.c_void_p), ("do_step", ctypes.c_void_p),
                ("get_real", ctypes.c_void_p), ("get_bool", ctypes.c_void_p),
                ("in_vr", ctypes.c_void_p), ("n_in", ctypes.c_size_t), ("in_buf", ctypes.c_void_p),
                ("in_runs", ctypes.c_void_p), ("n_in_runs", ctypes.c_size_t),
                ("out_vr", ctypes.c_void_p), ("n_out", ctypes.c_size_t), ("out", ctypes.c_void_p),
                ("bout_vr", ctypes.c_void_p), ("n_bout", ctypes.c_size_t), ("bout", ctypes.c_void_p),
                ("bout_slots", ctypes.c_void_p)]


class _Plan(ctypes.Structure):
    _fields_ = [("units", ctypes.POINTER(_Unit)), ("n_units", ctypes.c_size_t), ("gauss_seidel", ctypes.c_int),
                ("t0", ctypes.c_double), ("h", ctypes.c_double), ("pool", ctypes.c_void_p),
                ("table", ctypes.c_void_p), ("n_table", ctypes.c_size_t), ("table_dst", ctypes.c_void_p),
                ("rec_runs", ctypes.c_void_p), ("n_rec_runs", ctypes.c_size_t), ("row_len", ctypes.c_size_t),
                ("fail_unit", ctypes.c_long), ("fail_call", ctypes.c_long), ("fail_status", ctypes.c_int),
                ("fail_time", ctypes.c_double)]


def cache_dir():
    """Where the compiled kernel is kept."""
    if os.environ.get("HERS_COSIM_CACHE"):
        return Path(os.environ["HERS_COSIM_CACHE"])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "hers-fmu"


def _compiler():
    cc = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc")
    if not cc:
        return None, "no C compiler (cc, gcc or $CC) on PATH"
    try:
        version = subprocess.run([cc, "--version"], capture_output=True, text=True, timeout=30).stdout
    except (OSError, subprocess.SubprocessError) as e:
        return None, f"C compiler {cc} does not run: {e}"
    return (cc, version), None


def _build():
    if os.environ.get("HERS_COSIM_KERNEL", "1") == "0":
        return None, "HERS_COSIM_KERNEL=0"
    if os.name != "posix":
        return None, "the kernel is built on POSIX systems only"
    if not SOURCE.exists():
        return None, f"{SOURCE} is missing (an install without the package data)"
    found, why = _compiler()
    if found is None:
        return None, why
    cc, version = found
    key = hashlib.sha256(SOURCE.read_bytes() + version.encode() + " ".join(FLAGS).encode()
                         + f"{platform.machine()} {sys.maxsize}".encode()).hexdigest()[:16]
    for folder in (cache_dir(), Path(tempfile.gettempdir()) / f"hers-fmu-{os.getuid()}"):
        lib = folder / f"step_loop-{key}.so"
        try:
            folder.mkdir(mode=0o700, parents=True, exist_ok=True)
            st = folder.stat()
        except OSError:
            continue  # cannot be made: the next folder
        if st.st_uid != os.getuid() or st.st_mode & 0o022:
            continue  # someone else's, or writable by others: never load a library from there
        if not lib.exists():
            try:
                fd, tmp = tempfile.mkstemp(dir=folder, prefix=".step_loop-", suffix=".so")
                os.close(fd)
            except OSError:
                continue  # not writable: the next folder
            proc = subprocess.run([cc, *FLAGS, str(SOURCE), "-o", tmp], capture_output=True, text=True)
            if proc.returncode != 0:
                os.unlink(tmp)
                return None, f"{cc} failed on {SOURCE.name}: {' '.join(proc.stderr.split())[:300]}"
            os.replace(tmp, lib)  # atomic: a concurrent process sees the old state or the whole file
        try:
            dll = ctypes.CDLL(str(lib))
        except OSError as e:
            return None, f"cannot load {lib}: {e}"
        if dll.hers_sizeof_unit() != ctypes.sizeof(_Unit) or dll.hers_sizeof_plan() != ctypes.sizeof(_Plan):
            return None, f"{lib}: structure layout differs from cosim/step_loop_loader.py"
        fn = dll.hers_run_steps
        fn.argtypes = [ctypes.POINTER(_Plan), ctypes.c_long, ctypes.c_long, ctypes.c_void_p]
        fn.restype = ctypes.c_long
        return fn, None
    return None, f"no writable folder for the compiled kernel ({cache_dir()})"


def library():
    """The kernel's ``hers_run_steps`` function, built once per process; None if it cannot be built here."""
    if "fn" not in _STATE:
        _STATE["fn"], _STATE["reason"] = _build()
    return _STATE["fn"]


def reason():
    """Why the kernel is not used (None when it is)."""
    library()
    return _STATE["reason"]


def _array(values, ctype):
    return (ctype * max(len(values), 1))(*values)


def _addr(fn):
    return ctypes.cast(fn, ctypes.c_void_p).value


class _Kernel:
    """A `_Plan` for one run, holding every array it points to."""

    def __init__(self, fn, stepper):
        self.fn = fn
        pool = stepper.pool
        self.keep = []
        units = (_Unit * len(stepper.order))()
        for cu, u in zip(units, stepper.order):
            in_runs = _array([x for r in u.in_runs for x in r], ctypes.c_long)
            self.keep.append(in_runs)
            cu.component = u.slave.component
            cu.set_real, cu.do_step = _addr(u.f_set), _addr(u.f_do)
            cu.get_real, cu.get_bool = _addr(u.f_get), _addr(u.f_getb)
            if u.n_in:
                cu.in_vr, cu.n_in, cu.in_buf = ctypes.addressof(u.in_vr), u.n_in, ctypes.addressof(u.in_buf)
                cu.in_runs, cu.n_in_runs = ctypes.addressof(in_runs), len(u.in_runs)
            cu.out_vr, cu.n_out = ctypes.addressof(u.out_vr), u.n_out
            cu.out = pool.addr + _D * u.out_offset
            cu.bout_vr, cu.n_bout, cu.bout = ctypes.addressof(u.bout_vr), u.n_bout, ctypes.addressof(u.bout_buf)
            cu.bout_slots = pool.addr + _D * (u.out_offset + u.n_out)
        rec = _array([x for r in stepper.record for x in r], ctypes.c_long)
        self.keep += [units, rec, pool]
        p = self.plan = _Plan()
        p.units, p.n_units, p.gauss_seidel = units, len(stepper.order), int(bool(stepper.gs))
        p.t0, p.h, p.pool = stepper.t0, stepper.h, pool.addr
        table = stepper.table
        if table is not None and table.shape[1]:
            self.keep.append(table)
            p.table, p.n_table, p.table_dst = table.ctypes.data, table.shape[1], pool.addr + _D * pool.table_offset
        p.rec_runs, p.n_rec_runs, p.row_len = ctypes.addressof(rec), len(stepper.record), stepper.row_len
        self.order = stepper.order
        self.ref = ctypes.byref(p)

    def run(self, k0, k1, rows):
        done = self.fn(self.ref, k0, k1, rows)
        p = self.plan
        if p.fail_unit < 0:
            return done, None
        return done, (self.order[p.fail_unit], CALLS[p.fail_call], p.fail_time, p.fail_status)


def plan(stepper):
    """A kernel run for `stepper` (cosim.step_loop.Stepper), or None when the kernel cannot be built here."""
    fn = library()
    return None if fn is None else _Kernel(fn, stepper)
