"""The packaged archive out/RotorAuxBearing.fmu: its modelDescription.xml against the names of
docs/interface.md, the archive layout of docs/fmi-conformance.md, and the checks of fmpy and fmutool."""

import shutil
import subprocess
import sys
import tempfile
import zipfile
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

# docs/interface.md: name -> (type, unit, start); start None = calculated output (no start).
INPUTS = {
    "amb.Fx": ("Real", "N", 0.0),
    "amb.Fy": ("Real", "N", 0.0),
    "amb.active": ("Boolean", None, True),
    "drive.Omega": ("Real", "rad/s", 857.0),
    "drive.torque": ("Real", "N.m", 0.0),
    "amb.ix": ("Real", "A", 0.0),
    "amb.iy": ("Real", "A", 0.0),
}
PARAMETERS = {
    "rotor.m": ("Real", "kg", 3.36),
    "rotor.e": ("Real", "m", 2.92e-5),
    "rotor.R": ("Real", "m", 9.7e-3),
    "amb.k": ("Real", "N/m", 2.467e6),
    "amb.d": ("Real", "N.s/m", 100.0),
    "clearance": ("Real", "m", 3e-4),
    "gravity": ("Real", "m/s2", 0.0),
    "bearing.xs": ("Real", "m", 0.0),
    "bearing.ys": ("Real", "m", 0.0),
    "contact.law": ("Enumeration", None, 2),
    "contact.kc": ("Real", "N/m", 1e7),
    "contact.kH": ("Real", "N/m1.5", 2.4e9),
    "contact.alpha": ("Real", "s/m", 5.0),
    "contact.mu": ("Real", "1", 0.015),
    "bearing.mount": ("Enumeration", None, 1),
    "bearing.m": ("Real", "kg", 0.069),
    "bearing.k": ("Real", "N/m", 1e7),
    "bearing.d": ("Real", "N.s/m", 500.0),
    "solver.rtol": ("Real", "1", 1e-8),
    "solver.maxStep": ("Real", "s", 1e-3),
    "race.motion": ("Enumeration", None, 1),
    "race.J": ("Real", "kg.m2", 2e-6),
    "race.dragViscous": ("Real", "N.m.s/rad", 1e-7),
    "race.dragCoulomb": ("Real", "N.m", 5e-4),
    "contact.frictionModel": ("Enumeration", None, 2),
    "drive.mode": ("Enumeration", None, 1),
    "rotor.Ip": ("Real", "kg.m2", 1e-3),
    "rotor.startLevitated": ("Boolean", None, False),
    # the current-driven actuator (docs/actuator.md; MODEL.md section 10's defaults)
    "amb.actuator": ("Enumeration", None, 1),
    "amb.forceLaw": ("Enumeration", None, 1),
    "amb.ka": ("Real", "N.m2/A2", 7.2e-6),
    "amb.i0": ("Real", "A", 2.5),
    "amb.g0": ("Real", "m", 6e-4),
    "amb.iMax": ("Real", "A", 5.0),
    "amb.bandwidth": ("Real", "rad/s", 9425.0),
    "amb.slewRate": ("Real", "A/s", 1.5e4),
}
STATES = {
    "rotor.x": "m",
    "rotor.y": "m",
    "rotor.vx": "m/s",
    "rotor.vy": "m/s",
    "rotor.theta": "rad",
    "bearing.x": "m",
    "bearing.y": "m",
    "bearing.vx": "m/s",
    "bearing.vy": "m/s",
    "race.omega": "rad/s",
    "rotor.Omega": "rad/s",
    # the actuator's control currents (amb.actuator = currents; docs/actuator.md)
    "amb.currentX": "A",
    "amb.currentY": "A",
}
# Start values of the states other than 0: rotor.Omega's is the initial spin (torque mode).
STATE_STARTS = {"rotor.Omega": 857.0}
# Model Exchange: the continuous states in order (11 mechanical + 2 currents + 7 energies) and their
# derivative variables der(...) (causality local, initial calculated).
CONTINUOUS_STATES = list(STATES) + ["energy.friction", "energy.contactDamping",
                                    "energy.raceDrag", "energy.drive", "energy.ambInput",
                                    "energy.ambDamping", "energy.mountDamping"]
DERIVATIVES = {
    "der(rotor.x)": "m/s",
    "der(rotor.y)": "m/s",
    "der(rotor.vx)": "m/s2",
    "der(rotor.vy)": "m/s2",
    "der(rotor.theta)": "rad/s",
    "der(bearing.x)": "m/s",
    "der(bearing.y)": "m/s",
    "der(bearing.vx)": "m/s2",
    "der(bearing.vy)": "m/s2",
    "der(race.omega)": "rad/s2",
    "der(rotor.Omega)": "rad/s2",
    "der(amb.currentX)": "A/s",
    "der(amb.currentY)": "A/s",
    "der(energy.friction)": "W",
    "der(energy.contactDamping)": "W",
    "der(energy.raceDrag)": "W",
    "der(energy.drive)": "W",
    "der(energy.ambInput)": "W",
    "der(energy.ambDamping)": "W",
    "der(energy.mountDamping)": "W",
}
OUTPUTS = {
    "contact.active": ("Boolean", None),
    "contact.count": ("Integer", None),
    "contact.penetration": ("Real", "m"),
    "contact.N": ("Real", "N"),
    "contact.friction": ("Real", "N"),
    "contact.Fx": ("Real", "N"),
    "contact.Fy": ("Real", "N"),
    "contact.Nmax": ("Real", "N"),
    "amb.forceX": ("Real", "N"),
    "amb.forceY": ("Real", "N"),
    "whirl.speed": ("Real", "rad/s"),
    "whirl.ratio": ("Real", "1"),
    "whirl.backward": ("Boolean", None),
    "energy.friction": ("Real", "J"),
    "energy.contactDamping": ("Real", "J"),
    "energy.raceDrag": ("Real", "J"),
    "energy.drive": ("Real", "J"),
    "energy.ambInput": ("Real", "J"),
    "energy.ambDamping": ("Real", "J"),
    "energy.mountDamping": ("Real", "J"),
    "energy.mechanical": ("Real", "J"),
    "energy.balanceResidual": ("Real", "J"),
    "contact.slip": ("Real", "m/s"),
    "contact.sticking": ("Boolean", None),
    "nd.X": ("Real", "1"),
    "nd.Y": ("Real", "1"),
    "nd.N": ("Real", "1"),
    "nd.tau": ("Real", "1"),
    "nd.eta": ("Real", "1"),
    "touchdown.impactTime": ("Real", "s"),
    "touchdown.impactVelocity": ("Real", "m/s"),
    "touchdown.impactForce": ("Real", "N"),
    "touchdown.rolled": ("Boolean", None),
    "touchdown.rollingTime": ("Real", "s"),
    "touchdown.rollingHeat": ("Real", "J"),
    "whirl.backwardTime": ("Real", "s"),
    "amb.saturated": ("Boolean", None),
}
# Reals that change only at events (the first impact's and the first stick's, docs/model.md
# section 5): discrete.
DISCRETE_REALS = {"touchdown.impactTime", "touchdown.impactVelocity", "touchdown.rollingTime",
                  "touchdown.rollingHeat"}
EXPECTED_ENTRIES = {
    "modelDescription.xml",
    "binaries/linux64/RotorAuxBearing.so",
    "documentation/index.html",
    "documentation/licenses/LICENSE.txt",
}


@pytest.fixture(scope="module")
def md(fmu_path):
    return read_model_description(str(fmu_path), validate=True)


@pytest.fixture(scope="module")
def variables(md):
    return {v.name: v for v in md.modelVariables}


def _start(v):
    """The start value as fmpy parsed it (strings for Real/Integer in some versions)."""
    if v.start is None:
        return None
    if v.type == "Boolean":
        return v.start in (True, "true", "1", 1)
    if v.type in ("Integer", "Enumeration"):
        return int(v.start)
    return float(v.start)


def test_header_and_capabilities(md):
    assert md.fmiVersion == "2.0"
    assert md.modelName == "RotorAuxBearing"
    assert md.variableNamingConvention == "structured"
    assert len(md.guid) == 38 and md.guid[0] == "{" and md.guid[-1] == "}"
    # YYYY-MM-DDThh:mm:ssZ
    date = md.generationDateAndTime
    assert len(date) == 20 and date[4] == "-" and date[10] == "T" and date.endswith("Z"), date
    cs = md.coSimulation
    assert cs is not None and cs.modelIdentifier == "RotorAuxBearing"
    assert cs.canHandleVariableCommunicationStepSize is True
    assert cs.canNotUseMemoryManagementFunctions is True
    me = md.modelExchange
    assert me is not None and me.modelIdentifier == "RotorAuxBearing"
    # fmi2CompletedIntegratorStep samples contact.Nmax
    assert me.completedIntegratorStepNotNeeded is False
    assert me.canGetAndSetFMUstate is True and me.canSerializeFMUstate is True
    assert cs.canGetAndSetFMUstate is True and cs.canSerializeFMUstate is True
    assert me.canNotUseMemoryManagementFunctions is True
    # the gap, the Hunt-Crossley factor, the whirl ratio, the slip speed, the stick margin, and
    # the actuator's command and slew clamps on x and y (docs/actuator.md)
    assert md.numberOfEventIndicators == 9
    # the eleven mechanical states, the two control currents, seven energies
    assert md.numberOfContinuousStates == 20
    experiment = md.defaultExperiment
    assert (float(experiment.startTime), float(experiment.stopTime)) == (0.0, 0.5)
    assert float(experiment.stepSize) == 1e-4 and float(experiment.tolerance) == 1e-8
    assert {"logEvents", "logStatusWarning", "logStatusDiscard", "logStatusError",
            "logStatusFatal", "logAll"} <= {c.name for c in md.logCategories}


@pytest.fixture(scope="module")
def raw_variables(fmu_path):
    """ScalarVariable elements of the XML as written (fmpy fills in default attributes)."""
    with zipfile.ZipFile(fmu_path) as zf:
        root = ET.fromstring(zf.read("modelDescription.xml"))
    return {sv.get("name"): sv for sv in root.iter("ScalarVariable")}


@pytest.mark.parametrize("name", sorted(INPUTS))
def test_inputs(variables, raw_variables, name):
    type_, unit, start = INPUTS[name]
    v = variables[name]
    assert (v.causality, v.type, v.unit) == ("input", type_, unit)
    assert _start(v) == start
    # FMI 2.0: an input has a start value and no initial attribute
    assert raw_variables[name].get("initial") is None


@pytest.mark.parametrize("name", sorted(PARAMETERS))
def test_parameters(variables, name):
    type_, unit, start = PARAMETERS[name]
    v = variables[name]
    assert (v.causality, v.type, v.unit) == ("parameter", type_, unit)
    assert _start(v) == pytest.approx(start, rel=1e-15)
    assert v.description


@pytest.mark.parametrize("name", sorted(STATES))
def test_states(variables, name):
    v = variables[name]
    assert (v.causality, v.variability, v.initial) == ("output", "continuous", "exact")
    assert (v.type, v.unit, _start(v)) == ("Real", STATES[name], STATE_STARTS.get(name, 0.0))


@pytest.mark.parametrize("name", sorted(OUTPUTS))
def test_outputs(variables, name):
    type_, unit = OUTPUTS[name]
    v = variables[name]
    assert (v.causality, v.type, v.unit) == ("output", type_, unit)
    assert v.initial == "calculated" and v.start is None
    continuous = type_ == "Real" and name not in DISCRETE_REALS
    assert v.variability == ("continuous" if continuous else "discrete")


def test_enumerations_and_tunables(variables):
    law = variables["contact.law"].declaredType
    assert {(i.name, int(i.value)) for i in law.items} == {("linear", 1), ("hertz", 2)}
    mount = variables["bearing.mount"].declaredType
    assert {(i.name, int(i.value)) for i in mount.items} == {("fixed", 1), ("compliant", 2)}
    for name in ("amb.k", "amb.d", "contact.mu", "gravity"):
        assert variables[name].variability == "tunable", name
    for name in ("rotor.m", "clearance", "contact.kH", "solver.rtol"):
        assert variables[name].variability == "fixed", name
    assert float(variables["rotor.m"].min) == 0.0


def test_model_structure(md, variables):
    outputs = [v for v in md.modelVariables if v.causality == "output"]
    assert [u.variable for u in md.outputs] == outputs
    deps = {u.variable.name: {d.name for d in u.dependencies} for u in md.outputs}
    # the Co-Simulation view: the inputs among the knowns
    inputs = {name: d & set(INPUTS) for name, d in deps.items()}
    assert inputs["amb.forceX"] == {"amb.Fx", "amb.active"}
    assert inputs["amb.forceY"] == {"amb.Fy", "amb.active"}
    for name in ("whirl.ratio", "whirl.backward", "nd.eta", "contact.Fx", "contact.Fy",
                 "contact.friction"):
        assert inputs[name] == {"drive.Omega"}, name
    # the Model Exchange view: the states, each output that is a state depends on itself
    # (FMI 2.0.4 section 2.2.8: the knowns of an output are the inputs, the continuous states
    # and time)
    for name in CONTINUOUS_STATES:
        # rotor.Omega reads drive.Omega in speed mode
        assert deps[name] == {name} | ({"drive.Omega"} if name == "rotor.Omega" else set()), name
    assert deps["nd.X"] == {"rotor.x"} and deps["nd.tau"] == set()
    kinematics = {"rotor.x", "rotor.y", "rotor.vx", "rotor.vy",
                  "bearing.x", "bearing.y", "bearing.vx", "bearing.vy"}
    assert deps["contact.N"] == kinematics
    assert deps["amb.forceX"] == {"amb.Fx", "amb.active", "rotor.x", "rotor.vx", "amb.currentX"}
    # θ enters only the energy E (the mass centre's position and velocity)
    energy = {"energy.mechanical", "energy.balanceResidual"}
    assert all("rotor.theta" not in d for name, d in deps.items()
               if name != "rotor.theta" and name not in energy)
    assert all("rotor.theta" in deps[name] for name in energy)
    # InitialUnknowns: the outputs with initial calculated (the mechanical states are exact)
    # and the state derivatives (calculated)
    initial_unknowns = {u.variable.name for u in md.initialUnknowns}
    assert initial_unknowns == set(OUTPUTS) | set(DERIVATIVES)
    # Derivatives: one per continuous state, in state order, each naming its state
    assert [u.variable.name for u in md.derivatives] == list(DERIVATIVES)
    assert [u.variable.derivative.name for u in md.derivatives] == CONTINUOUS_STATES
    # no independent time variable (FMI 2.0 does not need one)
    assert not [v for v in md.modelVariables if v.causality == "independent"]


@pytest.mark.parametrize("name", sorted(DERIVATIVES))
def test_state_derivatives(variables, raw_variables, name):
    v = variables[name]
    assert (v.causality, v.variability, v.initial) == ("local", "continuous", "calculated")
    assert (v.type, v.unit, v.start) == ("Real", DERIVATIVES[name], None)
    state = name[len("der("):-1]
    assert v.derivative is variables[state]
    assert raw_variables[name].find("Real").get("derivative") is not None


def test_archive_layout(fmu_path):
    with zipfile.ZipFile(fmu_path) as zf:
        names = zf.namelist()
        assert set(names) == EXPECTED_ENTRIES
        for info in zf.infolist():
            assert not info.filename.startswith((".", "/")), info.filename
            assert "\\" not in info.filename
            assert not any(part.startswith(".") for part in info.filename.split("/"))
            assert info.compress_type in (zipfile.ZIP_DEFLATED, zipfile.ZIP_STORED)
        assert zf.read("binaries/linux64/RotorAuxBearing.so")[:4] == b"\x7fELF"
        html = zf.read("documentation/index.html").decode()
        for name in list(INPUTS) + list(PARAMETERS) + list(STATES) + list(OUTPUTS):
            assert f"<code>{name}</code>" in html, name
        assert "MIT OR Apache-2.0" in zf.read("documentation/licenses/LICENSE.txt").decode()


def test_shared_library_exports_only_fmi2_symbols(fmu_path):
    if shutil.which("nm") is None:
        pytest.skip("nm (binutils) not installed")
    with tempfile.TemporaryDirectory() as tmp:
        with zipfile.ZipFile(fmu_path) as zf:
            so = Path(zf.extract("binaries/linux64/RotorAuxBearing.so", tmp))
        listing = subprocess.run(["nm", "-D", "--defined-only", str(so)],
                                 check=True, capture_output=True, text=True).stdout
    symbols = [line.split()[-1] for line in listing.splitlines() if len(line.split()) >= 3]
    # the same library serves the FMI 3.0 archive (docs/fmi3.md): fmi2* and fmi3* only
    assert [s for s in symbols if not s.startswith(("fmi2", "fmi3"))] == []


def test_fmpy_validate_finds_no_problems(fmu_path):
    assert validate_fmu(str(fmu_path)) == []


def test_fmpy_validate_cli(fmu_path):
    fmpy = Path(sys.executable).with_name("fmpy")
    result = subprocess.run([str(fmpy), "validate", str(fmu_path)], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "No problems found" in result.stdout, result.stdout


def test_fmutool_check(fmu_path):
    fmutool = Path(sys.executable).with_name("fmutool")
    result = subprocess.run([str(fmutool), "-input", str(fmu_path), "-check"],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    log = result.stdout + result.stderr
    assert "compliant with FMI-2.0" in log and "No semantic error" in log, log
    assert not [line for line in log.splitlines() if line.startswith(("ERROR", "FATAL"))], log


def _me_instance(fmu_dir, md, start, integers=None):
    """A Model Exchange instance in Continuous-Time Mode after initialization from `start`
    (Reals) and `integers` (Integers and enumerations)."""
    from fmpy.fmi2 import FMU2Model
    fmu = FMU2Model(guid=md.guid, unzipDirectory=str(fmu_dir),
                    modelIdentifier=md.modelExchange.modelIdentifier, instanceName="deps")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    refs = {v.name: v.valueReference for v in md.modelVariables}
    fmu.setReal([refs[n] for n in start], list(start.values()))
    integers = integers or {}
    fmu.setInteger([refs[n] for n in integers], list(integers.values()))
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.newDiscreteStates()
    fmu.enterContinuousTimeMode()
    return fmu


def _outputs(fmu, outputs):
    values = []
    for v in outputs:
        get = {"Real": fmu.getReal, "Boolean": fmu.getBoolean, "Integer": fmu.getInteger}[v.type]
        values.append(get([v.valueReference])[0])
    return values


# Off the axes, so that no component of the contact normal is exactly 0: in contact
# (r = 1.015 c) and apart (r = 0.58 c), compliant mount (the bearing states matter).
DEPENDENCY_STARTS = [
    {"rotor.x": 0.97 * 3e-4, "rotor.y": 0.3 * 3e-4, "rotor.vx": 0.05, "rotor.vy": 0.1},
    {"rotor.x": 0.5 * 3e-4, "rotor.y": 0.3 * 3e-4, "rotor.vx": 0.05, "rotor.vy": 0.1},
]


@pytest.mark.parametrize("start", DEPENDENCY_STARTS, ids=["in contact", "apart"])
def test_declared_dependencies_hold_numerically(fmu_dir, md, start):
    """Perturbing one continuous state (fmi2SetContinuousStates, 1e-3 of its nominal) changes
    no output that does not declare that state among its dependencies."""
    import numpy as np
    from ctypes import POINTER, c_double
    outputs = [u.variable for u in md.outputs]
    deps = {u.variable.name: {d.name for d in u.dependencies} for u in md.outputs}
    fmu = _me_instance(fmu_dir, md, start, {"bearing.mount": 2})  # compliant
    try:
        n = md.numberOfContinuousStates
        x = np.zeros(n)
        nominal = np.zeros(n)
        pointer = lambda a: a.ctypes.data_as(POINTER(c_double))
        fmu.getContinuousStates(pointer(x), n)
        fmu.getNominalsOfContinuousStates(pointer(nominal), n)
        for i, name in enumerate(CONTINUOUS_STATES):
            base = x.copy()
            fmu.setContinuousStates(pointer(base), n)
            before = _outputs(fmu, outputs)
            moved = x.copy()
            moved[i] += 1e-3 * nominal[i]
            fmu.setContinuousStates(pointer(moved), n)
            after = _outputs(fmu, outputs)
            for v, b, a in zip(outputs, before, after):
                if name not in deps[v.name]:
                    assert a == b, f"{v.name} changes with {name} but does not declare it"
    finally:
        fmu.terminate()
        fmu.freeInstance()


def test_xml_nominals_are_the_run_time_nominals(fmu_dir, md, variables):
    """The nominal attribute of each continuous state equals fmi2GetNominalsOfContinuousStates
    at the default parameters."""
    import numpy as np
    from ctypes import POINTER, c_double
    fmu = _me_instance(fmu_dir, md, {})
    try:
        n = md.numberOfContinuousStates
        nominal = np.zeros(n)
        fmu.getNominalsOfContinuousStates(nominal.ctypes.data_as(POINTER(c_double)), n)
    finally:
        fmu.terminate()
        fmu.freeInstance()
    for i, name in enumerate(CONTINUOUS_STATES):
        assert float(variables[name].nominal) == nominal[i], name
