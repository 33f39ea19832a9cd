//! `run-up` and `run-down`: a drive-speed ramp (and optionally back), sampled along the way
//! and per revolution.

use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

use clap::{Args, ValueEnum};

use rotor_studies::analysis::history::{self, DriveProfile, Revolution, Sample};
use rotor_studies::analysis::plot::{self, Panel, Series};
use rotor_studies::analysis::section::settle;
use rotor_studies::analysis::setup::{contact_law_name, Case};
use rotor_studies::analysis::store;

use super::{begin, Figure, Out, Result, Study, Written};
use crate::model_args::ModelArgs;

/// Linear drive-speed ramp up through resonance: the largest radius per revolution
/// against η (optionally back down again, to show jumps and hysteresis).
#[derive(Args, Debug)]
pub struct RunUp {
    #[command(flatten)]
    pub ramp: RunArgs,
}

/// Drive-speed run-down, linear or the exponential aerodynamic run-down Ω0 e^{-t/T}.
#[derive(Args, Debug)]
pub struct RunDown {
    #[command(flatten)]
    pub ramp: RunArgs,
}

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum ProfileArg {
    /// Ω changes linearly in time (exact)
    Linear,
    /// Ω = Ω0 e^{-t/T} (run-down only), by linear ramps over --segment
    Exponential,
}

#[derive(Args, Debug)]
pub struct RunArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// η at the start of the ramp (1) [run-up 0.6, run-down 1.4]
    #[arg(long, value_name = "1")]
    pub from_eta: Option<f64>,
    /// η at the end of the ramp (1) [run-up 1.4, run-down 0.6]; exponential: ends here
    #[arg(long = "to-eta", value_name = "1")]
    pub to_eta: Option<f64>,
    /// Ramp duration (s); linear default 2 s
    #[arg(long, value_name = "S")]
    pub duration: Option<f64>,
    /// Drive-speed profile
    #[arg(long, value_enum, default_value_t = ProfileArg::Linear)]
    pub profile: ProfileArg,
    /// Exponential profile: time constant T of Ω0 e^{-t/T} (s)
    #[arg(long, default_value_t = 1.0, value_name = "S")]
    pub time_constant: f64,
    /// Exponential profile: length of the linear pieces approximating it (s)
    #[arg(long, default_value_t = 1e-3, value_name = "S")]
    pub segment: f64,
    /// Forcing periods at the starting speed before the ramp (1)
    #[arg(long, default_value_t = 300, value_name = "PERIODS")]
    pub settle: usize,
    /// Samples per revolution (1)
    #[arg(long, default_value_t = 32, value_name = "N")]
    pub per_revolution: usize,
    /// Then ramp back from the end to the start (same profile, reversed; linear) to show
    /// hysteresis
    #[arg(long = "return")]
    pub and_back: bool,
}

/// A ramp's samples and revolutions, each with its leg ("up" or "down").
pub struct Results {
    case: Case,
    samples: Vec<Sample>,
    legs: Vec<&'static str>,
    revs: Vec<Revolution>,
    rev_legs: Vec<&'static str>,
    started: Instant,
}

/// The [`Study`] of a ramp up (`$up` true) or down, by [`RunArgs`].
macro_rules! ramp_study {
    ($ty:ty, $up:expr, $name:expr) => {
        impl Study for $ty {
            type Results = Results;
            const NAME: &'static str = $name;
            fn run(&self, out: &mut Out) -> Result<Results> {
                self.ramp.run($up, out)
            }
            fn save(&self, r: &Results, out: &Path) -> Result<Vec<Written>> {
                self.ramp.save(r, out)
            }
            fn plot(&self, r: &Results, size: (u32, u32)) -> Figure {
                Figure::charts(
                    panels(&r.samples, &r.legs, &r.revs, &r.rev_legs, &r.case),
                    size,
                )
            }
            fn report(&self, r: &Results) {
                println!("done in {:.2} s", r.started.elapsed().as_secs_f64());
            }
        }
    };
}

ramp_study!(RunUp, true, "run-up");
ramp_study!(RunDown, false, "run-down");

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

impl RunArgs {
    /// A run-up (`up`) or a run-down.
    fn run(&self, up: bool, out: &mut Out) -> Result<Results> {
        let a = self;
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
        let (started, mut sim) = begin(&case, out)?;
        settle(&mut sim, a.settle).map_err(|e| e.to_string())?;
        let (mut samples, mut revs) = history::along_profile(&mut sim, &profile, a.per_revolution)
            .map_err(|e| e.to_string())?;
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
            let (s2, r2) = history::along_profile(&mut sim, &back, a.per_revolution)
                .map_err(|e| e.to_string())?;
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
        Ok(Results {
            case,
            samples,
            legs,
            revs,
            rev_legs,
            started,
        })
    }

    fn save(&self, r: &Results, out: &Path) -> Result<Vec<Written>> {
        let csv = store::with_suffix(out, ".csv");
        store::write_history(&csv, &r.samples, &r.case, Some(&r.legs))?;
        let rcsv = store::with_suffix(out, "-revolutions.csv");
        store::write_csv(
            &rcsv,
            "leg,t,eta,max_radius,max_N_bar,contact,whirl_ratio",
            |w| {
                for (r, l) in r.revs.iter().zip(&r.rev_legs) {
                    writeln!(
                        w,
                        "{l},{},{},{},{},{},{}",
                        r.t,
                        r.eta,
                        r.max_radius,
                        r.max_normal_force,
                        u8::from(r.contact),
                        r.whirl_ratio
                    )?;
                }
                Ok(())
            },
        )?;
        Ok(vec![
            (csv, Some(format!("{} samples", r.samples.len()))),
            (rcsv, Some(format!("{} revolutions", r.revs.len()))),
        ])
    }
}

/// A run-up or run-down: the largest radius, the largest contact force and the mean whirl
/// ratio per revolution against η, and the radius against time; one colour per leg (`legs`
/// per sample, `rev_legs` per revolution: "up" or "down").
fn panels(
    samples: &[Sample],
    legs: &[&str],
    revs: &[Revolution],
    rev_legs: &[&str],
    case: &Case,
) -> Vec<Panel> {
    let mut by_leg: BTreeMap<&str, Vec<&Revolution>> = BTreeMap::new();
    for (r, l) in revs.iter().zip(rev_legs) {
        by_leg.entry(l).or_default().push(r);
    }
    let color = |l: &str| {
        if l == "up" {
            plot::BLUE_
        } else {
            plot::ORANGE_
        }
    };
    let mut radius = Panel::new(
        format!(
            "largest radius per revolution ({})",
            contact_law_name(case.params.contact_law)
        ),
        "η = Ω/ω_n",
        "r_max / c",
    );
    let mut force = Panel::new("largest contact force per revolution", "η = Ω/ω_n", "N̄ max");
    let mut whirl = Panel::new("mean whirl ratio per revolution", "η = Ω/ω_n", "ψ'/Ω");
    for (l, rs) in &by_leg {
        radius = radius.with(
            Series::line(rs.iter().map(|r| (r.eta, r.max_radius)).collect(), color(l)).labelled(*l),
        );
        force = force.with(
            Series::line(
                rs.iter().map(|r| (r.eta, r.max_normal_force)).collect(),
                color(l),
            )
            .labelled(*l),
        );
        whirl = whirl.with(
            Series::line(
                rs.iter().map(|r| (r.eta, r.whirl_ratio)).collect(),
                color(l),
            )
            .labelled(*l),
        );
    }
    let mut time = Panel::new("radius over time", "t (s)", "r / c");
    let mut k = 0;
    while k < samples.len() {
        let l = legs[k];
        let end = legs[k..]
            .iter()
            .position(|x| *x != l)
            .map_or(samples.len(), |n| k + n);
        time = time.with(Series::line(
            samples[k..end].iter().map(|s| (s.t, s.radius)).collect(),
            color(l),
        ));
        k = end;
    }
    vec![radius, time, force, whirl]
}
