//! `bifurcation`: a sweep of one parameter under the chosen protocols, resumable, and its
//! diagram.

use std::path::Path;

use clap::{Args, ValueEnum};

use rotor_studies::analysis::classify::Motion;
use rotor_studies::analysis::plot::{self, Panel, Series};
use rotor_studies::analysis::setup::{contact_law_name, Case};
use rotor_studies::analysis::sweep::{self, by_branch, Direction, Protocol, SweepSpec};
use rotor_studies::analysis::sweep::{SectionRow, SummaryRow, SweepFiles};

use super::{param_label, points_to_run, print_case, run_points, start_and_section, thread_pool};
use super::{
    ClassifyArgs, Figure, Out, Periods, Result, Resume, SectionArgs, SectionSetup, Study, Written,
};
use crate::model_args::describe;

/// Sweep η (or any parameter): X on the section against the parameter, every point
/// classified, under the same-initial-state protocol and/or continuation up and down.
#[derive(Args, Debug)]
pub struct Bifurcation {
    #[command(flatten)]
    pub setup: SectionSetup,
    /// Swept parameter: eta, drive.Omega, an FMU parameter name (clearance, contact.mu, …),
    /// or a start or section setting (start.ratio, start.radius, start.angle, rotor.theta,
    /// section.phase)
    #[arg(long, default_value = "eta", value_name = "NAME")]
    pub param: String,
    #[command(flatten)]
    pub section: SectionArgs,
    /// First value of the swept parameter (its unit) [eta: 0.55; required for any other]
    #[arg(long, value_name = "VALUE")]
    pub from: Option<f64>,
    /// Last value (its unit; included when on the grid) [eta: 1.5; required for any other]
    #[arg(long, value_name = "VALUE")]
    pub to: Option<f64>,
    /// Step (its unit) [eta: 0.0073; required for any other]
    #[arg(long, value_name = "VALUE")]
    pub step: Option<f64>,
    #[command(flatten)]
    pub periods: Periods<100, true>,
    /// Protocol
    #[arg(long, value_enum, default_value_t = ProtocolArg::Both)]
    pub protocol: ProtocolArg,
    #[command(flatten)]
    pub resume: Resume<true>,
    #[command(flatten)]
    pub classify: ClassifyArgs,
}

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum ProtocolArg {
    /// Every point from the same initial state (the paper's protocol)
    SameIc,
    /// Each point from the previous point's end state, up and down
    Continuation,
    /// Both
    Both,
}

/// η's grid when --param is eta and the flags do not say: 0.55 to 1.5 by 0.0073.
const ETA_GRID: (f64, f64, f64) = (0.55, 1.5, 0.0073);

impl Bifurcation {
    /// --from, --to and --step: as given, or η's grid for η; any other parameter has no
    /// default range (η's would be meaningless in its unit), so all three must be given.
    pub fn range(&self) -> Result<(f64, f64, f64)> {
        match (self.from, self.to, self.step) {
            (Some(from), Some(to), Some(step)) => Ok((from, to, step)),
            (from, to, step) if matches!(self.param.as_str(), "eta" | "nd.eta") => Ok((
                from.unwrap_or(ETA_GRID.0),
                to.unwrap_or(ETA_GRID.1),
                step.unwrap_or(ETA_GRID.2),
            )),
            _ => Err(format!(
                "bifurcation --param {}: give its range with --from, --to and --step (in its unit); \
only eta has a default range ({} … {}, step {})",
                self.param, ETA_GRID.0, ETA_GRID.1, ETA_GRID.2
            )),
        }
    }
}

/// A sweep's rows and sections read back from its files.
pub struct Results {
    case: Case,
    files: SweepFiles,
    rows: Vec<SummaryRow>,
    sections: Vec<SectionRow>,
}

impl Study for Bifurcation {
    type Results = Results;

    const NAME: &'static str = "bifurcation";

    fn run(&self, out: &mut Out) -> Result<Results> {
        let a = self;
        let (from, to, step) = a.range()?;
        thread_pool(a.resume.threads)?;
        let case = a.setup.case(a.section.section_phase, true)?;
        let mut probe = case;
        probe.set(&a.param, from)?;
        probe.check_start()?;
        probe.set(&a.param, to)?;
        probe.check_start()?;
        if !(step > 0.0 && to >= from) {
            return Err("need --step > 0 and --to ≥ --from".into());
        }
        let out = out.prefix()?;
        let branches = match a.protocol {
            ProtocolArg::SameIc => vec![(Protocol::SameInitial, Direction::Up)],
            ProtocolArg::Continuation => vec![
                (Protocol::Continuation, Direction::Up),
                (Protocol::Continuation, Direction::Down),
            ],
            ProtocolArg::Both => vec![
                (Protocol::SameInitial, Direction::Up),
                (Protocol::Continuation, Direction::Up),
                (Protocol::Continuation, Direction::Down),
            ],
        };
        let spec = SweepSpec {
            case,
            parameter: a.param.clone(),
            values: sweep::grid(from, to, step),
            transient: a.periods.transient,
            sampled: a.periods.sampled,
            classify: a.classify.settings(false),
            branches,
        };
        print_case(&case);
        let config = format!(
            "rotor-studies bifurcation param={} from={from} to={to} step={step} transient={} \
sampled={} {}{} | {}",
            a.param,
            a.periods.transient,
            a.periods.sampled,
            a.classify.fingerprint(),
            start_and_section(&case),
            describe(&case)
        );
        let (mut files, finished) = SweepFiles::open(&out, &config, a.resume.fresh)?;
        let todo = sweep::point_count(&spec, &finished);
        println!(
            "sweeping {} over {} values ({} … {}, step {}), {} transient + {} sampled periods per point, branches: {}; {}",
            a.param,
            spec.values.len(),
            from,
            spec.values.last().copied().unwrap_or(from),
            step,
            a.periods.transient,
            a.periods.sampled,
            spec.branches
                .iter()
                .map(|(p, d)| format!("{} {}", p.label(), d.label()))
                .collect::<Vec<_>>()
                .join(", "),
            points_to_run(todo, finished.len())
        );
        run_points(
            todo,
            "point",
            |on_point| Ok(sweep::run_sweep(&spec, &finished, on_point)),
            |r| files.append(r),
            |r| {
                r.error.as_ref().map(|e| {
                    format!(
                        "point {} = {} ({} {}): integration failed: {e}",
                        a.param,
                        r.value,
                        r.protocol.label(),
                        r.direction.label()
                    )
                })
            },
        )?;
        let rows = sweep::read_summary(&files.summary_path, &config)?;
        let sections = sweep::read_sections(&files.section_path)?;
        report_branches(&rows, &a.param);
        Ok(Results {
            case,
            files,
            rows,
            sections,
        })
    }

    fn save(&self, r: &Results, _out: &Path) -> Result<Vec<Written>> {
        Ok(vec![
            (
                r.files.summary_path.clone(),
                Some("one row per point".into()),
            ),
            (
                r.files.section_path.clone(),
                Some("the section samples".into()),
            ),
        ])
    }

    fn plot(&self, r: &Results, size: (u32, u32)) -> Figure {
        let panels = panels(&r.rows, &r.sections, &self.param, &r.case);
        Figure::charts(panels, size)
    }
}

/// Print, per branch, the runs of equal classification as value ranges.
fn report_branches(rows: &[SummaryRow], param: &str) {
    let by = by_branch(rows);
    let mut keys: Vec<_> = by.keys().copied().collect();
    keys.sort();
    for key in keys {
        let pts = &by[&key];
        println!(
            "{} {} ({} points), {param}:",
            key.0.label(),
            key.1.label(),
            pts.len()
        );
        let mut runs: Vec<(String, f64, f64, usize)> = Vec::new();
        for r in pts {
            let label = r.motion.map_or("?".into(), |m| m.label());
            match runs.last_mut() {
                Some(last) if last.0 == label => {
                    last.2 = r.value;
                    last.3 += 1;
                }
                _ => runs.push((label, r.value, r.value, 1)),
            }
        }
        for (label, lo, hi, n) in runs {
            println!("    {lo:.4} … {hi:.4}  {label} ({n})");
        }
    }
}

/// The plotted code of a motion: n for period-n, 0 quasi-periodic, -1 chaotic.
fn motion_code(m: Option<Motion>) -> f64 {
    match m {
        Some(Motion::NoContactPeriod1) => 1.0,
        Some(Motion::Periodic(n)) => n as f64,
        Some(Motion::QuasiPeriodic) => 0.0,
        Some(Motion::Chaotic) => -1.0,
        None => f64::NAN,
    }
}

/// The bifurcation diagram of a sweep of `param` read back from its files: X on the section
/// per protocol, the contact time fraction and the kind of motion against the parameter.
fn panels(rows: &[SummaryRow], sections: &[SectionRow], param: &str, case: &Case) -> Vec<Panel> {
    let xlabel = param_label(param);
    let branch_pts = |b: (Protocol, Direction)| -> Vec<(f64, f64)> {
        sections
            .iter()
            .filter(|s| s.branch == b)
            .map(|s| (s.value, s.x))
            .collect()
    };
    let same = branch_pts((Protocol::SameInitial, Direction::Up));
    let up = branch_pts((Protocol::Continuation, Direction::Up));
    let down = branch_pts((Protocol::Continuation, Direction::Down));
    let law = contact_law_name(case.params.contact_law);
    let mut panels = Vec::new();
    if !same.is_empty() {
        panels.push(
            Panel::new(
                format!(
                    "X on the section, every point from the same state ({law}, c = {} mm)",
                    case.params.clearance * 1e3
                ),
                xlabel.clone(),
                "X = x/c",
            )
            .with(Series::dots(same, plot::BLUE_)),
        );
    }
    if !up.is_empty() || !down.is_empty() {
        panels.push(
            Panel::new("X on the section, continuation", xlabel.clone(), "X = x/c")
                .with(Series::dots(down, plot::ORANGE_).labelled("down"))
                .with(Series::dots(up, plot::BLUE_).labelled("up")),
        );
    }
    let by = by_branch(rows);
    let colors = [
        (
            (Protocol::SameInitial, Direction::Up),
            plot::BLUE_,
            "same state",
        ),
        (
            (Protocol::Continuation, Direction::Up),
            plot::GREEN_,
            "cont. up",
        ),
        (
            (Protocol::Continuation, Direction::Down),
            plot::ORANGE_,
            "cont. down",
        ),
    ];
    let mut fraction =
        Panel::new("contact time fraction", xlabel.clone(), "fraction").y_range(-0.05, 1.05);
    let mut kind = Panel::new(
        "motion: n = period-n, 0 = quasi-periodic, -1 = chaotic",
        xlabel.clone(),
        "n",
    );
    for (b, color, label) in colors {
        if let Some(pts) = by.get(&b) {
            fraction = fraction.with(
                Series::line(
                    pts.iter().map(|r| (r.value, r.contact_fraction)).collect(),
                    color,
                )
                .labelled(label),
            );
            let mut s = Series::dots(
                pts.iter()
                    .map(|r| (r.value, motion_code(r.motion)))
                    .collect(),
                color,
            )
            .labelled(label);
            s.style = plot::Style::Dots(2);
            kind = kind.with(s);
        }
    }
    panels.push(fraction);
    panels.push(kind);
    panels
}
