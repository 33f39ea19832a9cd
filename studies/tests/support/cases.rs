//! The constructed cases the tests and benches share.
#![allow(dead_code)] // each test binary uses its own subset

use rotor_aux_bearing::model::ContactLaw;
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
