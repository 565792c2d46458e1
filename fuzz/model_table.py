"""The C harness's view of an FMU: a flat text table written from its modelDescription.xml.

The sanitizer harness and the fuzz target (``fuzz/fmi2_engine.c``) know nothing of a particular FMU: they
read ``target.tbl`` from the target directory at start-up.  One line per fact, fields separated by single
spaces; strings that may contain spaces are hex-encoded (``-`` for "absent"):

    fmiVersion 2.0
    modelIdentifier GuardTestSlave
    guid <hex of the GUID>
    flag canGetAndSetFMUstate 1            (also canSerializeFMUstate, providesDirectionalDerivative,
                                            canInterpolateInputs, maxOutputDerivativeOrder; FMI 2.0's
                                            names, also for FMI 3.0's canGetAndSetFMUState etc.;
                                            FMI 3.0 only: hasEventMode, modelExchange and
                                            scheduledExecution, 1 if that interface is declared)
    category <hex of a log category name>
    var <type> <vr> <causality> <variability> <initial> <start> <min> <max> <hex of the name>
    option <key> <value>                   (added by fuzz/build.py: libpython, stateformat, stub, literallog)

``type`` is the FMI 2.0 element name (Real, Integer, Boolean, String; Enumeration is written as Integer)
or, for an FMI 3.0 model description, the FMI 3.0 one (Float64, Int32, Boolean, String, Binary, ...), so
that an FMI 3.0 harness reads the same format.  ``start`` of a String is hex-encoded; numbers are written
with ``repr`` (17 significant digits).  ``initial`` is the FMI default when the attribute is absent.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from hers_io import model_description

__all__ = ["table_text", "write_table"]

# the table's flag names (FMI 2.0's) and the attribute FMI 3.0 spells them with
_FLAGS = {"canGetAndSetFMUstate": "canGetAndSetFMUState", "canSerializeFMUstate": "canSerializeFMUState",
          "providesDirectionalDerivative": "providesDirectionalDerivatives",
          "canInterpolateInputs": "canInterpolateInputs", "maxOutputDerivativeOrder": "maxOutputDerivativeOrder"}


def _hex(text: str | None) -> str:
    return "-" if text is None else (text.encode("utf-8").hex() or "00")


def _flag(el: ET.Element, attribute: str, name: str) -> str:
    value = el.get(attribute)
    if name == "maxOutputDerivativeOrder":
        return str(int(value or 0))
    return "1" if (value or "false").strip().lower() in ("true", "1") else "0"


def _number(text: str | None, is_string: bool) -> str:
    if text is None:
        return "-"
    if is_string:
        return _hex(text)
    text = text.strip()
    if text.lower() in ("true", "false"):
        return "1" if text.lower() == "true" else "0"
    return repr(float(text)) if any(c in text for c in ".eEnN") else str(int(text))


def table_text(model_description_xml: bytes | str, options: dict[str, str] | None = None) -> str:
    """The text of target.tbl for one modelDescription.xml (FMI 2.0 or 3.0, co-simulation)."""
    md = model_description.read(model_description_xml)
    version, root, cs = md.fmi_version, md.root, md.co_simulation
    if not version.startswith(("2.", "3.")):
        raise ValueError(f"fmiVersion must be 2.x or 3.x but was {version!r}")
    if cs is None:
        raise ValueError("modelDescription.xml has no <CoSimulation> element")
    lines = [f"fmiVersion {version}", f"modelIdentifier {md.model_identifier}", f"guid {_hex(md.guid)}"]
    lines += [f"flag {name} {_flag(cs, name if version.startswith('2.') else name3, name)}"
              for name, name3 in _FLAGS.items()]
    if not version.startswith("2."):  # FMI 3.0: event mode, and the other interfaces an instance may have
        lines += [f"flag hasEventMode {_flag(cs, 'hasEventMode', 'hasEventMode')}",
                  f"flag modelExchange {int(root.find('ModelExchange') is not None)}",
                  f"flag scheduledExecution {int(root.find('ScheduledExecution') is not None)}"]
    lines += [f"category {_hex(c.get('name'))}" for c in root.iter("Category") if c.get("name")]
    for v in md.variables:
        vtype = "Integer" if v.type == "Enumeration" and version.startswith("2.") else v.type
        is_string = vtype in ("String", "Binary")
        lines.append(" ".join([
            "var", vtype, str(v.value_reference), v.causality, v.variability, v.initial or "-",
            _number(v.start, is_string), _number(v.min, False), _number(v.max, False), _hex(v.name or "")]))
    for key, value in (options or {}).items():
        lines.append(f"option {key} {value}")
    return "\n".join(lines) + "\n"


def write_table(target_dir: Path, options: dict[str, str] | None = None) -> Path:
    """Write target_dir/target.tbl from target_dir/modelDescription.xml."""
    target_dir = Path(target_dir)
    out = target_dir / "target.tbl"
    out.write_text(table_text((target_dir / "modelDescription.xml").read_bytes(), options), encoding="ascii")
    return out
