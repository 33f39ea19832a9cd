//! States on attractors that coexist with others, for the Lyapunov tests and bench: runs from
//! rest may reach a different attractor, so these start on the one wanted.

use rotor_aux_bearing::model::system::state;
use rotor_aux_bearing::model::State;

/// A state whose first five entries (x, y, x', y', θ) are `head`, the others 0.
const fn with_zeros(head: [f64; 5]) -> State {
    let mut y = [0.0; state::COUNT];
    let mut i = 0;
    while i < head.len() {
        y[i] = head[i];
        i += 1;
    }
    y
}

/// On the torus at η = 1.0318 (misaligned linear): the state after 500 periods from rest at
/// rtol 1e-8 (model of 2026-12, commit 1a1bfd6); runs at rtol 1e-10 from rest reach the
/// coexisting chaotic attractor instead, and so may later versions of the right-hand side.
pub const TORUS: State = with_zeros([
    2.6724624077385547e-5,
    -4.590511461890067e-5,
    0.0028524805693338423,
    0.1699920187251471,
    3141.5926535898025,
]);

/// On the period-2 orbit of Hertz contact with α = 0.2 s/m at η = 1.28 (misaligned 0.8 c):
/// the state after 500 periods from rest (as [`TORUS`]).
pub const HERTZ_P2: State = with_zeros([
    0.00039539574924624696,
    -0.00011023529704399378,
    0.0946894472963205,
    0.20154914875220184,
    3141.5926535898006,
]);
