"""Builds out/ssp/RotorWithController.ssp: SystemStructure.ssd (SSP 1.0) describing the closed
loop, plus resources/RotorAuxBearing.fmu and resources/AmbController.fmu.

The SSD is generated, not hand-written: components and connectors from the two FMUs'
modelDescription.xml, connections from system.LINKS, the rotor's parameter bindings from
system.rotor_start_values (amb.active = false, gravity, resting position). A copy of the SSD
is written next to the archive (out/ssp/SystemStructure.ssd) for reading and review.

The system's last child is OMSimulator's vendor annotation (type "org.openmodelica": a fixed-step
master at the system's communication step, system.COMMUNICATION_STEP): OMSimulator imports an
SSP only with it, and SSP 1.0 lets every other tool skip an annotation type it does not know.

With --system two-planes: out/ssp/RotorTwoBearingsWithControllers.ssp, RotorTwoBearings and
the components ControllerA and ControllerB (both resources/AmbController.fmu, each with its
plane gains bound), wired as system.TWO_PLANES.links(); its readable copy is
out/ssp/RotorTwoBearingsWithControllers.ssd. With --system current:
out/ssp/RotorWithCurrentController.ssp, the current-driven loop (system.PLANAR_CURRENT; the
enumerations amb.actuator and controller.command bound as ssv:Integer codes); its readable copy
is out/ssp/RotorWithCurrentController.ssd. run_ssp simulates an archive with fmpy's SSP master.

Usage: python -m rotor_tools.closed_loop.ssp [--system planar|current|two-planes]
       [--out out/ssp/RotorWithController.ssp]   (also scripts/build_ssp.py)"""

from __future__ import annotations

import argparse
import zipfile
from pathlib import Path
from xml.etree import ElementTree as ET

import numpy as np

from ..fmi import model_defaults
from ..paths import require
from .system import COMMUNICATION_STEP, PLANAR, STOP_TIME, SYSTEMS, Loop

SSD = "http://ssp-standard.org/SSP1/SystemStructureDescription"
SSC = "http://ssp-standard.org/SSP1/SystemStructureCommon"
SSV = "http://ssp-standard.org/SSP1/SystemStructureParameterValues"
OMS = "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"
NAMESPACES = {"ssd": SSD, "ssc": SSC, "ssv": SSV, "oms": OMS}
# OMSimulator's annotation type and the master it selects (its tolerances only matter to its
# variable-step masters; the values are OMSimulator's usual ones).
OMS_ANNOTATION_TYPE = "org.openmodelica"
OMS_MASTER = {"description": "oms-ma", "absoluteTolerance": "1e-4", "relativeTolerance": "1e-4"}
# Component names in the planar SSD (the connections name them) and their FMUs.
COMPONENTS = PLANAR.components
SYSTEM = PLANAR.name
SSD_NAME = "SystemStructure.ssd"


def q(ns: str, tag: str) -> str:
    return f"{{{NAMESPACES[ns]}}}{tag}"


def connectors_used(loop: Loop = PLANAR) -> dict[str, set[str]]:
    """Per component, the variables the SSD declares as connectors (linked or recorded)."""
    used: dict[str, set[str]] = {name: set() for name in loop.components}
    for a, pa, b, pb in loop.links():
        used[a].add(pa)
        used[b].add(pb)
    used[loop.plant].update(loop.recorded)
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
        elif by_name[pname].type in ("Integer", "Enumeration"):
            # an enumeration by its code (amb.actuator, controller.command)
            ET.SubElement(p, q("ssv", "Integer"), {"value": str(int(value))})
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


def ssd_xml(step: float = COMMUNICATION_STEP, loop: Loop = PLANAR) -> str:
    """The SystemStructure.ssd text of `loop`, from the FMUs in out/."""
    from fmpy import read_model_description

    for ns, uri in NAMESPACES.items():
        ET.register_namespace(ns, uri)
    root = ET.Element(q("ssd", "SystemStructureDescription"), {
        "version": "1.0", "name": loop.name, "generationTool": "rotor_tools.closed_loop.ssp"})
    system = ET.SubElement(root, q("ssd", "System"), {
        "name": loop.name, "description": loop.description})
    elements = ET.SubElement(system, q("ssd", "Elements"))
    used = connectors_used(loop)
    controller_defaults = model_defaults(loop.controller_fmu)
    values = {loop.plant: loop.plant_starts(model_defaults(loop.plant_fmu))}
    for name in loop.controllers:
        values[name] = loop.controller_starts(controller_defaults)
    for name, fmu in loop.components.items():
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
        if values[name]:
            _parameter_bindings(component, by_name, values[name])
    connections = ET.SubElement(system, q("ssd", "Connections"))
    for a, pa, b, pb in loop.links():
        ET.SubElement(connections, q("ssd", "Connection"), {
            "startElement": a, "startConnector": pa, "endElement": b, "endConnector": pb})
    _oms_annotation(system, step)
    ET.SubElement(root, q("ssd", "DefaultExperiment"),
                  {"startTime": "0.0", "stopTime": repr(float(STOP_TIME))})
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def build(out: Path | None = None, write_copy: bool = True, loop: Loop = PLANAR) -> Path:
    """Writes the archive out (default: the loop's) and, with write_copy, the SSD next to it
    (loop.ssd_copy); returns out. Components sharing an FMU share its one resources/ file."""
    require(*loop.components.values())
    xml = ssd_xml(loop=loop)
    out = Path(loop.ssp if out is None else out)
    out.parent.mkdir(parents=True, exist_ok=True)
    if write_copy:
        (out.parent / loop.ssd_copy).write_text(xml)
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr(SSD_NAME, xml)
        for fmu in dict.fromkeys(loop.components.values()):
            z.write(fmu, f"resources/{fmu.name}")
    return out


def ssp_parameter_set(archive: Path):
    """The SSD's own parameter bindings as one fmpy ParameterSet for fmpy.ssp's master (which
    reads the bindings but does not apply them): names prefixed by their component, values
    typed (fmpy sets a Boolean as `value != 0.0`, so the text "false" would be true)."""
    from fmpy.ssp.ssd import Parameter, ParameterSet, read_ssd

    ssd = read_ssd(str(archive))
    out = ParameterSet(name="bindings")
    for component in ssd.system.elements:
        for binding in component.parameterBindings:
            for pset in binding.parameterValues:
                for p in pset.parameters:
                    value = (p.value == "true" if p.type == "Boolean"
                             else int(p.value) if p.type == "Integer" else float(p.value))
                    out.parameters.append(Parameter(name=f"{component.name}.{p.name}",
                                                    type=p.type, value=value))
    return out


def run_ssp(archive: Path, h: float, t_stop: float) -> np.ndarray:
    """Simulates the archive with fmpy's SSP master (fmpy.ssp.simulation.simulate_ssp: a
    parallel fixed-step master whose couplings start at 0; rotor_tools' run_loop(...,
    scheme="jacobi", zero_start=True) is the same scheme), with the SSD's parameter bindings.
    fmpy records each step's outputs at the step's start time; here they are at its end, the
    time they belong to (t_1 ... t_n), with the plant's connectors under their own names."""
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import read_ssd

    n = int(round(t_stop / h))
    # fmpy steps while its accumulated time < stop: stop half a step early to get n steps.
    result = simulate_ssp(str(archive), stop_time=(n - 0.5) * h, step_size=h,
                          parameter_set=ssp_parameter_set(archive))
    plant = read_ssd(str(archive)).system.elements[0].name
    names = [name for name in result.dtype.names if name.startswith(plant + ".")]
    columns = [h * np.arange(1, len(result) + 1)] + [result[name].astype(float) for name in names]
    dtype = [("time", float)] + [(name[len(plant) + 1:], float) for name in names]
    return np.rec.fromarrays(columns, dtype=dtype)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--system", choices=list(SYSTEMS), default="planar",
                    help="planar (out/ssp/RotorWithController.ssp), current "
                         "(out/ssp/RotorWithCurrentController.ssp) or two-planes "
                         "(out/ssp/RotorTwoBearingsWithControllers.ssp)")
    ap.add_argument("--out", type=Path, default=None, help="default: the system's archive")
    args = ap.parse_args(argv)
    loop = SYSTEMS[args.system]
    out = build(args.out, loop=loop)
    resources = ", ".join(f"resources/{f.name}" for f in dict.fromkeys(loop.components.values()))
    print(f"[build-ssp] wrote {out} ({SSD_NAME}, {resources}) and {out.parent / loop.ssd_copy}")


if __name__ == "__main__":
    main()
