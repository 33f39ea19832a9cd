"""A serialized FMU state restores in another process (FMI 2.0 canSerializeFMUstate; docs/fmi-conformance.md
"a serialized state restores in another process and another instance of the same FMU").

The state is taken mid-run, after contacts, with the integrator ahead of the communication
point; a fresh Python process loads the archive, restores the bytes into a never-initialized
instance and steps on. Its outputs must equal, bit for bit, those of the original instance
continuing in this process: the state is a value, not pointers into one process's memory."""

from rotor_tools.fmi import real_outputs
from rotor_tools.nominal import C
from rotor_tools.slave import Slave
from rotor_tools.state_child import continue_in_child, take_and_continue

H = 1e-4
BEFORE, AFTER = 150, 100  # steps before the snapshot (contacts happen by then) and after


def test_a_serialized_state_continues_bit_for_bit_in_another_process(fmu_dir, model_description,
                                                                    tmp_path):
    names = real_outputs(model_description) + ["contact.count"]
    parent = Slave(fmu_dir, model_description, "parent")
    try:
        parent.start(start_values={"rotor.x": 0.9 * C})
        for _ in range(BEFORE):
            parent.step(H)
        assert parent.get(["contact.count"])[0] >= 1, "the snapshot is taken after contacts"
        blob, t0, expected = take_and_continue(parent, "2", AFTER, H, names)
    finally:
        parent.close()

    got = continue_in_child("2", fmu_dir, blob, t0, AFTER, H, names, tmp_path)
    assert len(got) == AFTER
    for k, (a, b) in enumerate(zip(expected, got)):
        assert a == b, f"step {k}: outputs differ between the processes"
