//! `touchdown`: one run from the initial state, or its variants of race motion and friction
//! law side by side, with the race's spin-up, the heat before and after rolling and the
//! orbit's ending (docs/touchdown.md).

use std::time::Instant;

use rotor_aux_bearing::model::system::state;
use rotor_aux_bearing::model::{FrictionModel, RaceModel};
use rotor_studies::analysis::figures;
use rotor_studies::analysis::setup::{friction_model_name, race_motion_name, Case};
use rotor_studies::analysis::store;
use rotor_studies::analysis::touchdown::{self, RollingBy, TouchdownRun};

use super::{print_case, Result};
use crate::output::{self, figure, wrote};
use crate::{CompareArg, TouchdownArgs};

/// The variants of `case` that `compare` asks for: (race, friction) pairs.
fn variants(case: &Case, compare: CompareArg) -> Vec<(RaceModel, FrictionModel)> {
    let (race, friction) = (case.params.race_model, case.params.friction_model);
    let races = [RaceModel::Fixed, RaceModel::Rotating];
    let laws = [FrictionModel::Regularised, FrictionModel::StickSlip];
    match compare {
        CompareArg::None => vec![(race, friction)],
        CompareArg::Race => races.iter().map(|&r| (r, friction)).collect(),
        CompareArg::Friction => laws.iter().map(|&f| (race, f)).collect(),
        CompareArg::All => races
            .iter()
            .flat_map(|&r| laws.iter().map(move |&f| (r, f)))
            .collect(),
    }
}

fn label(race: RaceModel, friction: FrictionModel) -> String {
    format!(
        "{} race, {}",
        race_motion_name(race),
        friction_model_name(friction)
    )
}

pub fn touchdown(a: &TouchdownArgs) -> Result<()> {
    let mut base = a.model.case(Some(&a.drive))?;
    a.drive_mode.apply(&mut base)?;
    if !(a.duration > 0.0 && a.duration.is_finite()) {
        return Err(format!("--duration {}: must be positive", a.duration));
    }
    let window = a.tail.unwrap_or(0.25 * a.duration);
    if !(window > 0.0 && window <= a.duration) {
        return Err(format!("--tail {window}: must lie in (0, --duration]"));
    }
    let out = output::prefix(&a.output, "touchdown")?;
    let started = Instant::now();
    let list = variants(&base, a.compare);
    let mut runs: Vec<(String, TouchdownRun)> = Vec::new();
    for &(race, friction) in &list {
        let mut case = base;
        case.params.race_model = race;
        case.params.friction_model = friction;
        if race == RaceModel::Fixed {
            case.initial[state::OMEGA_R] = 0.0;
        }
        print_case(&case);
        let run = touchdown::run(&case, a.duration, a.per_period)?;
        runs.push((label(race, friction), run));
    }
    let v_eps = base.params.slip_regularisation;
    for (name, run) in &runs {
        let r = touchdown::report(run);
        let t = touchdown::tail(run, window);
        println!("{name}:");
        match r.first_contact {
            Some((t0, v)) => println!(
                "  first contact at t = {t0:.5} s (δ' = {v:.4} m/s); {} contact onsets; largest N {:.1} N",
                r.onsets, r.peak_normal_force
            ),
            None if run.samples.first().is_some_and(|s| s.in_contact) => println!(
                "  in contact from the start; {} contact onsets; largest N {:.1} N",
                r.onsets, r.peak_normal_force
            ),
            None => println!("  no contact"),
        }
        match r.rolling {
            Some(roll) => println!(
                "  rolling from t = {:.5} s ({}): ω_r = {:.3} rad/s, R_r ω_r = {:.5} m/s against R Ω + v_t = {:.5} m/s (R Ω / R_r = {:.3} rad/s)",
                roll.time,
                match roll.by {
                    RollingBy::StickEvent => "the first stick event",
                    RollingBy::SlipWithinRamp =>
                        "first sample in contact with |v_s| ≤ contact.vSlip",
                },
                roll.race_omega,
                roll.race_omega * run.case.params.race_radius(),
                roll.rotor_surface_speed,
                r.rolling_race_omega
            ),
            None => println!("  never rolls (v_s never reached 0 / the ramp of contact.vSlip)"),
        }
        match (r.rolling, r.heat_after) {
            (Some(roll), Some((after, power))) => println!(
                "  friction heat {:.6} J until rolling, {:.6e} J after ({:.4e} W on average); race drag {:.6} J until rolling, {:.6} J in all",
                roll.heat, after, power, roll.race_drag, r.race_drag
            ),
            _ => println!(
                "  friction heat {:.6} J in all; race drag {:.6} J",
                r.heat, r.race_drag
            ),
        }
        if let (Some(slip), Some((lo, hi)), Some(share)) =
            (r.slip_after, r.race_omega_after, r.rolling_share)
        {
            println!(
                "  after rolling: {:.1} % of the samples in contact roll ({}), largest |v_s| in contact {:.4e} m/s ({:.4} v_ε), ω_r between {:.3} and {:.3} rad/s",
                100.0 * share,
                if run.case.params.friction_model == FrictionModel::StickSlip {
                    "stick"
                } else {
                    "|v_s| ≤ v_ε"
                },
                slip,
                slip / v_eps,
                lo,
                hi
            );
        }
        if run.case.params.friction_model == FrictionModel::StickSlip {
            println!("  stick events {}, slip events {}", r.sticks, r.slips);
        }
        println!(
            "  race.omega at the end {:.3} rad/s; last {:.3} s: {} ({:.1} % of samples in contact, {} onsets, radius {:.4} c mean, {:.4} c largest, {:+.2} turns about the bearing centre = {:+.4} Ω on average, mean whirl ratio in contact {:.4})",
            r.race_omega_end,
            t.to - t.from,
            t.ending.label(),
            100.0 * t.contact_fraction,
            t.onsets,
            t.mean_radius,
            t.max_radius,
            t.turns,
            t.turn_rate,
            t.contact_whirl
        );
        if run.events_lost > 0 {
            println!(
                "  warning: {} events fell out of the model's event log between samples (use more --per-period)",
                run.events_lost
            );
        }
    }
    if runs.len() > 1 {
        println!(
            "{:<28} {:>12} {:>14} {:>14} {:>12}  ending",
            "variant", "rolling (s)", "heat until (J)", "heat after (J)", "ω_r end"
        );
        for (name, run) in &runs {
            let r = touchdown::report(run);
            let t = touchdown::tail(run, window);
            let (roll, until, after) = match (r.rolling, r.heat_after) {
                (Some(x), Some((q, _))) => (
                    format!("{:.5}", x.time),
                    format!("{:.6}", x.heat),
                    format!("{q:.3e}"),
                ),
                _ => ("never".into(), format!("{:.6}", r.heat), "-".into()),
            };
            println!(
                "{name:<28} {roll:>12} {until:>14} {after:>14} {:>12.3}  {} ({:+.2} turns)",
                r.race_omega_end,
                t.ending.label(),
                t.turns
            );
        }
    }
    let refs: Vec<(String, &TouchdownRun)> = runs.iter().map(|(n, r)| (n.clone(), r)).collect();
    let mut files = Vec::new();
    for (name, run) in &refs {
        let csv = if refs.len() == 1 {
            store::with_suffix(&out, ".csv")
        } else {
            store::with_suffix(&out, &format!("-{}.csv", store::variant_name(&run.case)))
        };
        store::write_history(&csv, &run.samples, &run.case, None)?;
        files.push((csv, format!("{name}: {} samples", run.samples.len())));
    }
    let events = store::with_suffix(&out, "-events.csv");
    let all: Vec<&TouchdownRun> = runs.iter().map(|(_, r)| r).collect();
    store::write_events(&events, &all)?;
    let panels = figures::touchdown(&refs, window, a.slip_zoom);
    let (w, h) = a.output.size;
    let svg = figure(&out, &panels, (w, h * 2))?;
    println!("done in {:.2} s", started.elapsed().as_secs_f64());
    for (f, what) in &files {
        wrote(f, Some(what));
    }
    wrote(&events, Some("every located event"));
    wrote(&svg, None);
    Ok(())
}
