//! `run-up` and `run-down`: a drive-speed ramp (and optionally back), sampled along the way
//! and per revolution.

use rotor_studies::analysis::figures;
use rotor_studies::analysis::history::{self, DriveProfile, Revolution};
use rotor_studies::analysis::section::settle;
use rotor_studies::analysis::store;

use super::{begin, Result};
use crate::output::{figure, wrote};
use crate::{ProfileArg, RunArgs};

/// η at which the revolutions start and stop touching, per leg.
fn contact_ranges(revs: &[Revolution]) -> String {
    let mut out = Vec::new();
    let mut was = false;
    if let Some(first) = revs.first().filter(|r| r.contact) {
        out.push(format!("in contact from the start (η = {:.4})", first.eta));
        was = true;
    }
    for r in revs {
        if r.contact != was {
            out.push(format!(
                "{} at η = {:.4} (t = {:.4} s)",
                if r.contact {
                    "contact starts"
                } else {
                    "contact ends"
                },
                r.eta,
                r.t
            ));
            was = r.contact;
        }
    }
    if out.is_empty() {
        "no contact".into()
    } else {
        out.join(", ")
    }
}

/// A run-up (`up`) or a run-down.
pub fn run(a: &RunArgs, up: bool) -> Result<()> {
    let mut case = a.model.case(None)?;
    let (from, to) = (
        a.from_eta.unwrap_or(if up { 0.6 } else { 1.4 }),
        a.to_eta.unwrap_or(if up { 1.4 } else { 0.6 }),
    );
    if up && a.profile == ProfileArg::Exponential {
        return Err("the exponential profile is a run-down: use run-down".into());
    }
    if (to > from) != up {
        return Err(format!(
            "{}: --from-eta {from} and --to-eta {to} go the other way",
            if up { "run-up" } else { "run-down" }
        ));
    }
    case.set_eta(from);
    let wn = case.params.natural_frequency();
    let (w0, w1) = (from * wn, to * wn);
    let profile = match a.profile {
        ProfileArg::Linear => DriveProfile::Linear {
            start: w0,
            end: w1,
            duration: a.duration.unwrap_or(2.0),
        },
        ProfileArg::Exponential => DriveProfile::Exponential {
            start: w0,
            time_constant: a.time_constant,
            duration: a.duration.unwrap_or(a.time_constant * (w0 / w1).ln()),
            segment: a.segment,
        },
    };
    let name = if up { "run-up" } else { "run-down" };
    let (out, started, mut sim) = begin(&case, &a.output, name)?;
    settle(&mut sim, a.settle).map_err(|e| e.to_string())?;
    let (mut samples, mut revs) =
        history::along_profile(&mut sim, &profile, a.per_revolution).map_err(|e| e.to_string())?;
    let leg1 = if up { "up" } else { "down" };
    let mut legs = vec![leg1; samples.len()];
    let mut rev_legs = vec![leg1; revs.len()];
    println!(
        "{name}: η {from} → {to} over {:.3} s ({}), after {} periods at η = {from}: {}",
        profile.duration(),
        match a.profile {
            ProfileArg::Linear =>
                format!("linear, Ω' = {:.1} rad/s²", (w1 - w0) / profile.duration()),
            ProfileArg::Exponential => format!(
                "Ω0 e^(-t/T), T = {} s, linear pieces of {} s",
                a.time_constant, a.segment
            ),
        },
        a.settle,
        contact_ranges(&revs)
    );
    if a.and_back {
        let end = sim.inputs().drive_speed.at(sim.time());
        let back = DriveProfile::Linear {
            start: end,
            end: w0,
            duration: profile.duration(),
        };
        let (s2, r2) =
            history::along_profile(&mut sim, &back, a.per_revolution).map_err(|e| e.to_string())?;
        let leg2 = if up { "down" } else { "up" };
        println!(
            "and back: η {:.4} → {from} over {:.3} s (linear): {}",
            end / wn,
            back.duration(),
            contact_ranges(&r2)
        );
        legs.extend(std::iter::repeat_n(leg2, s2.len()));
        rev_legs.extend(std::iter::repeat_n(leg2, r2.len()));
        samples.extend(s2);
        revs.extend(r2);
    }
    let csv = store::with_suffix(&out, ".csv");
    store::write_history(&csv, &samples, &case, Some(&legs))?;
    let rcsv = store::with_suffix(&out, "-revolutions.csv");
    store::write_revolutions(&rcsv, &revs, &rev_legs)?;
    let panels = figures::run(&samples, &legs, &revs, &rev_legs, &case);
    let svg = figure(&out, &panels, a.output.size)?;
    println!("done in {:.2} s", started.elapsed().as_secs_f64());
    wrote(&csv, Some(&format!("{} samples", samples.len())));
    wrote(&rcsv, Some(&format!("{} revolutions", revs.len())));
    wrote(&svg, None);
    Ok(())
}
