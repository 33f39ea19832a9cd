"""A serialized FMU state restores in another process (FMI 2.0 canSerializeFMUstate; docs/fmi-conformance.md
"a serialized state restores in another process and another instance of the same FMU").

The state is taken mid-run, after contacts, with the integrator ahead of the communication
point; a fresh Python process loads the archive, restores the bytes into a never-initialized
instance and steps on. Its outputs must equal, bit for bit, those of the original instance
continuing in this process: the state is a value, not pointers into one process's memory."""

import json
import subprocess
import sys

from rotor_tools.fmi import real_outputs
from rotor_tools.nominal import C
from rotor_tools.slave import Slave

H = 1e-4
BEFORE, AFTER = 150, 100  # steps before the snapshot (contacts happen by then) and after

CHILD = r"""
import json, sys
from fmpy import read_model_description
from rotor_tools.fmi import real_outputs
from rotor_tools.slave import Slave

fmu_dir, state_file, t0, steps, h = sys.argv[1], sys.argv[2], float(sys.argv[3]), int(sys.argv[4]), float(sys.argv[5])
md = read_model_description(fmu_dir, validate=False)
slave = Slave(fmu_dir, md, "child")
state = slave.fmu.deSerializeFMUstate(open(state_file, "rb").read())
slave.fmu.setFMUstate(state)
slave.fmu.freeFMUstate(state)
slave.time = t0
names = real_outputs(md) + ["contact.count"]
rows = []
for _ in range(steps):
    slave.step(h)
    rows.append([float(v).hex() for v in slave.get(names)])
slave.close()
print(json.dumps(rows))
"""


def test_a_serialized_state_continues_bit_for_bit_in_another_process(fmu_dir, model_description,
                                                                    tmp_path):
    names = real_outputs(model_description) + ["contact.count"]
    parent = Slave(fmu_dir, model_description, "parent")
    try:
        parent.start(start_values={"rotor.x": 0.9 * C})
        for _ in range(BEFORE):
            parent.step(H)
        assert parent.get(["contact.count"])[0] >= 1, "the snapshot is taken after contacts"
        state = parent.fmu.getFMUstate()
        blob = parent.fmu.serializeFMUstate(state)
        parent.fmu.freeFMUstate(state)
        t0 = parent.time
        expected = []
        for _ in range(AFTER):
            parent.step(H)
            expected.append([float(v).hex() for v in parent.get(names)])
    finally:
        parent.close()

    state_file = tmp_path / "state.bin"
    state_file.write_bytes(blob)
    # The child finds rotor_tools where this process does, installed into the venv; -B: it
    # writes no bytecode next to the package (its environment has no PYTHONPYCACHEPREFIX).
    result = subprocess.run(
        [sys.executable, "-B", "-c", CHILD, str(fmu_dir), str(state_file), repr(t0), str(AFTER), repr(H)],
        cwd=tmp_path, capture_output=True, text=True, timeout=120,
        env={"PATH": "/usr/bin:/bin"})
    assert result.returncode == 0, result.stderr
    got = json.loads(result.stdout.strip().splitlines()[-1])
    assert len(got) == AFTER
    for k, (a, b) in enumerate(zip(expected, got)):
        assert a == b, f"step {k}: outputs differ between the processes"
