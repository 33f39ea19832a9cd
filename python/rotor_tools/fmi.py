"""Small fmpy helpers shared by the tools and the tests: typed get/set by variable type, the
start values of a modelDescription.xml, result CSVs and input tables for simulate_fmu."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def set_value(fmu, kind: str, vr: int, value) -> None:
    """Sets one variable of an fmpy FMU2 instance by its type (Real, Boolean, Integer/Enumeration)."""
    if kind == "Real":
        fmu.setReal([vr], [float(value)])
    elif kind == "Boolean":
        fmu.setBoolean([vr], [bool(value)])
    else:
        fmu.setInteger([vr], [int(value)])


def get_value(fmu, kind: str, vr: int) -> float:
    """Reads one variable of an fmpy FMU2 instance by its type, as a float."""
    if kind == "Real":
        return fmu.getReal([vr])[0]
    if kind == "Boolean":
        return float(fmu.getBoolean([vr])[0])
    return float(fmu.getInteger([vr])[0])


def by_type(variables) -> tuple[list, list, list]:
    """The variables split into Real, Integer (and Enumeration) and Boolean, order kept."""
    reals = [v for v in variables if v.type == "Real"]
    integers = [v for v in variables if v.type in ("Integer", "Enumeration")]
    booleans = [v for v in variables if v.type == "Boolean"]
    return reals, integers, booleans


def model_defaults(fmu: Path) -> dict[str, float]:
    """Start values of the FMU's variables, from its modelDescription.xml."""
    from fmpy import read_model_description

    md = read_model_description(str(fmu), validate=False)
    values = {}
    for v in md.modelVariables:
        if v.start is None:
            continue
        if v.type == "Boolean":
            values[v.name] = v.start in (True, "true", "1", 1)
        else:
            values[v.name] = float(v.start)
    return values


def real_outputs(md) -> list[str]:
    """Names of all Real outputs (states and calculated), in modelDescription order."""
    return [v.name for v in md.modelVariables if v.causality == "output" and v.type == "Real"]


def input_table(rows, names, types=None) -> np.ndarray:
    """A structured array for simulate_fmu(input=...): rows of (time, value per name)."""
    types = types or {}
    dtype = [("time", np.float64)] + [(n, types.get(n, np.float64)) for n in names]
    return np.array([tuple(r) for r in rows], dtype=dtype)


def save_csv(path: Path, result: np.ndarray, names=None, fmt="%.18e") -> Path:
    """Writes columns of a structured result (default: all, time first) with a header line."""
    names = list(names or result.dtype.names)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    data = np.column_stack([np.asarray(result[n], dtype=float) for n in names])
    np.savetxt(path, data, delimiter=",", header=",".join(names), comments="", fmt=fmt)
    return path
