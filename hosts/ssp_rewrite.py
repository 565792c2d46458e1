"""Copies of an SSP rewritten for one master: every output declared (simulate_ssp), libcosim's OSP algorithm
annotation, inline parameter sets (Ecos, libcosim), components behind proxyfmu (Ecos); and an SSP unpacked.

Each writes an .ssp archive if `dest` ends in .ssp, else an unpacked folder, and returns `dest`.
"""
from __future__ import annotations

import shutil
import zipfile
from pathlib import Path
from xml.etree import ElementTree as ET

from .ssp_reader import OSP_NS, SSC_NS, SSD_NS, component_file, open_ssp, output_signals, read_system

__all__ = ["SSV_NS", "unpack_ssp", "observable_ssp", "with_osp_algorithm", "with_parameter_set", "proxy_ssp"]

SSV_NS = "http://ssp-standard.org/SSP1/SystemStructureParameterValues"


def unpack_ssp(ssp, dest):
    """Unpack an .ssp archive into folder `dest` and return it (a folder is copied)."""
    dest = Path(dest)
    if Path(ssp).is_dir():
        shutil.copytree(ssp, dest, dirs_exist_ok=True)
    else:
        with zipfile.ZipFile(ssp) as z:
            z.extractall(dest)
    return dest


def _write_ssp_like(src, ssd_xml, dest):
    """Write `ssd_xml` with the FMUs of `src`: an .ssp if `dest` ends in .ssp, else a folder."""
    dest = Path(dest)
    if dest.suffix == ".ssp":
        ssd_bytes, fmu_bytes = open_ssp(src)
        root = ET.fromstring(ssd_bytes)
        with zipfile.ZipFile(dest, "w", zipfile.ZIP_DEFLATED) as z:
            z.writestr("SystemStructure.ssd", ssd_xml)
            for comp in root.iter(f"{{{SSD_NS}}}Component"):
                s = component_file(comp.get("source"))
                if s not in z.namelist():
                    z.writestr(s, fmu_bytes(s))
        return dest
    unpack_ssp(src, dest)
    (dest / "SystemStructure.ssd").write_bytes(ssd_xml)
    return dest


def _ssd_tree(ssp):
    ET.register_namespace("ssd", SSD_NS)  # Ecos needs these prefixes literally (pugixml by name)
    ET.register_namespace("ssc", SSC_NS)
    ET.register_namespace("osp", OSP_NS)
    ssd_bytes, _ = open_ssp(ssp)
    return ET.ElementTree(ET.fromstring(ssd_bytes))


def _to_bytes(tree):
    ET.indent(tree.getroot())
    return ET.tostring(tree.getroot(), encoding="UTF-8", xml_declaration=True)


def observable_ssp(ssp, dest, signals=None):
    """A copy of `ssp` that declares each output in `signals` (default: every Real output) as an
    unconnected SSD connector.

    simulate_ssp records connectors only, and our SSD declares only the connected ones. So
    ``QuarterCar.z2ddot`` is not in simulate_ssp's result unless it is declared. Components,
    sources and connections stay as they are.
    """
    system = read_system(ssp)
    signals = output_signals(system) if signals is None else signals
    tree = _ssd_tree(ssp)
    for comp in tree.getroot().iter(f"{{{SSD_NS}}}Component"):
        name = comp.get("name")
        conns = comp.find(f"{{{SSD_NS}}}Connectors")
        if conns is None:
            conns = ET.SubElement(comp, f"{{{SSD_NS}}}Connectors")
        have = {c.get("name") for c in conns}
        for sig in signals:
            c, v = sig.split(".", 1)
            if c == name and v not in have:
                el = ET.SubElement(conns, f"{{{SSD_NS}}}Connector", name=v, kind="output")
                ET.SubElement(el, f"{{{SSC_NS}}}Real")
    return _write_ssp_like(ssp, _to_bytes(tree), dest)


def with_osp_algorithm(ssp, dest, step, workers=0):
    """An unpacked copy of `ssp` whose DefaultExperiment carries libcosim's OSP annotation
    ``<osp:FixedStepAlgorithm baseStepSize=step numWorkerThreads=workers/>``.

    This is the only way to set libcosim's worker threads from an SSP. ``numWorkerThreads="0"``
    steps the FMUs on the calling thread. ``xmlns:osp`` goes on the root element: libcosim fails
    on an ``xmlns`` attribute on osp:Algorithm itself. Open the result with
    ``CosimExecution.from_ssp_file(path)`` *without* a step size, which would replace the annotated
    algorithm.
    """
    tree = _ssd_tree(ssp)
    root = tree.getroot()
    de = root.find(f"{{{SSD_NS}}}DefaultExperiment")
    if de is None:
        de = ET.SubElement(root, f"{{{SSD_NS}}}DefaultExperiment", startTime="0")
    for old in de.findall(f"{{{SSD_NS}}}Annotations"):
        de.remove(old)
    anns = ET.SubElement(de, f"{{{SSD_NS}}}Annotations")
    ann = ET.SubElement(anns, f"{{{SSC_NS}}}Annotation", type="com.opensimulationplatform")
    alg = ET.SubElement(ann, f"{{{OSP_NS}}}Algorithm")
    ET.SubElement(alg, f"{{{OSP_NS}}}FixedStepAlgorithm", baseStepSize=repr(float(step)),
                  numWorkerThreads=str(int(workers)))
    return _write_ssp_like(ssp, _to_bytes(tree), dest)


def with_parameter_set(ssp, dest, values, name="scenario"):
    """A copy of `ssp` with `values` (``{component: {variable: value}}``) as inline SSP 1.0
    ParameterBindings, one ``ssv:ParameterSet`` named `name` per component.

    Who reads them (measured): the ecos CLI with ``--parameterSet NAME`` and ecospy with
    ``init(parameter_set=NAME)``; libcosim applies the first binding of each component by itself;
    fmpy's simulate_ssp ignores them. Ecos needs the ``ssd:``/``ssv:`` prefixes literally.
    """
    ET.register_namespace("ssv", SSV_NS)
    system = read_system(ssp)
    tree = _ssd_tree(ssp)
    for comp in tree.getroot().iter(f"{{{SSD_NS}}}Component"):
        vs = values.get(comp.get("name"))
        if not vs:
            continue
        pbs = ET.SubElement(comp, f"{{{SSD_NS}}}ParameterBindings")
        pv = ET.SubElement(ET.SubElement(pbs, f"{{{SSD_NS}}}ParameterBinding"), f"{{{SSD_NS}}}ParameterValues")
        ps = ET.SubElement(pv, f"{{{SSV_NS}}}ParameterSet", version="1.0", name=name)
        params = ET.SubElement(ps, f"{{{SSV_NS}}}Parameters")
        for var, value in vs.items():
            kind = system[comp.get("name")]["variables"][var][0]
            kind = "Integer" if kind == "Enumeration" else kind
            text = {"Real": repr(float(value)), "Integer": str(int(value)),
                    "Boolean": "true" if value else "false", "String": str(value)}[kind]
            p = ET.SubElement(params, f"{{{SSV_NS}}}Parameter", name=var)
            ET.SubElement(p, f"{{{SSV_NS}}}{kind}", value=text)
    return _write_ssp_like(ssp, _to_bytes(tree), dest)


def proxy_ssp(ssp, dest, components):
    """An unpacked copy of `ssp` whose `components` are loaded by Ecos through ``proxyfmu`` (a
    separate process): ``source="proxyfmu://localhost?file=resources/X.fmu"``."""
    tree = _ssd_tree(ssp)
    for comp in tree.getroot().iter(f"{{{SSD_NS}}}Component"):
        if comp.get("name") in components and not comp.get("source").startswith("proxyfmu://"):
            comp.set("source", f"proxyfmu://localhost?file={comp.get('source')}")
    return _write_ssp_like(ssp, _to_bytes(tree), dest)
