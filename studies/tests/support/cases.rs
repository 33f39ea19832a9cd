//! The constructed cases the tests and benches share.
#![allow(dead_code)] // each test binary uses its own subset

use rotor_aux_bearing::model::ContactLaw;
use rotor_aux_bearing::simulation::Simulation;
use rotor_studies::analysis::classify::{classify, Classification, ClassifySettings};
use rotor_studies::analysis::lyapunov::Spectrum;
use rotor_studies::analysis::section::Section;
use rotor_studies::analysis::setup::Case;

/// docs/figures.md's misaligned set-up at `eta`: bearing.xs = 0.8 c, linear contact
/// kc = 1e8 N/m, otherwise docs/model.md §3's defaults, from rest at the centre.
pub fn misaligned(eta: f64) -> Case {
    let mut case = Case::default();
    case.params.contact_law = ContactLaw::PiecewiseLinear;
    case.params.linear_stiffness = 1e8;
    case.params.misalignment = [0.8 * case.params.clearance, 0.0];
    case.set_eta(eta);
    case
}

/// The default classification of `section`, sampled from `after` on.
pub fn classified(case: &Case, section: &Section, after: &Simulation) -> Classification {
    classify(section, after, case.settings, &ClassifySettings::default()).unwrap()
}

/// A spectrum whose exponents sum to `exact` per period by Liouville (S = I or det S = 1):
/// its divergence quadrature to 1e-8 relative and the sum of its exponents to 1e-6 (the
/// integration's error; docs/lyapunov.md's table of checks).
/// Printed first (for docs/lyapunov.md) under `label`.
pub fn assert_sum_is(label: &str, s: &Spectrum, exact: f64) {
    eprintln!(
        "{label}: λ = {:?} per period, Σλ = {:.9}, divergence {:.9}, ln|det S| {:e}, \
         exact {exact:.9}, {} saltations (largest |S − I| {:.1e})",
        s.exponents,
        s.sum(),
        s.divergence,
        s.saltation_log_det,
        s.saltations,
        s.largest_saltation_deviation
    );
    assert!(
        (s.divergence - exact).abs() <= 1e-8 * exact.abs(),
        "divergence {} against {exact}",
        s.divergence
    );
    assert!(
        (s.sum() - exact).abs() <= 1e-6 * exact.abs(),
        "Σλ = {} against {exact}",
        s.sum()
    );
}
