//! FMU states (`fmi3GetFMUState` & co.): a snapshot holds the state machine's state, the
//! experiment, the clock and a clone of the model, no pointers. Its bytes are the FMI 2.0
//! glue's sealed envelope (`fmi_core::serial`: magic, versions, GUID, length, checksum) around a
//! payload whose glue part starts with the tag [`GLUE_TAG`], so a state serialized by one
//! process restores in another, and a state of the FMI 2.0 interface of the same library is
//! refused by name (and the other way round: the tag is no FMI 2.0 state bit).

use fmi_core::glue;
use fmi_core::snapshot::{self as parts, Experiment, Saved};
use fmi_core::CoSimModel;

use crate::instance::{Clock, Instance};
use crate::state_machine::{self, Interface, State};

const SNAPSHOT_MAGIC: u64 = 0x5275_7374_5374_3033;

/// First 4 bytes of the glue part of an FMI 3.0 state's payload (`"FMI3"` little-endian).
pub const GLUE_TAG: u32 = u32::from_le_bytes(*b"FMI3");

/// Everything `fmi3SetFMUState` restores.
#[derive(Clone, Debug)]
pub struct Snapshot<M: CoSimModel> {
    magic: u64,
    /// The interface the state was taken with (a state restores only into an instance of the
    /// same interface type and Co-Simulation flags).
    pub(crate) interface: Interface,
    pub(crate) saved: Saved<State, Clock, M>,
}

fmi_core::impl_tagged!(Snapshot, SNAPSHOT_MAGIC);

fn interface_code(interface: Interface) -> u32 {
    match interface {
        Interface::ModelExchange => 0,
        Interface::CoSimulation {
            event_mode_used,
            early_return_allowed,
        } => 1 | (u32::from(event_mode_used) << 1) | (u32::from(early_return_allowed) << 2),
    }
}

fn interface_of(code: u32) -> Option<Interface> {
    match code {
        0 => Some(Interface::ModelExchange),
        c if c & 1 == 1 && c < 8 => Some(Interface::CoSimulation {
            event_mode_used: c & 2 != 0,
            early_return_allowed: c & 4 != 0,
        }),
        _ => None,
    }
}

impl<M: CoSimModel> Snapshot<M> {
    pub(crate) fn of(instance: &Instance<M>) -> Self {
        Snapshot {
            magic: SNAPSHOT_MAGIC,
            interface: instance.interface,
            saved: instance.saved(),
        }
    }
}

impl<M: CoSimModel> glue::Snapshot for Snapshot<M> {
    /// The bytes of `fmi3SerializeFMUState`: envelope, glue part, model part.
    fn to_bytes(&self) -> Vec<u8> {
        let saved = &self.saved;
        parts::seal(&saved.model, |w| {
            w.u32(GLUE_TAG);
            parts::write_state(w, saved.state);
            w.u32(interface_code(self.interface));
            saved.experiment.write(w);
            w.f64(saved.clock.time);
            w.bool(saved.clock.terminated);
        })
    }

    /// The snapshot of bytes written by [`Self::to_bytes`], or why they are refused.
    fn from_bytes(bytes: &[u8]) -> Result<Self, String> {
        let ((state, interface, experiment, clock), model) = parts::open(bytes, |r| {
            let tag = r.u32("the FMI 3.0 tag")?;
            if tag != GLUE_TAG {
                return Err(format!(
                    "not an FMI 3.0 state: the payload starts with {tag:#010x}, not the tag \"FMI3\" \
                     (a state of this FMU's FMI 2.0 interface?)"
                ));
            }
            let state: State = parts::read_state(r, |s| state_machine::GET_FMU_STATE.allows(s))?;
            let code = r.u32("the interface type")?;
            let interface =
                interface_of(code).ok_or_else(|| format!("interface code {code} is not one"))?;
            let experiment = Experiment::read(r)?;
            let time = r.f64("clock.time")?;
            let terminated = r.bool("clock.terminated")?;
            Ok((state, interface, experiment, Clock { time, terminated }))
        })?;
        Ok(Snapshot {
            magic: SNAPSHOT_MAGIC,
            interface,
            saved: Saved {
                state,
                experiment,
                clock,
                model,
            },
        })
    }
}
