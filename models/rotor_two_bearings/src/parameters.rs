//! The two-plane rotor's parameters and their defaults (docs/two-planes.md section 3), and the
//! check that rejects impossible values by their FMU variable names.

use rotor_aux_bearing::model::actuator::{self, Actuator, AmbModel, Field};
use rotor_aux_bearing::model::{BearingParameters, DriveMode, FrictionModel};

/// One active magnetic bearing: its station on the rotor axis and its spring–damper, the same
/// in x and y (docs/two-planes.md section 2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Amb {
    /// `ambA.z` / `ambB.z`: axial station z_j from the mass centre's plane (m).
    pub z: f64,
    /// `ambA.k` / `ambB.k`: stiffness k_j (N/m).
    pub stiffness: f64,
    /// `ambA.d` / `ambB.d`: damping d_j (N s/m).
    pub damping: f64,
    /// `ambA.active` / `ambB.active`: the spring–damper acts (false: the AMB has failed; its
    /// external force input still acts, as in the planar model).
    pub active: bool,
    /// `ambA.ka`, `ambA.i0`, … (`ambB.*`) and `amb.forceLaw`: the current-driven actuator of
    /// each axis (the planar component `rotor_aux_bearing::model::actuator`), acting instead
    /// of the spring–damper when [`Parameters::amb_model`] is `Currents` (docs/two-planes.md
    /// section 11).
    pub actuator: Actuator,
}

/// The actuator defaults per AMB (docs/two-planes.md section 11, MODEL.md section 10): the
/// planar `actuator::PLANAR` with half its k_a, so that each AMB has half the planar k_i and
/// k_s (100 N/A, 4.1667e5 N/m; 250 N at the current limit, centred).
pub const ACTUATOR: Actuator = Actuator {
    force_constant: 3.6e-6,
    ..actuator::PLANAR
};

/// One auxiliary (touchdown) bearing: where it sits on the axis, and the bearing itself, the
/// planar model's per-bearing component ([`BearingParameters`]: clearance, contact law and
/// friction, journal radius R, misalignment, mount, race; docs/two-planes.md section 3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AuxBearing {
    /// `bearingA.z` / `bearingB.z`: axial station z_k (m).
    pub z: f64,
    /// `bearingA.clearance`, `bearingA.kH`, … (`bearingB.*`): the bearing's own parameters.
    pub params: BearingParameters,
}

/// Index of AMB or bearing A (the end at negative z) in the arrays below.
pub const A: usize = 0;
/// Index of AMB or bearing B (the end at positive z).
pub const B: usize = 1;

/// Every physical parameter of the two-plane rotor, SI units; field docs give the FMU variable
/// name (INTERFACE.md, "The two-plane FMU").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Parameters {
    /// `rotor.m`: mass m (kg).
    pub mass: f64,
    /// `rotor.e`: static unbalance, the mass centre's distance e from the geometric axis (m).
    pub eccentricity: f64,
    /// `rotor.Ip`: polar moment of inertia I_p (kg m²).
    pub polar_inertia: f64,
    /// `rotor.It`: transverse moment of inertia I_t about the mass centre (kg m²).
    pub transverse_inertia: f64,
    /// `rotor.chi`: couple unbalance, the angle χ between the principal and the geometric axis
    /// (rad).
    pub couple_angle: f64,
    /// `rotor.phiChi`: the phase φ_χ of the couple unbalance ahead of the static one (rad).
    pub couple_phase: f64,
    /// `ambA.*`, `ambB.*`.
    pub amb: [Amb; 2],
    /// `bearingA.*`, `bearingB.*`.
    pub bearing: [AuxBearing; 2],
    /// `gravity`: g (m/s²) in −y, acting at the mass centre.
    pub gravity: f64,
    /// `drive.mode`: the spin prescribed (speed) or a state driven by `drive.torque` and the
    /// friction torques (torque; docs/two-planes.md section 2).
    pub drive_mode: DriveMode,
    /// `amb.actuator`: both AMBs are spring–dampers or current-driven actuators
    /// (docs/two-planes.md section 11).
    pub amb_model: AmbModel,
}

impl Default for Parameters {
    /// The defaults of docs/two-planes.md section 3 (the paper's Table 1 where it has them).
    fn default() -> Self {
        let mut planar_bearing = rotor_aux_bearing::model::Parameters::default().bearing;
        // *Assumed*: the regularised friction by default (the planar default is the
        // stick–slip law, which the two-plane rotor has too: docs/two-planes.md section 6),
        // so that the FMU's first version keeps its behaviour.
        planar_bearing.friction_model = FrictionModel::Regularised;
        Parameters {
            // Table 1.
            mass: 3.36,
            // Table 1.
            eccentricity: 2.92e-5,
            // Table 1.
            polar_inertia: 0.001,
            // Table 1.
            transverse_inertia: 0.017,
            // Couple unbalance off by default.
            couple_angle: 0.0,
            couple_phase: 0.0,
            amb: [
                Amb {
                    // *Assumed*: a 0.24 m rotor (I_t and m of a cylinder), AMBs at ±0.10 m.
                    z: -0.10,
                    // *Assumed*: half the paper's k1 = 2.467e6 N/m and d1 = 100 N s/m, so that
                    // the cylindrical mode keeps the planar ω_n.
                    stiffness: 1.2335e6,
                    damping: 50.0,
                    active: true,
                    actuator: ACTUATOR,
                },
                Amb {
                    // *Assumed*, as AMB A.
                    z: 0.10,
                    stiffness: 1.2335e6,
                    damping: 50.0,
                    active: true,
                    actuator: ACTUATOR,
                },
            ],
            // Each bearing is one SKF 6004 with the planar model's defaults (its variable
            // table's start values: Table 1's clearance, kH, α, μ, the assumed kc and R), but
            // the regularised friction.
            bearing: [
                AuxBearing {
                    // *Assumed*: outboard of the AMBs.
                    z: -0.12,
                    params: planar_bearing,
                },
                AuxBearing {
                    // *Assumed*, as bearing A.
                    z: 0.12,
                    params: planar_bearing,
                },
            ],
            // Off, as in the paper.
            gravity: 0.0,
            // The planar model's default.
            drive_mode: DriveMode::Speed,
            // The paper's ideal closed loop.
            amb_model: AmbModel::SpringDamper,
        }
    }
}

/// Why a parameter value is impossible.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Problem {
    /// NaN or infinite.
    NotFinite,
    /// Must be > 0.
    NotPositive,
    /// Must be ≥ 0.
    Negative,
    /// The station coincides with that of the named variable.
    SameStationAs(&'static str),
    /// An actuator parameter refused by `Actuator::validate`, with its reason.
    Actuator(&'static str),
}

/// A parameter with an impossible value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParameterError {
    /// The FMU variable name (INTERFACE.md), e.g. `ambA.z`.
    pub name: &'static str,
    pub value: f64,
    pub problem: Problem,
}

impl std::fmt::Display for ParameterError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "parameter {} = {}: ", self.name, self.value)?;
        match self.problem {
            Problem::NotFinite => write!(f, "must be finite"),
            Problem::NotPositive => write!(f, "must be > 0"),
            Problem::Negative => write!(f, "must be >= 0"),
            Problem::SameStationAs(other) => {
                write!(f, "the same station as {other}: the two planes must differ")
            }
            Problem::Actuator(reason) => write!(f, "{reason}"),
        }
    }
}

impl std::error::Error for ParameterError {}

/// The variable names of AMB j's fields: (z, k, d).
const AMB_NAMES: [[&str; 3]; 2] = [
    ["ambA.z", "ambA.k", "ambA.d"],
    ["ambB.z", "ambB.k", "ambB.d"],
];
/// The variable names of AMB j's actuator parameters, in the order of `actuator::Field`
/// (each ends with its `Field::suffix`, a unit test checks).
pub(crate) const ACTUATOR_NAMES: [[&str; 6]; 2] = [
    [
        "ambA.ka",
        "ambA.i0",
        "ambA.g0",
        "ambA.iMax",
        "ambA.bandwidth",
        "ambA.slewRate",
    ],
    [
        "ambB.ka",
        "ambB.i0",
        "ambB.g0",
        "ambB.iMax",
        "ambB.bandwidth",
        "ambB.slewRate",
    ],
];

/// The FMU variable name of AMB `j`'s actuator parameter `field`.
pub(crate) fn actuator_name(j: usize, field: Field) -> &'static str {
    ACTUATOR_NAMES[j][field as usize]
}

/// The variable names of bearing k's fields (INTERFACE.md, "The two-plane FMU"), in the order
/// of [`BearingNames`]'s fields.
const BEARING_NAMES: [BearingNames; 2] = [
    BearingNames {
        z: "bearingA.z",
        clearance: "bearingA.clearance",
        radius: "bearingA.R",
        misalignment: ["bearingA.xs", "bearingA.ys"],
        hertz: "bearingA.kH",
        linear: "bearingA.kc",
        alpha: "bearingA.alpha",
        mu: "bearingA.mu",
        mass: "bearingA.m",
        mount_stiffness: "bearingA.k",
        mount_damping: "bearingA.d",
        race_inertia: "bearingA.race.J",
        race_viscous: "bearingA.race.dragViscous",
        race_coulomb: "bearingA.race.dragCoulomb",
    },
    BearingNames {
        z: "bearingB.z",
        clearance: "bearingB.clearance",
        radius: "bearingB.R",
        misalignment: ["bearingB.xs", "bearingB.ys"],
        hertz: "bearingB.kH",
        linear: "bearingB.kc",
        alpha: "bearingB.alpha",
        mu: "bearingB.mu",
        mass: "bearingB.m",
        mount_stiffness: "bearingB.k",
        mount_damping: "bearingB.d",
        race_inertia: "bearingB.race.J",
        race_viscous: "bearingB.race.dragViscous",
        race_coulomb: "bearingB.race.dragCoulomb",
    },
];

/// The FMU variable names of one auxiliary bearing's parameters. The laws' choices and the
/// slip regularisation are one variable for both bearings (`contact.law`,
/// `contact.frictionModel`, `contact.vSlip`, `race.motion`, as in the planar FMU).
struct BearingNames {
    z: &'static str,
    clearance: &'static str,
    radius: &'static str,
    misalignment: [&'static str; 2],
    hertz: &'static str,
    linear: &'static str,
    alpha: &'static str,
    mu: &'static str,
    mass: &'static str,
    mount_stiffness: &'static str,
    mount_damping: &'static str,
    race_inertia: &'static str,
    race_viscous: &'static str,
    race_coulomb: &'static str,
}

/// The bounds of the planar variable table's rows (docs/interface.md), per bearing: c, kc,
/// kH, v_ε, m_b, k2, J > 0; R, α, μ, d2, b, T_c ≥ 0; the misalignment finite.
fn check_bearing(b: &BearingParameters, n: &BearingNames) -> Result<(), ParameterError> {
    use Rule::*;
    check(n.clearance, b.clearance, Positive)?;
    check(n.radius, b.contact_radius, NonNegative)?;
    check(n.misalignment[0], b.misalignment[0], Finite)?;
    check(n.misalignment[1], b.misalignment[1], Finite)?;
    check(n.hertz, b.hertz_stiffness, Positive)?;
    check(n.linear, b.linear_stiffness, Positive)?;
    check(n.alpha, b.hunt_crossley_alpha, NonNegative)?;
    check(n.mu, b.friction_coefficient, NonNegative)?;
    check("contact.vSlip", b.slip_regularisation, Positive)?;
    check(n.mass, b.bearing_mass, Positive)?;
    check(n.mount_stiffness, b.mount_stiffness, Positive)?;
    check(n.mount_damping, b.mount_damping, NonNegative)?;
    check(n.race_inertia, b.race_inertia, Positive)?;
    check(n.race_viscous, b.race_drag_viscous, NonNegative)?;
    check(n.race_coulomb, b.race_drag_coulomb, NonNegative)?;
    Ok(())
}

/// A value and the rule it must satisfy.
#[derive(Clone, Copy)]
enum Rule {
    Finite,
    Positive,
    NonNegative,
}

fn check(name: &'static str, value: f64, rule: Rule) -> Result<(), ParameterError> {
    let problem = if !value.is_finite() {
        Some(Problem::NotFinite)
    } else {
        match rule {
            Rule::Finite => None,
            Rule::Positive => (value <= 0.0).then_some(Problem::NotPositive),
            Rule::NonNegative => (value < 0.0).then_some(Problem::Negative),
        }
    };
    match problem {
        Some(problem) => Err(ParameterError {
            name,
            value,
            problem,
        }),
        None => Ok(()),
    }
}

impl Parameters {
    /// Reject impossible values: non-finite ones, m, I_p, I_t ≤ 0, e, χ, k or d < 0, a
    /// bearing's parameter outside the planar table's bounds, two AMBs or two bearings at one
    /// station. The first failure is returned, named by its FMU variable.
    pub fn validate(&self) -> Result<(), ParameterError> {
        check("rotor.m", self.mass, Rule::Positive)?;
        check("rotor.e", self.eccentricity, Rule::NonNegative)?;
        check("rotor.Ip", self.polar_inertia, Rule::Positive)?;
        check("rotor.It", self.transverse_inertia, Rule::Positive)?;
        check("rotor.chi", self.couple_angle, Rule::NonNegative)?;
        check("rotor.phiChi", self.couple_phase, Rule::Finite)?;
        check("gravity", self.gravity, Rule::Finite)?;
        for (amb, [z, k, d]) in self.amb.iter().zip(AMB_NAMES) {
            check(z, amb.z, Rule::Finite)?;
            check(k, amb.stiffness, Rule::NonNegative)?;
            check(d, amb.damping, Rule::NonNegative)?;
        }
        for (bearing, names) in self.bearing.iter().zip(&BEARING_NAMES) {
            check(names.z, bearing.z, Rule::Finite)?;
            check_bearing(&bearing.params, names)?;
        }
        if self.amb[A].z == self.amb[B].z {
            return Err(ParameterError {
                name: AMB_NAMES[B][0],
                value: self.amb[B].z,
                problem: Problem::SameStationAs(AMB_NAMES[A][0]),
            });
        }
        if self.bearing[A].z == self.bearing[B].z {
            return Err(ParameterError {
                name: BEARING_NAMES[B].z,
                value: self.bearing[B].z,
                problem: Problem::SameStationAs(BEARING_NAMES[A].z),
            });
        }
        if self.amb_model == AmbModel::Currents {
            let floor = self.gap_floor();
            for (j, amb) in self.amb.iter().enumerate() {
                amb.actuator
                    .validate(floor)
                    .map_err(|refusal| ParameterError {
                        name: actuator_name(j, refusal.field),
                        value: refusal.value,
                        problem: Problem::Actuator(refusal.reason),
                    })?;
            }
        }
        Ok(())
    }

    /// The air gap's floor of `Actuator::validate`: the largest auxiliary-bearing clearance
    /// plus its misalignment's magnitude (the rotor must meet an auxiliary bearing before a
    /// magnet; MODEL.md section 10).
    pub fn gap_floor(&self) -> f64 {
        self.bearing
            .iter()
            .map(|b| b.params.gap_floor())
            .fold(0.0, f64::max)
    }

    /// The AMBs are current-driven actuators (`amb.actuator = currents`).
    pub fn currents(&self) -> bool {
        self.amb_model == AmbModel::Currents
    }

    /// Σ k_j over the active AMBs (N/m): the cylindrical stiffness.
    pub fn translational_stiffness(&self) -> f64 {
        self.active_ambs().map(|a| a.stiffness).sum()
    }

    /// k_θ = Σ k_j z_j² over the active AMBs (N m/rad): the conical stiffness.
    pub fn tilt_stiffness(&self) -> f64 {
        self.active_ambs().map(|a| a.stiffness * a.z * a.z).sum()
    }

    /// c_θ = Σ d_j z_j² over the active AMBs (N m s/rad): the conical damping.
    pub fn tilt_damping(&self) -> f64 {
        self.active_ambs().map(|a| a.damping * a.z * a.z).sum()
    }

    /// The AMBs whose spring–damper acts: the active ones, with `amb.actuator =
    /// springDamper` (none with current-driven actuators).
    pub fn active_ambs(&self) -> impl Iterator<Item = &Amb> {
        let springs = !self.currents();
        self.amb.iter().filter(move |a| springs && a.active)
    }
}

#[cfg(test)]
mod tests;
