"""Builds out/ssp/RotorWithController.ssp: SystemStructure.ssd (SSP 1.0) describing the closed
loop, plus resources/RotorAuxBearing.fmu and resources/AmbController.fmu.

The SSD is generated, not hand-written: components and connectors from the two FMUs'
modelDescription.xml, connections from system.LINKS, the rotor's parameter bindings from
system.rotor_start_values (amb.active = false, gravity, resting position). A copy of the SSD
is written next to the archive (out/ssp/SystemStructure.ssd) for reading and review.

The system's last child is OMSimulator's vendor annotation (type "org.openmodelica": a fixed-step
master at the system's communication step, system.COMMUNICATION_STEP): OMSimulator imports an
SSP only with it, and SSP 1.0 lets every other tool skip an annotation type it does not know.

Usage: python -m rotor_tools.closed_loop.ssp [--out out/ssp/RotorWithController.ssp]
       (also scripts/build_ssp.py)"""

from __future__ import annotations

import argparse
import zipfile
from pathlib import Path
from xml.etree import ElementTree as ET

from ..fmi import model_defaults
from ..paths import CONTROLLER_FMU, ROTOR_FMU, SSP, require
from .system import COMMUNICATION_STEP, LINKS, RECORDED, STOP_TIME, rotor_start_values

SSD = "http://ssp-standard.org/SSP1/SystemStructureDescription"
SSC = "http://ssp-standard.org/SSP1/SystemStructureCommon"
SSV = "http://ssp-standard.org/SSP1/SystemStructureParameterValues"
OMS = "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"
NAMESPACES = {"ssd": SSD, "ssc": SSC, "ssv": SSV, "oms": OMS}
# OMSimulator's annotation type and the master it selects (its tolerances only matter to its
# variable-step masters; the values are OMSimulator's usual ones).
OMS_ANNOTATION_TYPE = "org.openmodelica"
OMS_MASTER = {"description": "oms-ma", "absoluteTolerance": "1e-4", "relativeTolerance": "1e-4"}
# Component names in the SSD (the connections name them) and their FMUs.
COMPONENTS = {"RotorAuxBearing": ROTOR_FMU, "AmbController": CONTROLLER_FMU}
SYSTEM = "RotorWithController"
SSD_NAME = "SystemStructure.ssd"


def q(ns: str, tag: str) -> str:
    return f"{{{NAMESPACES[ns]}}}{tag}"


def connectors_used() -> dict[str, set[str]]:
    """Per component, the variables the SSD declares as connectors (linked or recorded)."""
    used: dict[str, set[str]] = {name: set() for name in COMPONENTS}
    for a, pa, b, pb in LINKS:
        used[a].add(pa)
        used[b].add(pb)
    used["RotorAuxBearing"].update(RECORDED)
    return used


def _type_element(parent, variable):
    kind = {"Real": "Real", "Integer": "Integer", "Boolean": "Boolean", "Enumeration": "Integer"}[
        variable.type
    ]
    attrs = {"unit": variable.unit} if kind == "Real" and variable.unit else {}
    ET.SubElement(parent, q("ssc", kind), attrs)


def _parameter_bindings(component, by_name, values):
    bindings = ET.SubElement(component, q("ssd", "ParameterBindings"))
    binding = ET.SubElement(bindings, q("ssd", "ParameterBinding"))
    parameter_values = ET.SubElement(binding, q("ssd", "ParameterValues"))
    pset = ET.SubElement(parameter_values, q("ssv", "ParameterSet"),
                         {"version": "1.0", "name": "closedLoop"})
    params = ET.SubElement(pset, q("ssv", "Parameters"))
    for pname, value in values.items():
        p = ET.SubElement(params, q("ssv", "Parameter"), {"name": pname})
        if by_name[pname].type == "Boolean":
            ET.SubElement(p, q("ssv", "Boolean"), {"value": "true" if value else "false"})
        else:
            ET.SubElement(p, q("ssv", "Real"), {"value": repr(float(value))})


def _oms_annotation(system, step: float) -> None:
    """OMSimulator's simulation settings, as the system's last child."""
    annotations = ET.SubElement(system, q("ssd", "Annotations"))
    annotation = ET.SubElement(annotations, q("ssc", "Annotation"), {"type": OMS_ANNOTATION_TYPE})
    oms = ET.SubElement(annotation, q("oms", "Annotations"))
    info = ET.SubElement(oms, q("oms", "SimulationInformation"))
    ET.SubElement(info, q("oms", "FixedStepMaster"), {
        "description": OMS_MASTER["description"], "stepSize": repr(float(step)),
        "absoluteTolerance": OMS_MASTER["absoluteTolerance"],
        "relativeTolerance": OMS_MASTER["relativeTolerance"]})


def ssd_xml(step: float = COMMUNICATION_STEP) -> str:
    """The SystemStructure.ssd text, from the FMUs in out/."""
    from fmpy import read_model_description

    for ns, uri in NAMESPACES.items():
        ET.register_namespace(ns, uri)
    root = ET.Element(q("ssd", "SystemStructureDescription"), {
        "version": "1.0", "name": SYSTEM, "generationTool": "rotor_tools.closed_loop.ssp"})
    system = ET.SubElement(root, q("ssd", "System"), {
        "name": SYSTEM,
        "description": "RotorAuxBearing levitated by AmbController (internal AMB off, gravity on): "
                       "lift-off, centring, speed ramp, power loss at tFail, touchdown"})
    elements = ET.SubElement(system, q("ssd", "Elements"))
    used = connectors_used()
    rotor_values = rotor_start_values(model_defaults(ROTOR_FMU))
    for name, fmu in COMPONENTS.items():
        md = read_model_description(str(fmu), validate=False)
        by_name = {v.name: v for v in md.modelVariables}
        component = ET.SubElement(elements, q("ssd", "Component"), {
            "name": name, "type": "application/x-fmu-sharedlibrary",
            "source": f"resources/{fmu.name}"})
        connectors = ET.SubElement(component, q("ssd", "Connectors"))
        for var_name in sorted(used[name]):
            v = by_name[var_name]
            connector = ET.SubElement(connectors, q("ssd", "Connector"),
                                      {"name": v.name, "kind": v.causality})
            _type_element(connector, v)
        if name == "RotorAuxBearing":
            _parameter_bindings(component, by_name, rotor_values)
    connections = ET.SubElement(system, q("ssd", "Connections"))
    for a, pa, b, pb in LINKS:
        ET.SubElement(connections, q("ssd", "Connection"), {
            "startElement": a, "startConnector": pa, "endElement": b, "endConnector": pb})
    _oms_annotation(system, step)
    ET.SubElement(root, q("ssd", "DefaultExperiment"),
                  {"startTime": "0.0", "stopTime": repr(float(STOP_TIME))})
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def build(out: Path = SSP, write_copy: bool = True) -> Path:
    """Writes the archive out (and, with write_copy, the SSD next to it) and returns out."""
    require(*COMPONENTS.values())
    xml = ssd_xml()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    if write_copy:
        (out.parent / SSD_NAME).write_text(xml)
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr(SSD_NAME, xml)
        for fmu in COMPONENTS.values():
            z.write(fmu, f"resources/{fmu.name}")
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=SSP)
    args = ap.parse_args(argv)
    out = build(args.out)
    print(f"[build-ssp] wrote {out} ({SSD_NAME}, resources/{ROTOR_FMU.name}, "
          f"resources/{CONTROLLER_FMU.name}) and {out.parent / SSD_NAME}")


if __name__ == "__main__":
    main()
