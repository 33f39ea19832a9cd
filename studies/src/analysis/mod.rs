//! The paper's studies on the physics core: time histories, stroboscopic (Poincaré)
//! sections, classification of the motion, bifurcation sweeps under both protocols, drive
//! speed run-ups and run-downs, touchdowns (race spin-up, heat, stick), drops from the levitated
//! state and their sweeps, their CSV files and SVG pictures. Used by the
//! `rotor-studies` command-line program.

pub mod classify;
pub mod drop;
pub mod ensemble;
pub mod history;
pub mod lyapunov;
pub mod map;
pub mod plot;
pub mod recover;
pub mod section;
pub mod setup;
pub mod store;
pub mod sweep;
pub mod touchdown;
pub mod two_plane;

pub use classify::{classify, Classification, ClassifySettings, Motion};
pub use section::{sample, settle, Section, SectionPoint};
pub use setup::Case;
pub use sweep::{run_sweep, Direction, Protocol, SweepSpec};

/// The mean of `values` (their sum over their number), NaN when there are none.
pub fn mean_or_nan(values: &[f64]) -> f64 {
    if values.is_empty() {
        f64::NAN
    } else {
        values.iter().sum::<f64>() / values.len() as f64
    }
}
