//! The forces on the two-plane rotor (docs/two-planes.md section 2): forces applied at stations
//! on the axis and their resultant, the AMB spring–damper, and the static and couple
//! unbalance.
//!
//! Every force that acts at a station (each AMB, each auxiliary bearing's contact force,
//! docs/two-planes.md section 6) is a [`StationForce`]; [`Resultant::of`] sums any list of them into the
//! force and the moment about the mass centre that the equations of motion need.

use nalgebra::Vector2;

use crate::parameters::Amb;
use crate::state::StationMotion;

/// A force on the rotor applied where its axis crosses the plane `z`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StationForce {
    /// The station (m).
    pub z: f64,
    /// (F_x, F_y) (N).
    pub force: Vector2<f64>,
}

/// The sum of station forces: the force and the moment (M_x, M_y) = (−Σ z F_y, Σ z F_x) about
/// the mass centre (small tilts).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Resultant {
    pub force: Vector2<f64>,
    pub moment: Vector2<f64>,
}

impl Resultant {
    pub fn of(stations: impl IntoIterator<Item = StationForce>) -> Self {
        stations
            .into_iter()
            .fold(Resultant::default(), |sum, s| Resultant {
                force: sum.force + s.force,
                moment: sum.moment + Vector2::new(-s.z * s.force.y, s.z * s.force.x),
            })
    }
}

/// The force of an AMB on the rotor at its station moving as `at`: −k u − d u' while active
/// (nothing when it has failed), plus the external force input `input` (which acts either way,
/// as in the planar model, docs/model.md section 2).
pub fn amb_force(amb: &Amb, at: &StationMotion, input: Vector2<f64>) -> StationForce {
    let spring_damper = if amb.active {
        -amb.stiffness * at.position - amb.damping * at.velocity
    } else {
        Vector2::zeros()
    };
    StationForce {
        z: amb.z,
        force: spring_damper + input,
    }
}

/// The force of a current-driven AMB (docs/two-planes.md section 11) on the rotor at its
/// station moving as `at`, with the control currents `currents` (x, y; A): per axis the
/// planar actuator's `Actuator::force` at the axis's displacement there while active
/// (nothing when it has failed), plus the external force input `input`.
pub fn actuator_force(
    amb: &Amb,
    at: &StationMotion,
    currents: [f64; 2],
    input: Vector2<f64>,
) -> StationForce {
    let actuator = if amb.active {
        let a = &amb.actuator;
        Vector2::new(
            a.force(at.position.x, currents[0]),
            a.force(at.position.y, currents[1]),
        )
    } else {
        Vector2::zeros()
    };
    StationForce {
        z: amb.z,
        force: actuator + input,
    }
}

/// The static unbalance's inertial force on the geometric axis (the planar model, docs/model.md section 2),
/// F_u = m e (Ω² cos θ + Ω' sin θ, Ω² sin θ − Ω' cos θ): −m times the mass centre's
/// acceleration relative to the axis, e (cos θ, sin θ), with θ' = Ω.
pub fn unbalance_force(
    mass: f64,
    eccentricity: f64,
    omega: f64,
    omega_dot: f64,
    theta: f64,
) -> Vector2<f64> {
    let (sin, cos) = theta.sin_cos();
    let (a, b) = (
        mass * eccentricity * omega * omega,
        mass * eccentricity * omega_dot,
    );
    Vector2::new(a * cos + b * sin, a * sin - b * cos)
}

/// The couple unbalance's moment (M_ux, M_uy) on the geometric axis, with ψ = θ + φ_χ:
/// M_u = (I_t − I_p) χ (Ω² − i Ω') e^{iψ} in the complex form of the tilt Φ = β_y − i β_x,
/// that is M_uy = Re M_u = (I_t − I_p) χ (Ω² cos ψ + Ω' sin ψ) and
/// M_ux = −Im M_u = −(I_t − I_p) χ (Ω² sin ψ − Ω' cos ψ).
pub fn couple_unbalance_moment(
    inertia_difference: f64,
    chi: f64,
    omega: f64,
    omega_dot: f64,
    psi: f64,
) -> Vector2<f64> {
    // The same rotating load as the static unbalance's with amplitude (I_t − I_p) χ at ψ,
    // turned by +90°: (M_ux, M_uy) = (−F_y, F_x).
    let f = unbalance_force(inertia_difference, chi, omega, omega_dot, psi);
    Vector2::new(-f.y, f.x)
}

#[cfg(test)]
mod tests;
