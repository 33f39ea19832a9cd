//! The AMB as a current-driven actuator, one axis (docs/actuator.md; the spec's MODEL.md
//! section 10): the bias-current force law with its negative stiffness, the coil current limit
//! and the amplifier's current loop with its slew limit. Both clamps are modes switched at
//! located events, like stick–slip (docs/model.md 8.2): inside a step the right-hand side is
//! smooth, and a command that sits on a limit does not chatter.
//!
//! The component is the same for the planar rotor (axes x, y of its one AMB) and for each AMB
//! of the two-plane rotor. It knows nothing of the rotor: it maps the axis's displacement s at
//! the actuator, the control current i (a state) and the command i_ref (an input) to a force
//! and to the current's rate.

use model_description::{enumeration, Placeholder};

// One line per enumeration: its Rust enum, FMI type, codes, names and descriptions (the type
// names are shared by both rotor FMUs, as their other enumerations are).
enumeration! {
    /// `amb.actuator`: the paper's ideal closed loop (a spring–damper, docs/model.md section 2)
    /// or the actuator of this module, driven by current commands. (MODEL.md's name
    /// `amb.model` is a Modelica keyword, which docs/fmi-conformance.md keeps out of names.)
    pub enum AmbModel: "RotorAuxBearing.AmbActuator", "What the AMB is: an ideal spring-damper or a current-driven actuator" { SpringDamper = 1, "springDamper", "The paper's ideal closed loop: a spring-damper (amb.k, amb.d) plus the force inputs"; Currents = 2, "currents", "Bias-current actuator driven by the current commands amb.ix, amb.iy (negative stiffness, current limit, slew limit)"; }
    /// `amb.forceLaw`: the bias-current law or its linearisation at the centre.
    pub enum ForceLaw: "RotorAuxBearing.AmbForceLaw", "Force law of the current-driven AMB" { Nonlinear = 1, "nonlinear", "f = ka [(i0 + i)^2 / (g0 - s)^2 - (i0 - i)^2 / (g0 + s)^2]"; Linearised = 2, "linearised", "f = ki i + ks s, the tangent of the nonlinear law at the centre"; }
}

/// One actuator axis's parameters (docs/actuator.md, "Parameters").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Actuator {
    /// `amb.forceLaw`.
    pub law: ForceLaw,
    /// `amb.ka`: actuator constant k_a (N m²/A²).
    pub force_constant: f64,
    /// `amb.i0`: bias current i0 (A).
    pub bias_current: f64,
    /// `amb.g0`: nominal air gap g0 (m).
    pub air_gap: f64,
    /// `amb.iMax`: coil current limit i_max (A).
    pub max_current: f64,
    /// `amb.bandwidth`: current-loop bandwidth ω_a (rad/s).
    pub bandwidth: f64,
    /// `amb.slewRate`: amplifier slew limit S = U_max / L (A/s).
    pub slew_rate: f64,
}

/// The planar defaults (docs/actuator.md; all assumed): k_i = 200 N/A, k_s = 8.333e5 N/m,
/// 500 N at the current limit with the rotor centred. The start values of the planar FMU's
/// `amb.*` actuator rows are read from it.
pub const PLANAR: Actuator = Actuator {
    law: ForceLaw::Nonlinear,
    force_constant: 7.2e-6,
    bias_current: 2.5,
    air_gap: 6.0e-4,
    max_current: 5.0,
    bandwidth: 9425.0,
    slew_rate: 1.5e4,
};

impl Default for Actuator {
    /// [`PLANAR`].
    fn default() -> Self {
        PLANAR
    }
}

impl Placeholder for Actuator {
    /// Every number NaN (the parameter tables write their start values over it).
    const PLACEHOLDER: Self = Actuator {
        law: ForceLaw::Nonlinear,
        force_constant: f64::NAN,
        bias_current: f64::NAN,
        air_gap: f64::NAN,
        max_current: f64::NAN,
        bandwidth: f64::NAN,
        slew_rate: f64::NAN,
    };
}

/// A parameter of [`Actuator`], for the error that names it (each model spells the FMU
/// variable: `amb.i0` in the planar FMU, `ambA.i0` in the two-plane one).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    ForceConstant,
    BiasCurrent,
    AirGap,
    MaxCurrent,
    Bandwidth,
    SlewRate,
}

impl Field {
    /// The variable's name after the AMB's prefix (`ka`, `i0`, `g0`, `iMax`, `bandwidth`,
    /// `slewRate`; docs/interface.md).
    pub fn suffix(self) -> &'static str {
        match self {
            Field::ForceConstant => "ka",
            Field::BiasCurrent => "i0",
            Field::AirGap => "g0",
            Field::MaxCurrent => "iMax",
            Field::Bandwidth => "bandwidth",
            Field::SlewRate => "slewRate",
        }
    }
}

/// An impossible actuator parameter: which, its value, and why.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Refusal {
    pub field: Field,
    pub value: f64,
    pub reason: &'static str,
}

/// One side of a limit: which clamp of an axis holds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Clamp {
    /// Inside the limits: the law acts unclamped.
    #[default]
    Free,
    /// At the upper limit (+i_lim, or +S).
    Upper,
    /// At the lower limit (−i_lim, or −S).
    Lower,
}

/// The amplifier's mode on one axis: the command clamp (|i_ref| against i_lim) and the slew
/// clamp (|ω_a (i_ref,clamped − i)| against S).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Mode {
    pub command: Clamp,
    pub slew: Clamp,
}

impl Mode {
    /// `amb.saturated`: the axis is at its current or its slew limit.
    pub fn saturated(self) -> bool {
        self.command != Clamp::Free || self.slew != Clamp::Free
    }
}

/// The mode events of one axis: the command clamp's, then the slew clamp's.
pub const EVENTS: usize = 2;
/// Index of the command clamp's event function in [`Actuator::event_functions`].
pub const COMMAND_EVENT: usize = 0;
/// Index of the slew clamp's event function.
pub const SLEW_EVENT: usize = 1;

/// The side of a limit that holds from a point on: beyond it when `excess` (the amount beyond
/// the limit) is positive, or 0 and rising; on a limit with no rate, where it was (`beyond`):
/// a command that sits on a limit keeps its mode.
fn beyond_limit(excess: f64, rate: f64, beyond: bool) -> bool {
    super::positive_from(excess, rate, beyond)
}

/// The clamp of `value` (rate `rate`) against ±`limit`, from a point on, given the clamp that
/// held before it.
fn clamp_from(value: f64, rate: f64, limit: f64, before: Clamp) -> Clamp {
    if beyond_limit(value - limit, rate, before == Clamp::Upper) {
        Clamp::Upper
    } else if beyond_limit(-value - limit, -rate, before == Clamp::Lower) {
        Clamp::Lower
    } else {
        Clamp::Free
    }
}

/// The mode-signed function of a clamp (positive while `clamp` holds) and its rate, for
/// `value` with rate `rate` against ±`limit`. Free: the distance to the nearer limit.
fn clamp_function(clamp: Clamp, value: f64, rate: f64, limit: f64) -> (f64, f64) {
    match clamp {
        Clamp::Upper => (value - limit, rate),
        Clamp::Lower => (-limit - value, -rate),
        Clamp::Free if value >= 0.0 => (limit - value, -rate),
        Clamp::Free => (limit + value, rate),
    }
}

impl Actuator {
    /// k_i = 4 k_a i0 / g0² (N/A): the force per control current at the centre.
    pub fn current_gain(&self) -> f64 {
        4.0 * self.force_constant * self.bias_current / (self.air_gap * self.air_gap)
    }

    /// k_s = 4 k_a i0² / g0³ (N/m): the negative stiffness at the centre.
    pub fn negative_stiffness(&self) -> f64 {
        4.0 * self.force_constant * self.bias_current * self.bias_current / self.air_gap.powi(3)
    }

    /// i_lim = min(i0, i_max − i0) (A): the largest control current that keeps both coils'
    /// currents i0 ± i within [0, i_max].
    pub fn current_limit(&self) -> f64 {
        self.bias_current.min(self.max_current - self.bias_current)
    }

    /// The force on the rotor along the axis (N) at displacement `s` (m, towards the upper
    /// magnet) and control current `i` (A).
    pub fn force(&self, s: f64, i: f64) -> f64 {
        match self.law {
            ForceLaw::Nonlinear => {
                let (i0, g0) = (self.bias_current, self.air_gap);
                self.force_constant
                    * ((i0 + i).powi(2) / (g0 - s).powi(2) - (i0 - i).powi(2) / (g0 + s).powi(2))
            }
            ForceLaw::Linearised => self.current_gain() * i + self.negative_stiffness() * s,
        }
    }

    /// ∂f/∂s and ∂f/∂i at (`s`, `i`): the actuator's stiffness (negative stiffness is a
    /// positive ∂f/∂s) and its current gain there.
    pub fn force_gradient(&self, s: f64, i: f64) -> (f64, f64) {
        match self.law {
            ForceLaw::Nonlinear => {
                let (i0, g0, ka) = (self.bias_current, self.air_gap, self.force_constant);
                let (upper, lower) = (g0 - s, g0 + s);
                let ds = 2.0
                    * ka
                    * ((i0 + i).powi(2) / upper.powi(3) + (i0 - i).powi(2) / lower.powi(3));
                let di = 2.0 * ka * ((i0 + i) / upper.powi(2) + (i0 - i) / lower.powi(2));
                (ds, di)
            }
            ForceLaw::Linearised => (self.negative_stiffness(), self.current_gain()),
        }
    }

    /// The mode that holds from a point on: the command's clamp from its value and rate, then
    /// the slew clamp of the current's demanded rate in that command mode, each keeping the
    /// clamp `before` when it sits exactly on a limit with no rate.
    pub fn mode_from(&self, before: Mode, current: f64, command: f64, command_rate: f64) -> Mode {
        let command_clamp = clamp_from(command, command_rate, self.current_limit(), before.command);
        let free = Mode {
            command: command_clamp,
            slew: Clamp::Free,
        };
        let (demand, demand_rate) = self.demanded_rate(free, current, command, command_rate);
        Mode {
            command: command_clamp,
            slew: clamp_from(demand, demand_rate, self.slew_rate, before.slew),
        }
    }

    /// The command the current loop follows in `mode`: i_ref, or the limit it is clamped to,
    /// and its rate.
    fn held_command(&self, mode: Mode, command: f64, command_rate: f64) -> (f64, f64) {
        match mode.command {
            Clamp::Free => (command, command_rate),
            Clamp::Upper => (self.current_limit(), 0.0),
            Clamp::Lower => (-self.current_limit(), 0.0),
        }
    }

    /// The unclamped current rate u = ω_a (i_ref,held − i) and its rate u' along the current's
    /// rate in `mode`.
    fn demanded_rate(
        &self,
        mode: Mode,
        current: f64,
        command: f64,
        command_rate: f64,
    ) -> (f64, f64) {
        let (held, held_rate) = self.held_command(mode, command, command_rate);
        let demand = self.bandwidth * (held - current);
        let rate = self.bandwidth * (held_rate - self.current_rate(mode, current, command));
        (demand, rate)
    }

    /// i' in `mode`: ω_a (i_ref,held − i), or ±S at the slew limit.
    pub fn current_rate(&self, mode: Mode, current: f64, command: f64) -> f64 {
        match mode.slew {
            Clamp::Free => {
                let (held, _) = self.held_command(mode, command, 0.0);
                self.bandwidth * (held - current)
            }
            Clamp::Upper => self.slew_rate,
            Clamp::Lower => -self.slew_rate,
        }
    }

    /// The mode-independent indicators of the clamps (Model Exchange's event indicators,
    /// continuous across a switch): i_lim − |i_ref| (the command is clamped while negative)
    /// and S − |ω_a (clamp(i_ref, ±i_lim) − i)| (the current slews while negative).
    pub fn indicators(&self, current: f64, command: f64) -> [f64; EVENTS] {
        let limit = self.current_limit();
        let held = command.clamp(-limit, limit);
        [
            limit - command.abs(),
            self.slew_rate - (self.bandwidth * (held - current)).abs(),
        ]
    }

    /// The mode after the event function `which` ([`COMMAND_EVENT`] or [`SLEW_EVENT`]) of
    /// `mode` reached 0 (a located event): a free clamp engages on the side the value went
    /// (the command's sign, or the demanded rate's), an engaged one frees. The other clamp
    /// stays: at either switch the current's rate is continuous. (At the located point the
    /// function is at or just past 0, where [`Actuator::mode_from`] could still read the old
    /// side: a switch that did not switch would fire again at once.)
    pub fn switched(&self, mode: Mode, which: usize, current: f64, command: f64) -> Mode {
        let flip = |clamp: Clamp, side: f64| match clamp {
            Clamp::Free if side >= 0.0 => Clamp::Upper,
            Clamp::Free => Clamp::Lower,
            Clamp::Upper | Clamp::Lower => Clamp::Free,
        };
        if which == COMMAND_EVENT {
            Mode {
                command: flip(mode.command, command),
                ..mode
            }
        } else {
            let (demand, _) = self.demanded_rate(mode, current, command, 0.0);
            Mode {
                slew: flip(mode.slew, demand),
                ..mode
            }
        }
    }

    /// The mode-signed event functions of `mode` ([`COMMAND_EVENT`], [`SLEW_EVENT`]) and their
    /// rates: each positive while its clamp holds and 0 where it ends, so the solver locates a
    /// switch as a sign change and the mode at the switch comes from [`Actuator::mode_from`].
    pub fn event_functions(
        &self,
        mode: Mode,
        current: f64,
        command: f64,
        command_rate: f64,
    ) -> ([f64; EVENTS], [f64; EVENTS]) {
        let (c, dc) = clamp_function(mode.command, command, command_rate, self.current_limit());
        let (demand, demand_rate) = self.demanded_rate(mode, current, command, command_rate);
        let (s, ds) = clamp_function(mode.slew, demand, demand_rate, self.slew_rate);
        ([c, s], [dc, ds])
    }

    /// Refuses impossible parameters: each must be finite and positive, the bias current
    /// below the coil limit (i0 < i_max, else no control current is possible), and the air
    /// gap larger than `gap_floor` (the auxiliary clearance plus any misalignment: the rotor
    /// must meet the auxiliary bearing before the magnet).
    pub fn validate(&self, gap_floor: f64) -> Result<(), Refusal> {
        let refuse = |field, value, reason| {
            Err(Refusal {
                field,
                value,
                reason,
            })
        };
        let positive = [
            (Field::ForceConstant, self.force_constant),
            (Field::BiasCurrent, self.bias_current),
            (Field::AirGap, self.air_gap),
            (Field::MaxCurrent, self.max_current),
            (Field::Bandwidth, self.bandwidth),
            (Field::SlewRate, self.slew_rate),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return refuse(field, value, "must be finite and positive");
            }
        }
        if self.bias_current >= self.max_current {
            return refuse(
                Field::BiasCurrent,
                self.bias_current,
                "must be below the coil current limit iMax",
            );
        }
        if self.air_gap <= gap_floor {
            return refuse(
                Field::AirGap,
                self.air_gap,
                "must exceed the auxiliary clearance plus the misalignment",
            );
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
