"""documentation/licenses/ for the FMUs: the project's licence and that of every third-party part they carry.

A hers-fmu FMU holds code from four sources, and `add_licenses` writes one
file per licence plus a README.txt that says which file covers which part:

============================================  ===========================================================
part of the FMU                               licence (file under documentation/licenses/)
============================================  ===========================================================
resources/hers_fmu_*/, hers_slave_*.py,       hers-fmu, MIT (hers-fmu.txt, the repository's LICENSE)
the slave script; binaries/linux64/<id>.so
(the native guard, fmus/guard)
resources/pythonfmu/ (the Python wrapper),    pythonfmu 0.7, MIT (pythonfmu.txt: the LICENSE file of the
binaries/linux64/<id>_pythonfmu.so,           installed pythonfmu distribution, byte for byte)
binaries/win64/<id>.dll (its export library)
the same export library                       cppfmu (SINTEF Ocean), MPL 2.0 (cppfmu-MPL-2.0.txt): pythonfmu
                                              builds its export library from C++ sources that include cppfmu
the guard and the export library              FMI 2.0 headers (Modelica Association), 2-Clause BSD
                                              (fmi2-headers.txt: the notice of fmi2Functions.h as fmpy
                                              ships it, the header the guard is compiled against)
============================================  ===========================================================

The container FMU (fmus/system.py) adds fmu-manipulation-toolbox's container
runtime (2-Clause BSD, the LICENSE file of the installed distribution) and the
notices of the FMI 2.0 and 3.0 headers that runtime is compiled against.
Every text is read from the installed package that provides the part, so a
new version of a dependency brings its own licence text; a missing text is a
build error, never a silently incomplete FMU.
"""
import importlib.metadata
import zipfile
from pathlib import Path

__all__ = ["LicenseError", "project_license", "pythonfmu_license", "fmi2_headers_notice", "bsd_notice", "cppfmu_license",
           "container_license", "container_headers_notices", "fmu_licenses", "add_licenses", "LICENSE_DIR"]

ROOT = Path(__file__).resolve().parent.parent
#: Folder of the licence files inside an FMU.
LICENSE_DIR = "documentation/licenses"
_THIRD_PARTY = Path(__file__).with_name("third_party_licenses")


class LicenseError(RuntimeError):
    """A licence text that an FMU must carry could not be found; the message names it and where it was looked for."""


def _kept_text(path, what):
    """The text of a licence kept in the repository; LicenseError naming `what` and `path` if it is missing."""
    if not path.is_file():
        raise LicenseError(f"{what} {path} is missing")
    return path.read_text(encoding="utf-8")


def project_license():
    """The repository's LICENSE (MIT)."""
    return _kept_text(ROOT / "LICENSE", "the project's licence")


def _distribution_license(dist_name):
    """(version, text) of the licence file an installed distribution declares (License-File, metadata 2.2+)."""
    try:
        dist = importlib.metadata.distribution(dist_name)
    except importlib.metadata.PackageNotFoundError as e:
        raise LicenseError(f"{dist_name} is not installed: cannot read its licence") from e
    declared = dist.metadata.get_all("License-File") or []
    candidates = [f for f in (dist.files or []) if f.name in declared
                  or f.name.upper().startswith(("LICENSE", "LICENCE", "COPYING"))]
    for f in candidates:
        if f.parent.name == "licenses" or f.parent.name.endswith(".dist-info"):
            text = f.read_text(encoding="utf-8")
            if text and text.strip():
                return dist.version, text
    raise LicenseError(f"no licence file found in the metadata of {dist_name} {dist.version} "
                       f"(declared: {declared or 'none'})")


def pythonfmu_license():
    """(version, text) of the installed pythonfmu's LICENSE."""
    return _distribution_license("pythonfmu")


def container_license():
    """(version, text) of the installed fmu-manipulation-toolbox's LICENSE (its container runtime)."""
    return _distribution_license("fmu-manipulation-toolbox")


def cppfmu_license():
    """The Mozilla Public License 2.0 (Debian's /usr/share/common-licenses/MPL-2.0, kept in the repository)."""
    return _kept_text(_THIRD_PARTY / "MPL-2.0.txt", "the MPL 2.0 text")


def bsd_notice(header):
    """The copyright and 2-Clause BSD notice at the head of an FMI header file."""
    text = header.read_text(encoding="utf-8", errors="replace")
    start = text.find("Copyright")
    end = text.find("*/", start)
    if start < 0 or end < 0 or "BSD" not in text[start:end]:
        raise LicenseError(f"no copyright notice with the BSD licence found in {header}")
    return text[start:end].rstrip() + "\n"


def fmi2_headers_notice():
    """The copyright and 2-Clause BSD notice of the FMI 2.0 headers the guard is compiled against."""
    from fmus.guard.guard import find_fmi2_headers

    return bsd_notice(find_fmi2_headers() / "fmi2Functions.h")


def container_headers_notices():
    """{2: notice, 3: notice}: the FMI 2.0 and 3.0 headers' notices, from the copies fmu-manipulation-toolbox
    ships (resources/fmi/) with its container runtime, which implements both APIs."""
    try:
        import fmu_manipulation_toolbox
    except ImportError as e:
        raise LicenseError("fmu-manipulation-toolbox is not installed: cannot read its FMI headers") from e
    folder = Path(fmu_manipulation_toolbox.__file__).parent / "resources" / "fmi"
    out = {}
    for v in (2, 3):
        header = folder / f"fmi{v}Functions.h"
        if not header.is_file():
            raise LicenseError(f"the FMI {v}.0 header {header} of fmu-manipulation-toolbox is missing")
        out[v] = bsd_notice(header)
    return out


def _readme(pythonfmu_version, extra_rows=(), guarded=True):
    ours = "the model code under resources/ (hers_fmu_*, hers_slave_*.py, the slave script)"
    export = "binaries/linux64/<id>_pythonfmu.so" if guarded else "binaries/linux64/<id>.so"
    rows = [
        ("hers-fmu.txt", "hers-fmu (MIT)",
         ours + (" and binaries/linux64/<id>.so, the native guard of fmus/guard" if guarded else "")),
        ("pythonfmu.txt", f"pythonfmu {pythonfmu_version} (MIT)",
         f"resources/pythonfmu/ (the Python wrapper), {export} and "
         "binaries/win64/<id>.dll (pythonfmu's export library)"),
        ("cppfmu-MPL-2.0.txt", "cppfmu, Copyright SINTEF Ocean (Mozilla Public License 2.0)",
         "part of pythonfmu's export library, which pythonfmu builds from C++ sources that include cppfmu; "
         "its source code is at https://github.com/viproma/cppfmu and in pythonfmu's repository, "
         "https://github.com/NTNU-IHB/PythonFMU"),
        ("fmi2-headers.txt", "FMI 2.0 headers, Modelica Association (2-Clause BSD)",
         ("the guard and " if guarded else "") + "pythonfmu's export library are compiled against them"),
    ] + list(extra_rows)
    lines = ["Licences of the parts of this FMU", "=================================", "",
             "This FMU is distributed under the MIT licence of hers-fmu (hers-fmu.txt). It carries third-party",
             "parts under their own licences; each file in this folder is one licence text:", ""]
    for name, who, what in rows:
        lines += [f"{name}", f"    {who}", f"    covers: {what}", ""]
    return "\n".join(lines)


def fmu_licenses(extra=None, guarded=True):
    """{file name: text} for documentation/licenses/ of a pythonfmu FMU built here.

    Parameters
    ----------
    extra : dict or None
        {file name: (who, what it covers, text)} for further parts (the container runtime).
    guarded : bool
        The linux64 binary is the native guard (else pythonfmu's own library).
    """
    version, pythonfmu_text = pythonfmu_license()
    extra = extra or {}
    files = {
        "hers-fmu.txt": project_license(),
        "pythonfmu.txt": pythonfmu_text,
        "cppfmu-MPL-2.0.txt": cppfmu_license(),
        "fmi2-headers.txt": fmi2_headers_notice(),
    }
    for name, (_, _, text) in extra.items():
        files[name] = text
    files["README.txt"] = _readme(version, [(n, who, what) for n, (who, what, _) in extra.items()], guarded)
    return files


def add_licenses(fmu, extra=None, guarded=True):
    """Append documentation/licenses/* to the FMU archive `fmu` (replacing any previous copy)."""
    files = fmu_licenses(extra, guarded)
    fmu = Path(fmu)
    with zipfile.ZipFile(fmu) as z:
        names = z.namelist()
    if any(n.startswith(LICENSE_DIR + "/") for n in names):
        with zipfile.ZipFile(fmu) as z:
            items = [(i, z.read(i)) for i in z.infolist() if not i.filename.startswith(LICENSE_DIR + "/")]
        with zipfile.ZipFile(fmu, "w", zipfile.ZIP_DEFLATED) as z:
            for info, data in items:
                z.writestr(info, data)
    with zipfile.ZipFile(fmu, "a", zipfile.ZIP_DEFLATED) as z:
        for name, text in files.items():
            z.writestr(f"{LICENSE_DIR}/{name}", text.encode("utf-8"))
    return sorted(files)
