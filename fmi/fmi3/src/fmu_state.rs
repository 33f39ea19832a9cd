//! FMU states (`fmi3GetFMUState` & co.): a snapshot holds the state machine's state, the
//! experiment, the clock and a clone of the model, no pointers. Its bytes are the FMI 2.0
//! glue's sealed envelope (`fmi_core::serial`: magic, versions, GUID, length, checksum) around a
//! payload whose glue part starts with the tag [`GLUE_TAG`], so a state serialized by one
//! process restores in another, and a state of the FMI 2.0 interface of the same library is
//! refused by name (and the other way round: the tag is no FMI 2.0 state bit).

use fmi_core::glue;
use fmi_core::registry::Tagged;
use fmi_core::serial::{self, Reader, Writer};
use fmi_core::CoSimModel;

use crate::instance::{Clock, Experiment, Instance};
use crate::state_machine::{self, Interface, State};

const SNAPSHOT_MAGIC: u64 = 0x5275_7374_5374_3033;

/// First 4 bytes of the glue part of an FMI 3.0 state's payload (`"FMI3"` little-endian).
pub const GLUE_TAG: u32 = u32::from_le_bytes(*b"FMI3");

/// Everything `fmi3SetFMUState` restores.
#[derive(Clone, Debug)]
pub struct Snapshot<M: CoSimModel> {
    magic: u64,
    pub(crate) state: State,
    /// The interface the state was taken with (a state restores only into an instance of the
    /// same interface type and Co-Simulation flags).
    pub(crate) interface: Interface,
    pub(crate) experiment: Experiment,
    pub(crate) clock: Clock,
    pub(crate) model: M,
}

impl<M: CoSimModel> Tagged for Snapshot<M> {
    const TAG: u64 = SNAPSHOT_MAGIC;
    fn tag(&self) -> u64 {
        self.magic
    }
    fn clear_tag(&mut self) {
        self.magic = 0;
    }
}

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
            state: instance.state,
            interface: instance.interface,
            experiment: instance.experiment,
            clock: instance.clock,
            model: instance.model.clone(),
        }
    }
}

impl<M: CoSimModel> glue::Snapshot for Snapshot<M> {
    /// The bytes of `fmi3SerializeFMUState`: envelope, glue part, model part.
    fn to_bytes(&self) -> Vec<u8> {
        let mut payload = Vec::new();
        let mut w = Writer::new(&mut payload);
        w.u32(GLUE_TAG);
        w.u32(u32::from(self.state.bit()));
        w.u32(interface_code(self.interface));
        w.f64(self.experiment.start_time);
        w.option_f64(self.experiment.stop_time);
        w.f64(self.clock.time);
        w.bool(self.clock.terminated);
        self.model.serialize(&mut payload);
        serial::seal(M::GUID, M::STATE_VERSION, &payload)
    }

    /// The snapshot of bytes written by [`Self::to_bytes`], or why they are refused.
    fn from_bytes(bytes: &[u8]) -> Result<Self, String> {
        let payload = serial::open(bytes, M::GUID, M::STATE_VERSION)?;
        let mut r = Reader::new(payload);
        let tag = r.u32("the FMI 3.0 tag")?;
        if tag != GLUE_TAG {
            return Err(format!(
                "not an FMI 3.0 state: the payload starts with {tag:#010x}, not the tag \"FMI3\" \
                 (a state of this FMU's FMI 2.0 interface?)"
            ));
        }
        let bit = r.u32("the instance state")?;
        let state = u16::try_from(bit)
            .ok()
            .and_then(State::from_bit)
            .filter(|s| state_machine::GET_FMU_STATE.allows(*s))
            .ok_or_else(|| {
                format!("instance state {bit:#x} is not a state an FMU state can be taken in")
            })?;
        let code = r.u32("the interface type")?;
        let interface =
            interface_of(code).ok_or_else(|| format!("interface code {code} is not one"))?;
        let start_time = r.f64("experiment.startTime")?;
        let stop_time = r.option_f64("experiment.stopTime")?;
        let time = r.f64("clock.time")?;
        let terminated = r.bool("clock.terminated")?;
        let model = M::deserialize(&payload[r.position()..])
            .map_err(|why| format!("model state: {why}"))?;
        Ok(Snapshot {
            magic: SNAPSHOT_MAGIC,
            state,
            interface,
            experiment: Experiment {
                start_time,
                stop_time,
            },
            clock: Clock { time, terminated },
            model,
        })
    }
}
