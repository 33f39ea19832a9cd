//! The Campbell diagram of the linearised rotor (docs/two-planes.md section 4): its modes over
//! a list of spin speeds, and the synchronous critical speeds where a forward frequency equals
//! Ω, located on the diagram and refined by bisection; also the closed form of the undamped
//! synchronous critical speeds for comparison.

use crate::linear::{LinearError, LinearSystem, Mode, Shape, Whirl};
use crate::parameters::{ParameterError, Parameters};

/// The modes at one spin speed.
#[derive(Clone, Debug, PartialEq)]
pub struct CampbellRow {
    /// Ω (rad/s).
    pub omega: f64,
    /// The oscillating modes in increasing frequency (four for a rotor on two AMBs).
    pub modes: Vec<Mode>,
}

/// A spin speed at which a forward mode's frequency equals Ω.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CriticalSpeed {
    /// Ω = ω (rad/s).
    pub omega: f64,
    /// The shape of the mode there.
    pub shape: Shape,
}

/// The diagram and the critical speeds inside its range.
#[derive(Clone, Debug, PartialEq)]
pub struct Campbell {
    pub rows: Vec<CampbellRow>,
    /// In increasing Ω.
    pub critical_speeds: Vec<CriticalSpeed>,
}

/// The forward modes at Ω, in increasing frequency.
fn forward_modes(system: &LinearSystem, omega: f64) -> Result<Vec<Mode>, LinearError> {
    let mut modes = system.modes(omega)?;
    modes.retain(|m| m.whirl == Whirl::Forward);
    Ok(modes)
}

/// The `index`-th forward frequency minus Ω (None where there are not so many forward modes).
fn mismatch(system: &LinearSystem, omega: f64, index: usize) -> Result<Option<f64>, LinearError> {
    Ok(forward_modes(system, omega)?
        .get(index)
        .map(|m| m.frequency - omega))
}

/// The modes at every Ω of `omegas` (in the given order), and the synchronous critical speeds
/// between consecutive speeds: where the n-th forward frequency minus Ω changes sign, refined
/// by bisection to 1e-12 relative.
pub fn campbell(system: &LinearSystem, omegas: &[f64]) -> Result<Campbell, LinearError> {
    let rows = omegas
        .iter()
        .map(|&omega| {
            Ok(CampbellRow {
                omega,
                modes: system.modes(omega)?,
            })
        })
        .collect::<Result<Vec<_>, LinearError>>()?;
    let mut critical_speeds = Vec::new();
    for (n, pair) in rows.windows(2).enumerate() {
        let last = n + 2 == rows.len();
        let forward = |row: &CampbellRow| -> Vec<Mode> {
            row.modes
                .iter()
                .copied()
                .filter(|m| m.whirl == Whirl::Forward)
                .collect()
        };
        let (left, right) = (forward(&pair[0]), forward(&pair[1]));
        for (index, (m0, m1)) in left.iter().zip(&right).enumerate() {
            let (g0, g1) = (m0.frequency - pair[0].omega, m1.frequency - pair[1].omega);
            // A zero at the right end belongs to the next pair (or ends the list).
            let crosses = g0 == 0.0 || ((g0 < 0.0) != (g1 < 0.0) && g1 != 0.0);
            if crosses || (last && g1 == 0.0) {
                let omega = if crosses {
                    bisect(system, index, (pair[0].omega, g0), pair[1].omega)?
                } else {
                    pair[1].omega
                };
                // The shape at the crossing (the left end's if the branch was lost there).
                let shape = forward_modes(system, omega)?
                    .get(index)
                    .map_or(m0.shape, |m| m.shape);
                critical_speeds.push(CriticalSpeed { omega, shape });
            }
        }
    }
    critical_speeds.sort_by(|a, b| a.omega.total_cmp(&b.omega));
    Ok(Campbell {
        rows,
        critical_speeds,
    })
}

/// The zero of the `index`-th forward frequency minus Ω between `a` (where it is `ga`) and `b`.
fn bisect(
    system: &LinearSystem,
    index: usize,
    (mut a, mut ga): (f64, f64),
    mut b: f64,
) -> Result<f64, LinearError> {
    for _ in 0..200 {
        if ga == 0.0 {
            return Ok(a);
        }
        if (b - a).abs() <= 1e-12 * a.abs().max(b.abs()) {
            break;
        }
        let mid = 0.5 * (a + b);
        match mismatch(system, mid, index)? {
            Some(g) if (g < 0.0) == (ga < 0.0) => (a, ga) = (mid, g),
            // A sign change, or the branch lost (a frequency merging with another): keep the
            // left half.
            _ => b = mid,
        }
    }
    Ok(0.5 * (a + b))
}

/// The undamped synchronous critical speeds in closed form: forward whirl at ω = Ω makes the
/// gyroscopic moment I_p Ω² Φ, so Ω² solves det(K_c − Ω² diag(m, I_t − I_p)) = 0 with the
/// complex stiffness K_c = [[Σk, Σkz], [Σkz, Σkz²]] of the active AMBs; in increasing order,
/// positive roots only (a disc-like rotor, I_p ≥ I_t, has no conical one).
pub fn undamped_critical_speeds(p: &Parameters) -> Result<Vec<f64>, ParameterError> {
    p.validate()?;
    let (k, kz, kzz) = p.active_ambs().fold((0.0, 0.0, 0.0), |(k, kz, kzz), a| {
        (
            k + a.stiffness,
            kz + a.stiffness * a.z,
            kzz + a.stiffness * a.z * a.z,
        )
    });
    let (m, j) = (p.mass, p.transverse_inertia - p.polar_inertia);
    // m j s² − (m kzz + j k) s + (k kzz − kz²) = 0 for s = Ω².
    let (qa, qb, qc) = (m * j, -(m * kzz + j * k), k * kzz - kz * kz);
    let roots: Vec<f64> = if qa.abs() <= 1e-14 * (m * p.transverse_inertia) {
        vec![-qc / qb]
    } else {
        let disc = (qb * qb - 4.0 * qa * qc).max(0.0).sqrt();
        // The numerically stable pair of roots.
        let big = -0.5 * (qb + qb.signum() * disc);
        if big == 0.0 {
            vec![]
        } else {
            vec![big / qa, qc / big]
        }
    };
    let mut speeds: Vec<f64> = roots
        .into_iter()
        .filter(|s| s.is_finite() && *s > 0.0)
        .map(f64::sqrt)
        .collect();
    speeds.sort_by(f64::total_cmp);
    Ok(speeds)
}
