//! The parts of an FMU-state snapshot both glues keep alike: the experiment settings and the
//! instance state, with their bytes in the snapshot's payload.

use crate::frame::StateSet;
use crate::serial::{self, Reader, Writer};
use crate::traits::CoSimModel;

/// What an FMU state saves of an instance in both glues: the state-machine state, the
/// experiment, the clock and the model (`S` and `C`: the glue's state and clock types).
/// [`crate::impl_glue!`] gives each instance `saved` and `put_back`.
#[derive(Clone, Debug)]
pub struct Saved<S, C, M> {
    pub state: S,
    pub experiment: Experiment,
    pub clock: C,
    pub model: M,
}

/// Experiment settings (`fmi2SetupExperiment`, `fmi3EnterInitializationMode`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Experiment {
    pub start_time: f64,
    pub stop_time: Option<f64>,
}

impl Default for Experiment {
    fn default() -> Self {
        Experiment {
            start_time: 0.0,
            stop_time: None,
        }
    }
}

impl Experiment {
    /// Appends the start time and the optional stop time.
    pub fn write(&self, w: &mut Writer<'_>) {
        w.f64(self.start_time);
        w.option_f64(self.stop_time);
    }

    /// The experiment written by [`Self::write`].
    pub fn read(r: &mut Reader<'_>) -> Result<Self, String> {
        let start_time = r.f64("experiment.startTime")?;
        let stop_time = r.option_f64("experiment.stopTime")?;
        Ok(Experiment {
            start_time,
            stop_time,
        })
    }
}

/// Appends the bit of an instance state.
pub fn write_state<S: StateSet>(w: &mut Writer<'_>, state: S) {
    w.u32(u32::from(state.bit()));
}

/// The instance state written by [`write_state`], refused unless `can_take` (the states an FMU
/// state can be taken in) allows it.
pub fn read_state<S: StateSet>(
    r: &mut Reader<'_>,
    can_take: impl Fn(S) -> bool,
) -> Result<S, String> {
    let bit = r.u32("the instance state")?;
    u16::try_from(bit)
        .ok()
        .and_then(|bit| S::EVERY.iter().copied().find(|s| s.bit() == bit))
        .filter(|s| can_take(*s))
        .ok_or_else(|| {
            format!("instance state {bit:#x} is not a state an FMU state can be taken in")
        })
}

/// The bytes of an FMU state: the sealed envelope ([`serial::seal`]) around the glue's part,
/// which `glue` writes, and the model's part.
pub fn seal<M: CoSimModel>(model: &M, glue: impl FnOnce(&mut Writer<'_>)) -> Vec<u8> {
    let mut payload = Vec::new();
    let mut w = Writer::new(&mut payload);
    glue(&mut w);
    model.serialize(&mut payload);
    serial::seal(M::GUID, M::STATE_VERSION, &payload)
}

/// The glue's part (read by `glue`) and the model of bytes written by [`seal`], or why they
/// are refused.
pub fn open<M: CoSimModel, G>(
    bytes: &[u8],
    glue: impl FnOnce(&mut Reader<'_>) -> Result<G, String>,
) -> Result<(G, M), String> {
    let payload = serial::open(bytes, M::GUID, M::STATE_VERSION)?;
    let mut r = Reader::new(payload);
    let part = glue(&mut r)?;
    let model =
        M::deserialize(&payload[r.position()..]).map_err(|why| format!("model state: {why}"))?;
    Ok((part, model))
}
