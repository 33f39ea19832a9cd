"""Variable names that every importer accepts: no part of a name (the pieces between the dots)
of either FMU is a Modelica keyword or the name of a Modelica/FMI variable attribute.

Some importers map an FMU's variable names onto Modelica component references (e.g.
`Omega.start` would read as the start attribute of a variable Omega, `Omega.end` as a use of
the keyword `end`) and refuse or mangle such names. The derivative variables `der(x)` follow
the FMI standard's own convention and are checked by their argument."""

import re
import zipfile
from xml.etree import ElementTree as ET

import pytest

from rotor_tools.paths import CONTROLLER_FMU, ROTOR_FMU

# Modelica 3.x keywords (specification, section 2.3.3).
KEYWORDS = {
    "algorithm", "and", "annotation", "block", "break", "class", "connect", "connector",
    "constant", "constrainedby", "der", "discrete", "each", "else", "elseif", "elsewhen",
    "encapsulated", "end", "enumeration", "equation", "expandable", "extends", "external",
    "false", "final", "flow", "for", "function", "if", "import", "impure", "in", "initial",
    "inner", "input", "loop", "model", "not", "operator", "or", "outer", "output", "package",
    "parameter", "partial", "protected", "public", "pure", "record", "redeclare", "replaceable",
    "return", "stream", "then", "true", "type", "when", "while", "within",
}
# Attributes of Modelica's predefined types and of FMI 2.0's <Real>/<Integer>/... elements,
# and the built-in variable time.
ATTRIBUTES = {
    "quantity", "unit", "displayUnit", "min", "max", "start", "fixed", "nominal", "unbounded",
    "stateSelect", "relativeQuantity", "declaredType", "derivative", "time",
}
RESERVED = KEYWORDS | ATTRIBUTES

DERIVATIVE = re.compile(r"^der\((?P<arg>[^()]+)\)$")


def name_parts(name: str) -> list[str]:
    """The dot-separated parts of a variable name; der(x) contributes the parts of x."""
    m = DERIVATIVE.match(name)
    return (m.group("arg") if m else name).split(".")


def variable_names(fmu) -> list[str]:
    with zipfile.ZipFile(fmu) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    return [v.get("name") for v in root.iter("ScalarVariable")]


def test_name_parts_of_a_synthetic_table():
    assert name_parts("der(rotor.x)") == ["rotor", "x"]
    assert name_parts("drive.OmegaStart") == ["drive", "OmegaStart"]
    bad = [n for n in ("Omega.start", "Omega.end", "a.each.b", "x.min", "der(y.nominal)",
                       "rotor.x", "drive.OmegaEnd")
           if RESERVED & set(name_parts(n))]
    assert bad == ["Omega.start", "Omega.end", "a.each.b", "x.min", "der(y.nominal)"]


@pytest.mark.parametrize("fmu", [ROTOR_FMU, CONTROLLER_FMU], ids=lambda p: p.stem)
def test_no_name_part_is_a_modelica_keyword_or_attribute(fmu):
    if not fmu.is_file():
        pytest.fail(f"{fmu} is missing: run scripts/build-fmu.sh")
    names = variable_names(fmu)
    assert names
    offending = {n: sorted(RESERVED & set(name_parts(n))) for n in names
                 if RESERVED & set(name_parts(n))}
    assert not offending, offending
    # A name part is an identifier (no empty parts, no nested parentheses beside der(...)).
    for n in names:
        for part in name_parts(n):
            assert re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", part), n


def test_the_drive_ramp_parameters_have_their_new_names():
    names = set(variable_names(CONTROLLER_FMU))
    assert {"drive.OmegaStart", "drive.OmegaEnd", "ramp.tStart", "ramp.tEnd"} <= names
    assert not {"Omega.start", "Omega.end"} & names
