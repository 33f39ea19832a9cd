"""The ensemble file of docs/ensembles.md ("The ensemble file"): parsed with tomllib, checked
against the FMU's modelDescription.xml, and expanded case by case.

Spec.values(i), the values case i sets, is a pure function of the file and i (the grid point
⌊i / count⌋ and the draws of draws.py), so a case can run alone, anywhere, in any order.
Every refused input raises SpecError with one message that starts with the key it is about."""

from __future__ import annotations

import hashlib
import json
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from . import draws

# docs/ensembles.md, "The row": the drop quantities read at the end when `outputs` is not given.
# Some of them are added to the FMU by other work: they are not checked here beyond the usual
# "unknown variable" check, which a file that names its outputs avoids.
DEFAULT_OUTPUTS = (
    "touchdown.impactTime", "touchdown.impactVelocity", "touchdown.impactForce",
    "contact.Nmax", "contact.count",
    "touchdown.rolled", "touchdown.rollingTime", "touchdown.rollingHeat",
    "whirl.backwardTime",
    "energy.friction", "energy.raceDrag",
    "rotor.Omega", "race.omega", "rotor.x", "rotor.y",
)

# RotorTwoBearings' default outputs (docs/ensembles.md, "The row"): each bearing's first impact,
# peak force, onsets and heat, and the final translation and tilt states (the whirl at each
# station is classified from them, docs/two-planes.md section 9).
TWO_PLANE_OUTPUTS = tuple(
    f"bearing{k}.{q}" for k in "AB"
    for q in ("impactTime", "impactVelocity", "Nmax", "count", "energy.friction")
) + ("rotor.x", "rotor.y", "rotor.vx", "rotor.vy", "rotor.betaX", "rotor.betaY", "rotor.wX", "rotor.wY")

# Per model: the AMB switches run.fail sets false (docs/ensembles.md, "One case", step 4), the
# default outputs, the archive scripts/build-fmu.sh writes (out/MODEL.fmu).
MODELS = {
    "RotorAuxBearing": {"fail": ("amb.active",), "outputs": DEFAULT_OUTPUTS},
    "RotorTwoBearings": {"fail": ("ambA.active", "ambB.active"), "outputs": TWO_PLANE_OUTPUTS},
}


def model_of(text: str) -> str:
    """The `model` of an ensemble file's text (to find its archive before the file is checked)."""
    try:
        model = tomllib.loads(text).get("model")
    except tomllib.TOMLDecodeError as e:
        raise SpecError(f"TOML: {e}") from None
    if model not in MODELS:
        raise SpecError(f"model: {model!r} is none of {', '.join(MODELS)}")
    return model

def drop_file(count: int, seed: int, stop: float, fail: float, race: str,
              outputs=DEFAULT_OUTPUTS) -> str:
    """The text of a short drop ensemble: gravity, Ω = 1285.30 rad/s, the race `race`, the AMB
    failing at `fail`, `stop` seconds at h = 1e-4 s, the unbalance phase drawn uniformly and μ
    from normal(0.015, 0.002). The bench's drop (rotor-ensemble bench) and the tests' file."""
    names = ", ".join(f'"{name}"' for name in outputs)
    return f"""model = "RotorAuxBearing"
count = {count}
seed = {seed}
outputs = [{names}]

[run]
stop = {stop}
step = 1e-4
fail = {fail}

[base]
"gravity" = 9.81
"drive.Omega" = 1285.30
"race.motion" = "{race}"

[draw."rotor.theta"]
uniform = [0.0, 6.283185307179586]

[draw."contact.mu"]
normal = [0.015, 0.002]
"""


TOP_KEYS = {"model", "count", "seed", "run", "base", "draw", "grid", "outputs"}
RUN_KEYS = {"stop", "step", "fail", "tolerance"}
DISTRIBUTIONS = ("uniform", "normal", "list")


class SpecError(ValueError):
    """A refused ensemble file; the message names the key."""


def name_order(names):
    """Names sorted by their UTF-8 bytes (docs/ensembles.md: "in name order", "byte order")."""
    return sorted(names, key=lambda n: n.encode("utf-8"))


@dataclass(frozen=True)
class Var:
    """One FMU variable as the ensemble uses it."""
    name: str
    kind: str          # Real, Integer, Enumeration, Boolean
    vr: int
    settable: bool
    items: tuple = ()  # Enumeration: ((item name, code), ...)
    start: object = None

    def typed(self, value, key):
        """The value as the FMU type's Python value (float, int code, bool), or SpecError."""
        if self.kind == "Real":
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise SpecError(f"{key}: {self.name} is a Real: expected a number, got {value!r}")
            return float(value)
        if self.kind == "Integer":
            if isinstance(value, bool) or not isinstance(value, int):
                raise SpecError(f"{key}: {self.name} is an Integer: expected an integer, got {value!r}")
            return value
        if self.kind == "Boolean":
            if not isinstance(value, bool):
                raise SpecError(f"{key}: {self.name} is a Boolean: expected true or false, got {value!r}")
            return value
        names = dict(self.items)
        if isinstance(value, str):
            if value not in names:
                raise SpecError(f"{key}: {value!r} is not an item of {self.name} "
                                f"({', '.join(f'{n} = {c}' for n, c in self.items)})")
            return names[value]
        if isinstance(value, int) and not isinstance(value, bool):
            if value not in names.values():
                raise SpecError(f"{key}: {value} is not a code of {self.name} "
                                f"({', '.join(f'{n} = {c}' for n, c in self.items)})")
            return value
        raise SpecError(f"{key}: {self.name} is an enumeration: expected an item name or code, got {value!r}")


def _settable(v) -> bool:
    """What an importer may set before or in Initialization Mode (FMI 2.0, the fmi2SetXXX
    table): no constants, no calculated parameters or independent variables; parameters and
    inputs, and other variables (a state's output) whose initial is exact or approx."""
    if v.variability == "constant" or v.causality in ("calculatedParameter", "independent"):
        return False
    if v.causality in ("parameter", "input"):
        return True
    return v.initial in ("exact", "approx")


def model_variables(md) -> dict[str, Var]:
    """The modelDescription's variables by name (fmpy.read_model_description's result)."""
    out = {}
    for v in md.modelVariables:
        items = ()
        if v.type == "Enumeration" and v.declaredType is not None:
            items = tuple((it.name, int(it.value)) for it in v.declaredType.items)
        start = v.start
        if start is not None:
            if v.type == "Real":
                start = float(start)
            elif v.type == "Boolean":
                start = start in (True, "true", "1", 1)
            else:
                start = int(start)
        out[v.name] = Var(v.name, v.type, v.valueReference, _settable(v), items, start)
    return out


@dataclass(frozen=True)
class Draw:
    name: str
    kind: str      # uniform, normal, list
    args: tuple    # (a, b), (mu, sigma) or the list's typed values

    def value(self, seed: int, i: int):
        if self.kind == "uniform":
            return draws.uniform(self.args[0], self.args[1], seed, i, self.name)
        if self.kind == "normal":
            return draws.normal(self.args[0], self.args[1], seed, i, self.name)
        return self.args[draws.pick(len(self.args), seed, i, self.name)]


@dataclass(frozen=True)
class Spec:
    """A checked ensemble file. Picklable: it travels to the Dask workers with the cases."""
    model: str
    count: int
    seed: int
    stop: float
    step: float
    steps: int                 # n = stop / step
    fail: float
    tolerance: float | None
    base: dict                 # name -> typed value
    draws: tuple               # Draw, in name order
    grid: tuple                # (name, (typed values...)), in name order
    outputs: tuple             # Var, in the file's order
    variables: dict            # name -> Var of every variable set or read
    fingerprint: str
    text: str = field(repr=False)
    fail_switches: tuple = ()   # Var of each AMB switch run.fail sets false, in the model's order

    @property
    def points(self) -> int:
        return math.prod(len(values) for _, values in self.grid)

    @property
    def total(self) -> int:
        """count × (number of grid points) cases, numbered from 0."""
        return self.count * self.points

    @property
    def inputs(self) -> list[str]:
        """The drawn and grid variables, in name order: the row's columns after `case`."""
        return name_order([d.name for d in self.draws] + [name for name, _ in self.grid])

    @property
    def columns(self) -> list[str]:
        return ["case", *self.inputs, *(v.name for v in self.outputs), "error"]

    def point(self, i: int) -> dict:
        """The grid point of case i: p = ⌊i / count⌋, its digits with the last variable (in name
        order) fastest."""
        p = i // self.count
        values = {}
        for name, options in reversed(self.grid):
            p, digit = divmod(p, len(options))
            values[name] = options[digit]
        return values

    def drawn(self, i: int) -> dict:
        return {d.name: d.value(self.seed, i) for d in self.draws}

    def case_inputs(self, i: int) -> dict:
        """The grid and drawn values of case i (the row's input columns)."""
        if not 0 <= i < self.total:
            raise IndexError(f"case {i} is not in 0..{self.total - 1}")
        values = self.point(i)
        values.update(self.drawn(i))
        return {name: values[name] for name in name_order(values)}

    def values(self, i: int) -> dict:
        """Everything case i sets: [base], overridden by the grid point and the draws, in name
        order (docs/ensembles.md, "One case", step 2)."""
        values = dict(self.base)
        values.update(self.case_inputs(i))
        return {name: values[name] for name in name_order(values)}


def fingerprint(data: dict) -> str:
    """sha256 of the parsed file as canonical JSON: the same ensemble whatever its layout and
    comments (the store refuses a file with another fingerprint)."""
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _number(value, key, positive=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise SpecError(f"{key}: expected a finite number, got {value!r}")
    if positive and value <= 0:
        raise SpecError(f"{key}: must be > 0, got {value!r}")
    return float(value)


def _table(value, key):
    if not isinstance(value, dict):
        raise SpecError(f"{key}: expected a table, got {value!r}")
    return value


def _unknown(table, allowed, where):
    for key in table:
        if key not in allowed:
            raise SpecError(f"{where}{key}: unknown key (allowed: {', '.join(sorted(allowed))})")


def _quoted(name):
    return json.dumps(name)


def steps_of(stop: float, step: float, key="run.step") -> int:
    """n = stop / step, which must be a whole number: the nearest integer, accepted when the
    quotient is within 1e-9 n of it (0.3 / 7.5e-5 is 4000.0000000000005 in floating point)."""
    q = stop / step
    n = round(q)
    if n < 1 or abs(q - n) > 1e-9 * n:
        raise SpecError(f"{key}: run.stop / run.step = {q!r} is not a whole number of steps")
    return n


def parse(text: str, md) -> Spec:
    """Checks an ensemble file's text against the modelDescription `md`."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise SpecError(f"TOML: {e}") from None
    return build(data, md, text)


def load(path, md) -> Spec:
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise SpecError(f"{path}: {e.strerror}") from None
    return parse(text, md)


def build(data: dict, md, text: str = "") -> Spec:
    _unknown(data, TOP_KEYS, "")
    for key in ("model", "count", "seed", "run"):
        if key not in data:
            raise SpecError(f"{key}: required key missing")
    variables = model_variables(md)

    model = data["model"]
    names = {md.modelName, md.coSimulation.modelIdentifier if md.coSimulation else None}
    if not isinstance(model, str) or model not in names:
        raise SpecError(f"model: {model!r} is not the FMU's model ({md.modelName})")
    if model not in MODELS:
        raise SpecError(f"model: {model!r} is none of {', '.join(MODELS)}")
    count = data["count"]
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        raise SpecError(f"count: expected an integer >= 1, got {count!r}")
    seed = data["seed"]
    # TOML integers are signed 64-bit: a seed < 2^63 is one every TOML reader accepts.
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2 ** 63:
        raise SpecError(f"seed: expected an integer 0 <= seed < 2^63, got {seed!r}")

    run = _table(data["run"], "run")
    _unknown(run, RUN_KEYS, "run.")
    for key in ("stop", "step", "fail"):
        if key not in run:
            raise SpecError(f"run.{key}: required key missing")
    stop = _number(run["stop"], "run.stop", positive=True)
    step = _number(run["step"], "run.step", positive=True)
    fail = _number(run["fail"], "run.fail")
    steps = steps_of(stop, step)
    tolerance = None
    if "tolerance" in run:
        tolerance = _number(run["tolerance"], "run.tolerance", positive=True)

    def settable(name, key):
        if name not in variables:
            hint = ""
            if key.startswith("grid.") and name in TOP_KEYS:
                hint = " (a top-level key must come before the first [table])"
            raise SpecError(f"{key}: unknown variable {name!r}{hint}")
        var = variables[name]
        if not var.settable:
            raise SpecError(f"{key}: {name} cannot be set by the importer (it is calculated or an output)")
        return var

    used = {}
    base = {}
    for name, value in _table(data.get("base", {}), "base").items():
        key = f"base.{_quoted(name)}"
        var = settable(name, key)
        base[name] = var.typed(value, key)
        used[name] = var

    drawn = []
    for name, table in _table(data.get("draw", {}), "draw").items():
        key = f"draw.{_quoted(name)}"
        var = settable(name, key)
        table = _table(table, key)
        _unknown(table, set(DISTRIBUTIONS), key + ".")
        if len(table) != 1:
            raise SpecError(f"{key}: expected exactly one of {', '.join(DISTRIBUTIONS)}")
        kind, args = next(iter(table.items()))
        key = f"{key}.{kind}"
        if not isinstance(args, list):
            raise SpecError(f"{key}: expected a list, got {args!r}")
        if kind in ("uniform", "normal"):
            if var.kind != "Real":
                article = "an" if var.kind[0] in "AEIOU" else "a"
                raise SpecError(f"{key}: {name} is {article} {var.kind}: {kind} draws a Real (use list)")
            if len(args) != 2:
                raise SpecError(f"{key}: expected two numbers, got {args!r}")
            a, b = (_number(x, key) for x in args)
            if kind == "uniform" and b < a:
                raise SpecError(f"{key}: expected a <= b, got {args!r}")
            if kind == "normal" and b < 0:
                raise SpecError(f"{key}: the standard deviation must be >= 0, got {b!r}")
            drawn.append(Draw(name, kind, (a, b)))
        else:
            if not args:
                raise SpecError(f"{key}: the list is empty")
            drawn.append(Draw(name, kind, tuple(var.typed(x, key) for x in args)))
        used[name] = var

    grid = []
    for name, options in _table(data.get("grid", {}), "grid").items():
        key = f"grid.{_quoted(name)}"
        var = settable(name, key)
        if any(d.name == name for d in drawn):
            raise SpecError(f"{key}: {name} is both drawn and on the grid")
        if not isinstance(options, list) or not options:
            raise SpecError(f"{key}: expected a non-empty list of values, got {options!r}")
        grid.append((name, tuple(var.typed(x, key) for x in options)))
        used[name] = var

    outputs_given = "outputs" in data
    names = data.get("outputs", list(MODELS[model]["outputs"]))
    if not isinstance(names, list) or not names or not all(isinstance(n, str) for n in names):
        raise SpecError(f"outputs: expected a non-empty list of variable names, got {names!r}")
    inputs = {d.name for d in drawn} | {name for name, _ in grid}
    outputs = []
    for name in names:
        key = "outputs" if outputs_given else "outputs (the default list)"
        if name not in variables:
            raise SpecError(f"{key}: unknown variable {name!r}")
        if name in inputs:
            raise SpecError(f"{key}: {name} is drawn or on the grid: a column holds one value, "
                            "leave it out of outputs")
        if any(v.name == name for v in outputs):
            raise SpecError(f"{key}: {name} is listed twice")
        outputs.append(variables[name])
        used[name] = variables[name]
    for switch in MODELS[model]["fail"]:
        if switch not in variables:
            raise SpecError(f"model: the FMU has no {switch} (docs/ensembles.md, One case, step 4)")
        used[switch] = variables[switch]

    by_name = {d.name: d for d in drawn}
    grid_by_name = dict(grid)
    return Spec(
        model=model, count=count, seed=seed, stop=stop, step=step, steps=steps, fail=fail,
        tolerance=tolerance,
        base={name: base[name] for name in name_order(base)},
        draws=tuple(by_name[n] for n in name_order(by_name)),
        grid=tuple((n, grid_by_name[n]) for n in name_order(grid_by_name)),
        outputs=tuple(outputs),
        variables=used,
        fingerprint=fingerprint(data),
        text=text,
        fail_switches=tuple(variables[name] for name in MODELS[model]["fail"]),
    )
