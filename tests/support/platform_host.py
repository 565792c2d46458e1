"""The C host hosts/platform_host.c on every platform the native FMUs ship: compile it, write its plans,
run it (natively, under wine or under qemu-aarch64) and read what it prints.

    host = Host.build(P.by_name("x86-windows"), tmp)        # or None when a tool is missing (`missing`)
    plan = system_plan(host, ssp, work, 2, {"Road": {"profile": 1}}, signals, 1e-3, 1000)
    [rows] = host.run(plan, tmp / "plan.txt")                # one list of text rows per system of the plan

A plan may hold many systems separated by ``end``: one host process plays them all, so wine and qemu start once
per platform.  Values come back as the text the host printed (%.17g): equal texts are equal doubles.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

from fmus.native import platforms as P
from hosts.native_host import HOST_SOURCE

SOURCE = HOST_SOURCE
WARNINGS = ("-Wall", "-Wextra", "-Werror")
#: Where qemu-aarch64 finds the aarch64 loader and libc (Debian's libc6-arm64-cross).
AARCH64_SYSROOT = Path("/usr/aarch64-linux-gnu")


def required() -> bool:
    """CI (CI=true) and HERS_REQUIRE_EMULATORS=1 want every emulator and compiler: a missing one fails."""
    return os.environ.get("CI", "").lower() == "true" or os.environ.get("HERS_REQUIRE_EMULATORS") == "1"


def need(reason: str | None) -> None:
    """Skip with `reason` (if any), or fail where emulators are `required`."""
    import pytest

    if reason:
        pytest.fail(reason) if required() else pytest.skip(reason)


def host_or_skip(hosts: dict, platform: str) -> "Host":
    """The Host of `platform` from the platform_hosts fixture, or skip / fail with why there is none."""
    h = hosts[P.by_name(platform).name]
    need(h if isinstance(h, str) else None)
    return h


def headers() -> Path:
    from fmus.guard.guard import find_fmi2_headers
    return find_fmi2_headers()


def _wine_loader(bits: int) -> str | None:
    """wine64 for 64-bit programs, wine32's loader for 32-bit ones (Debian puts them in /usr/lib/wine)."""
    name = "wine64" if bits == 64 else "wine"
    own = Path("/usr/lib/wine") / name
    if own.is_file():
        return str(own)
    return shutil.which(name) if bits == 64 else None


def compiler(platform: P.Platform) -> tuple[list[str], str] | None:
    """(command prefix, name) that compiles the host for `platform`, or None."""
    extra = list(platform.extra) if platform.name == "x86-windows" else []  # SSE2: the host adds t0 + k h too
    if platform.name == "x86_64-linux" and shutil.which("gcc"):
        return ["gcc"], "gcc"
    if platform.name == "aarch64-linux":
        if shutil.which("aarch64-linux-gnu-gcc"):
            return ["aarch64-linux-gnu-gcc"], "aarch64-linux-gnu-gcc"
        if shutil.which("zig"):
            return ["zig", "cc", "-target", "aarch64-linux-gnu.2.17"], "zig cc"
    if platform.mingw and shutil.which(platform.mingw):  # -static: the .exe needs no mingw DLL under wine
        return [platform.mingw, "-static", *extra], platform.mingw
    return None


def runner(platform: P.Platform) -> tuple[list[str], str] | None:
    """(command prefix, name) that runs a program of `platform` here, or None."""
    if platform is P.HOST:
        return [], "native"
    if platform.name == "aarch64-linux":
        q = shutil.which("qemu-aarch64")
        if q and (AARCH64_SYSROOT / "lib" / "ld-linux-aarch64.so.1").is_file():
            return [q, "-L", str(AARCH64_SYSROOT)], "qemu-aarch64"
        return None
    if platform.os == "windows":
        loader = _wine_loader(64 if platform.name == "x86_64-windows" else 32)
        return ([loader], "wine64" if platform.name == "x86_64-windows" else "wine32") if loader else None
    return None


def missing(platform: P.Platform) -> str | None:
    """What this machine lacks to compile and run the host for `platform` (None: nothing)."""
    if compiler(platform) is None:
        return {"x86_64-linux": "gcc", "aarch64-linux": "aarch64-linux-gnu-gcc (Debian gcc-aarch64-linux-gnu) or zig"}\
            .get(platform.name, f"{platform.mingw} (Debian gcc-mingw-w64)")
    if runner(platform) is None:
        return {"aarch64-linux": "qemu-aarch64 and /usr/aarch64-linux-gnu (Debian qemu-user, libc6-arm64-cross)",
                "x86_64-windows": "wine64 (Debian wine64)", "x86-windows": "wine32 (Debian wine32:i386)"}\
            .get(platform.name, "an emulator")
    return None


def _wineserver() -> str:
    return shutil.which("wineserver") or "/usr/lib/wine/wineserver64"


#: Seconds the wineserver (and the services it started) outlives the last program: the runs of a test module
#: reuse it, and a test process that dies without `close` leaves nothing running for long.
WINE_PERSIST = 60


class Wine:
    """One WINEPREFIX for the test session: created once (the first start takes about 10 s), its wineserver kept
    running between the programs (WINE_PERSIST) until `close`, so each later program starts in about a second."""

    def __init__(self, prefix: Path):
        self.prefix = Path(prefix)
        self.env = dict(os.environ, WINEPREFIX=str(self.prefix), WINEDEBUG="-all",
                        WINEDLLOVERRIDES="mscoree,mshtml=")  # no Mono or Gecko installer at the first start
        self.env.pop("DISPLAY", None)
        self.started = False

    def start(self, loader: str) -> None:
        if self.started:
            return
        self.prefix.mkdir(parents=True, exist_ok=True)
        # the server first; no pipe of ours to it or to the services wineboot starts, which outlive
        # the command and would hold a captured stdout open
        subprocess.run([_wineserver(), f"-p{WINE_PERSIST}"], env=self.env, stdin=subprocess.DEVNULL,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=60)  # 2: one runs already
        self.started = True
        log = self.prefix / "wineboot.log"
        with open(log, "w") as f:
            rc = subprocess.run([loader, "wineboot", "--init"], env=self.env, stdin=subprocess.DEVNULL, stdout=f,
                                stderr=f, timeout=300).returncode
        if rc != 0:
            raise RuntimeError(f"wineboot --init failed ({rc}): {log.read_text()[-2000:]}")

    def close(self) -> None:
        if self.started:
            subprocess.run([_wineserver(), "-k"], env=self.env, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL, timeout=60)
            self.started = False


def windows_path(path: Path) -> str:
    """The path wine's Z: drive gives a Linux path (what winepath -w prints, without starting wine)."""
    return "Z:" + str(Path(path).resolve()).replace("/", "\\")


@dataclass
class Host:
    """The host compiled for one platform, and how to run it here."""

    platform: P.Platform
    exe: Path
    compiled_with: str
    run_with: str
    prefix: list = field(default_factory=list)
    wine: Wine | None = None

    @classmethod
    def build(cls, platform: P.Platform, out_dir: Path, wine: Wine | None = None) -> "Host":
        comp, runner_ = compiler(platform), runner(platform)
        if comp is None or runner_ is None:
            raise LookupError(missing(platform))
        cmd, cname = comp
        exe = Path(out_dir) / f"platform_host-{platform.name}{'.exe' if platform.os == 'windows' else ''}"
        libs = [] if platform.os == "windows" else ["-ldl"]
        proc = subprocess.run([*cmd, "-std=c99", "-O2", *WARNINGS, f"-I{headers()}", str(SOURCE), "-o", str(exe),
                               *libs], capture_output=True, text=True)
        if proc.returncode != 0:
            raise RuntimeError(f"{cname} failed to compile {SOURCE.name} for {platform.name}:\n{proc.stderr}")
        prefix, rname = runner_
        return cls(platform, exe, cname, rname, prefix, wine if platform.os == "windows" else None)

    @property
    def windows(self) -> bool:
        return self.platform.os == "windows"

    def path(self, p: Path) -> str:
        """A path as the host sees it."""
        return windows_path(p) if self.windows else str(Path(p).resolve())

    def run(self, plan: str, plan_file: Path, timeout: float = 300) -> list[list[str]]:
        """Run `plan` (written to `plan_file`); one list of printed rows per system."""
        plan_file = Path(plan_file)
        plan_file.write_text(plan)
        env = None
        if self.wine is not None:
            self.wine.start(self.prefix[0])
            env = self.wine.env
        proc = subprocess.run([*self.prefix, str(self.exe), self.path(plan_file)], capture_output=True, text=True,
                              timeout=timeout, env=env)
        if proc.returncode != 0:
            raise RuntimeError(f"platform_host ({self.platform.name}, {self.run_with}) exited {proc.returncode}:\n"
                               f"{proc.stderr[-3000:]}")
        systems, rows = [], []
        for line in proc.stdout.splitlines():
            if line == "# end":
                systems.append(rows)
                rows = []
            elif line:
                rows.append(line)
        return systems


# ------------------------------------------------------------------------------------------------ model descriptions
@dataclass
class Var:
    name: str
    vr: int
    type: str  # "real", "int" or "bool"
    causality: str
    start: str | None


_TYPES = {"Real": "real", "Float64": "real", "Integer": "int", "Int32": "int", "Enumeration": "int",
          "Boolean": "bool"}


@dataclass
class Unpacked:
    """An FMU unzipped, with what a plan needs from its model description (FMI 2.0 or 3.0)."""

    path: Path
    root: Path
    version: int
    ident: str
    token: str
    vars: list

    @classmethod
    def of(cls, fmu: Path, dest: Path) -> "Unpacked":
        from hers_io import model_description

        dest = Path(dest)
        with zipfile.ZipFile(fmu) as z:
            z.extractall(dest)
        md = model_description.read(dest)
        out = [Var(v.name, v.value_reference, _TYPES[v.type], v.causality, v.start) for v in md.variables
               if v.type in _TYPES]
        return cls(Path(fmu), dest, md.major, md.model_identifier, md.guid, out)

    def var(self, name: str) -> Var:
        return next(v for v in self.vars if v.name == name)

    @property
    def outputs(self) -> list:
        return [v for v in self.vars if v.causality == "output"]

    def library(self, platform: P.Platform) -> Path:
        return self.root / "binaries" / P.folder(platform, self.version) / f"{self.ident}{platform.suffix}"

    def resources(self, host: Host) -> str:
        """The FMU's resources/ as instantiate wants it on the host's platform: FMI 2.0 a file URI
        (file:///Z:/... under wine), FMI 3.0 a path that ends in a separator."""
        res = self.root / "resources"
        if self.version == 3:
            return host.path(res) + ("\\" if host.windows else "/")
        return "file:///" + host.path(res).replace("\\", "/").lstrip("/")

    def fmu_line(self, host: Host, name: str, resources: bool = False) -> str:
        line = f"{'fmu' if self.version == 2 else 'fmu3'} {name} {host.path(self.library(host.platform))} {self.token}"
        return f"{line} {self.resources(host)}" if resources else line


# ------------------------------------------------------------------------------------------------ plans
def system_plan(host: Host, ssp: Path, work: Path, values: dict, signals, h: float, n: int) -> tuple[str, list]:
    """The plan of an SSP's system (its FMUs unpacked under `work`): every connection, `values`, `signals`
    ("Comp.var", or None for every output of every FMU), run 0..n h.  Returns (plan, recorded signal names)."""
    from cosim.ssp import read_ssp

    system = read_ssp(ssp)
    models, lines = {}, []
    for name in system.order():
        models[name] = m = Unpacked.of(system.components[name], Path(work) / name)
        lines.append(m.fmu_line(host, name))
    for comp, vals in values.items():
        for var, x in vals.items():
            v = models[comp].var(var)
            lines.append(f"{v.type} {comp} {v.vr} {x!r}")
    for c in system.connections:
        lines.append(f"link {c.end} {models[c.end].var(c.end_connector).vr} {c.start} "
                     f"{models[c.start].var(c.start_connector).vr}")
    if signals is None:
        signals = [f"{comp}.{v.name}" for comp, m in models.items() for v in m.outputs]
    for s in signals:
        comp, var = s.split(".", 1)
        v = models[comp].var(var)
        lines.append(f"record {comp} {v.vr} {v.type}")
    lines.append(f"run 0.0 {h!r} {n}")
    return "\n".join(lines) + "\n", list(signals)


def read_csv_header(path: Path) -> list[str]:
    with open(path) as f:
        return [w.strip().strip('"') for w in f.readline().split(",")]


def crosscheck_plan(host: Host, model: Unpacked, name: str, in_csv: Path | None, start: float, step: float,
                    n: int, starts=None) -> tuple[str, list]:
    """The plan of one cross-check set: the FMU alone, `starts` ({variable: value}) set before initialization,
    every column of `in_csv` (if any) set at each t_k, every output recorded, then the inputs read back (the
    numbers the host parsed).  Returns (plan, recorded names)."""
    lines = [model.fmu_line(host, name)]
    for var, x in (starts or {}).items():
        v = model.var(var)
        lines.append(f"{v.type} {name} {v.vr} {x!r}")
    recorded = [v.name for v in model.outputs]
    if in_csv is not None:
        columns = read_csv_header(in_csv)[1:]
        lines.append(f"input {name} {host.path(in_csv)} {' '.join(str(model.var(c).vr) for c in columns)}")
        recorded += columns
    for r in recorded:
        v = model.var(r)
        lines.append(f"record {name} {v.vr} {v.type}")
    lines.append(f"run {start!r} {step!r} {n}")
    return "\n".join(lines) + "\n", recorded
