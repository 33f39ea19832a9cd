//! FMU states (`fmi2GetFMUstate` & co.): a snapshot is a boxed value holding a clone of the
//! model, the state machine's state, the experiment and the clock. No pointers, so it
//! serializes to bytes that restore in any instance of the same FMU.
//!
//! An `fmi2FMUstate` handed to the importer points to a [`Snapshot`]. Each instance keeps the
//! addresses of the snapshots it created and not yet freed: a pointer that is not one of them
//! is refused without being dereferenced, and `fmi2FreeInstance` frees the ones the importer
//! forgot. A magic tag in the snapshot guards against a stale address being reused.

use crate::sys::{fmi2Status, fmi2Status_fmi2Pending};

use super::instance::{Clock, Instance};
use super::state_machine::{self, State};
use fmi_core::glue;
use fmi_core::snapshot::{self as parts, Experiment, Saved};
use fmi_core::CoSimModel;

const SNAPSHOT_MAGIC: u64 = 0x5275_7374_5374_6174;

/// Everything `fmi2SetFMUstate` restores.
#[derive(Clone, Debug)]
pub struct Snapshot<M: CoSimModel> {
    magic: u64,
    pub(crate) saved: Saved<State, Clock, M>,
}

impl<M: CoSimModel> Snapshot<M> {
    pub(crate) fn of(instance: &Instance<M>) -> Self {
        Snapshot {
            magic: SNAPSHOT_MAGIC,
            saved: instance.saved(),
        }
    }
}

impl<M: CoSimModel> glue::Snapshot for Snapshot<M> {
    /// The bytes of `fmi2SerializeFMUstate`: envelope, glue part, model part.
    fn to_bytes(&self) -> Vec<u8> {
        let saved = &self.saved;
        parts::seal(&saved.model, |w| {
            parts::write_state(w, saved.state);
            saved.experiment.write(w);
            w.f64(saved.clock.time);
            w.f64(saved.clock.last_successful_time);
            // fmi2Status is an unsigned or a signed C enum, depending on the platform's bindgen.
            #[allow(clippy::unnecessary_cast)]
            w.u32(saved.clock.last_step_status as u32);
            w.bool(saved.clock.terminated);
        })
    }

    /// The snapshot of bytes written by [`Self::to_bytes`], or why they are refused.
    fn from_bytes(bytes: &[u8]) -> Result<Self, String> {
        let ((state, experiment, clock), model) = parts::open(bytes, |r| {
            let state: State = parts::read_state(r, |s| state_machine::GET_FMU_STATE.allows(s))?;
            let experiment = Experiment::read(r)?;
            let time = r.f64("clock.time")?;
            let last_successful_time = r.f64("clock.lastSuccessfulTime")?;
            let status = r.u32("clock.lastStepStatus")?;
            #[allow(clippy::unnecessary_cast)]
            let pending = fmi2Status_fmi2Pending as u32;
            if status > pending {
                return Err(format!(
                    "clock.lastStepStatus = {status} is not an fmi2Status"
                ));
            }
            let terminated = r.bool("clock.terminated")?;
            let clock = Clock {
                time,
                last_successful_time,
                last_step_status: status as fmi2Status,
                terminated,
            };
            Ok((state, experiment, clock))
        })?;
        Ok(Snapshot {
            magic: SNAPSHOT_MAGIC,
            saved: Saved {
                state,
                experiment,
                clock,
                model,
            },
        })
    }
}

fmi_core::impl_tagged!(Snapshot, SNAPSHOT_MAGIC);
