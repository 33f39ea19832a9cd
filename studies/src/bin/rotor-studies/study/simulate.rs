//! `simulate`: a time history at constant speed and its orbit.

use std::path::Path;
use std::time::Instant;

use clap::Args;

use rotor_aux_bearing::model::{FrictionModel, RaceModel};
use rotor_studies::analysis::history::{self, Sample};
use rotor_studies::analysis::plot::{self, Panel, Series};
use rotor_studies::analysis::section::settle;
use rotor_studies::analysis::setup::{friction_model_name, race_motion_name, Case};
use rotor_studies::analysis::store;

use super::two_plane::{self, ModelChoice};
use super::{begin, DrivenSetup, Figure, Out, Result, Study, Written};
use crate::model_args::StartArgs;

/// Time history of X, Y, N̄ and the whirl ratio, and the orbit with the clearance circle.
#[derive(Args, Debug)]
pub struct Simulate {
    /// The model: planar (RotorAuxBearing) or two-bearings (RotorTwoBearings: the orbit at each
    /// bearing, the settings from --scenario by its FMU names; docs/two-planes.md)
    #[arg(long = "model", value_enum, default_value_t = ModelChoice::Planar)]
    pub which: ModelChoice,
    #[command(flatten)]
    pub setup: DrivenSetup,
    #[command(flatten)]
    pub start: StartArgs,
    /// Forcing periods run before recording starts (1)
    #[arg(long, default_value_t = 0, value_name = "PERIODS")]
    pub transient: usize,
    /// Forcing periods recorded (1); alternatively --duration
    #[arg(long, default_value_t = 100.0, value_name = "PERIODS")]
    pub periods: f64,
    /// Recorded duration (s), instead of --periods
    #[arg(long, value_name = "S")]
    pub duration: Option<f64>,
    /// Samples per forcing period (1); contact events between samples are located exactly
    #[arg(long, default_value_t = 64, value_name = "N")]
    pub per_period: usize,
    /// Plot axes in SI units (mm, s, N, rad/s) instead of nondimensional (X, τ, N̄)
    #[arg(long)]
    pub dimensional: bool,
}

/// A recorded run of either model.
pub enum Results {
    Planar(Box<PlanarRun>),
    TwoPlane(Box<two_plane::Recorded>),
}

/// A recorded run of the planar model.
pub struct PlanarRun {
    case: Case,
    periods: f64,
    rows: Vec<Sample>,
    summary: history::Summary,
    last: Sample,
    started: Instant,
}

impl Study for Simulate {
    type Results = Results;

    const NAME: &'static str = "simulate";

    fn run(&self, out: &mut Out) -> Result<Results> {
        if self.which == ModelChoice::TwoBearings {
            out.prefix()?;
            let omega = self.setup.drive.drive_omega;
            let period = std::f64::consts::TAU / omega.unwrap_or(857.0).abs().max(1.0);
            let duration = self.duration.unwrap_or(self.periods * period);
            let r = two_plane::run(
                &self.setup.model,
                &self.setup.drive,
                0.0,
                None,
                duration,
                self.per_period,
            )?;
            return Ok(Results::TwoPlane(Box::new(r)));
        }
        let mut case = self.setup.case()?;
        self.start.apply(&mut case, &self.setup.model)?;
        let (started, mut sim) = begin(&case, out)?;
        if self.transient > 0 {
            settle(&mut sim, self.transient).map_err(|e| e.to_string())?;
        }
        let periods = match self.duration {
            Some(d) => d / case.forcing_period(),
            None => self.periods,
        };
        let rows = history::constant_speed(&mut sim, periods, self.per_period)
            .map_err(|e| e.to_string())?;
        Ok(Results::Planar(Box::new(PlanarRun {
            case,
            periods,
            summary: history::summary(&rows, &sim),
            last: rows.last().copied().unwrap_or(history::sample_now(&sim)),
            rows,
            started,
        })))
    }

    fn save(&self, r: &Results, out: &Path) -> Result<Vec<Written>> {
        let r = match r {
            Results::Planar(r) => r,
            Results::TwoPlane(r) => return two_plane::save(r, out),
        };
        let csv = store::with_suffix(out, ".csv");
        store::write_history(&csv, &r.rows, &r.case, None)?;
        Ok(vec![(csv, Some(format!("{} samples", r.rows.len())))])
    }

    fn plot(&self, r: &Results, size: (u32, u32)) -> Figure {
        let panels = match r {
            Results::Planar(r) => panels(&r.rows, &r.case, self.dimensional),
            Results::TwoPlane(r) => two_plane::panels(r),
        };
        // two panels a row: more than four get more height
        let (w, h) = size;
        let size = (w, h * panels.len().div_ceil(2).max(2) as u32 / 2);
        Figure::charts(panels, size)
    }

    fn report(&self, r: &Results) {
        let r = match r {
            Results::Planar(r) => r,
            Results::TwoPlane(r) => return two_plane::print_history(r),
        };
        let (s, case, rows) = (&r.summary, &r.case, &r.rows);
        let k1c = case.params.amb_stiffness * case.params.clearance;
        println!(
            "simulated {:.1} forcing periods (τ {:.1} … {:.1}) in {:.2} s: {} contact onsets, {:.1} % of samples in contact, largest N̄ {:.4} ({:.1} N), largest radius {:.4} c{}",
            r.periods,
            s.first_tau,
            s.last_tau,
            r.started.elapsed().as_secs_f64(),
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
        let (p, last) = (&case.params, &r.last);
        let mut race = format!(
            "{}, {}: energy.friction {:.6} J",
            race_motion_name(p.race_model),
            friction_model_name(p.friction_model),
            last.friction_energy
        );
        if p.race_model == RaceModel::Rotating {
            race += &format!(
                ", race.omega {:.3} rad/s at the end (R Ω / R_r = {:.3}), energy.raceDrag {:.6} J",
                last.race_omega,
                p.contact_radius * last.omega / p.race_radius(),
                last.race_drag_energy
            );
        }
        if p.friction_model == FrictionModel::StickSlip {
            let contact = rows.iter().filter(|s| s.in_contact).count();
            let sticking = rows.iter().filter(|s| s.sticking).count();
            race += &format!(", sticking in {sticking} of {contact} samples in contact");
        }
        println!("{race}");
    }
}

/// The orbit with the clearance circle, X and Y, N̄ and the whirl ratio against time; in SI
/// units (mm, s, N) when `dimensional`, else nondimensional (X, τ, N̄). With the rotating race
/// also the surface speeds R Ω and R_r ω_r with the slip v_s, and the friction heat and the
/// race's drag loss.
fn panels(rows: &[Sample], case: &Case, dimensional: bool) -> Vec<Panel> {
    let p = &case.params;
    let (c, k1c, wn) = (
        p.clearance,
        p.amb_stiffness * p.clearance,
        p.natural_frequency(),
    );
    let (sx, st, sn, xl, tl, nl) = if dimensional {
        (c * 1e3, 1.0 / wn, k1c, "x (mm)", "t (s)", "N (N)")
    } else {
        (1.0, 1.0, 1.0, "X = x/c", "τ = ω_n t", "N̄ = N/(k1 c)")
    };
    let yl = if dimensional { "y (mm)" } else { "Y = y/c" };
    let pts = |f: &dyn Fn(&Sample) -> (f64, f64)| rows.iter().map(f).collect::<Vec<_>>();
    let orbit = Panel::new(format!("orbit, η = {:.4}", case.eta()), xl, yl)
        .with_circle(sx, plot::GREY_)
        .with(Series::line(pts(&|s| (s.x * sx, s.y * sx)), plot::BLUE_));
    let lim = rows.iter().map(|s| s.radius).fold(1.0, f64::max) * sx * 1.05;
    let orbit = orbit.x_range(-lim, lim).y_range(-lim, lim);
    let xt = Panel::new("time history", tl, xl)
        .with(Series::line(pts(&|s| (s.tau * st, s.x * sx)), plot::BLUE_).labelled("X"))
        .with(Series::line(pts(&|s| (s.tau * st, s.y * sx)), plot::ORANGE_).labelled("Y"));
    let nt = Panel::new("contact force", tl, nl).with(Series::line(
        pts(&|s| (s.tau * st, s.normal_force * sn)),
        plot::RED_,
    ));
    let wt = Panel::new("whirl ratio ψ'/Ω (negative: backward)", tl, "ψ'/Ω").with(Series::line(
        pts(&|s| (s.tau * st, s.whirl_ratio)),
        plot::GREEN_,
    ));
    let mut panels = vec![orbit, xt, nt, wt];
    // the rotating race adds its panels (a fixed race keeps the picture of the paper's runs)
    if p.race_model == RaceModel::Rotating {
        let surface = p.contact_radius * case.inputs.drive_speed.value;
        let (t0, t1) = (
            rows.first().map_or(0.0, |s| s.tau * st),
            rows.last().map_or(0.0, |s| s.tau * st),
        );
        panels.push(
            Panel::new(
                "surface speeds: R Ω (rotor), R_r ω_r (race), v_s in contact",
                tl,
                "m/s",
            )
            .with(Series::line(vec![(t0, surface), (t1, surface)], plot::GREY_).labelled("R Ω"))
            .with(
                Series::line(pts(&|s| (s.tau * st, s.race_surface_speed)), plot::BLUE_)
                    .labelled("R_r ω_r"),
            )
            .with(
                Series::dots(
                    rows.iter()
                        .filter(|s| s.in_contact)
                        .map(|s| (s.tau * st, s.slip))
                        .collect(),
                    plot::RED_,
                )
                .labelled("v_s"),
            ),
        );
        panels.push(
            Panel::new("dissipated energies", tl, "J")
                .with(
                    Series::line(pts(&|s| (s.tau * st, s.friction_energy)), plot::RED_)
                        .labelled("energy.friction"),
                )
                .with(
                    Series::line(pts(&|s| (s.tau * st, s.race_drag_energy)), plot::PURPLE_)
                        .labelled("energy.raceDrag"),
                ),
        );
    }
    panels
}
