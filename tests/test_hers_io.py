"""hers_io.model_description: the one reader of modelDescription.xml, on FMI 2.0 and 3.0 text."""
import pytest

from hers_io import model_description as MD

FMI2 = b"""<?xml version="1.0"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}" generationTool="t">
  <CoSimulation modelIdentifier="m" canGetAndSetFMUstate="true"/>
  <ModelVariables>
    <ScalarVariable name="p" valueReference="3" causality="parameter" variability="fixed">
      <Real start="1.5" min="0" unit="m"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="4" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="c" valueReference="5" variability="constant"><Integer start="2"/></ScalarVariable>
    <ScalarVariable name="u" valueReference="6" causality="input" variability="discrete">
      <Enumeration declaredType="E" start="1"/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"""

FMI3 = b"""<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{t}">
  <CoSimulation modelIdentifier="m3" hasEventMode="1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent"/>
    <Int32 name="k" valueReference="1" causality="parameter" variability="tunable" start="7"/>
    <String name="s" valueReference="2" causality="parameter" variability="fixed"><Start value="abc"/></String>
  </ModelVariables>
</fmiModelDescription>"""


def test_fmi2_variables_with_the_standards_defaults():
    md = MD.read(FMI2)
    assert (md.major, md.model_name, md.guid, md.generation_tool, md.model_identifier) == (2, "M", "{g}", "t", "m")
    assert md.flag("canGetAndSetFMUstate") and not md.flag("canSerializeFMUstate")
    rows = [(v.name, v.value_reference, v.type, v.causality, v.variability, v.initial, v.start) for v in md.variables]
    assert rows == [("p", 3, "Real", "parameter", "fixed", "exact", "1.5"),
                    ("y", 4, "Real", "output", "continuous", "calculated", None),
                    ("c", 5, "Integer", "local", "constant", "exact", "2"),
                    ("u", 6, "Enumeration", "input", "discrete", None, "1")]
    assert md.by_name["p"].min == "0" and md.by_name["p"].unit == "m"


def test_fmi3_variables_token_and_string_start():
    md = MD.read(FMI3)
    assert (md.major, md.guid, md.model_identifier) == (3, "{t}", "m3")
    assert [(v.name, v.type, v.variability, v.initial, v.start) for v in md.variables] == [
        ("time", "Float64", "continuous", None, None), ("k", "Int32", "tunable", "exact", "7"),
        ("s", "String", "fixed", "exact", "abc")]


def test_sources_fmu_folder_and_file(tmp_path):
    import zipfile

    (tmp_path / "d").mkdir()
    (tmp_path / "d" / "modelDescription.xml").write_bytes(FMI2)
    with zipfile.ZipFile(tmp_path / "x.fmu", "w") as z:
        z.writestr("modelDescription.xml", FMI2)
    for source in (tmp_path / "x.fmu", str(tmp_path / "x.fmu"), tmp_path / "d", tmp_path / "d" / "modelDescription.xml",
                   FMI2.decode()):
        assert MD.read(source).model_identifier == "m"


def test_a_scalar_variable_without_a_type_is_refused():
    bad = b'<fmiModelDescription fmiVersion="2.0"><ModelVariables><ScalarVariable name="v" valueReference="0"/>' \
          b'</ModelVariables></fmiModelDescription>'
    with pytest.raises(ValueError, match="'v' has no type element"):
        MD.read(bad)


def test_absent_variability_follows_each_version():
    """FMI 2.0 (section 2.2.7): continuous whatever the type; FMI 3.0: continuous for floats, else discrete."""
    fmi2 = b'<fmiModelDescription fmiVersion="2.0"><ModelVariables><ScalarVariable name="i" valueReference="0" ' \
           b'causality="output"><Integer/></ScalarVariable></ModelVariables></fmiModelDescription>'
    fmi3 = b'<fmiModelDescription fmiVersion="3.0"><ModelVariables><Int32 name="i" valueReference="0" ' \
           b'causality="output"/><Float32 name="x" valueReference="1" causality="output"/></ModelVariables>' \
           b'</fmiModelDescription>'
    assert [(v.variability, v.initial) for v in MD.read(fmi2).variables] == [("continuous", "calculated")]
    assert [v.variability for v in MD.read(fmi3).variables] == ["discrete", "continuous"]
