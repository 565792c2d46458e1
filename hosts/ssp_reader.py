"""A plain reader of an SSP for the hosts here: its components, and the type and causality of each variable
of their FMUs (FMI 2.0 or 3.0), read without unpacking anything to disk.

    system = read_system("HersSystem.ssp")   # {name: {"source": ..., "variables": {var: (type, causality)}}}
    output_signals(system)                   # ["Road.q", ...], every Real output
"""
from __future__ import annotations

import io
import zipfile
from pathlib import Path
from xml.etree import ElementTree as ET

from hers_io import model_description
from hers_io.ssp import SSC_NS, SSD_NS

__all__ = ["SSD_NS", "SSC_NS", "OSP_NS", "open_ssp", "component_file", "read_system", "output_signals"]

OSP_NS = "http://opensimulationplatform.com/SSP/OSPAnnotations"


def open_ssp(ssp):
    """(SSD bytes, function(source) -> FMU bytes) for an .ssp archive, an unpacked folder or an .ssd."""
    ssp = Path(ssp)
    if ssp.is_dir():
        base = ssp
        ssd = (ssp / "SystemStructure.ssd").read_bytes()
    elif ssp.suffix == ".ssd":
        base = ssp.parent
        ssd = ssp.read_bytes()
    else:
        with zipfile.ZipFile(ssp) as z:
            ssd = z.read("SystemStructure.ssd")
            blobs = {n: z.read(n) for n in z.namelist() if n.endswith(".fmu")}
        return ssd, lambda src: blobs[src]
    return ssd, lambda src: (base / src).read_bytes()


def component_file(source):
    """The FMU file of a component's ``source``: X for ``proxyfmu://localhost?file=X``, else the source itself."""
    return source.split("file=", 1)[1] if source.startswith("proxyfmu://") else source


#: FMI 3.0 variable elements -> the FMI 2.0 type names the helpers here use.
_FMI3_KINDS = {"Float64": "Real", "Float32": "Real", "Int32": "Integer", "Boolean": "Boolean", "String": "String"}


def read_system(ssp):
    """Components of an SSP: ``{name: {"source": str, "variables": {var: (type, causality)}}}``.

    Reads SystemStructure.ssd and each FMU's modelDescription.xml without unpacking anything to disk.
    A ``proxyfmu://localhost?file=X`` source is resolved to X.
    """
    ssd_bytes, fmu_bytes = open_ssp(ssp)
    root = ET.fromstring(ssd_bytes)
    out = {}
    for comp in root.iter(f"{{{SSD_NS}}}Component"):
        src = comp.get("source")
        with zipfile.ZipFile(io.BytesIO(fmu_bytes(component_file(src)))) as z:
            md = model_description.read(z.read("modelDescription.xml"))
        # FMI 2.0: Real | Integer | Boolean | String | Enumeration; FMI 3.0 as those names
        variables = {v.name: (_FMI3_KINDS.get(v.type, v.type), v.causality) for v in md.variables}
        out[comp.get("name")] = {"source": src, "variables": variables}
    return out


def output_signals(ssp, components=None):
    """Every Real output as ``"Component.variable"``, in SSD and modelDescription order."""
    system = ssp if isinstance(ssp, dict) else read_system(ssp)
    return [f"{c}.{v}" for c, info in system.items() if components is None or c in components
            for v, (kind, causality) in info["variables"].items() if kind == "Real" and causality == "output"]

