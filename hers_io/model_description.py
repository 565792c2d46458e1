"""modelDescription.xml of an FMI 2.0 or 3.0 FMU, parsed in one place.

`read` gives what the callers of this project need: the variables with their value
references, causality, variability, initial, type, start and range, the model identifier
and capability flags of <CoSimulation>, and the GUID (FMI 3.0: the instantiation token).
`xml_root` gives the parsed tree itself, for a caller that rewrites it.
"""
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from xml.etree import ElementTree as ET

__all__ = ["ModelDescription", "Variable", "read", "xml_root", "default_initial", "FMI2_TYPES", "FMI3_TYPES"]

#: FMI 2.0: the type elements of a <ScalarVariable>.
FMI2_TYPES = ("Real", "Integer", "Boolean", "String", "Enumeration")
#: FMI 3.0: the variable elements of <ModelVariables>.
FMI3_TYPES = ("Float32", "Float64", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64",
              "Boolean", "String", "Binary", "Enumeration", "Clock")
_FLOATS = ("Real", "Float32", "Float64")


def default_initial(causality, variability):
    """FMI 2.0 section 2.2.7 (FMI 3.0 table 22 gives the same): ``initial`` when the attribute is absent.

    None where the standard allows no ``initial`` (inputs, the independent variable).
    """
    if causality == "parameter" or (causality in ("output", "local") and variability == "constant"):
        return "exact"
    if causality in ("calculatedParameter", "output", "local"):
        return "calculated"
    return None


@dataclass(frozen=True)
class Variable:
    """One model variable.

    Attributes
    ----------
    name : str
    value_reference : int
    type : str
        The type element's tag: Real, Integer, Boolean, String, Enumeration (FMI 2.0), or the
        variable's own tag (FMI 3.0: Float64, Int32, ...).
    causality, variability : str
        The attributes, or the standard's defaults ("local"; "continuous", in FMI 3.0 for floats only,
        else "discrete").
    initial : str or None
        The attribute, or `default_initial`.
    start, min, max, unit, description : str or None
        The attributes' text (FMI 3.0 String and Binary: the first <Start value=...>).
    element, typed : xml.etree.ElementTree.Element
        The variable's element and the one that carries its type attributes.
    """

    name: str
    value_reference: int
    type: str
    causality: str
    variability: str
    initial: str | None
    start: str | None
    min: str | None
    max: str | None
    unit: str | None
    description: str | None
    element: ET.Element = field(repr=False, compare=False)
    typed: ET.Element = field(repr=False, compare=False)


@dataclass
class ModelDescription:
    """The parts of a modelDescription.xml this project reads; ``root`` is the whole tree."""

    fmi_version: str
    model_name: str
    guid: str | None
    generation_tool: str | None
    model_identifier: str | None
    co_simulation: ET.Element | None = field(repr=False)
    variables: list = field(repr=False)
    root: ET.Element = field(repr=False)

    @property
    def major(self):
        """2 or 3."""
        return int(self.fmi_version.split(".", 1)[0])

    @property
    def by_name(self):
        """Variable name -> `Variable`."""
        return {v.name: v for v in self.variables}

    def flag(self, name):
        """A boolean capability attribute of <CoSimulation> (False when absent)."""
        value = self.co_simulation.get(name) if self.co_simulation is not None else None
        return (value or "false").strip().lower() in ("true", "1")


def xml_root(source):
    """The parsed modelDescription.xml of `source`: an FMU file, an extracted FMU folder, an .xml file, or
    the XML itself (bytes or str)."""
    if isinstance(source, (bytes, str)) and (isinstance(source, bytes) or source.lstrip().startswith("<")):
        return ET.fromstring(source)
    path = Path(source)
    if path.is_dir():
        path = path / "modelDescription.xml"
    if path.suffix == ".xml":
        return ET.parse(path).getroot()
    with zipfile.ZipFile(path) as z:
        return ET.fromstring(z.read("modelDescription.xml"))


def _variable(el, fmi3):
    if fmi3:
        if el.tag not in FMI3_TYPES:
            return None
        typed = el
    else:
        if el.tag != "ScalarVariable":
            return None
        typed = next((c for c in el if c.tag in FMI2_TYPES), None)
        if typed is None:
            raise ValueError(f"variable {el.get('name')!r} has no type element")
    causality = el.get("causality", "local")
    # absent: FMI 2.0 section 2.2.7 says continuous whatever the type; FMI 3.0 continuous for floats only
    variability = el.get("variability", "continuous" if not fmi3 or typed.tag in _FLOATS else "discrete")
    start = typed.get("start")
    if start is None and fmi3 and typed.tag in ("String", "Binary"):  # FMI 3.0 writes <Start value="..."/>
        child = typed.find("Start")
        start = child.get("value") if child is not None else None
    return Variable(el.get("name"), int(el.get("valueReference")), typed.tag, causality, variability,
                    el.get("initial") or default_initial(causality, variability), start, typed.get("min"),
                    typed.get("max"), typed.get("unit"), el.get("description"), el, typed)


def read(source):
    """The `ModelDescription` of `source` (as for `xml_root`), FMI 2.0 or 3.0."""
    root = source if isinstance(source, ET.Element) else xml_root(source)
    version = root.get("fmiVersion", "")
    fmi3 = version.startswith("3.")
    cs = root.find("CoSimulation")
    mv = root.find("ModelVariables")
    variables = [v for v in (_variable(el, fmi3) for el in (mv if mv is not None else ())) if v is not None]
    return ModelDescription(version, root.get("modelName"), root.get("instantiationToken" if fmi3 else "guid"),
                            root.get("generationTool"), cs.get("modelIdentifier") if cs is not None else None, cs,
                            variables, root)
