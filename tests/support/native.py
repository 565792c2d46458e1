"""Helpers for the tests of the native FMUs: a raw FMI 2.0 host that records every status and message, the
run of one call sequence on two builds side by side, and the parsing of a model description.

`Raw` calls fmpy's ctypes functions directly (never its Python wrappers, which raise), with a logger that
keeps (status, text) of every message.  `lockstep` drives a pythonfmu and a native instance of the same
model through the same calls and returns, per call, what each returned, logged and then read back, with
the only texts that may differ between the builds normalised (`normalise`).
"""
from __future__ import annotations

import ctypes
import itertools
import math
import struct
import subprocess
import xml.etree.ElementTree as ET
import zipfile
from ctypes import byref, c_double, c_int, c_size_t, c_uint, c_void_p
from pathlib import Path

from fmpy import extract

OK, WARNING, DISCARD, ERROR, FATAL = range(5)
MODELS = ("HersController", "QuarterCar", "Road")
_ids = itertools.count(1)
_EXTRACTED = {}

#: The messages that name the implementation behind the guard (the only texts that differ by design), and the
#: GUIDs, which differ between any two builds.
SYNC_NOTES = ("pythonfmu steps synchronously", "the native model steps synchronously")


def extracted(fmu: Path) -> str:
    key = str(fmu)
    if key not in _EXTRACTED:
        _EXTRACTED[key] = extract(key)
    return _EXTRACTED[key]


class Model:
    """The variables of a modelDescription.xml (FMI 2.0), parsed here."""

    def __init__(self, fmu: Path):
        with zipfile.ZipFile(fmu) as z:
            root = ET.fromstring(z.read("modelDescription.xml"))
        self.path = Path(fmu)
        self.name = root.get("modelName")
        self.guid = root.get("guid")
        self.ident = root.find("CoSimulation").get("modelIdentifier")
        self.vars = []
        for sv in root.find("ModelVariables"):
            el = next(c for c in sv if c.tag in ("Real", "Integer", "Boolean"))
            self.vars.append(dict(name=sv.get("name"), vr=int(sv.get("valueReference")), type=el.tag,
                                  causality=sv.get("causality"), start=el.get("start"), min=el.get("min"),
                                  max=el.get("max")))
        self.by_name = {v["name"]: v for v in self.vars}
        self.of_type = {t: [v for v in self.vars if v["type"] == t] for t in ("Real", "Integer", "Boolean")}


class Raw:
    """One FMI 2.0 instance driven through the raw C functions."""

    def __init__(self, model: Model, name="inst", logging_on=True, guid=None):
        from fmpy.fmi2 import FMU2Slave

        from cosim.workarounds import make_callbacks  # one permanent logger behind fmpy's global proxy
        self.model = model
        self.msgs = []
        self.cb = make_callbacks(self.msgs, with_status=True)
        self.slave = FMU2Slave(guid=model.guid, unzipDirectory=extracted(model.path), modelIdentifier=model.ident,
                               instanceName=name)
        self.f = self.slave._functions
        uri = Path(extracted(model.path), "resources").as_uri().encode()
        self.c = self.f["fmi2Instantiate"](name.encode(), 1, (guid or model.guid).encode(), uri, byref(self.cb), 0,
                                           1 if logging_on else 0)

    def call(self, fname, *args):
        n0 = len(self.msgs)
        status = self.f[fname](self.c, *args)
        return status, self.msgs[n0:]

    def set(self, vtype, vrs, values):
        n = len(vrs)
        arr = (c_double * n)(*values) if vtype == "Real" else (c_int * n)(*[int(v) for v in values])
        return self.call(f"fmi2Set{vtype}", (c_uint * n)(*vrs), n, arr)

    def get(self, vtype, vrs):
        n = len(vrs)
        out = (c_double * max(n, 1))() if vtype == "Real" else (c_int * max(n, 1))()
        status, msgs = self.call(f"fmi2Get{vtype}", (c_uint * max(n, 1))(*vrs), n, out)
        return status, msgs, list(out)[:n]

    def get_state(self, handle=None):
        handle = handle if handle is not None else c_void_p()
        status, msgs = self.call("fmi2GetFMUstate", byref(handle))
        return status, msgs, handle

    def serialize(self, handle):
        size = c_size_t()
        status, msgs = self.call("fmi2SerializedFMUstateSize", handle, byref(size))
        if status > WARNING:
            return status, msgs, None
        buf = ctypes.create_string_buffer(size.value)
        status2, msgs2 = self.call("fmi2SerializeFMUstate", handle, buf, size.value)
        return max(status, status2), msgs + msgs2, buf.raw if status2 <= WARNING else None

    def deserialize(self, blob, handle=None):
        handle = handle if handle is not None else c_void_p()
        buf = ctypes.create_string_buffer(blob, max(len(blob), 1))
        status, msgs = self.call("fmi2DeSerializeFMUstate", buf, len(blob), byref(handle))
        return status, msgs, handle

    def free(self):
        if self.c:
            self.f["fmi2FreeInstance"](self.c)
        self.slave.freeLibrary()
        self.c = None


def bits(values):
    """Bitwise identity of a list of floats / ints (-0.0 != 0.0, NaN == NaN)."""
    return b"".join(struct.pack("<d", v) if isinstance(v, float) else struct.pack("<q", int(v)) for v in values)


def normalise(msgs, guids):
    """(status, text) with each build's GUID and the implementation's name in the GetStatus note replaced."""
    out = []
    for status, text in msgs:
        for g in guids:
            text = text.replace(g, "<GUID>")
        for note in SYNC_NOTES:
            text = text.replace(note, "<the FMU steps synchronously>")
        out.append((status, text))
    return out


def read_everything(host: Raw):
    """Status and bits of every Real, Integer and Boolean variable."""
    out = []
    for vtype in ("Real", "Integer", "Boolean"):
        vs = host.model.of_type[vtype]
        if vs:
            status, msgs, vals = host.get(vtype, [v["vr"] for v in vs])
            out.append((vtype, status, bits(vals) if status <= WARNING else None))
    return out


def finite(x):
    return isinstance(x, float) and math.isfinite(x)


# ------------------------------------------------------------------------------------------------ the C host
HOST_SOURCE = Path(__file__).with_name("platform_host.c")


def compile_host(dest_dir: Path) -> Path:
    """tests/support/platform_host.c, a host with no Python in it, compiled for this machine into dest_dir."""
    from fmus.guard.guard import find_fmi2_headers
    exe = Path(dest_dir) / "platform_host"
    proc = subprocess.run(["gcc", "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", f"-I{find_fmi2_headers()}",
                           str(HOST_SOURCE), "-o", str(exe), "-ldl"], capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"gcc failed on {HOST_SOURCE}:\n{proc.stderr}")
    return exe


def host_plan(ssp_dir: Path, values, signals, h, n, resources=False) -> str:
    """The plan file of platform_host: the FMUs of ssp_dir/HersSystem.ssp (unpacked into ssp_dir/unpacked), its
    connections, values and records.  ``resources=True`` passes each FMU's resources folder as
    fmuResourceLocation (pythonfmu reads its slave from there; a C model reads none)."""
    from cosim.ssp import read_ssp
    system = read_ssp(Path(ssp_dir) / "HersSystem.ssp")
    lines, models = [], {}
    for name in system.order():
        fmu = system.components[name]
        m = models[name] = Model(fmu)
        unz = Path(ssp_dir) / "unpacked" / name
        with zipfile.ZipFile(fmu) as z:
            z.extractall(unz)
        uri = f" {(unz / 'resources').as_uri()}" if resources else ""
        lines.append(f"fmu {name} {unz / 'binaries' / 'linux64' / (m.ident + '.so')} {m.guid}{uri}")
    for comp, vals in values.items():
        for var, x in vals.items():
            v = models[comp].by_name[var]
            lines.append(f"{'real' if v['type'] == 'Real' else 'int'} {comp} {v['vr']} {x!r}")
    for c in system.connections:
        lines.append(f"link {c.end} {models[c.end].by_name[c.end_connector]['vr']} {c.start} "
                     f"{models[c.start].by_name[c.start_connector]['vr']}")
    for s in signals:
        comp, var = s.split(".")
        lines.append(f"record {comp} {models[comp].by_name[var]['vr']}")
    lines.append(f"run 0.0 {h!r} {n}")
    return "\n".join(lines) + "\n"
