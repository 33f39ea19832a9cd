//! `simulate`: a time history at constant speed and its orbit.

use rotor_studies::analysis::figures;
use rotor_studies::analysis::history;
use rotor_studies::analysis::section::settle;
use rotor_studies::analysis::store;

use super::{begin, Result};
use crate::output::{figure, wrote};
use crate::SimulateArgs;

pub fn simulate(a: &SimulateArgs) -> Result<()> {
    let case = a.model.case(Some(&a.drive))?;
    let (out, started, mut sim) = begin(&case, &a.output, "simulate")?;
    if a.transient > 0 {
        settle(&mut sim, a.transient).map_err(|e| e.to_string())?;
    }
    let periods = match a.duration {
        Some(d) => d / case.forcing_period(),
        None => a.periods,
    };
    let rows =
        history::constant_speed(&mut sim, periods, a.per_period).map_err(|e| e.to_string())?;
    let csv = store::with_suffix(&out, ".csv");
    store::write_history(&csv, &rows, &case, None)?;
    let svg = figure(
        &out,
        &figures::history(&rows, &case, a.dimensional),
        a.output.size,
    )?;
    let s = history::summary(&rows, &sim);
    let k1c = case.params.amb_stiffness * case.params.clearance;
    println!(
        "simulated {:.1} forcing periods (τ {:.1} … {:.1}) in {:.2} s: {} contact onsets, {:.1} % of samples in contact, largest N̄ {:.4} ({:.1} N), largest radius {:.4} c{}",
        periods,
        s.first_tau,
        s.last_tau,
        started.elapsed().as_secs_f64(),
        s.onsets,
        s.contact_percent,
        s.peak_normal_force,
        s.peak_normal_force * k1c,
        s.peak_radius,
        match s.contact_whirl_mean {
            Some(w) => format!(", mean whirl ratio in contact {w:.4}"),
            None => String::new(),
        }
    );
    wrote(&csv, Some(&format!("{} samples", rows.len())));
    wrote(&svg, None);
    Ok(())
}
