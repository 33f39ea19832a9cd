//! Model parameters (docs/model.md section 3) with their defaults and validation.

/// Normal contact law between rotor and auxiliary-bearing race.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactLaw {
    /// N = kc δ.
    PiecewiseLinear,
    /// N = kH δ^{3/2} (1 + 3/2 α δ'), clamped at 0 (Hunt–Crossley damping).
    Hertz,
}

/// How the auxiliary bearing sits in the housing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mount {
    /// Rigid: the bearing centre stays at the misalignment offset.
    Fixed,
    /// On a spring–damper (k2, d2) with the bearing mass mb.
    Compliant,
}

/// The auxiliary bearing's inner race (docs/model.md section 8.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RaceModel {
    /// The race stands still (ω_r ≡ 0), as in the paper.
    Fixed,
    /// The race turns at ω_r (a state), J ω_r' = R_r f - T_d(ω_r).
    Rotating,
}

/// The tangential law of the contact (docs/model.md sections 2 and 8.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrictionModel {
    /// μ N clamp(v_s / v_ε, -1, 1).
    Regularised,
    /// Coulomb friction with sticking as a contact mode; the transitions are located events.
    StickSlip,
}

/// How the rotor's spin Ω is set (docs/model.md section 8.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DriveMode {
    /// Ω is prescribed by the input `drive.Omega` (a ramp), as in the paper.
    Speed,
    /// Ω is a state, (I_p + m e²) Ω' - m e (x'' sin θ - y'' cos θ) = T - R f - m g e cos θ,
    /// driven by the input torque `drive.torque` and the friction's torque.
    Torque,
}

/// Every physical parameter, SI units. Field docs give the FMU variable name.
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
    /// `rotor.R`: rotor radius at the contact R (m); slip velocity v_t + R Ω.
    pub contact_radius: f64,
    /// `amb.k`: AMB stiffness k1 (N/m).
    pub amb_stiffness: f64,
    /// `amb.d`: AMB damping d1 (N s/m).
    pub amb_damping: f64,
    /// `clearance`: radial clearance c between rotor and race (m).
    pub clearance: f64,
    /// `gravity`: g (m/s²), acting in -y; 0 as in the paper.
    pub gravity: f64,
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
    /// `drive.mode`.
    pub drive_mode: DriveMode,
}

impl Default for Parameters {
    fn default() -> Self {
        Parameters {
            mass: 3.36,
            polar_inertia: 0.001,
            transverse_inertia: 0.017,
            eccentricity: 2.92e-5,
            contact_radius: 9.7e-3,
            amb_stiffness: 2.467e6,
            amb_damping: 100.0,
            clearance: 3.0e-4,
            gravity: 0.0,
            contact_law: ContactLaw::Hertz,
            linear_stiffness: 1.0e7,
            hertz_stiffness: 2.4e9,
            hunt_crossley_alpha: 5.0,
            friction_coefficient: 0.015,
            slip_regularisation: 1.0e-3,
            mount: Mount::Fixed,
            bearing_mass: 0.069,
            mount_stiffness: 1.0e7,
            mount_damping: 500.0,
            misalignment: [0.0, 0.0],
            friction_model: FrictionModel::StickSlip,
            race_model: RaceModel::Fixed,
            race_inertia: 2.0e-6,
            race_drag_viscous: 1.0e-7,
            race_drag_coulomb: 5.0e-4,
            drive_mode: DriveMode::Speed,
        }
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

enum Bound {
    Positive,
    NonNegative,
    Finite,
}

fn check(name: &'static str, value: f64, bound: Bound) -> Result<(), ParameterError> {
    let fail = |reason| {
        Err(ParameterError {
            name,
            value,
            reason,
        })
    };
    if !value.is_finite() {
        return fail("must be a finite number");
    }
    match bound {
        Bound::Positive if value <= 0.0 => fail("must be positive"),
        Bound::NonNegative if value < 0.0 => fail("must not be negative"),
        _ => Ok(()),
    }
}

impl Parameters {
    /// Reject impossible values; the error names the parameter and its value.
    pub fn validate(&self) -> Result<(), ParameterError> {
        use Bound::*;
        check("rotor.m", self.mass, Positive)?;
        check("rotor.Ip", self.polar_inertia, Positive)?;
        check("rotor.It", self.transverse_inertia, Positive)?;
        check("rotor.e", self.eccentricity, NonNegative)?;
        check("rotor.R", self.contact_radius, NonNegative)?;
        check("amb.k", self.amb_stiffness, Positive)?;
        check("amb.d", self.amb_damping, NonNegative)?;
        check("clearance", self.clearance, Positive)?;
        check("gravity", self.gravity, Finite)?;
        check("contact.kc", self.linear_stiffness, Positive)?;
        check("contact.kH", self.hertz_stiffness, Positive)?;
        check("contact.alpha", self.hunt_crossley_alpha, NonNegative)?;
        check("contact.mu", self.friction_coefficient, NonNegative)?;
        check("contact.vSlip", self.slip_regularisation, Positive)?;
        check("bearing.m", self.bearing_mass, Positive)?;
        check("bearing.k", self.mount_stiffness, Positive)?;
        check("bearing.d", self.mount_damping, NonNegative)?;
        check("bearing.xs", self.misalignment[0], Finite)?;
        check("bearing.ys", self.misalignment[1], Finite)?;
        check("race.J", self.race_inertia, Positive)?;
        check("race.dragViscous", self.race_drag_viscous, NonNegative)?;
        check("race.dragCoulomb", self.race_drag_coulomb, NonNegative)?;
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

    /// Drive speed Ω for a frequency ratio η = Ω/ω_n.
    pub fn drive_speed_for(&self, eta: f64) -> f64 {
        eta * self.natural_frequency()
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
