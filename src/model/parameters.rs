//! Model parameters (docs/model.md section 3) and the enumerations they choose from. Their
//! defaults, bounds and codes are the variable table's rows ([`crate::interface`]): one
//! declaration each.

use model_description::{enumeration, Placeholder};

use super::actuator::{Actuator, AmbModel};

// One line per enumeration: its Rust enum, FMI type, codes, names and descriptions.
enumeration! {
    /// Normal contact law between rotor and auxiliary-bearing race: N = kc δ, or
    /// N = kH δ^{3/2} (1 + 3/2 α δ') clamped at 0 (Hunt–Crossley damping).
    pub enum ContactLaw: "RotorAuxBearing.ContactLaw", "Normal-force law of the rotor-bearing contact" { PiecewiseLinear = 1, "linear", "Piecewise linear: N = kc delta"; Hertz = 2, "hertz", "Hertz with Hunt-Crossley damping: N = kH delta^1.5 (1 + 1.5 alpha delta')"; }
    /// How the auxiliary bearing sits in the housing: rigid, the bearing centre at the
    /// misalignment offset, or on a spring–damper (k2, d2) with the bearing mass mb.
    pub enum Mount: "RotorAuxBearing.BearingMount", "How the auxiliary bearing is mounted" { Fixed = 1, "fixed", "Rigid: the bearing centre does not move"; Compliant = 2, "compliant", "Mass on a spring-damper (bearing.m, bearing.k, bearing.d)"; }
    /// The auxiliary bearing's inner race (docs/model.md section 8.1): standing still
    /// (ω_r ≡ 0, as in the paper) or turning at the state ω_r, J ω_r' = R_r f - T_d(ω_r).
    pub enum RaceModel: "RotorAuxBearing.RaceModel", "Whether the auxiliary bearing's inner race turns" { Fixed = 1, "fixed", "The race stands still"; Rotating = 2, "rotating", "The race spins at race.omega: J omega_r' = R_r f - T_d(omega_r)"; }
    /// The tangential law of the contact (docs/model.md sections 2 and 8.2): μ N
    /// clamp(v_s / v_ε, -1, 1), or Coulomb friction with sticking as a contact mode whose
    /// transitions are located events.
    pub enum FrictionModel: "RotorAuxBearing.FrictionModel", "Tangential law of the rotor-race contact" { Regularised = 1, "regularised", "mu N clamp(v_s / contact.vSlip, -1, 1)"; StickSlip = 2, "stickSlip", "Coulomb friction with sticking as a contact mode (located stick and slip events)"; }
    /// How the rotor's spin Ω is set (docs/model.md section 8.3): prescribed by the input
    /// `drive.Omega` (a ramp, as in the paper), or a state, (I_p + m e²) Ω' - m e (x'' sin θ -
    /// y'' cos θ) = T - R f - m g e cos θ, driven by the input torque `drive.torque` and the
    /// friction's torque.
    pub enum DriveMode: "RotorAuxBearing.DriveMode", "How the rotor's spin Omega is set" { Speed = 1, "speed", "Prescribed by the input drive.Omega"; Torque = 2, "torque", "A state (rotor.Omega) driven by the input drive.torque and the friction torque"; }
}

/// Declares [`Parameters`] and `Parameters::BLANK`, every field at its
/// [`Placeholder`] (NaN, the first enumeration item), which [`Default`] overwrites with the
/// start values of the variable table's rows.
macro_rules! parameters {
    ($(#[$m:meta])* pub struct $name:ident { $($(#[$fm:meta])* pub $field:ident: $ty:ty,)* }) => {
        $(#[$m])*
        pub struct $name { $($(#[$fm])* pub $field: $ty,)* }

        impl $name {
            /// Every field at its placeholder, before the table's start values are written.
            pub const BLANK: $name = $name { $($field: <$ty as Placeholder>::PLACEHOLDER,)* };
        }
    };
}

parameters! {
/// Every physical parameter, SI units. Field docs give the FMU variable name; the defaults,
/// bounds and codes are the variable table's rows ([`crate::interface`]).
///
/// What belongs to the one auxiliary bearing is its own struct, [`BearingParameters`] (field
/// `bearing`), the per-bearing component that the two-plane model uses twice
/// (docs/architecture.md, docs/model.md section 3). `Parameters` dereferences to it, so that the
/// planar model reads `params.clearance` as before.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Parameters {
    /// `rotor.m`: rotor mass m (kg).
    pub mass: f64,
    /// `rotor.Ip`: polar moment of inertia I_p about the mass centre (kg m², Table 1); the
    /// spin's inertia in torque mode (docs/model.md 8.3) and in the energy ½ I_p Ω².
    pub polar_inertia: f64,
    /// `rotor.It`: transverse moment of inertia (kg m², Table 1). Unused: the model is planar
    /// with the gyroscopic effect neglected, as in the paper.
    pub transverse_inertia: f64,
    /// `rotor.e`: unbalance eccentricity e (m).
    pub eccentricity: f64,
    /// `amb.k`: AMB stiffness k1 (N/m).
    pub amb_stiffness: f64,
    /// `amb.d`: AMB damping d1 (N s/m).
    pub amb_damping: f64,
    /// `gravity`: g (m/s²), acting in -y; 0 as in the paper.
    pub gravity: f64,
    /// The auxiliary bearing: clearance, contact and friction laws, journal radius,
    /// misalignment, mount and race.
    pub bearing: BearingParameters,
    /// `drive.mode`.
    pub drive_mode: DriveMode,
    /// `amb.actuator`: the spring–damper (`amb.k`, `amb.d`) or the current-driven actuator.
    pub amb_model: AmbModel,
    /// `amb.forceLaw`, `amb.ka`, `amb.i0`, `amb.g0`, `amb.iMax`, `amb.bandwidth`,
    /// `amb.slewRate`: the actuator of both axes (docs/actuator.md).
    pub actuator: Actuator,
}
}

parameters! {
/// One auxiliary bearing and its contact with the rotor (docs/model.md sections 2, 3 and 8.1,
/// 8.2): everything of the contact that is not the rotor's. The planar model has one (the
/// variable names below), the two-plane model one per bearing (`bearingA.*`, `bearingB.*`).
/// The contact functions of [`super::contact`] take it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BearingParameters {
    /// `rotor.R`: rotor (journal) radius at the contact R (m); slip velocity v_t + R Ω.
    pub contact_radius: f64,
    /// `clearance`: radial clearance c between rotor and race (m).
    pub clearance: f64,
    /// `contact.law`.
    pub contact_law: ContactLaw,
    /// `contact.kc`: piecewise-linear contact stiffness kc (N/m).
    pub linear_stiffness: f64,
    /// `contact.kH`: Hertz stiffness kH (N/m^1.5).
    pub hertz_stiffness: f64,
    /// `contact.alpha`: Hunt–Crossley damping α (s/m).
    pub hunt_crossley_alpha: f64,
    /// `contact.mu`: Coulomb friction coefficient μ (1).
    pub friction_coefficient: f64,
    /// `contact.vSlip`: slip speed below which friction ramps linearly to zero (m/s), so that
    /// the right-hand side stays finite at zero slip.
    pub slip_regularisation: f64,
    /// `bearing.mount`.
    pub mount: Mount,
    /// `bearing.m`: bearing mass mb (kg), compliant mount only.
    pub bearing_mass: f64,
    /// `bearing.k`: mount stiffness k2 (N/m), compliant mount only.
    pub mount_stiffness: f64,
    /// `bearing.d`: mount damping d2 (N s/m), compliant mount only.
    pub mount_damping: f64,
    /// `bearing.xs`, `bearing.ys`: misalignment of the bearing centre (m).
    pub misalignment: [f64; 2],
    /// `contact.frictionModel`.
    pub friction_model: FrictionModel,
    /// `race.motion`.
    pub race_model: RaceModel,
    /// `race.J`: polar inertia J of the race about the bearing centre (kg m²).
    pub race_inertia: f64,
    /// `race.dragViscous`: viscous drag b of the race's ball bearing (N m s/rad).
    pub race_drag_viscous: f64,
    /// `race.dragCoulomb`: Coulomb drag T_c of the race's ball bearing (N m).
    pub race_drag_coulomb: f64,
}
}

impl Placeholder for BearingParameters {
    const PLACEHOLDER: Self = BearingParameters::BLANK;
}

/// The planar model reads and writes its bearing's fields as its own (`params.clearance`):
/// the planar code and the variable table did not change when the bearing became a struct.
impl std::ops::Deref for Parameters {
    type Target = BearingParameters;
    fn deref(&self) -> &BearingParameters {
        &self.bearing
    }
}

impl std::ops::DerefMut for Parameters {
    fn deref_mut(&mut self) -> &mut BearingParameters {
        &mut self.bearing
    }
}

impl Default for Parameters {
    /// The start values of the variable table's rows (docs/model.md section 3).
    fn default() -> Self {
        crate::interface::default_parameters()
    }
}

/// A parameter with an impossible value.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterError {
    /// The FMU variable name of the parameter.
    pub name: &'static str,
    pub value: f64,
    pub reason: &'static str,
}

impl std::fmt::Display for ParameterError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "parameter {} = {}: {}",
            self.name, self.value, self.reason
        )
    }
}

impl std::error::Error for ParameterError {}

impl Parameters {
    /// Reject impossible values (outside a row's bounds, or not finite); the error names the
    /// parameter and its value.
    /// With `amb.actuator = currents` also the actuator's own checks
    /// ([`Actuator::validate`]): i0 below iMax, and g0 beyond the clearance plus the
    /// misalignment (the rotor meets the auxiliary bearing first).
    pub fn validate(&self) -> Result<(), ParameterError> {
        crate::interface::validate_parameters(self)?;
        if self.amb_model == AmbModel::Currents {
            self.actuator
                .validate(self.gap_floor())
                .map_err(|refusal| {
                    let name = crate::interface::amb_parameter_name(refusal.field);
                    ParameterError {
                        name,
                        value: refusal.value,
                        reason: refusal.reason,
                    }
                })?;
        }
        Ok(())
    }

    /// ω_n = √(k1/m), rad/s.
    pub fn natural_frequency(&self) -> f64 {
        (self.amb_stiffness / self.mass).sqrt()
    }

    /// ζ = d1 / (2√(k1 m)).
    pub fn damping_ratio(&self) -> f64 {
        self.amb_damping / (2.0 * (self.amb_stiffness * self.mass).sqrt())
    }

    /// Drive speed Ω for a frequency ratio η = Ω/ω_n.
    pub fn drive_speed_for(&self, eta: f64) -> f64 {
        eta * self.natural_frequency()
    }
}

impl BearingParameters {
    /// c + |misalignment| (m): how far the rotor's axis gets from the magnets' centre before it
    /// meets this bearing, the floor of the actuator's air gap g0 (`Actuator::validate`).
    pub fn gap_floor(&self) -> f64 {
        let [xs, ys] = self.misalignment;
        self.clearance + xs.hypot(ys)
    }

    /// R_r = R + c: the radius at which the rotor touches the race (m).
    pub fn race_radius(&self) -> f64 {
        self.contact_radius + self.clearance
    }

    /// The race's drag torque T_d = b ω_r + T_c sgn(ω_r) (N m), with sgn regularised like the
    /// friction: clamp(R_r ω_r / v_ε, -1, 1) (docs/model.md section 8.1).
    pub fn race_drag(&self, race_speed: f64) -> f64 {
        let ramp = (self.race_radius() * race_speed / self.slip_regularisation).clamp(-1.0, 1.0);
        self.race_drag_viscous * race_speed + self.race_drag_coulomb * ramp
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derived_quantities_match_model_md_section_3() {
        // docs/model.md §3: ω_n = 856.870 rad/s, ζ = 0.0173666 (printed to 6 significant digits).
        let p = Parameters::default();
        assert!((p.natural_frequency() - 856.870).abs() < 5e-4);
        assert!((p.damping_ratio() - 0.0173666).abs() < 5e-8);
    }

    #[test]
    fn defaults_are_valid() {
        assert_eq!(Parameters::default().validate(), Ok(()));
    }

    /// Every field has a table row that gives its default: none keeps its NaN placeholder.
    #[test]
    fn every_field_has_a_default() {
        let text = format!("{:?}", Parameters::default());
        assert!(!text.contains("NaN"), "{text}");
    }

    #[test]
    fn impossible_values_are_rejected_by_name() {
        type Spoil = fn(&mut Parameters);
        let cases: [(Spoil, &str); 8] = [
            (|p| p.mass = 0.0, "rotor.m"),
            (|p| p.mass = f64::NAN, "rotor.m"),
            (|p| p.clearance = -1e-4, "clearance"),
            (|p| p.hertz_stiffness = 0.0, "contact.kH"),
            (|p| p.linear_stiffness = -1.0, "contact.kc"),
            (|p| p.amb_damping = -1.0, "amb.d"),
            (|p| p.friction_coefficient = -0.1, "contact.mu"),
            (|p| p.misalignment[1] = f64::INFINITY, "bearing.ys"),
        ];
        for (spoil, name) in cases {
            let mut p = Parameters::default();
            spoil(&mut p);
            let err = p.validate().expect_err(name);
            assert_eq!(err.name, name);
            assert!(err.to_string().contains(name), "{err}");
        }
    }
}
