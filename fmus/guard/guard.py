"""Wrap the linux64 binary of a pythonfmu 0.7.0 FMU in a native FMI 2.0 guard layer.

``guard_fmu(path)`` post-processes a pythonfmu-built co-simulation FMU *in place*:

* ``binaries/linux64/<id>.so`` (pythonfmu's export library) is renamed to
  ``binaries/linux64/<id>_pythonfmu.so``;
* ``fmi2guard.c`` is compiled together with a header generated from the FMU's
  ``modelDescription.xml`` (value references, causality, variability, initial, names, capability
  flags, GUID) into a new ``binaries/linux64/<id>.so`` that checks the FMI 2.0 state machine and the
  arguments of every call, maps logged errors to return codes and forwards to the renamed library
  (see the comment at the top of ``fmi2guard.c`` for the exact rules);
* the header also records the building interpreter (`building_python`: version, executable,
  Py_ENABLE_SHARED, sysconfig ``LIBDIR``/``INSTSONAME``).  pythonfmu's binary does not link libpython, so in
  a host without Python the guard loads that libpython first (RTLD_GLOBAL), trying ``$HERS_FMU_LIBPYTHON``,
  the recorded path, then the soname on the loader's path, and sets the interpreter's home to that
  libpython's prefix; where nothing loads fmi2Instantiate fails with one message naming every candidate.
  A process that already has Python's C API (fmpy, LD_PRELOAD) gets nothing loaded.

Only linux64 is handled: ``binaries/win64`` (and any other platform directory) is left untouched, so
on Windows the FMU still runs unguarded.  ``modelDescription.xml`` and every other entry are copied
byte for byte.  Running ``guard_fmu`` on an already guarded FMU rebuilds the guard from the existing
``<id>_pythonfmu.so`` (idempotent).
"""
from __future__ import annotations

import importlib.util
import os
import platform
import shutil
import subprocess
import sys
import sysconfig
import tempfile
import zipfile
from dataclasses import dataclass
from pathlib import Path

from hers_io import model_description

__all__ = ["guard_fmu", "generate_header", "find_fmi2_headers", "building_python", "BuildingPython",
           "GUARD_SOURCE", "BACKEND_SOURCES", "GUARD_INCLUDES", "LIBPYTHON_ENV"]

GUARD_SOURCE = Path(__file__).with_name("fmi2guard.c")
#: what the guard is compiled with over pythonfmu: its backend and the version-independent core
BACKEND_SOURCES = [Path(__file__).with_name("fmi2_pythonfmu.c"),
                   Path(__file__).resolve().parents[1] / "native" / "src" / "fmu_core.c"]
#: the folders of the headers those include (fmi2_api.h; fmu_core.h, hers_hash.h)
GUARD_INCLUDES = [Path(__file__).parent, BACKEND_SOURCES[1].parent]
INNER_SUFFIX = "_pythonfmu"
#: the host's override of the libpython the guard loads (fmi2guard.c, load_python)
LIBPYTHON_ENV = "HERS_FMU_LIBPYTHON"


@dataclass(frozen=True)
class BuildingPython:
    """The interpreter that builds the FMU, as the guard records it (its libpython is what pythonfmu's binary
    needs in a host without Python)."""

    version: str  # e.g. "3.11.7"
    executable: str
    shared: bool  # sysconfig Py_ENABLE_SHARED
    libpython: str  # absolute LIBDIR/INSTSONAME of a shared build; "" for a static one
    soname: str  # what the dynamic loader is asked for last, e.g. "libpython3.11.so.1.0"


def building_python() -> BuildingPython:
    """This interpreter's BuildingPython (sysconfig LIBDIR, INSTSONAME, Py_ENABLE_SHARED)."""
    shared = bool(sysconfig.get_config_var("Py_ENABLE_SHARED"))
    instsoname = sysconfig.get_config_var("INSTSONAME") or ""  # libpython3.11.a in a static build
    libdir = sysconfig.get_config_var("LIBDIR") or ""
    xy = f"{sys.version_info.major}.{sys.version_info.minor}"
    conventional = f"libpython{xy}{sysconfig.get_config_var('ABIFLAGS') or ''}.so.1.0"
    return BuildingPython(version=platform.python_version(), executable=sys.executable or "", shared=shared,
                          libpython=os.path.join(libdir, instsoname) if shared and libdir and instsoname else "",
                          soname=instsoname if shared and ".so" in instsoname else conventional)


_CAUSALITY = {
    "parameter": "C_PARAMETER",
    "calculatedParameter": "C_CALCULATED_PARAMETER",
    "input": "C_INPUT",
    "output": "C_OUTPUT",
    "local": "C_LOCAL",
    "independent": "C_INDEPENDENT",
}
_VARIABILITY = {
    "constant": "V_CONSTANT",
    "fixed": "V_FIXED",
    "tunable": "V_TUNABLE",
    "discrete": "V_DISCRETE",
    "continuous": "V_CONTINUOUS",
}
_INITIAL = {"exact": "I_EXACT", "approx": "I_APPROX", "calculated": "I_CALCULATED"}
_TYPES = ("Real", "Integer", "Boolean", "String")  # Enumeration is accessed as Integer
_STATUS_CATEGORY = ("logStatusOk", "logStatusWarning", "logStatusDiscard", "logStatusError",
                    "logStatusFatal")


def c_string(text: str) -> str:
    """`text` as a C string literal: printable ASCII as it is, every other byte of its UTF-8 as an octal escape."""
    out = []
    for b in text.encode("utf-8"):
        ch = chr(b)
        if 0x20 <= b < 0x7F and ch not in '"\\?':
            out.append(ch)
        else:
            out.append(f"\\{b:03o}")
    return '"' + "".join(out) + '"'


#: The direct value-reference tables cover the value references below this (and below 4 n + 64 for n
#: variables), larger ones are found by binary search.
_DIRECT_LIMIT = 65536


def _slot_tables(tables: dict[str, dict[int, tuple]]) -> list[str]:
    """guard_slot[type][vr]: the variable of each value reference below GUARD_VR_DIRECT, so that the guard
    finds a variable with one range check (a binary search only for the value references above)."""
    vrs = [vr for t in _TYPES for vr in tables[t]]
    cap = min(_DIRECT_LIMIT, 4 * len(vrs) + 64)
    direct = 1 + max([vr for vr in vrs if vr < cap], default=0)
    lines = [f"#define GUARD_VR_DIRECT {direct}u",
             f"#define GUARD_VR_SPARSE {int(any(vr >= direct for vr in vrs))}",
             f"static const GuardVar *const guard_slot[4][{direct}] = {{"]
    for t in _TYPES:
        index = {vr: k for k, vr in enumerate(sorted(tables[t]))}
        cells = [f"&guard_vars_{t.lower()}[{index[vr]}]" if vr in index else "NULL" for vr in range(direct)]
        lines += ["    {" + ", ".join(cells) + "},"]
    return lines + ["};"]


def generate_header(model_description_xml: bytes | str, python: BuildingPython | None = None) -> str:
    """C header with the tables ``fmi2guard.c`` needs, from the text of modelDescription.xml.

    ``python`` (guard_fmu passes `building_python()`) adds the interpreter whose libpython the guard loads
    into a host without Python.  Without it the guard loads no Python: the native build (its inner is C and
    its header ships in sources/) and the fuzz stub.
    """
    if python is not None and (not python.soname or (python.shared and not os.path.isabs(python.libpython))):
        raise ValueError(f"python: a shared build needs an absolute libpython path and every build a soname, "
                         f"but got libpython={python.libpython!r}, soname={python.soname!r}")
    md = model_description.read(model_description_xml)
    if md.major != 2:
        raise ValueError(f"not an FMI 2.0 model description (fmiVersion={md.fmi_version!r})")
    cs = md.co_simulation
    if cs is None:
        raise ValueError("modelDescription.xml has no <CoSimulation> element")
    identifier, guid = md.model_identifier, md.guid
    if not identifier or not guid:
        raise ValueError("modelDescription.xml lacks modelIdentifier or guid")

    tables: dict[str, dict[int, tuple]] = {t: {} for t in _TYPES}
    for v in md.variables:
        vtype = "Integer" if v.type == "Enumeration" else v.type
        if v.causality not in _CAUSALITY or v.variability not in _VARIABILITY:
            raise ValueError(f"variable {v.name!r}: bad causality/variability {v.causality!r}/{v.variability!r}")
        if not 0 <= v.value_reference <= 0xFFFFFFFF:
            raise ValueError(f"variable {v.name!r}: value reference {v.value_reference} out of range")
        # aliases (same type and vr): the first variable wins (names are only used in messages)
        tables[vtype].setdefault(v.value_reference, (v.causality, v.variability, v.initial, v.name or ""))

    categories = [c.get("name", "") for c in md.root.iter("Category") if c.get("name")]

    def default_category(status: int) -> str:
        for name in (_STATUS_CATEGORY[status], "logAll"):
            if name in categories:
                return name
        return categories[0] if categories else ""

    lines = [
        f"/* generated by fmus/guard/guard.py from modelDescription.xml of {identifier} - do not edit */",
        f"#define GUARD_MODEL_IDENTIFIER {c_string(identifier)}",
        f"#define GUARD_GUID {c_string(guid)}",
        f"#define GUARD_INNER_LIB {c_string(identifier + INNER_SUFFIX + '.so')}",
        f"#define GUARD_CAN_GET_AND_SET_FMU_STATE {int(md.flag('canGetAndSetFMUstate'))}",
        f"#define GUARD_CAN_SERIALIZE_FMU_STATE {int(md.flag('canSerializeFMUstate'))}",
        f"#define GUARD_PROVIDES_DIRECTIONAL_DERIVATIVE {int(md.flag('providesDirectionalDerivative'))}",
        f"#define GUARD_CAN_INTERPOLATE_INPUTS {int(md.flag('canInterpolateInputs'))}",
        f"#define GUARD_MAX_OUTPUT_DERIVATIVE_ORDER {int(cs.get('maxOutputDerivativeOrder', '0'))}",
        "",
    ]
    if python is not None:
        lines += [
            "/* the Python that built the FMU: its libpython is loaded into a host without Python */",
            f"#define GUARD_PYTHON_VERSION {c_string(python.version)}",
            f"#define GUARD_PYTHON_EXECUTABLE {c_string(python.executable)}",
            f"#define GUARD_PYTHON_SHARED {1 if python.shared else 0}",
            f"#define GUARD_LIBPYTHON_PATH {c_string(python.libpython if python.shared else '')}",
            f"#define GUARD_LIBPYTHON_SONAME {c_string(python.soname)}",
            "",
        ]
    lines += ["#ifndef GUARD_NO_VARIABLES /* the pythonfmu backend needs only the defines */"]
    for vtype in _TYPES:
        rows = sorted(tables[vtype].items())
        body = [f"    {{{vr}u, {_CAUSALITY[c]}, {_VARIABILITY[v]}, {_INITIAL.get(i, 'I_NONE')}, "
                f"{c_string(n)}}}," for vr, (c, v, i, n) in rows]
        if not body:
            body = ["    {0u, 0, 0, 0, \"\"}, /* placeholder: no variables of this type */"]
        lines += [f"static const GuardVar guard_vars_{vtype.lower()}[] = {{", *body, "};"]
    lines += [
        "static const GuardVar *const guard_vars[4] = {guard_vars_real, guard_vars_integer, "
        "guard_vars_boolean, guard_vars_string};",
        "static const size_t guard_nvars[4] = {"
        + ", ".join(f"{len(tables[t])}u" for t in _TYPES) + "};",
        *_slot_tables(tables),
        "static const char *const guard_default_category[5] = {"
        + ", ".join(c_string(default_category(s)) for s in range(5)) + "};",
        f"#define GUARD_N_LOG_CATEGORIES {len(categories)}u",
        "static const char *const guard_log_categories[] = {"
        + ", ".join([c_string(c) for c in categories] or ['""']) + "};",
        "#endif",
        "",
    ]
    return "\n".join(lines)


def find_fmi2_headers() -> Path:
    """Directory with fmi2Functions.h / fmi2FunctionTypes.h / fmi2TypesPlatform.h (shipped by fmpy)."""
    spec = importlib.util.find_spec("fmpy")
    if spec is None or not spec.submodule_search_locations:
        raise RuntimeError("fmpy is not installed: cannot find the FMI 2.0 headers")
    pkg = Path(list(spec.submodule_search_locations)[0])
    needed = ("fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h")
    candidates = [pkg / "c-code"] + sorted({p.parent for p in pkg.rglob("fmi2Functions.h")})
    for d in candidates:
        if all((d / n).is_file() for n in needed):
            return d
    raise RuntimeError(f"no FMI 2.0 headers ({', '.join(needed)}) under {pkg}")


def _compile(header: str, out: Path, fmu_path: Path) -> None:
    gcc = shutil.which("gcc")
    if gcc is None:
        raise RuntimeError(f"cannot guard {fmu_path}: gcc not found")
    include = find_fmi2_headers()
    with tempfile.TemporaryDirectory(prefix="fmi2guard_") as tmp:
        (Path(tmp) / "guard_tables.h").write_text(header, encoding="ascii")
        cmd = [gcc, "-std=c99", "-O2", "-shared", "-fPIC", "-fvisibility=hidden", "-Wall",
               "-Wextra", "-Wno-unused-parameter", f"-I{tmp}", f"-I{include}",
               *[f"-I{d}" for d in GUARD_INCLUDES], '-DGUARD_TABLES_HEADER="guard_tables.h"', "-o", str(out),
               str(GUARD_SOURCE), *[str(f) for f in BACKEND_SOURCES], "-Wl,-z,defs", "-Wl,-Bsymbolic", "-ldl"]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0 or not out.is_file():
            raise RuntimeError(f"cannot guard {fmu_path}: gcc failed (exit {proc.returncode}):\n"
                               f"{proc.stderr}")


def guard_fmu(fmu_path: Path, python: BuildingPython | None = None) -> None:
    """Install the native guard into the linux64 binary of a pythonfmu FMU, rewriting the zip in place.

    The guard records ``python`` (default: this interpreter, `building_python()`) and loads its libpython
    into a host without Python.  binaries/win64 (and every other entry, modelDescription.xml included) is
    left untouched.
    Raises RuntimeError (naming the FMU, with gcc's stderr) if the guard does not compile, and
    ValueError if the FMU is not an FMI 2.0 co-simulation FMU with a linux64 binary.
    """
    fmu_path = Path(fmu_path)
    with zipfile.ZipFile(fmu_path) as zin:
        infos = zin.infolist()
        contents = {i.filename: zin.read(i) for i in infos}
    if "modelDescription.xml" not in contents:
        raise ValueError(f"{fmu_path}: no modelDescription.xml")
    header = generate_header(contents["modelDescription.xml"], python or building_python())
    identifier = model_description.read(contents["modelDescription.xml"]).model_identifier
    so_name = f"binaries/linux64/{identifier}.so"
    inner_name = f"binaries/linux64/{identifier}{INNER_SUFFIX}.so"
    already_guarded = inner_name in contents
    if so_name not in contents:
        raise ValueError(f"{fmu_path}: no {so_name}")
    inner_bytes = contents[inner_name] if already_guarded else contents[so_name]
    if inner_bytes[:4] != b"\x7fELF":
        raise ValueError(f"{fmu_path}: {inner_name if already_guarded else so_name} is not an ELF file")

    with tempfile.TemporaryDirectory(prefix="fmi2guard_") as tmp:
        out = Path(tmp) / f"{identifier}.so"
        _compile(header, out, fmu_path)
        guard_bytes = out.read_bytes()

    fd, tmp_zip = tempfile.mkstemp(prefix=fmu_path.name + ".", suffix=".tmp", dir=fmu_path.parent)
    os.close(fd)
    try:
        with zipfile.ZipFile(tmp_zip, "w") as zout:
            for info in infos:
                if info.filename == so_name:
                    zout.writestr(_clone(info, so_name), guard_bytes)
                    if not already_guarded:
                        zout.writestr(_clone(info, inner_name), inner_bytes)
                else:
                    zout.writestr(info, contents[info.filename])
        shutil.copymode(fmu_path, tmp_zip)
        os.replace(tmp_zip, fmu_path)
    except BaseException:
        Path(tmp_zip).unlink(missing_ok=True)
        raise


def _clone(info: zipfile.ZipInfo, name: str) -> zipfile.ZipInfo:
    new = zipfile.ZipInfo(name, date_time=info.date_time)
    new.compress_type = zipfile.ZIP_DEFLATED
    new.external_attr = info.external_attr
    new.create_system = info.create_system
    return new
