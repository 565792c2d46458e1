"""Every binary of every native FMU, FMI 2.0 and 3.0, read with lief: the right format and CPU for its folder, no
library beyond what every installation of that OS has, nothing exported but the FMI functions, and the same FMI
functions on every platform.

* Windows DLL: PE for x64 or i386 as the folder says; imports only KERNEL32.dll and the C runtime (msvcrt.dll, or
  the UCRT's ucrtbase.dll / api-ms-win-crt-*); no libgcc_s, libwinpthread or other mingw DLL.
* Linux .so: ELF for x86-64 or AArch64; NEEDED only libc.so.6 and libm.so.6; no glibc symbol version newer than
  the baseline fmus/native/platforms.py states (2.17).
* macOS .dylib: Mach-O for x86_64 or arm64; LC_BUILD_VERSION macOS with the minimum release platforms.py states
  (10.15, 11.0); loads only /usr/lib/libSystem.B.dylib; install name @rpath/<id>.dylib.
* Everywhere: the exported names are FMI functions of the version's header, and exactly the ones the x86-64 Linux
  binary exports (undecorated on win32: no _name or name@N).

The macOS binaries are checked here and nowhere run (no emulator for macOS is packaged for this machine).  The
Windows and aarch64 binaries also run: tests/fmus/test_platforms.py.
"""
from __future__ import annotations

import re
import zipfile
from pathlib import Path

import pytest

from fmus.native import platforms as P
from tests.support.native import MODELS
from tests.support.platform_host import headers, required

try:
    import lief
except ImportError:  # pip install lief (the test extra)
    if required():
        raise
    pytest.skip("lief is not installed (pip install lief)", allow_module_level=True)
lief.logging.disable()

VERSIONS = (2, 3)
#: The C runtime a DLL may import besides KERNEL32: msvcrt (mingw-w64) or the UCRT (a zig or MSVC build).
C_RUNTIME = re.compile(r"(msvcrt\.dll|ucrtbase\.dll|api-ms-win-crt-[a-z0-9-]+\.dll)", re.I)
PE_MACHINE = {"x86_64-windows": "AMD64", "x86-windows": "I386"}
ELF_MACHINE = {"x86_64-linux": "X86_64", "aarch64-linux": "AARCH64"}
MACHO_CPU = {"x86_64-darwin": "X86_64", "aarch64-darwin": "ARM64"}
#: zig's Mach-O linker (like Apple's ld for any dylib) exports the image header symbol of the dylib and the
#: __dso_handle that C++ and atexit use to name the image; they are the loader's, not functions of ours
MACHO_LINKER_SYMBOLS = {"__mh_dylib_header", "___dso_handle"}


def fmi_functions(version: int) -> set[str]:
    """Every function the FMI headers of `version` declare (fmi2Functions.h / fmi3Functions.h)."""
    text = (headers() / f"fmi{version}Functions.h").read_text()
    return set(re.findall(rf"#define\s+(fmi{version}\w+)\s+fmi{version}FullName\(\1\)", text))


def _binaries(folder: Path, version: int, dest: Path) -> dict:
    """{(model, platform): path of the unpacked binary} of the session's native FMUs."""
    out = {}
    for model in MODELS:
        with zipfile.ZipFile(folder / f"{model}.fmu") as z:
            for name in z.namelist():
                parts = name.split("/")
                if len(parts) == 3 and parts[0] == "binaries" and parts[2]:
                    z.extract(name, dest / model)
                    out[(model, P.by_name(parts[1]))] = dest / model / name
    return out


@pytest.fixture(scope="module")
def binaries(native_fmu_dir, native3_fmu_dir, tmp_path_factory):
    d = tmp_path_factory.mktemp("platform_binaries")
    return {2: _binaries(native_fmu_dir, 2, d / "fmi2"), 3: _binaries(native3_fmu_dir, 3, d / "fmi3")}


def _platforms(version):
    return [p for p in P.PLATFORMS if p.folder(version)]


def _binary(binaries, version, model, platform):
    path = binaries[version].get((model, platform))
    if path is None:
        reason = f"the FMI {version}.0 {model}.fmu has no binaries/{P.folder(platform, version)} (no toolchain here)"
        pytest.fail(reason) if required() else pytest.skip(reason)
    return path


def _parsed(binaries, version, model, os_name, kind):
    """(platform, lief binary) of each platform of `os_name`, each asserted to be of the `kind` its OS uses."""
    for p in _platforms(version):
        if p.os == os_name:
            b = lief.parse(str(_binary(binaries, version, model, p)))
            assert isinstance(b, kind), p.name
            yield p, b


def exports(path: Path) -> set[str]:
    """The names a loader finds in the binary (Mach-O names without the leading underscore of C symbols)."""
    b = lief.parse(str(path))
    if isinstance(b, lief.PE.Binary):
        return {e.name for e in b.get_export().entries}
    if isinstance(b, lief.ELF.Binary):
        return {s.name for s in b.exported_symbols}
    return {e.symbol.name for e in b.dyld_info.exports}


def _version(text: str) -> tuple:
    """'10.15' and Mach-O's 10.15.0 alike: (10, 15, 0)."""
    parts = [int(x) for x in text.split(".")]
    return tuple(parts + [0] * (3 - len(parts)))


@pytest.mark.parametrize("version", VERSIONS)
def test_every_platform_is_in_every_native_fmu(binaries, version):
    """Each FMU carries a binary for every platform of the version, named after its model identifier."""
    for model in MODELS:
        for p in _platforms(version):
            path = _binary(binaries, version, model, p)
            assert path.name == f"{model}{p.suffix}"


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("model", MODELS)
def test_windows_dlls_import_only_kernel32_and_the_c_runtime(binaries, version, model):
    for p, b in _parsed(binaries, version, model, "windows", lief.PE.Binary):
        assert b.header.machine.name == PE_MACHINE[p.name], (p.name, b.header.machine)
        dlls = [i.name for i in b.imports]
        assert "kernel32.dll" in {d.lower() for d in dlls}, dlls
        assert all(d.lower() == "kernel32.dll" or C_RUNTIME.fullmatch(d) for d in dlls), (p.name, dlls)


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("model", MODELS)
def test_linux_libraries_need_only_libc_and_libm_of_glibc_2_17(binaries, version, model):
    for p, b in _parsed(binaries, version, model, "linux", lief.ELF.Binary):
        assert b.header.machine_type.name == ELF_MACHINE[p.name], (p.name, b.header.machine_type)
        assert set(b.libraries) <= {"libc.so.6", "libm.so.6"}, (p.name, b.libraries)
        needed = {a.name for r in b.symbols_version_requirement for a in r.get_auxiliary_symbols()}
        assert needed and all(v.startswith("GLIBC_") for v in needed), needed
        newest = max(needed, key=lambda v: _version(v[len("GLIBC_"):]))
        assert _version(newest[len("GLIBC_"):]) <= _version(p.minimum), (p.name, sorted(needed))


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("model", MODELS)
def test_macos_dylibs_state_their_cpu_minimum_release_and_libsystem(binaries, version, model):
    for p, b in _parsed(binaries, version, model, "darwin", lief.MachO.Binary):
        assert b.header.cpu_type.name == MACHO_CPU[p.name], (p.name, b.header.cpu_type)
        assert b.has_build_version and b.build_version.platform.name == "MACOS", p.name
        minos = ".".join(str(x) for x in b.build_version.minos)
        assert _version(minos) == _version(p.minimum), (p.name, minos, p.minimum)
        ids = [lib.name for lib in b.libraries if lib.command.name == "ID_DYLIB"]
        loads = [lib.name for lib in b.libraries if lib.command.name != "ID_DYLIB"]
        assert ids == [f"@rpath/{model}.dylib"], (p.name, ids)
        assert loads == ["/usr/lib/libSystem.B.dylib"], (p.name, loads)


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("model", MODELS)
def test_every_platform_exports_the_same_fmi_functions_and_nothing_else(binaries, version, model):
    fmi = fmi_functions(version)
    reference = exports(_binary(binaries, version, model, P.HOST))
    assert {f"fmi{version}DoStep", f"fmi{version}GetVersion"} <= reference <= fmi, sorted(reference - fmi)
    for p in _platforms(version):
        names = exports(_binary(binaries, version, model, p))
        if p.os == "darwin":
            assert MACHO_LINKER_SYMBOLS <= names, p.name
            names = {n[1:] for n in names - MACHO_LINKER_SYMBOLS}  # C names carry a leading _ in Mach-O
        assert names == reference, (p.name, sorted(names ^ reference))


def test_the_checks_can_fail(native_fmu_dir, tmp_path):
    """What the checks look for is there to see: a library built with this machine's gcc against its glibc (2.36)
    needs a GLIBC_ version newer than 2.17 (dlopen moved into libc in 2.34), and a stray exported function shows in
    `exports` and is no FMI function."""
    import shutil
    import subprocess

    if shutil.which("gcc") is None:
        pytest.skip("gcc not installed")
    src = tmp_path / "new.c"
    src.write_text("#include <dlfcn.h>\n__attribute__((visibility(\"default\"))) int "
                   "fmi2Extra(void) { return dlopen(\"x\", 0) != 0; }\n")
    so = tmp_path / "new.so"
    subprocess.run(["gcc", "-shared", "-fPIC", str(src), "-o", str(so)], check=True)
    b = lief.parse(str(so))
    versions = {a.name for r in b.symbols_version_requirement for a in r.get_auxiliary_symbols()}
    assert max(_version(v[len("GLIBC_"):]) for v in versions) > _version(P.HOST.minimum), versions
    assert "fmi2Extra" in exports(so) and "fmi2Extra" not in fmi_functions(2)
