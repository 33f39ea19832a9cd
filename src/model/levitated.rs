//! The levitated start of a drop: the AMB's steady state without contact, exact for the
//! linear model (docs/model.md row 2). The rotor sits on the static sag
//! z_s = (F_x + i (F_y − m g)) / k1 plus the steady unbalance orbit z = H m e Ω² e^{iθ},
//! H = 1/(k1 − m Ω² + i d1 Ω); a compliant bearing rests at its own sag −m_b g / k2. Starting
//! there, the levitated phase has no transient (the AMB's damping ratio is about 0.02, so a
//! start at rest would ring for seconds).

use super::parameters::{Mount, Parameters};
use super::system::{state, Inputs, State};

/// The AMB's steady state without contact at the spin `omega` (SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LevitatedOrbit {
    /// The static sag: the orbit's centre (x, y), (F_x, F_y − m g) / k1.
    pub centre: [f64; 2],
    /// The unbalance orbit's radius |H| m e Ω², and the rotor's position and velocity on it
    /// at the unbalance phase θ.
    pub radius: f64,
    pub position: [f64; 2],
    pub velocity: [f64; 2],
    /// The bearing centre (a compliant bearing at its own static sag −m_b g / k2).
    pub bearing: [f64; 2],
    /// The largest distance of the orbit from the bearing centre: levitated if below c.
    pub reach: f64,
}

/// The steady orbit for `p`, the external AMB forces of `inputs`, the spin `omega` and the
/// unbalance phase `theta` now.
pub fn orbit(p: &Parameters, inputs: &Inputs, omega: f64, theta: f64) -> LevitatedOrbit {
    let (m, k, d) = (p.mass, p.amb_stiffness, p.amb_damping);
    let centre = [
        inputs.amb_force[0].value / k,
        (inputs.amb_force[1].value - m * p.gravity) / k,
    ];
    // u = H m e Ω² e^{iθ}, H = 1 / (k - m Ω² + i d Ω)
    let (re, im) = (k - m * omega * omega, d * omega);
    let h2 = re * re + im * im;
    let (hr, hi) = (re / h2, -im / h2);
    let f0 = m * p.eccentricity * omega * omega;
    let (c, s) = (theta.cos(), theta.sin());
    let (ux, uy) = (f0 * (hr * c - hi * s), f0 * (hr * s + hi * c));
    let bearing_sag = match p.mount {
        Mount::Fixed => 0.0,
        Mount::Compliant => -p.bearing_mass * p.gravity / p.mount_stiffness,
    };
    let bearing = [p.misalignment[0], p.misalignment[1] + bearing_sag];
    let radius = f0 / h2.sqrt();
    LevitatedOrbit {
        centre,
        radius,
        position: [centre[0] + ux, centre[1] + uy],
        velocity: [-omega * uy, omega * ux],
        bearing,
        reach: (centre[0] - bearing[0]).hypot(centre[1] - bearing[1]) + radius,
    }
}

/// Why there is no levitated start; each caller words it for its own flags or variables
/// (the Display text is the FMU's).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NoLevitatedStart {
    /// `amb.active` is false.
    AmbOff,
    /// The steady orbit at `omega` reaches the clearance `clearance` (or is not finite): the
    /// AMB does not hold the rotor clear.
    Reaches {
        orbit: LevitatedOrbit,
        omega: f64,
        clearance: f64,
    },
}

impl std::fmt::Display for NoLevitatedStart {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NoLevitatedStart::AmbOff => {
                write!(f, "amb.active = false: a levitated start needs the AMB on")
            }
            NoLevitatedStart::Reaches {
                orbit,
                omega,
                clearance,
            } => write!(
                f,
                "at Omega = {omega} rad/s the AMB's steady orbit (unbalance response {:.4} c \
                 about the sag) reaches {:.4} c from the bearing centre: the AMB does not hold \
                 the rotor clear, so there is no levitated start",
                orbit.radius / clearance,
                orbit.reach / clearance
            ),
        }
    }
}

/// `y` with the rotor on its [`orbit`] at the phase `y[THETA]` and the spin `omega`, and a
/// compliant bearing at rest at its sag (the phase, the spins and the race keep their values),
/// or why there is none.
pub fn start(
    p: &Parameters,
    inputs: &Inputs,
    omega: f64,
    y: &State,
) -> Result<State, NoLevitatedStart> {
    use state::*;
    if !inputs.amb_active {
        return Err(NoLevitatedStart::AmbOff);
    }
    let orbit = orbit(p, inputs, omega, y[THETA]);
    if orbit.reach.is_nan() || orbit.reach >= p.clearance {
        return Err(NoLevitatedStart::Reaches {
            orbit,
            omega,
            clearance: p.clearance,
        });
    }
    let mut out = *y;
    [out[X], out[Y]] = orbit.position;
    [out[VX], out[VY]] = orbit.velocity;
    [out[XB], out[YB], out[VXB], out[VYB]] = [0.0, orbit.bearing[1] - p.misalignment[1], 0.0, 0.0];
    Ok(out)
}
