//! Adaptive explicit Runge–Kutta integration with dense output and event location.
//!
//! The solver knows nothing of rotors. A [`HybridSystem`] supplies
//! - the right-hand side of `N` dynamic states and of `Q` quadratures (integrals of functions
//!   of the state that do not feed back into it, such as dissipated energies),
//! - `M` event functions, signed by the system's current mode so that a value `>= 0` means
//!   "the mode is still valid" and a crossing to negative means "switch the mode here",
//! - the mode switch itself ([`HybridSystem::handle_event`]).
//!
//! [`Integrator`] holds the whole integrator state as a plain `Copy` value (so an FMU state
//! snapshot is a copy) and allocates nothing per step.

//!
//! The work is split in layers: `integrator` holds the state and settings, `step` takes one
//! step (PI step-size control around the tableau of the chosen [`Method`]: Dormand–Prince
//! 5(4) in `dopri5` or 8(5,3) in `dop853`), `driver` runs the steps to a requested time and
//! owns the output policy, events and limits, `events` locates events on a step's continuous
//! extension (of the method's order: 4 or 7).

mod dop853;
mod dopri5;
mod driver;
mod events;
mod integrator;
mod step;

pub(crate) use driver::Lookahead;
pub use integrator::{step_budget, Integrator, Method, SolverSettings, SolverStats};

/// A system of ODEs with discrete modes switched at the zeros of event functions.
pub trait HybridSystem<const N: usize, const Q: usize, const M: usize> {
    /// The time derivative of the dynamic states (`dydt`) and of the quadratures (`dqdt`)
    /// in the current mode. Every component is written (the stages are not cleared between
    /// trials).
    fn derivatives(&self, t: f64, y: &[f64; N], dydt: &mut [f64; N], dqdt: &mut [f64; Q]);

    /// The mode-signed event functions `s` and their time derivatives `dsdt`, given the state
    /// and its time derivative; `s` depends on the state alone (it is also asked with a zero
    /// derivative). `s[i] >= 0` while the current mode holds for event `i`.
    /// A function that is inactive in the current mode returns `s = 1`, `dsdt = 0`.
    fn event_functions(
        &self,
        t: f64,
        y: &[f64; N],
        dydt: &[f64; N],
        s: &mut [f64; M],
        dsdt: &mut [f64; M],
    );

    /// Event `index` has crossed zero at `t` (state `y`): switch the mode. Called after the
    /// integrator has stopped exactly there; the right-hand side is re-evaluated afterwards.
    fn handle_event(&mut self, t: f64, y: &[f64; N], index: usize);

    /// [`Self::handle_event`] with the quadratures `q` at the event, which the integrator
    /// calls: a system that records a quadrature at an event overrides it (the default
    /// ignores `q`).
    fn handle_event_at(&mut self, t: f64, y: &[f64; N], q: &[f64; Q], index: usize) {
        let _ = q;
        self.handle_event(t, y, index);
    }

    /// The states that evolve; the others have zero derivatives in the current
    /// configuration (a model's optional states). The integrator skips them: they keep their
    /// values, and neither the error norm nor the starting step sees them.
    fn evolving_states(&self) -> IndexSet {
        IndexSet::prefix(N)
    }

    /// The quadratures in the error norm: those whose integrands can be non-zero and that the
    /// step size must resolve. The others are integrated along with the steps but do not steer
    /// them (an integrand that is zero in this configuration, or one only monitored).
    fn evolving_quadratures(&self) -> IndexSet {
        IndexSet::prefix(Q)
    }

    /// Called with the state at the end of each accepted step (or at the output point inside
    /// it), at each event, and at each interior maximum of the monitored quantity (below), for
    /// monitoring (peak values and the like). Must not change the right-hand side.
    fn observe(&mut self, _t: f64, _y: &[f64; N]) {}

    /// The rate of a monitored quantity whose running maximum `observe` keeps (a peak force),
    /// where it is defined; `None` where it is not. Where the rate turns from positive to
    /// negative inside a step, the driver locates the maximum on the step's continuous
    /// extension and observes the state there, so the peak is found between the step ends
    /// however long the steps are.
    fn monitored_rate(&self, _t: f64, _y: &[f64; N], _dydt: &[f64; N]) -> Option<f64> {
        None
    }
}

/// A set of indices below [`IndexSet::CAPACITY`] (128: states or quadratures), as the bits of
/// a word. 128 admits the tangent integration of docs/lyapunov.md with up to 10 tangent states
/// (11 + 10² entries: a compliant mount with a rotating race in torque mode).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct IndexSet(u128);

impl IndexSet {
    /// The number of indices a set can hold: `0..CAPACITY`.
    pub const CAPACITY: usize = u128::BITS as usize;

    /// The empty set.
    pub const EMPTY: IndexSet = IndexSet(0);

    /// The indices `0..n` (n ≤ [`IndexSet::CAPACITY`]).
    pub const fn prefix(n: usize) -> Self {
        assert!(n <= Self::CAPACITY, "an IndexSet holds indices below 128");
        if n == Self::CAPACITY {
            IndexSet(u128::MAX)
        } else {
            IndexSet((1u128 << n) - 1)
        }
    }

    /// The indices `range`.
    pub const fn range(range: std::ops::Range<usize>) -> Self {
        IndexSet(Self::prefix(range.end).0 & !Self::prefix(range.start).0)
    }

    /// This set and `index`.
    pub const fn with(self, index: usize) -> Self {
        assert!(
            index < Self::CAPACITY,
            "an IndexSet holds indices below 128"
        );
        IndexSet(self.0 | (1u128 << index))
    }

    /// This set and `other`.
    pub const fn union(self, other: IndexSet) -> Self {
        IndexSet(self.0 | other.0)
    }

    pub const fn contains(&self, index: usize) -> bool {
        index < Self::CAPACITY && self.0 & (1u128 << index) != 0
    }

    pub const fn len(&self) -> usize {
        self.0.count_ones() as usize
    }

    pub const fn is_empty(&self) -> bool {
        self.0 == 0
    }

    /// The indices below `L` in increasing order, packed at the front of an array, and their
    /// number.
    pub fn indices<const L: usize>(&self) -> ([usize; L], usize) {
        let mut out = [0; L];
        let mut n = 0;
        for i in 0..L {
            if self.contains(i) {
                out[n] = i;
                n += 1;
            }
        }
        (out, n)
    }
}

/// Why the integrator could not reach the requested time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SolverError {
    /// The step size fell below the smallest step representable at this time.
    StepSizeTooSmall { t: f64, h: f64 },
    /// The state or its derivative stopped being finite.
    NonFinite { t: f64 },
    /// Events followed each other faster than `zeno_interval` more than `zeno_limit` times.
    Zeno { t: f64, events: u32 },
    /// More steps than `max_steps` in one call.
    TooManySteps { t: f64, steps: u64 },
    /// A requested end time lies before the current time, or is not finite.
    InvalidEndTime { t: f64, t_end: f64 },
}

impl std::fmt::Display for SolverError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            SolverError::StepSizeTooSmall { t, h } => write!(
                f,
                "step size {h:e} s too small at t = {t} s: the tolerance cannot be met"
            ),
            SolverError::NonFinite { t } => {
                write!(f, "the state became NaN or infinite at t = {t} s")
            }
            SolverError::Zeno { t, events } => write!(
                f,
                "chattering contact (Zeno): {events} events in quick succession up to t = {t} s"
            ),
            SolverError::TooManySteps { t, steps } => {
                write!(f, "more than {steps} integrator steps before t = {t} s")
            }
            SolverError::InvalidEndTime { t, t_end } => {
                write!(f, "cannot integrate from t = {t} s to t = {t_end} s")
            }
        }
    }
}

impl std::error::Error for SolverError {}

/// What happened during one call of [`Integrator::advance_to`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AdvanceReport {
    /// Events located and handled in this call.
    pub events: u32,
}

#[cfg(test)]
mod tests;
