"""The SSP archive of the closed loop (out/ssp/RotorWithController.ssp, rotor_tools.closed_loop.ssp):
well formed, every name in it a variable of its FMU (read from the FMUs in out/) with the right
causality, OMSimulator's vendor annotation where OMSimulator looks for it, and accepted by a
third-party SSP consumer (fmucontainer)."""

import subprocess
import sys
import zipfile
from pathlib import Path
from xml.etree import ElementTree as ET

import pytest

from rotor_tools import closed_loop as cl
from rotor_tools.closed_loop import ssp

NS = {"ssd": ssp.SSD, "ssc": ssp.SSC, "ssv": ssp.SSV, "oms": ssp.OMS}


@pytest.fixture(scope="module")
def variables():
    """{component: {name: fmpy variable}} from the FMUs in out/."""
    from fmpy import read_model_description

    out = {}
    for component, fmu in ssp.COMPONENTS.items():
        if not fmu.is_file():
            pytest.fail(f"{fmu} is missing: run scripts/build-fmu.sh")
        md = read_model_description(str(fmu), validate=False)
        out[component] = {v.name: v for v in md.modelVariables}
    return out


@pytest.fixture(scope="module")
def archive(tmp_path_factory):
    return ssp.build(tmp_path_factory.mktemp("ssp") / "RotorWithController.ssp")


@pytest.fixture(scope="module")
def root(archive):
    with zipfile.ZipFile(archive) as z:
        return ET.fromstring(z.read(ssp.SSD_NAME))


def test_the_system_step_is_the_controllers_default_experiment():
    from fmpy import read_model_description

    experiment = read_model_description(str(cl.CONTROLLER_FMU), validate=False).defaultExperiment
    assert float(experiment.stepSize) == cl.COMMUNICATION_STEP
    assert float(experiment.stopTime) == cl.STOP_TIME


def test_archive_layout_and_the_readable_copy(archive, root):
    assert root.tag == f"{{{ssp.SSD}}}SystemStructureDescription" and root.get("version") == "1.0"
    with zipfile.ZipFile(archive) as z:
        names = set(z.namelist())
        inside = z.read(ssp.SSD_NAME).decode()
    assert (archive.parent / ssp.SSD_NAME).read_text() == inside == ssp.ssd_xml()
    sources = [c.get("source") for c in root.findall("ssd:System/ssd:Elements/ssd:Component", NS)]
    assert sorted(sources) == sorted(f"resources/{f.name}" for f in ssp.COMPONENTS.values())
    assert set(sources) <= names
    experiment = root.find("ssd:DefaultExperiment", NS)
    assert float(experiment.get("stopTime")) == cl.STOP_TIME


def test_omsimulator_annotation_is_the_last_child_of_the_system(archive, root):
    system = root.find("ssd:System", NS)
    last = list(system)[-1]
    assert last.tag == f"{{{ssp.SSD}}}Annotations"
    (annotation,) = list(last)
    assert annotation.tag == f"{{{ssp.SSC}}}Annotation"
    assert annotation.get("type") == "org.openmodelica"
    master = annotation.find("oms:Annotations/oms:SimulationInformation/oms:FixedStepMaster", NS)
    assert master is not None
    assert float(master.get("stepSize")) == cl.COMMUNICATION_STEP == 5e-5
    assert master.get("description") == "oms-ma"
    assert float(master.get("absoluteTolerance")) == float(master.get("relativeTolerance")) == 1e-4
    # The oms prefix is declared on the root element, with OMSimulator's schema URI.
    with zipfile.ZipFile(archive) as z:
        text = z.read(ssp.SSD_NAME).decode()
    root_tag = text[text.index("<ssd:SystemStructureDescription"):]
    root_tag = root_tag[:root_tag.index(">")]
    assert f'xmlns:oms="{ssp.OMS}"' in root_tag
    assert ssp.OMS == "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"


def settable_before_initialization(v) -> bool:
    """What an SSP parameter binding may set (a start value, FMI 2.0 section 4.2.4): a
    parameter, an input, or a variable whose start value is exact or approx (a state)."""
    return v.causality in ("parameter", "input") or v.initial in ("exact", "approx")


def test_connectors_and_bindings_name_variables_of_their_fmu(root, variables):
    components = {}
    for comp in root.findall("ssd:System/ssd:Elements/ssd:Component", NS):
        name = comp.get("name")
        fmu_vars = variables[name]
        connectors = {}
        for con in comp.findall("ssd:Connectors/ssd:Connector", NS):
            assert con.get("name") in fmu_vars, (name, con.get("name"))
            v = fmu_vars[con.get("name")]
            assert con.get("kind") == v.causality, con.get("name")
            real = con.find("ssc:Real", NS)
            if real is not None:
                assert v.type == "Real" and real.get("unit") == v.unit, con.get("name")
            connectors[con.get("name")] = con.get("kind")
        bound = {}
        for p in comp.findall("ssd:ParameterBindings//ssv:Parameter", NS):
            assert p.get("name") in fmu_vars, (name, p.get("name"))
            v = fmu_vars[p.get("name")]
            assert settable_before_initialization(v), p.get("name")
            bound[p.get("name")] = v.causality
        components[name] = (connectors, bound)
    assert set(components) == set(ssp.COMPONENTS)
    # The rotor's system settings: a parameter, an input's start and a state's (exact) start.
    assert components["RotorAuxBearing"][1] == {
        "gravity": "parameter", "amb.active": "input", "rotor.y": "output"}
    assert variables["RotorAuxBearing"]["rotor.y"].initial == "exact"
    assert components["AmbController"][1] == {}

    connections = root.findall("ssd:System/ssd:Connections/ssd:Connection", NS)
    assert len(connections) == len(cl.LINKS) == 5
    for con in connections:
        start = components[con.get("startElement")][0][con.get("startConnector")]
        end = components[con.get("endElement")][0][con.get("endConnector")]
        assert (start, end) == ("output", "input"), ET.tostring(con)


def test_fmpy_reads_the_ssd_against_the_ssp_schema(archive):
    """fmpy's SSP reader validates the SSD against the SSP 1.0 schema it ships."""
    read_ssd = pytest.importorskip("fmpy.ssp.ssd").read_ssd
    system = read_ssd(str(archive), validate=True).system
    assert {e.name for e in system.elements} == set(ssp.COMPONENTS)


def test_fmucontainer_accepts_the_ssp(archive, tmp_path):
    """A third-party SSP consumer: fmucontainer builds a container from the archive."""
    local = tmp_path / archive.name
    local.write_bytes(archive.read_bytes())
    fmucontainer = Path(sys.executable).with_name("fmucontainer")
    run = subprocess.run([str(fmucontainer), "-container", f"{local.name}:{cl.COMMUNICATION_STEP}",
                          "-fmu-directory", str(tmp_path)], cwd=tmp_path, capture_output=True, text=True)
    assert run.returncode == 0 and (tmp_path / "RotorWithController.fmu").is_file(), run.stdout + run.stderr
