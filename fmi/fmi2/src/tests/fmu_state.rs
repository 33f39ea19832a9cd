//! FMU state: get, set, free, serialize and deserialize, and what is refused.

use super::*;

impl Fmu {
    pub(super) fn get_state(&self, slot: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { ffi::get_fmu_state::<M>(self.c, slot) }
    }
    pub(super) fn set_state(&self, s: fmi2FMUstate) -> fmi2Status {
        unsafe { ffi::set_fmu_state::<M>(self.c, s) }
    }
    pub(super) fn free_state(&self, slot: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { ffi::free_fmu_state::<M>(self.c, slot) }
    }
    pub(super) fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut size = 0usize;
        self.expect_ok(unsafe { ffi::serialized_fmu_state_size::<M>(self.c, s, &mut size) });
        let mut bytes = vec![0 as fmi2Byte; size];
        self.expect_ok(unsafe {
            ffi::serialize_fmu_state::<M>(self.c, s, bytes.as_mut_ptr(), size)
        });
        bytes.into_iter().map(|b| b as u8).collect()
    }
    pub(super) fn deserialize(&self, bytes: &[u8], slot: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { ffi::deserialize_fmu_state::<M>(self.c, bytes.as_ptr().cast(), bytes.len(), slot) }
    }
    pub(super) fn registered_states(&self) -> usize {
        unsafe { Instance::<M>::from_component(self.c) }
            .unwrap()
            .fmu_states
            .len()
    }
    pub(super) fn set_input_derivative(&self, vr: u32, order: i32, value: f64) -> fmi2Status {
        unsafe { ffi::set_real_input_derivatives::<M>(self.c, &vr, 1, &order, &value) }
    }
    pub(super) fn output_derivative(&self, vr: u32, order: i32) -> (fmi2Status, f64) {
        let mut value = f64::NAN;
        let status =
            unsafe { ffi::get_real_output_derivatives::<M>(self.c, &vr, 1, &order, &mut value) };
        (status, value)
    }
}

#[test]
fn a_restored_state_re_steps_bit_identically_like_a_master_rejecting_a_step() {
    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_ok(fmu.step(0.0, 0.25));
    let mut saved = fmu.saved_state();
    assert!(!saved.is_null());
    // the master tries a step of 0.5, rejects it and retries with two of 0.25
    fmu.expect_ok(fmu.step(0.25, 0.5));
    fmu.expect_ok(fmu.set_state(saved));
    assert_eq!(fmu.last_successful_time(), (OK, 0.25));
    fmu.expect_ok(fmu.step(0.25, 0.25));
    fmu.expect_ok(fmu.step(0.5, 0.25));
    let reference = Fmu::in_state(State::StepComplete);
    for t in [0.0, 0.25, 0.5] {
        reference.expect_ok(reference.step(t, 0.25));
    }
    for vr in [X, V] {
        assert_eq!(fmu.real(vr).to_bits(), reference.real(vr).to_bits());
    }
    assert_eq!(fmu.integer(STEPS), 3, "the rejected step is forgotten");
    fmu.expect_ok(fmu.free_state(&mut saved));
    assert!(saved.is_null());
}

#[test]
fn get_fmu_state_reuses_a_non_null_state_and_free_of_null_is_a_no_op() {
    let fmu = Fmu::in_state(State::StepComplete);
    let mut s = fmu.saved_state();
    let first = s;
    fmu.expect_ok(fmu.step(0.0, 0.1));
    let x = fmu.real(X);
    fmu.expect_ok(fmu.get_state(&mut s));
    assert_eq!(s, first, "the state was overwritten in place");
    assert_eq!(fmu.registered_states(), 1);
    fmu.expect_ok(fmu.step(0.1, 0.1));
    fmu.expect_ok(fmu.set_state(s));
    assert_eq!(fmu.real(X), x, "the reused state holds the second snapshot");
    fmu.expect_ok(fmu.free_state(&mut s));
    assert!(s.is_null());
    assert_eq!(fmu.registered_states(), 0);
    fmu.expect_ok(fmu.free_state(&mut s));
    // A state the importer forgets is freed with the instance (no leak, no crash).
    let _forgotten = fmu.saved_state();
    assert_eq!(fmu.registered_states(), 1);
}

#[test]
fn foreign_state_pointers_are_refused_without_being_used() {
    let fmu = Fmu::in_state(State::StepComplete);
    let mut junk = [0u64; 16];
    let foreign = junk.as_mut_ptr() as fmi2FMUstate;
    fmu.expect_error(
        fmu.set_state(foreign),
        &["fmi2SetFMUstate", "not an FMU state"],
    );
    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_error(fmu.set_state(ptr::null_mut()), &["fmi2SetFMUstate", "NULL"]);
    let fmu = Fmu::in_state(State::StepComplete);
    let mut slot = foreign;
    fmu.expect_error(
        fmu.get_state(&mut slot),
        &["fmi2GetFMUstate", "not an FMU state"],
    );
    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_error(
        fmu.free_state(&mut slot),
        &["fmi2FreeFMUstate", "not an FMU state"],
    );
    let fmu = Fmu::in_state(State::StepComplete);
    let mut size = 0usize;
    let status = unsafe { ffi::serialized_fmu_state_size::<M>(fmu.c, foreign, &mut size) };
    fmu.expect_error(status, &["fmi2SerializedFMUstateSize", "not an FMU state"]);
    assert!(
        junk.iter().all(|&w| w == 0),
        "nothing was written through it"
    );
    // A state of another instance is not this instance's.
    let other = Fmu::in_state(State::StepComplete);
    let mut theirs = other.saved_state();
    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_error(
        fmu.set_state(theirs),
        &["fmi2SetFMUstate", "not an FMU state of this instance"],
    );
    other.expect_ok(other.free_state(&mut theirs));
    // A freed state is no longer ours.
    let fmu = Fmu::in_state(State::StepComplete);
    let mut s = fmu.saved_state();
    let stale = s;
    fmu.expect_ok(fmu.free_state(&mut s));
    fmu.expect_error(
        fmu.set_state(stale),
        &["fmi2SetFMUstate", "not an FMU state"],
    );
}

#[test]
fn after_an_error_a_state_saved_before_it_repairs_the_instance() {
    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_ok(fmu.step(0.0, 0.1));
    let s = fmu.saved_state();
    let x = fmu.real(X);
    let status = fmu.step(0.5, 0.1); // not the previous end time
    assert_eq!(status, ERROR);
    fmu.take();
    assert_eq!(fmu.state(), State::Error);
    fmu.expect_ok(fmu.set_state(s));
    assert_eq!(fmu.state(), State::StepComplete);
    assert_eq!(fmu.real(X), x);
    fmu.expect_ok(fmu.step(0.1, 0.1));
    // a state saved in initialization mode takes the instance back there
    let fmu = Fmu::in_state(State::InitializationMode);
    let s = fmu.saved_state();
    fmu.expect_ok(fmu.exit());
    fmu.expect_ok(fmu.step(0.0, 0.1));
    fmu.expect_ok(fmu.set_state(s));
    assert_eq!(fmu.state(), State::InitializationMode);
    // and every state the table allows works
    for state in REACHABLE {
        let fmu = Fmu::in_state(state);
        let mut s: fmi2FMUstate = ptr::null_mut();
        let status = fmu.get_state(&mut s);
        if state == State::Fatal {
            assert_eq!(status, ERROR);
            continue;
        }
        fmu.expect_ok(status);
        fmu.expect_ok(fmu.set_state(s));
        assert_eq!(fmu.state(), state);
        let bytes = fmu.serialize(s);
        fmu.expect_ok(fmu.deserialize(&bytes, &mut s));
        fmu.expect_ok(fmu.free_state(&mut s));
    }
}

#[test]
fn a_serialized_state_restores_in_a_new_instance_bit_identically() {
    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_ok(fmu.set_real(FORCE, 0.3));
    fmu.expect_ok(fmu.set_input_derivative(FORCE, 1, -0.4));
    fmu.expect_ok(fmu.step(0.0, 0.3));
    let s = fmu.saved_state();
    let bytes = fmu.serialize(s);
    assert_eq!(&bytes[..8], b"FMI2STAT");

    let fresh = Fmu::new("fresh", true);
    let mut restored: fmi2FMUstate = ptr::null_mut();
    fresh.expect_ok(fresh.deserialize(&bytes, &mut restored));
    fresh.expect_ok(fresh.set_state(restored));
    assert_eq!(fresh.state(), State::StepComplete);
    assert_eq!(fresh.last_successful_time(), (OK, 0.3));
    for t in [0.3, 0.6] {
        fmu.expect_ok(fmu.step(t, 0.3));
        fresh.expect_ok(fresh.step(t, 0.3));
    }
    for vr in [X, V, FORCE] {
        assert_eq!(fresh.real(vr).to_bits(), fmu.real(vr).to_bits());
    }
    assert_eq!(fresh.integer(STEPS), fmu.integer(STEPS));
    // deserializing into an existing state reuses it
    let before = restored;
    fresh.expect_ok(fresh.deserialize(&bytes, &mut restored));
    assert_eq!(restored, before);
    assert_eq!(fresh.registered_states(), 1);
}

#[test]
fn foreign_truncated_corrupted_or_other_guid_bytes_are_refused_with_one_message() {
    let fmu = Fmu::in_state(State::StepComplete);
    let s = fmu.saved_state();
    let good = fmu.serialize(s);
    let name = "fmi2DeSerializeFMUstate";

    let mut other_guid =
        fmi_core::serial::seal("{another-fmu}", M::STATE_VERSION, &good[good.len() - 64..]);
    let mut other_version = good.clone();
    other_version[12] ^= 1; // the model's state version, checksum left stale
    let mut corrupted = good.clone();
    let last = corrupted.len() - 1;
    corrupted[last] ^= 0x10;
    let cases: Vec<(Vec<u8>, &[&str])> = vec![
        (
            b"PK\x03\x04 this is a zip file, not a state".to_vec(),
            &["not a serialized FMU state", "magic"],
        ),
        (good[..5].to_vec(), &["too short"]),
        (
            good[..good.len() - 1].to_vec(),
            &["does not match the header", "truncated"],
        ),
        (
            [good.clone(), vec![0]].concat(),
            &["does not match the header"],
        ),
        (corrupted, &["checksum mismatch", "corrupted"]),
        (std::mem::take(&mut other_guid), &["{another-fmu}", GUID]),
        (other_version, &["checksum mismatch"]),
    ];
    for (bytes, needles) in cases {
        let fmu = Fmu::in_state(State::StepComplete);
        let mut out: fmi2FMUstate = ptr::null_mut();
        let mut all = vec![name, "refused"];
        all.extend_from_slice(needles);
        fmu.expect_error(fmu.deserialize(&bytes, &mut out), &all);
        assert!(out.is_null());
    }
    // a correctly sealed envelope of another state version
    let payload_at = good.len() - (good.len() - (8 + 4 + 4 + 4 + GUID.len() + 8 + 8));
    let resealed = fmi_core::serial::seal(GUID, M::STATE_VERSION + 1, &good[payload_at..]);
    let fmu = Fmu::in_state(State::StepComplete);
    let mut out: fmi2FMUstate = ptr::null_mut();
    fmu.expect_error(
        fmu.deserialize(&resealed, &mut out),
        &[name, "state version 5"],
    );
    // a well-sealed payload with an invalid boolean inside the model's part
    let mut payload = good[payload_at..].to_vec();
    // damping.on, t, tolerance (an Option<f64>), positive, pending
    let damping_on_at = payload.len() - (1 + 8 + 9 + 2);
    assert_eq!(payload[damping_on_at], 1, "damping.on");
    payload[damping_on_at] = 7;
    let bad_bool = fmi_core::serial::seal(GUID, M::STATE_VERSION, &payload);
    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_error(
        fmu.deserialize(&bad_bool, &mut out),
        &[name, "damping.on = 7"],
    );
    // a size that is too small for serializing
    let fmu = Fmu::in_state(State::StepComplete);
    let s = fmu.saved_state();
    let mut small = [0 as fmi2Byte; 4];
    let status = unsafe { ffi::serialize_fmu_state::<M>(fmu.c, s, small.as_mut_ptr(), 4) };
    fmu.expect_error(status, &["fmi2SerializeFMUstate", "size = 4"]);
}
