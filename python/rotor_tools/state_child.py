"""A serialized FMU state continued in another process, for the tests that it is a value
(tests/python/test_state_across_processes.py for FMI 2.0, test_fmi3_events.py for FMI 3.0).

`take_and_continue` serializes a running slave's state and records its outputs over the next
steps; `continue_in_child` hands the bytes to a fresh Python process
(`python -B -m rotor_tools.state_child VERSION FMU_DIR STATE_FILE T0 STEPS H NAMES_JSON`),
which restores them into a never-initialized instance of the same archive, steps on and
prints the same outputs. Outputs are rows of `float.hex` strings, compared bit for bit."""

from __future__ import annotations

import json
import subprocess
import sys

# The FMU-state calls of fmpy's FMU2Slave and FMU3Slave: get, serialize, deserialize, set, free.
STATE_CALLS = {
    "2": ("getFMUstate", "serializeFMUstate", "deSerializeFMUstate", "setFMUstate", "freeFMUstate"),
    "3": ("getFMUState", "serializeFMUState", "deserializeFMUState", "setFMUState", "freeFMUState"),
}


def _rows(slave, steps: int, h: float, names):
    rows = []
    for _ in range(steps):
        slave.step(h)
        rows.append([float(v).hex() for v in slave.get(names)])
    return rows


def take_and_continue(slave, version: str, steps: int, h: float, names):
    """(bytes, t0, rows): the slave's state serialized now, its time and its outputs `names`
    over `steps` more steps of `h`."""
    get, serialize, _, _, free = (getattr(slave.fmu, c) for c in STATE_CALLS[version])
    state = get()
    blob = bytes(serialize(state))
    free(state)
    t0 = slave.time
    return blob, t0, _rows(slave, steps, h, names)


def continue_in_child(version: str, fmu_dir, blob: bytes, t0: float, steps: int, h: float, names,
                      tmp_path):
    """The rows a fresh process computes from `blob` (see the module). The child finds
    rotor_tools where this process does, installed into the venv, with nothing else of this
    environment; -B: it writes no bytecode next to the package."""
    state_file = tmp_path / "state.bin"
    state_file.write_bytes(blob)
    result = subprocess.run(
        [sys.executable, "-B", "-m", "rotor_tools.state_child", version, str(fmu_dir),
         str(state_file), repr(t0), str(steps), repr(h), json.dumps(names)],
        cwd=tmp_path, capture_output=True, text=True, timeout=120,
        env={"PATH": "/usr/bin:/bin"})
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout.strip().splitlines()[-1])


def _child(version: str, fmu_dir: str, state_file: str, t0: float, steps: int, h: float, names):
    from fmpy import read_model_description

    md = read_model_description(fmu_dir, validate=False)
    if version == "2":
        from rotor_tools.slave import Slave as Instance
    else:
        from rotor_tools.fmi3 import Slave3 as Instance
    slave = Instance(fmu_dir, md, "child")
    _, _, deserialize, set_state, free = (getattr(slave.fmu, c) for c in STATE_CALLS[version])
    with open(state_file, "rb") as f:
        state = deserialize(f.read())
    set_state(state)
    free(state)
    slave.time = t0
    rows = _rows(slave, steps, h, names)
    slave.close()
    print(json.dumps(rows))


if __name__ == "__main__":
    a = sys.argv
    _child(a[1], a[2], a[3], float(a[4]), int(a[5]), float(a[6]), json.loads(a[7]))
