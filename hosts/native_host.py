"""The C host hosts/platform_host.c built for this machine, and its plan of an SSP's system.

    exe = compile_host(tmp)                                  # gcc, -Werror
    plan = host_plan(ssp_dir, {"Road": {"profile": 1}}, ["QuarterCar.z2"], 1e-3, 1000)

The builds and plans for every platform the FMUs ship (wine, qemu) are tests/support/platform_host.py's.
"""
from __future__ import annotations

import subprocess
import zipfile
from pathlib import Path

from hers_io import model_description

__all__ = ["HOST_SOURCE", "Model", "compile_host", "host_plan"]

HOST_SOURCE = Path(__file__).with_name("platform_host.c")


class Model:
    """The variables of a modelDescription.xml (FMI 2.0), parsed here."""

    def __init__(self, fmu: Path):
        md = model_description.read(fmu)
        self.path = Path(fmu)
        self.name, self.guid, self.ident = md.model_name, md.guid, md.model_identifier
        self.vars = [dict(name=v.name, vr=v.value_reference, type=v.type, causality=v.causality, start=v.start,
                          min=v.min, max=v.max) for v in md.variables if v.type in ("Real", "Integer", "Boolean")]
        self.by_name = {v["name"]: v for v in self.vars}
        self.of_type = {t: [v for v in self.vars if v["type"] == t] for t in ("Real", "Integer", "Boolean")}


def compile_host(dest_dir: Path) -> Path:
    """hosts/platform_host.c, a host with no Python in it, compiled for this machine into dest_dir."""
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
