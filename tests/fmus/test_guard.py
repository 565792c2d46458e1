"""Tests of the native FMI 2.0 guard (fmus/guard): builds its own pythonfmu FMU into a tmp dir.

Run: python -m pytest -q fmus/guard/test_guard.py   (add -s to see the overhead numbers)
"""
from __future__ import annotations

import ctypes
import math
import shutil
import subprocess
import sys
import textwrap
import time
import zipfile
from ctypes import byref, c_double, c_int, c_uint, c_void_p
from pathlib import Path

import pytest

fmpy = pytest.importorskip("fmpy")
pytest.importorskip("pythonfmu")
if not sys.platform.startswith("linux") or shutil.which("gcc") is None:
    pytest.skip("the guard is linux64 only and needs gcc", allow_module_level=True)

from fmpy import calloc, extract, free, read_model_description  # noqa: E402
from fmpy.fmi1 import FMICallException  # noqa: E402  (fmpy.fmi2 does not re-export it)
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE,  # noqa: E402
                       fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)

from fmus.guard.guard import generate_header, guard_fmu  # noqa: E402

HERE = Path(__file__).resolve().parents[2] / "fmus" / "guard"
SLAVE = HERE / "_testslave" / "GuardTestSlave.py"
ID = "GuardTestSlave"
VR = dict(u=0, k=1, y=2, k2=3, offset=4, steps=5, mode=6, flag=7, label=8)
OK, WARNING, DISCARD, ERROR, FATAL = range(5)
FMI2_FUNCTIONS = """fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate fmi2Reset
fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal fmi2SetInteger fmi2SetBoolean
fmi2SetString fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate fmi2SerializedFMUstateSize
fmi2SerializeFMUstate fmi2DeSerializeFMUstate fmi2GetDirectionalDerivative fmi2SetRealInputDerivatives
fmi2GetRealOutputDerivatives fmi2DoStep fmi2CancelStep fmi2GetStatus fmi2GetRealStatus
fmi2GetIntegerStatus fmi2GetBooleanStatus fmi2GetStringStatus""".split()


# ----------------------------------------------------------------------------------------- fixtures
def build_test_fmu(dest_dir: Path) -> Path:
    """Build the throwaway pythonfmu slave into dest_dir (unguarded)."""
    from pythonfmu.builder import FmuBuilder

    return Path(FmuBuilder.build_FMU(SLAVE, dest=dest_dir, canGetAndSetFMUstate=True,
                                     canSerializeFMUstate=True))


class Built:
    def __init__(self, root: Path):
        self.plain_fmu = build_test_fmu(root / "plain")
        self.guarded_fmu = root / "guarded" / f"{ID}.fmu"
        self.guarded_fmu.parent.mkdir()
        shutil.copy2(self.plain_fmu, self.guarded_fmu)
        guard_fmu(self.guarded_fmu)
        self.md = read_model_description(str(self.guarded_fmu))
        self.plain_dir = extract(str(self.plain_fmu), unzipdir=str(root / "plain_x"))
        self.guarded_dir = extract(str(self.guarded_fmu), unzipdir=str(root / "guarded_x"))


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> Built:
    return Built(tmp_path_factory.mktemp("guard"))


# fmpy's logger proxy (formats the variadic message) keeps ONE global Python logger, so all hosts
# share a single dispatcher keyed by componentEnvironment.
_MESSAGES: dict[int, list] = {}


def _dispatch(env, name, status, category, message):
    _MESSAGES.setdefault(env or 0, []).append(
        (status, (category or b"").decode(), (message or b"").decode("utf-8", "replace")))


_LOGGER = fmi2CallbackLoggerTYPE(_dispatch)
_ALLOC = fmi2CallbackAllocateMemoryTYPE(calloc)
_FREE = fmi2CallbackFreeMemoryTYPE(free)
_next_env = [1000]


class Host:
    """One FMU instance with a logger that records (status, category, message)."""

    def __init__(self, unzipdir, md, logging_on=False, name="inst", guid=None):
        _next_env[0] += 1
        self.env = _next_env[0]
        self.messages = _MESSAGES.setdefault(self.env, [])
        self.cb = fmi2CallbackFunctions()
        self.cb.logger = _LOGGER
        self.cb.allocateMemory = _ALLOC
        self.cb.freeMemory = _FREE
        self.cb.componentEnvironment = self.env
        self.fmu = FMU2Slave(guid=guid or md.guid, unzipDirectory=unzipdir,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate(callbacks=self.cb, loggingOn=logging_on)
        self.c = self.fmu.component

    def status(self, fn, *args) -> int:
        """Call an fmpy method, returning the FMI status instead of raising."""
        try:
            res = fn(*args)
        except FMICallException as e:
            return e.status
        return res if isinstance(res, int) else OK

    def init(self, **start):
        f = self.fmu
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
        for name, value in start.items():
            f.setReal([VR[name]], [value])
        f.exitInitializationMode()

    def texts(self, min_status=0):
        return [m for s, _, m in self.messages if s >= min_status]

    def free(self):
        self.fmu.freeInstance()


def run_sequence(fmu: FMU2Slave, n=40):
    """A normal run; returns everything observable."""
    out = []
    fmu.setReal([VR["k"]], [3.0])  # parameter, initial=exact: settable in instantiated
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setReal([VR["u"]], [0.5])
    fmu.setInteger([VR["mode"]], [2])
    fmu.exitInitializationMode()
    t, h = 0.0, 0.01
    for i in range(n):
        fmu.setReal([VR["u"], VR["offset"]], [10.0 * math.sin(t), 0.1 * i])
        fmu.setBoolean([VR["flag"]], [i % 2 == 0])
        fmu.doStep(t, h)
        t += h
        out.append((fmu.getReal([VR["u"], VR["k"], VR["y"], VR["k2"], VR["offset"]]),
                    fmu.getInteger([VR["steps"], VR["mode"]]), fmu.getBoolean([VR["flag"]]),
                    fmu.getString([VR["label"]])))
    fmu.terminate()
    return out


# ----------------------------------------------------------------------------------------- tests
def test_zip_layout_and_exports(built, tmp_path):
    with zipfile.ZipFile(built.plain_fmu) as zp, zipfile.ZipFile(built.guarded_fmu) as zg:
        plain = {i.filename: zp.read(i) for i in zp.infolist()}
        guarded = {i.filename: zg.read(i) for i in zg.infolist()}
    so, inner = f"binaries/linux64/{ID}.so", f"binaries/linux64/{ID}_pythonfmu.so"
    assert set(guarded) == set(plain) | {inner}
    assert guarded[inner] == plain[so] and guarded[so] != plain[so]
    for name in plain:  # everything else byte-identical, modelDescription.xml and win64 included
        if name != so:
            assert guarded[name] == plain[name], name
    lib = ctypes.CDLL(str(Path(built.guarded_dir) / so))
    missing = [f for f in FMI2_FUNCTIONS if not hasattr(lib, f)]
    assert not missing
    lib.fmi2GetVersion.restype = ctypes.c_char_p
    assert lib.fmi2GetVersion() == b"2.0"
    lib.fmi2FreeInstance.argtypes = [c_void_p]
    lib.fmi2FreeInstance(None)  # must not crash
    # idempotent: guarding again rebuilds the guard around the same inner library
    again = tmp_path / f"{ID}.fmu"
    shutil.copy2(built.guarded_fmu, again)
    guard_fmu(again)
    with zipfile.ZipFile(again) as za:
        assert sorted(za.namelist()) == sorted(guarded) and za.read(inner) == plain[so]


def test_header_generation_error_is_reported(built, tmp_path, monkeypatch):
    from fmus.guard import guard as guard_mod

    bad = tmp_path / "bad.fmu"
    shutil.copy2(built.plain_fmu, bad)
    monkeypatch.setattr(guard_mod, "generate_header", lambda md, python=None: "#error deliberately broken\n")
    with pytest.raises(RuntimeError, match=r"(?s)bad\.fmu.*deliberately broken"):
        guard_fmu(bad)
    with zipfile.ZipFile(bad) as z, zipfile.ZipFile(built.plain_fmu) as zp:  # left untouched
        assert z.namelist() == zp.namelist()
    hdr = generate_header(zipfile.ZipFile(built.plain_fmu).read("modelDescription.xml"))
    assert '{1u, C_PARAMETER, V_FIXED, I_EXACT, "k"}' in hdr


def test_normal_run_identical_to_unguarded(built):
    plain = FMU2Slave(guid=built.md.guid, unzipDirectory=built.plain_dir, modelIdentifier=ID,
                      instanceName="plain")
    plain.instantiate()
    ref = run_sequence(plain)
    plain.freeInstance()
    host = Host(built.guarded_dir, built.md)
    got = run_sequence(host.fmu)
    host.free()
    assert got == ref
    assert ref[-1][0][2] == pytest.approx(3.0 * 10.0 * math.sin(0.39) + 3.9)
    assert not host.texts(WARNING)


@pytest.mark.parametrize("logging_on", [False, True])
def test_python_logged_error_in_setter_gives_error(built, logging_on):
    h = Host(built.guarded_dir, built.md, logging_on=logging_on)
    h.init()
    assert h.status(h.fmu.setReal, [VR["u"]], [2e6]) == ERROR
    assert (ERROR, "logStatusError", "u must be <= 1e6 but was 2e+06") in h.messages
    assert h.fmu.getReal([VR["u"]]) == [0.0]  # getters allowed in error; value was ignored
    assert h.status(h.fmu.doStep, 0.0, 0.1) == ERROR  # error state
    assert "fmi2DoStep is not allowed in state error" in h.texts(ERROR)
    h.free()


def test_ok_messages_filtered_by_logging_on(built):
    quiet = Host(built.guarded_dir, built.md, logging_on=False)
    quiet.init()
    assert not [m for m in quiet.texts() if m.startswith("initialized")]
    quiet.free()
    loud = Host(built.guarded_dir, built.md, logging_on=True)
    loud.init()
    assert (OK, "logAll", "initialized: k = 2, k2 = 4") in loud.messages
    loud.free()
    # enabled later through fmi2SetDebugLogging; a message with printf conversions arrives as a
    # format with no arguments whose every '%' is doubled, so printf-style hosts print it verbatim
    late = Host(built.guarded_dir, built.md, logging_on=False)
    late.fmu.setDebugLogging(True, [])
    late.fmu.setupExperiment(startTime=0.0)
    late.fmu.enterInitializationMode()
    late.fmu.setInteger([VR["mode"]], [42])
    late.fmu.exitInitializationMode()
    assert "initialized: 100%% literal %%s %%d" in late.texts()
    assert "initialized: 100% literal %s %d" in [t.replace("%%", "%") for t in late.texts()]
    cats = (ctypes.c_char_p * 1)(b"noSuchCategory")
    assert late.status(late.fmu.fmi2SetDebugLogging, late.c, 1, 1, cats) == WARNING
    assert "log category 'noSuchCategory' is not defined" in " ".join(late.texts(WARNING))
    late.free()


def test_nan_and_inf_rejected_by_guard(built):
    for bad in (float("nan"), float("inf"), -float("inf")):
        h = Host(built.guarded_dir, built.md)
        h.init(u=1.5)
        assert h.status(h.fmu.setReal, [VR["u"]], [bad]) == ERROR
        (msg,) = h.texts(ERROR)
        assert msg == f"fmi2SetReal: u (vr 0) must be finite but was {bad:g}"
        assert h.fmu.getReal([VR["u"]]) == [1.5]  # never forwarded
        h.free()


def test_step_size_and_time_checks(built):
    cases = [((0.0, 0.0), "fmi2DoStep: communicationStepSize must be > 0 but was 0"),
             ((0.0, -0.1), "fmi2DoStep: communicationStepSize must be > 0 but was -0.1"),
             ((0.0, float("nan")), "fmi2DoStep: communicationStepSize must be finite but was nan"),
             ((float("inf"), 0.1), "fmi2DoStep: currentCommunicationPoint must be finite but was inf")]
    for args, text in cases:
        h = Host(built.guarded_dir, built.md)
        h.init()
        assert h.status(h.fmu.doStep, *args) == ERROR
        assert text in h.texts(ERROR)
        h.free()


def test_calls_in_wrong_state(built):
    h = Host(built.guarded_dir, built.md)
    assert h.status(h.fmu.doStep, 0.0, 0.1) == ERROR
    assert "fmi2DoStep is not allowed in state instantiated" in h.texts(ERROR)
    h.free()
    h = Host(built.guarded_dir, built.md)
    assert h.status(h.fmu.getReal, [VR["y"]]) == ERROR
    assert "fmi2GetReal is not allowed in state instantiated" in h.texts(ERROR)
    h.free()
    h = Host(built.guarded_dir, built.md)
    h.init()
    assert h.status(h.fmu.exitInitializationMode) == ERROR
    assert "fmi2ExitInitializationMode is not allowed in state stepComplete" in h.texts(ERROR)
    h.free()
    h = Host(built.guarded_dir, built.md)
    h.init()
    h.fmu.doStep(0.0, 0.1)
    h.fmu.terminate()
    assert h.status(h.fmu.setReal, [VR["u"]], [1.0]) == ERROR
    assert "fmi2SetReal is not allowed in state terminated" in h.texts(ERROR)
    assert h.status(h.fmu.terminate) == ERROR  # terminate is not allowed in error
    h.free()


def test_variable_access_rules(built):
    def fresh():
        h = Host(built.guarded_dir, built.md)
        h.init()
        return h

    h = fresh()  # inputs, tunable parameters: fine after initialization
    h.fmu.setReal([VR["u"], VR["offset"]], [1.0, 2.0])
    h.fmu.setInteger([VR["mode"]], [5])
    h.fmu.setBoolean([VR["flag"]], [True])
    h.fmu.doStep(0.0, 0.1)
    assert h.fmu.getReal([VR["y"]]) == [2.0 * 1.0 + 2.0]
    h.free()
    rejected = [
        ("setReal", [VR["y"]], [1.0], "fmi2SetReal: y (vr 2, causality=output, variability=continuous)"
         " cannot be set in state stepComplete: after initialization only inputs and tunable "
         "parameters can be set"),
        ("setReal", [VR["k2"]], [1.0], "fmi2SetReal: k2 (vr 3, causality=calculatedParameter"),
        ("setReal", [VR["k"]], [1.0], "fmi2SetReal: k (vr 1, causality=parameter, variability=fixed)"),
        ("setString", [VR["label"]], ["x"], "fmi2SetString: label (vr 8"),
        ("setInteger", [VR["steps"]], [1], "fmi2SetInteger: steps (vr 5, causality=output"),
        ("setReal", [99], [1.0], "fmi2SetReal: unknown value reference 99"),
        ("getReal", [99], None, "fmi2GetReal: unknown value reference 99"),
        ("setInteger", [VR["u"]], [1], "fmi2SetInteger: unknown value reference 0 (vr 0 is the Real "
         "variable u, not an Integer)"),
        ("getBoolean", [VR["u"]], None, "fmi2GetBoolean: unknown value reference 0"),
    ]
    for method, vrs, values, text in rejected:
        h = fresh()
        args = (vrs,) if values is None else (vrs, values)
        assert h.status(getattr(h.fmu, method), *args) == ERROR, method
        (msg,) = h.texts(ERROR)
        assert msg.startswith(text), msg
        h.free()
    # the calculatedParameter / output are readable, the atomic check left u untouched
    h = fresh()
    h.fmu.setReal([VR["u"]], [4.0])
    assert h.status(h.fmu.setReal, [VR["u"], VR["y"]], [5.0, 1.0]) == ERROR
    assert h.fmu.getReal([VR["u"], VR["k2"]]) == [4.0, 4.0]
    h.free()


def test_null_pointers(built):
    h = Host(built.guarded_dir, built.md)
    h.init()
    vr = (c_uint * 1)(0)
    assert h.status(h.fmu.fmi2SetReal, h.c, None, 1, None) == ERROR
    assert h.texts(ERROR) == ["fmi2SetReal: vr is NULL but nvr = 1"]
    assert h.status(h.fmu.fmi2GetReal, h.c, vr, 1, None) == ERROR
    assert h.status(h.fmu.fmi2GetFMUstate, h.c, None) == ERROR
    assert h.status(h.fmu.fmi2SetReal, None, vr, 1, (c_double * 1)(1.0)) == ERROR  # NULL instance
    h.free()
    h = Host(built.guarded_dir, built.md)
    h.init()
    assert h.status(h.fmu.fmi2SetReal, h.c, None, 0, None) == OK  # nvr = 0: nothing to do
    h.free()


def _first_step_with_u(built, u):
    """A new initialized instance whose first doStep (0 to 0.1 s) has input u: the host and the step's status."""
    h = Host(built.guarded_dir, built.md)
    h.init()
    h.fmu.setReal([VR["u"]], [u])
    return h, h.status(h.fmu.doStep, 0.0, 0.1)


def test_discard_and_error_from_do_step(built):
    h = Host(built.guarded_dir, built.md)
    h.init()
    h.fmu.doStep(0.0, 0.1)
    h.fmu.setReal([VR["u"]], [-2e6])
    assert h.status(h.fmu.doStep, 0.1, 0.1) == DISCARD
    assert (DISCARD, "logStatusDiscard", "u = -2e+06 < -1e6: step discarded") in h.messages
    last = c_double()
    h.fmu.fmi2GetRealStatus(h.c, 2, byref(last))  # fmi2LastSuccessfulTime, allowed in stepFailed
    assert h.fmu.getInteger([VR["steps"]]) == [1]
    assert h.status(h.fmu.doStep, 0.2, 0.1) == ERROR  # stepFailed: no doStep
    assert "fmi2DoStep is not allowed in state stepFailed" in h.texts(ERROR)
    h.free()
    h, status = _first_step_with_u(built, -2e9)
    assert status == ERROR
    assert "u = -2e+09 < -1e9: step failed" in h.texts(ERROR)
    h.free()
    h, status = _first_step_with_u(built, -2e6)
    assert status == DISCARD
    h.fmu.terminate()  # allowed in stepFailed
    h.free()


def test_status_functions(built):
    h = Host(built.guarded_dir, built.md)
    h.init()
    h.fmu.doStep(0.0, 0.25)
    t, b, s = c_double(), c_int(), c_int()
    assert h.fmu.fmi2GetRealStatus(h.c, 2, byref(t)) == OK and t.value == 0.25
    assert h.fmu.fmi2GetBooleanStatus(h.c, 3, byref(b)) == OK and b.value == 0
    assert h.status(h.fmu.fmi2GetStatus, h.c, 0, byref(s)) == DISCARD
    assert h.status(h.fmu.fmi2CancelStep, h.c) == ERROR
    h.free()


FATAL_SCRIPT = textwrap.dedent("""
    import sys
    from fmpy.fmi2 import FMU2Slave
    from tests.support.fmi import status_of as status
    unzipdir, guid = sys.argv[1], sys.argv[2]

    s = FMU2Slave(guid=guid, unzipDirectory=unzipdir, modelIdentifier="GuardTestSlave",
                  instanceName="doomed")
    s.instantiate()
    s.setupExperiment(startTime=0.0); s.enterInitializationMode(); s.exitInitializationMode()
    s.setReal([0], [12345.0])
    print("raise", status(s.doStep, 0.0, 0.1), flush=True)
    print("step", status(s.doStep, 0.1, 0.1), flush=True)
    print("terminate", status(s.terminate), flush=True)
    print("get", status(s.getReal, [0]), flush=True)
    print("reset", status(s.reset), flush=True)
    s.fmi2FreeInstance(s.component)
    print("freed", flush=True)
    t = FMU2Slave(guid=guid, unzipDirectory=unzipdir, modelIdentifier="GuardTestSlave",
                  instanceName="fresh")
    t.instantiate()
    t.setupExperiment(startTime=0.0); t.enterInitializationMode(); t.exitInitializationMode()
    t.setReal([0], [2.0]); t.doStep(0.0, 0.1)
    print("fresh", t.getReal([2])[0], flush=True)
    t.terminate(); t.freeInstance()
    s.freeLibrary()
    print("done", flush=True)
""")


def test_fatal_path_in_subprocess(built):
    proc = subprocess.run([sys.executable, "-c", FATAL_SCRIPT, built.guarded_dir, built.md.guid],
                          capture_output=True, text=True, timeout=120, cwd=Path(__file__).resolve().parents[2])
    assert proc.returncode == 0, proc.stdout + proc.stderr
    keys = {"raise", "step", "terminate", "get", "reset", "freed", "fresh", "done"}
    lines = {w[0]: (w[1:] or [""])[0] for w in (ln.split(" ", 1) for ln in proc.stdout.splitlines())
             if w and w[0] in keys}
    assert lines["raise"] == str(FATAL)
    assert lines["step"] == lines["terminate"] == lines["get"] == lines["reset"] == str(ERROR)
    assert "freed" in lines and float(lines["fresh"]) == 4.0 and "done" in lines
    assert "deliberate exception in do_step" in proc.stdout + proc.stderr
    assert "fmi2DoStep is not allowed in state fatal" in proc.stdout


def test_fmu_state_rollback_and_serialization(built):
    h = Host(built.guarded_dir, built.md)
    h.init()
    f = h.fmu

    def steps(t0, n):
        out = []
        for i in range(n):
            f.setReal([VR["u"]], [t0 + i])
            f.doStep(t0 + 0.1 * i, 0.1)
            out.append((f.getReal([VR["y"]])[0], f.getInteger([VR["steps"]])[0]))
        return out

    steps(0.0, 3)
    state = f.getFMUstate()
    first = steps(10.0, 5)
    f.setFMUstate(state)
    assert f.getInteger([VR["steps"]]) == [3]
    assert steps(10.0, 5) == first
    blob = f.serializeFMUstate(state)
    assert bytes(blob[:4]) == b"HGS1"
    state2 = f.deSerializeFMUstate(blob)
    f.setFMUstate(state2)
    assert steps(10.0, 5) == first
    # rollback out of the error state
    assert h.status(f.setReal, [VR["u"]], [float("nan")]) == ERROR
    assert h.status(f.doStep, 0.0, 0.1) == ERROR
    f.setFMUstate(state)
    assert steps(10.0, 5) == first
    f.freeFMUstate(state)
    f.freeFMUstate(state2)
    assert h.status(f.fmi2SetFMUstate, h.c, None) == ERROR
    h.free()


def test_reset(built):
    h = Host(built.guarded_dir, built.md)
    h.fmu.setReal([VR["k"]], [5.0])
    h.init(u=1.0)
    h.fmu.doStep(0.0, 0.1)
    assert h.fmu.getReal([VR["y"]]) == [5.0]
    h.fmu.reset()  # re-creates the Python object: k back to its default 2
    h.init(u=1.0)
    h.fmu.doStep(0.0, 0.1)
    assert h.fmu.getReal([VR["y"], VR["k"]]) == [2.0, 2.0]
    assert h.status(h.fmu.setReal, [VR["u"]], [float("nan")]) == ERROR
    h.fmu.reset()  # allowed in error
    h.init(u=3.0)
    h.fmu.doStep(0.0, 0.1)
    assert h.fmu.getReal([VR["y"]]) == [6.0]
    h.free()


def test_instantiate_rejects_wrong_guid(built):
    with pytest.raises(Exception, match="Failed to instantiate"):
        Host(built.guarded_dir, built.md, guid="{not-the-guid}")
    msgs = _MESSAGES[_next_env[0]]
    assert any("GUID mismatch" in m for _, _, m in msgs)


def test_validate_fmu_unchanged(built):
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(built.guarded_fmu)) == validate_fmu(str(built.plain_fmu))


def _per_call_us(fmu: FMU2Slave, n: int) -> tuple[float, float]:
    getreal, dostep = fmu.dll.fmi2GetReal, fmu.dll.fmi2DoStep
    getreal.argtypes = [c_void_p, ctypes.POINTER(c_uint), ctypes.c_size_t, ctypes.POINTER(c_double)]
    dostep.argtypes = [c_void_p, c_double, c_double, c_int]
    getreal.restype = dostep.restype = c_int
    c, vr, val = fmu.component, (c_uint * 1)(VR["y"]), (c_double * 1)()
    t0 = time.perf_counter()
    for _ in range(n):
        getreal(c, vr, 1, val)
    t1 = time.perf_counter()
    t = 0.0
    for _ in range(n):
        dostep(c, t, 1e-3, 1)
        t += 1e-3
    t2 = time.perf_counter()
    return (t1 - t0) / n * 1e6, (t2 - t1) / n * 1e6


def measure_overhead(built: Built, n: int = 100_000) -> dict:
    res = {}
    for label, unzipdir in (("unguarded", built.plain_dir), ("guarded", built.guarded_dir)):
        f = FMU2Slave(guid=built.md.guid, unzipDirectory=unzipdir, modelIdentifier=ID,
                      instanceName=label)
        f.instantiate()
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
        f.exitInitializationMode()
        _per_call_us(f, 1000)  # warm up
        res[label] = min((_per_call_us(f, n) for _ in range(2)), key=sum)
        f.terminate()
        f.freeInstance()
    return res


def test_overhead(built):
    res = measure_overhead(built)
    (g_get, g_step), (u_get, u_step) = res["guarded"], res["unguarded"]
    print(f"\nper call [us] (100k calls, ctypes host): getReal unguarded {u_get:.2f} guarded "
          f"{g_get:.2f}; doStep unguarded {u_step:.2f} guarded {g_step:.2f}")
    assert g_get < 2.0 * u_get + 2.0 and g_step < 2.0 * u_step + 2.0


# ------------------------------------------------- refusals found by the C harness (docs/robustness.md)
def _raw_instantiate(built, name, resources):
    """fmi2Instantiate with raw bytes (fmpy's instantiate encodes str); returns (component, messages)."""
    _next_env[0] += 1
    env = _next_env[0]
    cb = fmi2CallbackFunctions()
    cb.logger, cb.allocateMemory, cb.freeMemory, cb.componentEnvironment = _LOGGER, _ALLOC, _FREE, env
    slave = FMU2Slave(guid=built.md.guid, unzipDirectory=built.guarded_dir, modelIdentifier=ID,
                      instanceName="raw")
    comp = slave.fmi2Instantiate(name, 1, built.md.guid.encode(), resources, byref(cb), 0, 0)
    if comp:
        slave.fmi2FreeInstance(comp)
    return comp, [m for s, _, m in _MESSAGES.get(env, []) if s >= ERROR]


def test_instantiate_refuses_what_pythonfmu_crashes_on(built):
    """D13-D15: pythonfmu segfaulted on a non-UTF-8 instanceName and on a resources folder without its
    slavemodule.txt, and aborted the host on fmuResourceLocation NULL."""
    good = Path(built.guarded_dir, "resources").as_uri().encode()
    cases = [(b"bad\xff\xc0", good, "instanceName is not UTF-8"),
             (b"inst", None, "fmuResourceLocation must be the UTF-8 URI of the FMU's resources folder but "
                             "was NULL"),
             (b"inst", b"file:///tmp/\xff", "but was not UTF-8"),
             (b"inst", b"file:///dev/null", "fmuResourceLocation file:///dev/null is not the resources "
                                            "folder of GuardTestSlave (it has no slavemodule.txt)")]
    for name, resources, text in cases:
        comp, errors = _raw_instantiate(built, name, resources)
        assert not comp and any(text in m for m in errors), (name, resources, errors)
    comp, errors = _raw_instantiate(built, b"caf\xc3\xa9", good)  # UTF-8 is fine
    assert comp and not errors


def test_set_string_not_utf8_is_refused(built):
    """D12: a String that is not UTF-8 gave fmi2Fatal (pythonfmu) and the instance was lost."""
    h = Host(built.guarded_dir, built.md)
    vr, bad = (c_uint * 1)(VR["label"]), (ctypes.c_char_p * 1)(b"caf\xe9")
    assert h.status(h.fmu.fmi2SetString, h.c, vr, 1, bad) == ERROR
    assert h.texts(ERROR) == ["fmi2SetString: value[0] for label (vr 8) is not UTF-8 (FMI 2.0 strings are "
                              "UTF-8)"]
    h.fmu.reset()  # not fatal: the instance lives on
    h.fmu.setString([VR["label"]], ["caf\u00e9 \u20ac"])
    h.init()
    assert h.fmu.getString([VR["label"]]) == ["caf\u00e9 \u20ac".encode()]  # fmpy returns the bytes
    h.free()


def test_serialize_needs_the_exact_size(built):
    """D16: pythonfmu copied `size` bytes out of its state whatever its length: past its heap block for a
    larger buffer (a 1 MiB buffer segfaulted the host), a blob cut short for a smaller one."""
    h = Host(built.guarded_dir, built.md)
    h.init()
    state = h.fmu.getFMUstate()
    size = ctypes.c_size_t()
    h.fmu.fmi2SerializedFMUstateSize(h.c, state, byref(size))
    n = size.value
    for wrong in (n + 1, n - 1, n + (1 << 20)):
        buf = (ctypes.c_char * wrong)()
        h2 = Host(built.guarded_dir, built.md)
        h2.init()
        s2 = h2.fmu.getFMUstate()
        assert h2.status(h2.fmu.fmi2SerializeFMUstate, h2.c, s2, buf, wrong) == ERROR
        assert h2.texts(ERROR) == [f"fmi2SerializeFMUstate: size must be {n} (fmi2SerializedFMUstateSize) "
                                   f"but was {wrong}"]
        h2.fmu.freeFMUstate(s2)
        h2.free()
    buf = (ctypes.c_char * n)()
    assert h.status(h.fmu.fmi2SerializeFMUstate, h.c, state, buf, n) == OK
    h.fmu.freeFMUstate(state)
    h.free()


def test_resealed_state_word_must_be_a_reachable_state(built):
    """D20: a serialized state resealed (valid GUID hash and CRC) with the state word stepCanceled was
    accepted, and fmi2SetFMUstate put the instance into a state the guard never reaches."""
    import struct
    import zlib

    h = Host(built.guarded_dir, built.md)
    h.init()
    state = h.fmu.getFMUstate()
    blob = bytearray(h.fmu.serializeFMUstate(state))
    h.fmu.freeFMUstate(state)
    blob[4:8] = struct.pack(">I", 1 << 5)  # stepCanceled
    blob[-4:] = struct.pack(">I", zlib.crc32(bytes(blob[:-4])))
    buf = (ctypes.c_char * len(blob)).from_buffer(blob)
    handle = c_void_p()
    assert h.status(h.fmu.fmi2DeSerializeFMUstate, h.c, buf, len(blob), byref(handle)) == ERROR
    assert "invalid FMI state 32 in serialized state" in h.texts(ERROR)[-1] and not handle.value
    h.free()


@pytest.mark.parametrize("raw", [b"\xc0\x80", b"\xc1\xbf", b"\xe0\x80\xaf", b"\xed\xa0\x80", b"\xed\x9f\xbf",
                                 b"\xf0\x8f\xbf\xbf", b"\xf0\x9f\x98\x80", b"\xf4\x8f\xbf\xbf", b"\xf4\x90\x80\x80",
                                 b"\xe2\x82", b"\xe2\x82\xac", b"\x80", b"a\xffb", b"\xf5\x80\x80\x80", b""])
def test_set_string_takes_what_python_decodes(built, raw):
    """The guard's UTF-8 check (D12) accepts exactly what pythonfmu can make a str of: Python's strict
    decoder (overlong forms, surrogates and code points past U+10FFFF are refused)."""
    try:
        raw.decode("utf-8")
        expected = OK
    except UnicodeDecodeError:
        expected = ERROR
    h = Host(built.guarded_dir, built.md)
    assert h.status(h.fmu.fmi2SetString, h.c, (c_uint * 1)(VR["label"]), 1, (ctypes.c_char_p * 1)(raw)) == expected
    h.free()
