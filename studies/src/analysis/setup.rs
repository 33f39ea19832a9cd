//! A study case: parameters, drive speed, solver settings and the initial state, and the
//! table of every parameter a study can set or sweep by its FMU variable name.

use std::f64::consts::TAU;

use rotor_aux_bearing::model::system::state;
use rotor_aux_bearing::model::{
    ContactLaw, DriveMode, FrictionModel, Inputs, Mount, Parameters, RaceModel, Ramp, State,
};
use rotor_aux_bearing::model_description::{Enumerated, Enumeration};
use rotor_aux_bearing::simulation::{SetupError, Simulation};
use rotor_aux_bearing::solver::SolverSettings;

/// Everything that defines a run except what is swept or ramped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Case {
    pub params: Parameters,
    /// Inputs; `drive_speed` is the constant drive speed Ω (rad/s) of a fixed-speed study.
    pub inputs: Inputs,
    pub settings: SolverSettings,
    /// Initial state at t = 0 (SI, state order of [`state`]); the rotor's position and
    /// velocity are replaced by `start`'s unless it is [`StartKind::Given`].
    pub initial: State,
    /// Where the rotor starts, placed relative to the bearing centre when the simulation
    /// starts (so that a sweep of the offset or the contact law moves the start with them).
    pub start: StartSpec,
    /// Phase θ0 (rad) of the stroboscopic section: the state is sampled where θ ≡ θ0
    /// (mod 2π); 0 is the section of docs/model.md §4.
    pub section_phase: f64,
}

impl Default for Case {
    fn default() -> Self {
        Case {
            params: Parameters::default(),
            inputs: Inputs::default(),
            settings: SolverSettings::default(),
            initial: [0.0; state::COUNT],
            start: StartSpec::default(),
            section_phase: 0.0,
        }
    }
}

/// Why a case cannot start.
#[derive(Debug)]
pub enum StartError {
    /// The parameters or solver settings are refused by the simulation.
    Setup(SetupError),
    /// The start ([`StartSpec`]) does not exist for these parameters.
    Placement(String),
}

impl std::fmt::Display for StartError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StartError::Setup(e) => e.fmt(f),
            StartError::Placement(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for StartError {}

/// How the rotor's start is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum StartKind {
    /// The initial state as given (`rotor.x`, … ; at rest at the centre by default).
    #[default]
    Given,
    /// At rest on the race: at `radius` c from the bearing centre (default c + 1 µm, the
    /// start of docs/model.md row 14), at the angle `angle`.
    Race,
    /// In a circular whirl about the bearing centre: at `radius` c, at the angle `angle`,
    /// moving along the circle at ψ' = `ratio` ω_n (negative: backward). Default ratio: the
    /// friction-driven backward whirl −(ζ/μ + √(1 + ζ²/μ²)); default radius: the radius of
    /// that whirl's circular orbit without unbalance ([`whirl_orbit_radius`]).
    Whirl,
}

/// The start of a run (see [`StartKind`]); `None` takes the kind's default.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct StartSpec {
    pub kind: StartKind,
    /// Whirl speed ψ'/ω_n about the bearing centre (1).
    pub ratio: Option<f64>,
    /// Distance from the bearing centre, r/c (1).
    pub radius: Option<f64>,
    /// Angle of the start position about the bearing centre (rad), from +x.
    pub angle: f64,
}

/// The whirl speed ψ'/ω_n of the friction-driven backward whirl (docs/model.md row 10): on
/// a circle in contact the friction μN balances the AMB damping d1 r |ψ'| and the contact
/// force the centrifugal excess, N = k1 r (W² − 1), so W² − 1 = 2 ζ W / μ and
/// W = ζ/μ + √(1 + ζ²/μ²); returned negative (backward). None without friction.
pub fn backward_whirl_ratio(p: &Parameters) -> Option<f64> {
    let (zeta, mu) = (p.damping_ratio(), p.friction_coefficient);
    (mu > 0.0).then(|| -(zeta / mu + (1.0 + (zeta / mu).powi(2)).sqrt()))
}

/// The radius r/c of a circular whirl at ψ' = `ratio` ω_n about a centred bearing without
/// unbalance: the contact force must supply the centrifugal excess, N̂(A) = A (W² − 1) with
/// N̂ = N/(k1 c) and W = |ratio|: linear law κ (A − 1), κ = kc/k1, so
/// A = κ/(κ − (W² − 1)) when κ > W² − 1; Hertz K̂ (A − 1)^{3/2}, K̂ = kH √c / k1, one root
/// A > 1 (the difference is convex and negative at A = 1), found by bisection to 1e-14.
/// None where no such orbit exists (|W| ≤ 1: the AMB alone holds it inside; linear κ too
/// soft). Exact for the centred bearing; with an offset the AMB pulls towards the origin,
/// not the bearing centre, and the orbit is only approximately circular.
pub fn whirl_orbit_radius(p: &Parameters, ratio: f64) -> Option<f64> {
    let excess = ratio * ratio - 1.0;
    if excess <= 0.0 {
        return None;
    }
    match p.contact_law {
        ContactLaw::PiecewiseLinear => {
            let kappa = p.linear_stiffness / p.amb_stiffness;
            (kappa > excess).then(|| kappa / (kappa - excess))
        }
        ContactLaw::Hertz => {
            let k_hat = p.hertz_stiffness * p.clearance.sqrt() / p.amb_stiffness;
            let f = |a: f64| k_hat * (a - 1.0).powf(1.5) - a * excess;
            let (mut lo, mut hi) = (1.0, 2.0);
            while f(hi) < 0.0 {
                hi = 1.0 + 2.0 * (hi - 1.0);
                if hi > 1e12 {
                    return None;
                }
            }
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if f(mid) < 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
                if hi - lo <= 1e-14 * hi {
                    break;
                }
            }
            Some(0.5 * (lo + hi))
        }
    }
}

/// The rotor's state at the start of `case`: `case.initial` with the rotor's position and
/// velocity placed by `case.start`; Err where a whirl's default ratio or radius does not
/// exist.
pub fn placed_initial(case: &Case) -> Result<State, String> {
    let mut y = case.initial;
    let s = &case.start;
    let p = &case.params;
    if s.kind == StartKind::Given {
        return Ok(y);
    }
    let c = p.clearance;
    let wn = p.natural_frequency();
    let (radius, speed) = match s.kind {
        StartKind::Given => unreachable!(),
        StartKind::Race => (s.radius.unwrap_or(1.0 + 1e-6 / c), 0.0),
        StartKind::Whirl => {
            let ratio = match s.ratio {
                Some(r) => r,
                None => backward_whirl_ratio(p).ok_or(
                    "start in whirl: the friction-driven backward whirl needs contact.mu > 0 \
(or give the ratio)",
                )?,
            };
            let radius = match s.radius {
                Some(r) => r,
                None => whirl_orbit_radius(p, ratio).ok_or_else(|| {
                    format!(
                        "start in whirl at ψ'/ω_n = {ratio}: the {} law has no circular whirl \
orbit there (give the radius)",
                        contact_law_name(p.contact_law)
                    )
                })?,
            };
            (radius, ratio * wn)
        }
    };
    if !(radius.is_finite() && radius >= 0.0 && speed.is_finite() && s.angle.is_finite()) {
        return Err(format!(
            "start: radius {radius} c, whirl {} ω_n, angle {} rad: need finite values, radius ≥ 0",
            speed / wn,
            s.angle
        ));
    }
    let (sin, cos) = s.angle.sin_cos();
    let centre = [
        p.misalignment[0] + y[state::XB],
        p.misalignment[1] + y[state::YB],
    ];
    let r = radius * c;
    y[state::X] = centre[0] + r * cos;
    y[state::Y] = centre[1] + r * sin;
    // ψ' = (p × v_rel)/r²: moving along t = (−sin, cos) at r ψ', relative to the bearing
    y[state::VX] = y[state::VXB] - r * speed * sin;
    y[state::VY] = y[state::VYB] + r * speed * cos;
    Ok(y)
}

impl Case {
    /// η = Ω/ω_n of the constant drive speed.
    pub fn eta(&self) -> f64 {
        self.inputs.drive_speed.value / self.params.natural_frequency()
    }

    /// Set the constant drive speed from η.
    pub fn set_eta(&mut self, eta: f64) {
        self.set_drive_speed(self.params.drive_speed_for(eta));
    }

    /// Set the constant drive speed Ω (rad/s); in torque mode also the spin state's start.
    pub fn set_drive_speed(&mut self, omega: f64) {
        self.inputs.drive_speed = Ramp::constant(omega);
        if self.params.drive_mode == DriveMode::Torque {
            self.initial[state::OMEGA] = omega;
        }
    }

    /// Forcing period 2π/Ω (s) of the constant drive speed.
    pub fn forcing_period(&self) -> f64 {
        TAU / self.inputs.drive_speed.value
    }

    /// Run the case in torque mode (`drive.mode = torque`) with the constant drive torque
    /// `torque` (N m), the spin state `rotor.Omega` starting at the drive speed Ω (which
    /// then is the initial spin only: η and the forcing period of the case are the start's).
    pub fn set_torque_mode(&mut self, torque: f64) {
        self.params.drive_mode = DriveMode::Torque;
        self.inputs.drive_torque = Ramp::constant(torque);
        self.set_drive_speed(self.inputs.drive_speed.value);
    }

    /// A simulation from the initial state at t = 0, the rotor placed by `start`
    /// ([`placed_initial`]; Err where that start does not exist, see [`Case::check_start`]).
    pub fn start(&self) -> Result<Simulation, StartError> {
        let y = placed_initial(self).map_err(StartError::Placement)?;
        Simulation::new(self.params, self.inputs, self.settings, 0.0, y).map_err(StartError::Setup)
    }

    /// Whether `start` can place the rotor with these parameters (the message says why not).
    pub fn check_start(&self) -> Result<State, String> {
        placed_initial(self)
    }

    /// Set a parameter (or `eta`) by its FMU variable name, SI units.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), String> {
        if name == "eta" || name == "nd.eta" {
            self.set_eta(value);
            return Ok(());
        }
        if name == "drive.Omega" {
            self.set_drive_speed(value);
            return Ok(());
        }
        if let Some(result) = self.set_start(name, value) {
            return result;
        }
        let eta = self.eta();
        let entry = PARAMETERS.iter().find(|p| p.name == name).ok_or_else(|| {
            format!(
                "unknown parameter {name:?}; known: eta, drive.Omega, {}",
                names()
            )
        })?;
        entry.set(&mut self.params, value);
        // η stays what it was when ω_n changes (rotor.m, amb.k): the sweep variable is η.
        if name == "rotor.m" || name == "amb.k" {
            self.set_eta(eta);
        }
        self.params.validate().map_err(|e| e.to_string())
    }

    /// Set one of the start's or the section's settings of [`START_NAMES`] (None: `name` is
    /// not one of them). `start.ratio`, `start.radius` and `start.angle` need a start in whirl
    /// or on the race (the ratio: in whirl only).
    fn set_start(&mut self, name: &str, value: f64) -> Option<Result<(), String>> {
        let finite = |v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(format!("{name} = {v}: must be finite"))
            }
        };
        let kind = self.start.kind;
        let needs = |ok: bool, what: &str| {
            if ok {
                Ok(())
            } else {
                Err(format!("{name}: needs a start {what} (--start)"))
            }
        };
        let result = match name {
            "section.phase" => finite(value).map(|_| self.section_phase = value),
            "rotor.theta" => finite(value).map(|_| self.initial[state::THETA] = value),
            "start.ratio" => needs(kind == StartKind::Whirl, "in whirl")
                .and(finite(value))
                .map(|_| self.start.ratio = Some(value)),
            "start.radius" => needs(kind != StartKind::Given, "on the race or in whirl")
                .and(finite(value))
                .map(|_| self.start.radius = Some(value)),
            "start.angle" => needs(kind != StartKind::Given, "on the race or in whirl")
                .and(finite(value))
                .map(|_| self.start.angle = value),
            _ => return None,
        };
        Some(result)
    }

    /// Read a parameter (or `eta`, or one of [`START_NAMES`]) by name; the start's ratio and
    /// radius as placed ([`placed_initial`]'s defaults resolved).
    pub fn get(&self, name: &str) -> Option<f64> {
        match name {
            "eta" | "nd.eta" => Some(self.eta()),
            "drive.Omega" => Some(self.inputs.drive_speed.value),
            "section.phase" => Some(self.section_phase),
            "rotor.theta" => Some(self.initial[state::THETA]),
            "start.angle" => Some(self.start.angle),
            "start.ratio" | "start.radius" => {
                let y = placed_initial(self).ok()?;
                let p = &self.params;
                let rel = [
                    y[state::X] - p.misalignment[0] - y[state::XB],
                    y[state::Y] - p.misalignment[1] - y[state::YB],
                ];
                let v = [y[state::VX] - y[state::VXB], y[state::VY] - y[state::VYB]];
                let r2 = rel[0] * rel[0] + rel[1] * rel[1];
                Some(if name == "start.radius" {
                    r2.sqrt() / p.clearance
                } else if r2 > 0.0 {
                    (rel[0] * v[1] - rel[1] * v[0]) / r2 / p.natural_frequency()
                } else {
                    0.0
                })
            }
            _ => PARAMETERS
                .iter()
                .find(|p| p.name == name)
                .map(|p| p.get(&self.params)),
        }
    }
}

/// A real parameter that studies can set or sweep: a Real parameter row of the FMU's
/// variable table ([`rotor_aux_bearing::interface::real_parameters`]).
pub struct ParameterEntry {
    /// FMU variable name (docs/interface.md).
    pub name: &'static str,
    /// The row's unit as the studies print it (`kg m^2` for the table's `kg.m2`).
    pub unit: &'static str,
    field: fn(&mut Parameters) -> &mut f64,
}

impl ParameterEntry {
    pub fn set(&self, p: &mut Parameters, value: f64) {
        *(self.field)(p) = value;
    }

    pub fn get(&self, p: &Parameters) -> f64 {
        *(self.field)(&mut { *p })
    }
}

/// An FMI unit as text for people: `kg.m2` is `kg m^2`, `N/m1.5` is `N/m^1.5`.
pub fn display_unit(unit: &str) -> String {
    let mut out = String::new();
    let mut previous = ' ';
    for c in unit.chars() {
        match c {
            '.' if previous.is_ascii_alphabetic() => out.push(' '),
            d if d.is_ascii_digit() && previous.is_ascii_alphabetic() => {
                out.push('^');
                out.push(d);
            }
            other => out.push(other),
        }
        previous = c;
    }
    out
}

/// Every Real parameter of the FMU's table, in table order (the enumerations are not
/// sweepable).
pub static PARAMETERS: std::sync::LazyLock<Vec<ParameterEntry>> = std::sync::LazyLock::new(|| {
    rotor_aux_bearing::interface::real_parameters()
        .map(|(v, field)| ParameterEntry {
            name: v.name,
            unit: Box::leak(display_unit(v.unit.unwrap_or("1")).into_boxed_str()),
            field,
        })
        .collect()
});

/// The settings of a run's start and section that studies can set or sweep besides the
/// parameters (nondimensional where noted): `start.ratio` (ψ'/ω_n of a start in whirl),
/// `start.radius` (r/c from the bearing centre), `start.angle` (rad), `rotor.theta` (the
/// unbalance phase at the start, rad), `section.phase` (θ0 of the section, rad).
pub const START_NAMES: [&str; 5] = [
    "start.ratio",
    "start.radius",
    "start.angle",
    "rotor.theta",
    "section.phase",
];

fn names() -> String {
    PARAMETERS
        .iter()
        .map(|p| p.name)
        .chain(START_NAMES)
        .collect::<Vec<_>>()
        .join(", ")
}

/// The code of the item of `enumeration` named `text` (or given by its code), or the refusal
/// `race.motion "spin": expected fixed or rotating (or 1, 2)` for the variable `variable`.
pub fn code_named(variable: &str, enumeration: &Enumeration, text: &str) -> Result<i32, String> {
    let items = enumeration.items;
    items
        .iter()
        .find(|(name, code, _)| *name == text || code.to_string() == text)
        .map(|(_, code, _)| *code)
        .ok_or_else(|| {
            let names: Vec<&str> = items.iter().map(|i| i.0).collect();
            let codes: Vec<String> = items.iter().map(|i| i.1.to_string()).collect();
            format!(
                "{variable} {text:?}: expected {} (or {})",
                names.join(" or "),
                codes.join(", ")
            )
        })
}

/// An enumeration value by its FMU item name or code (see [`code_named`]).
pub fn named<E: Enumerated>(variable: &str, text: &str) -> Result<E, String> {
    code_named(variable, &E::ENUMERATION, text).map(|code| E::from_code(code).expect("a code of E"))
}

/// The contact law by its docs/interface.md enumeration name.
pub fn contact_law_named(name: &str) -> Result<ContactLaw, String> {
    named("contact.law", name)
}

/// The mount by its docs/interface.md enumeration name.
pub fn mount_named(name: &str) -> Result<Mount, String> {
    named("bearing.mount", name)
}

/// The race's motion by its FMU enumeration name (`race.motion`: fixed = 1, rotating = 2).
pub fn race_motion_named(name: &str) -> Result<RaceModel, String> {
    named("race.motion", name)
}

/// The friction law by its FMU enumeration name (`contact.frictionModel`: regularised = 1,
/// stickSlip = 2).
pub fn friction_model_named(name: &str) -> Result<FrictionModel, String> {
    named("contact.frictionModel", name)
}

/// The FMU enumeration name of the race's motion.
pub fn race_motion_name(model: RaceModel) -> &'static str {
    model.name()
}

/// The FMU enumeration name of the friction law.
pub fn friction_model_name(model: FrictionModel) -> &'static str {
    model.name()
}

/// A short label of the contact law for file contents (its FMU enumeration name).
pub fn contact_law_name(law: ContactLaw) -> &'static str {
    law.name()
}

/// The first time ≥ `t` at which the unbalance phase θ is a multiple of 2π, for the constant
/// drive speed `omega` (rad/s), given θ at `t`: the stroboscopic (Poincaré) section is θ ≡ 0.
pub fn next_section_time(t: f64, theta: f64, omega: f64) -> f64 {
    next_section_time_at(t, theta, omega, 0.0)
}

/// The first time ≥ `t` at which θ ≡ `phase` (mod 2π): the section of phase θ0 = `phase`.
pub fn next_section_time_at(t: f64, theta: f64, omega: f64, phase: f64) -> f64 {
    let theta = theta - phase;
    let phase = theta.rem_euclid(TAU);
    let to_go = if phase < 1e-12 * TAU || TAU - phase < 1e-12 * TAU {
        0.0
    } else {
        TAU - phase
    };
    t + to_go / omega
}
