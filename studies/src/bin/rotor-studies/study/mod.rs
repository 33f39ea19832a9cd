//! The studies of the command line, one module each, behind the [`Study`] trait: a study's
//! module holds its arguments (the subcommand's flags, a clap `Args` struct), its run, its CSV
//! files and its figure. [`execute`] drives every study the same way: run it (it prints the
//! set-up and what it finds), save its CSV files, draw its figure, print its report and list
//! the files written. Adding a study is one module here and one line of the `studies!` list
//! below.
//!
//! The shared pieces live here, written once: the output prefix and the "wrote" lines, the
//! flags every study of a section shares ([`OutputArgs`], [`ClassifyArgs`], [`SectionArgs`]),
//! the printed set-up ([`print_case`]) and the point runner of the parallel, resumable sweeps
//! ([`run_points`]). The engines (sections, classification, sweeps, drops, …) are the
//! library's ([`rotor_studies::analysis`]), as are the CSV helpers several studies share
//! ([`rotor_studies::analysis::store`]) and the SVG writer ([`rotor_studies::analysis::plot`]).

/// The studies, one line each: `module: Study…` declares the module (its file here) and a
/// subcommand per study type in it, named after the type in kebab case (`RunUp`: `run-up`),
/// its help the type's doc comment, in the order listed.
macro_rules! studies {
    ($($module:ident: $($(#[$attr:meta])* $study:ident)+,)*) => {
        $(pub mod $module;)*

        /// The subcommands.
        #[derive(clap::Subcommand, Debug)]
        pub enum Command {
            $($($(#[$attr])* $study(WithOutput<$module::$study>),)+)*
        }

        impl Command {
            pub fn execute(&self) -> Result<()> {
                match self {
                    $($(Command::$study(a) => a.execute(),)+)*
                }
            }
        }
    };
}

studies! {
    // `orbit`: the same run, for the orbit at each bearing (docs/two-planes.md).
    simulate: #[command(visible_alias = "orbit")] Simulate,
    poincare: Poincare,
    bifurcation: Bifurcation,
    map: Map,
    run: RunUp RunDown,
    touchdown: Touchdown,
    drop: Drop,
    campbell: Campbell,
    recover: Recover,
}

pub mod two_plane;

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};

use rotor_aux_bearing::model::{FrictionModel, RaceModel};
use rotor_aux_bearing::simulation::Simulation;
use rotor_studies::analysis::classify::{ClassifySettings, LyapunovMethod, Motion};
use rotor_studies::analysis::lyapunov::Spectrum;
use rotor_studies::analysis::plot::{self, MapPanel, Panel};
use rotor_studies::analysis::setup::Case;
use rotor_studies::analysis::store;

use crate::model_args::{describe, describe_start, DriveArgs, DriveModeArgs, ModelArgs, StartArgs};

pub type Result<T> = std::result::Result<T, String>;

/// A file a study wrote, with what it holds (said in parentheses) when given.
pub type Written = (PathBuf, Option<String>);

/// One study: `Self` is its flags (the subcommand's, less --out and --size: [`WithOutput`]).
pub trait Study: Args {
    /// What [`Study::run`] found: what the files, the figure and the report are made of.
    type Results;
    /// The name of its files without --out: `out/studies/<NAME>.*`.
    const NAME: &'static str;
    /// [`Study::NAME`], unless the flags choose another (a drop's sweep).
    fn name(&self) -> &'static str {
        Self::NAME
    }
    /// Check the flags and run the study, printing the set-up and what it does; `out` gives
    /// the output prefix (its folder made on first use). A sweep appends its points to its
    /// files as they finish and reads them back.
    fn run(&self, out: &mut Out) -> Result<Self::Results>;
    /// Write the study's CSV files under the prefix `out`; returns every file written, the
    /// sweeps' included, in the order they are listed.
    fn save(&self, results: &Self::Results, out: &Path) -> Result<Vec<Written>>;
    /// The figure drawn into `<prefix>.svg`; `size` is --size.
    fn plot(&self, results: &Self::Results, size: (u32, u32)) -> Figure;
    /// Printed once the files are written, before they are listed.
    fn report(&self, _results: &Self::Results) {}
}

// A study's flags and the output flags every study ends with (--out, --size): a subcommand
// (a plain comment: the subcommand's help is the study's doc comment).
#[derive(Args, Debug)]
pub struct WithOutput<S: Study> {
    #[command(flatten)]
    pub study: S,
    #[command(flatten)]
    pub output: OutputArgs,
}

impl<S: Study> WithOutput<S> {
    /// Run, save, plot and report the study, then list the files written.
    pub fn execute(&self) -> Result<()> {
        let study = &self.study;
        let mut out = Out::new(&self.output, study.name());
        let results = study.run(&mut out)?;
        let prefix = out.prefix()?;
        let mut files = study.save(&results, &prefix)?;
        let figure = study.plot(&results, self.output.size);
        files.push((figure.write(&prefix)?, None));
        study.report(&results);
        for (path, what) in &files {
            match what {
                Some(w) => println!("wrote {} ({w})", path.display()),
                None => println!("wrote {}", path.display()),
            }
        }
        Ok(())
    }
}

/// The model, the drive speed and the drive's mode: the set-up of a run at speed or torque.
#[derive(Args, Debug)]
pub struct DrivenSetup {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub drive: DriveArgs,
    #[command(flatten)]
    pub drive_mode: DriveModeArgs,
}

impl DrivenSetup {
    /// The case, driven at speed or by torque.
    pub fn case(&self) -> Result<Case> {
        let mut case = self.model.case(Some(&self.drive))?;
        self.drive_mode.apply(&mut case)?;
        Ok(case)
    }
}

/// The model, the drive speed and the start: the set-up of the studies on the section.
#[derive(Args, Debug)]
pub struct SectionSetup {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub drive: DriveArgs,
    #[command(flatten)]
    pub start: StartArgs,
}

impl SectionSetup {
    /// The case with its start placed (`checked`: refused where the start does not exist;
    /// a map places it anew at each point) and its section at θ ≡ `phase`.
    pub fn case(&self, phase: f64, checked: bool) -> Result<Case> {
        let mut case = self.model.case(Some(&self.drive))?;
        if checked {
            self.start.apply(&mut case, &self.model)?;
        } else {
            self.start.apply_unchecked(&mut case, &self.model)?;
        }
        case.set("section.phase", phase)?;
        Ok(case)
    }
}

/// The output prefix of a study: `--out` or `out/studies/<name>`, its folder made when it is
/// first asked for.
pub struct Out<'a> {
    args: &'a OutputArgs,
    name: &'static str,
    made: Option<PathBuf>,
}

impl<'a> Out<'a> {
    pub fn new(args: &'a OutputArgs, name: &'static str) -> Self {
        Out {
            args,
            name,
            made: None,
        }
    }

    /// The prefix, its folder made.
    pub fn prefix(&mut self) -> Result<PathBuf> {
        if let Some(p) = &self.made {
            return Ok(p.clone());
        }
        let p = self
            .args
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("out/studies").join(self.name));
        if let Some(dir) = p.parent() {
            if !dir.as_os_str().is_empty() {
                std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            }
        }
        self.made = Some(p.clone());
        Ok(p)
    }
}

/// A study's picture: panels drawn two to a row into `<prefix>.svg` of `size` px.
pub struct Figure {
    pub panels: Panels,
    pub size: (u32, u32),
}

/// The panels of a [`Figure`]: charts of series, or the coloured cells of a map.
pub enum Panels {
    Charts(Vec<Panel>),
    Map(Vec<MapPanel>),
}

impl Figure {
    pub fn charts(panels: Vec<Panel>, size: (u32, u32)) -> Self {
        Figure {
            panels: Panels::Charts(panels),
            size,
        }
    }

    /// Draw into `<prefix>.svg`; returns the file.
    pub fn write(&self, prefix: &Path) -> Result<PathBuf> {
        let svg = store::with_suffix(prefix, ".svg");
        match &self.panels {
            Panels::Charts(p) => plot::write_svg(&svg, p, 2, self.size)?,
            Panels::Map(p) => plot::write_svg(&svg, p, 2, self.size)?,
        }
        Ok(svg)
    }
}

#[derive(Args, Debug, Clone)]
#[command(next_help_heading = "Output")]
pub struct OutputArgs {
    /// Output path prefix: files are <PREFIX>.csv, <PREFIX>.svg (and <PREFIX>-*.csv)
    #[arg(long, value_name = "PREFIX")]
    pub out: Option<PathBuf>,
    /// Picture size in pixels, WIDTHxHEIGHT
    #[arg(long, value_name = "WxH", default_value = "1000x750", value_parser = parse_size)]
    pub size: (u32, u32),
}

fn parse_size(s: &str) -> Result<(u32, u32)> {
    let (w, h) = s
        .split_once('x')
        .ok_or("expected WIDTHxHEIGHT, e.g. 1000x750")?;
    Ok((
        w.parse().map_err(|_| "bad width")?,
        h.parse().map_err(|_| "bad height")?,
    ))
}

/// The workers of a resumable sweep and whether it starts over; `FILES`: its output is
/// several files (a bifurcation's), else one (a map's).
#[derive(Args, Debug, Clone)]
pub struct Resume<const FILES: bool> {
    /// Worker threads (default: every core)
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    #[arg(long, help = if FILES {
        "Start over instead of resuming the points already in the output files"
    } else {
        "Start over instead of resuming the points already in the output file"
    })]
    pub fresh: bool,
}

/// The forcing periods of a run on the section: discarded, then sampled (`SAMPLED` by
/// default); `PER_POINT`: per point of a sweep or map.
#[derive(Args, Debug, Clone)]
pub struct Periods<const SAMPLED: usize, const PER_POINT: bool> {
    #[arg(long, default_value_t = 500, value_name = "PERIODS", help = if PER_POINT {
        "Forcing periods discarded per point (1)"
    } else {
        "Forcing periods discarded before sampling (1)"
    })]
    pub transient: usize,
    #[arg(long, default_value = sampled_default(SAMPLED), value_name = "PERIODS", help = if PER_POINT {
        "Forcing periods sampled on the section per point (1)"
    } else {
        "Forcing periods sampled on the section (1)"
    })]
    pub sampled: usize,
}

/// The text of [`Periods`]'s default of --sampled (clap's `default_value_t` keeps one text
/// for every `SAMPLED`).
fn sampled_default(sampled: usize) -> &'static str {
    match sampled {
        100 => "100",
        200 => "200",
        1000 => "1000",
        n => unreachable!("add the text of --sampled {n}"),
    }
}

/// The phase of the stroboscopic section.
#[derive(Args, Debug, Clone)]
pub struct SectionArgs {
    /// Phase θ0 of the section: the state is sampled where θ ≡ θ0 (mod 2π) (rad) [0]
    #[arg(
        long = "section-phase",
        default_value_t = 0.0,
        value_name = "RAD",
        allow_hyphen_values = true
    )]
    pub section_phase: f64,
}

#[derive(Args, Debug, Clone)]
#[command(next_help_heading = "Classification")]
pub struct ClassifyArgs {
    /// Period-n tolerance: max-norm return distance of (X, Y, X', Y') after n periods (1)
    #[arg(long, default_value_t = 1e-4, value_name = "1")]
    pub period_tol: f64,
    /// Largest period n looked for (1)
    #[arg(long, default_value_t = 12, value_name = "N")]
    pub max_period: usize,
    /// Chaotic when the largest Lyapunov exponent exceeds this (natural log per forcing period)
    #[arg(long, default_value_t = 0.02, value_name = "1/PERIOD")]
    pub lyapunov_threshold: f64,
    /// Separation of the two trajectories of the exponent (nondimensional, units of c, c ω_n)
    #[arg(long, default_value_t = 1e-6, value_name = "1")]
    pub separation: f64,
    /// Skip the Lyapunov exponent; decide chaos by the 0–1 test (K > 0.5) instead
    #[arg(long)]
    pub no_lyapunov: bool,
    /// How the largest exponent is estimated (docs/lyapunov.md)
    #[arg(long, value_enum, default_value_t = LyapunovMethodArg::Variational)]
    pub lyapunov_method: LyapunovMethodArg,
}

impl ClassifyArgs {
    /// The classifier's settings; `spectrum`: the whole variational spectrum of every point,
    /// periodic ones too.
    pub fn settings(&self, spectrum: bool) -> ClassifySettings {
        ClassifySettings {
            period_tolerance: self.period_tol,
            max_period: self.max_period,
            lyapunov: !self.no_lyapunov,
            lyapunov_threshold: self.lyapunov_threshold,
            separation: self.separation,
            lyapunov_method: match self.lyapunov_method {
                LyapunovMethodArg::Variational => LyapunovMethod::Variational,
                LyapunovMethodArg::TwoTrajectory => LyapunovMethod::TwoTrajectory,
            },
            spectrum,
            ..ClassifySettings::default()
        }
    }

    /// The classifier's part of a sweep file's fingerprint.
    pub fn fingerprint(&self) -> String {
        format!(
            "period_tol={} max_period={} lyapunov={} threshold={} separation={} lyapunov_method={:?}",
            self.period_tol,
            self.max_period,
            !self.no_lyapunov,
            self.lyapunov_threshold,
            self.separation,
            self.lyapunov_method
        )
    }
}

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum LyapunovMethodArg {
    /// Variational equations with saltation matrices (every configuration)
    Variational,
    /// Two trajectories --separation apart, renormalised once per period
    TwoTrajectory,
}

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum DriveModeArg {
    /// Ω prescribed (drive.Omega): the drive holds it (drop: also after the failure)
    Speed,
    /// Ω a state (rotor.Omega), starting at drive.Omega (drop: the drive holds Ω until
    /// --drive-fail, zero torque after; simulate, touchdown: the torque --drive-torque)
    Torque,
}

/// Print the case: η, ω_n, ζ, e/c, the race and friction, the start, the section and the
/// model's settings.
pub fn print_case(case: &Case) {
    let p = &case.params;
    println!(
        "model: η = {:.4} (Ω = {:.2} rad/s), ω_n = {:.3} rad/s, ζ = {:.6}, e/c = {:.5}",
        case.eta(),
        case.inputs.drive_speed.value,
        p.natural_frequency(),
        p.damping_ratio(),
        p.eccentricity / p.clearance
    );
    println!("       {}", race_and_friction(case));
    if let Some(start) = describe_start(case) {
        println!("       {start}");
    }
    if case.section_phase != 0.0 {
        println!("       section θ ≡ {} rad (mod 2π)", case.section_phase);
    }
    println!("       {}", describe(case));
}

/// The start's and the section's settings for a sweep file's fingerprint: empty for the
/// given start and the section θ ≡ 0 (so that files of the earlier sweeps still resume).
pub fn start_and_section(case: &Case) -> String {
    let mut s = String::new();
    if case.start.kind != rotor_studies::analysis::setup::StartKind::Given {
        s += &format!(
            " start={:?} ratio={:?} radius={:?} angle={}",
            case.start.kind, case.start.ratio, case.start.radius, case.start.angle
        );
    }
    if case.section_phase != 0.0 {
        s += &format!(" section_phase={}", case.section_phase);
    }
    s
}

/// The race's motion and the friction law in words, for the printed summaries.
pub fn race_and_friction(case: &Case) -> String {
    let p = &case.params;
    let race = match p.race_model {
        RaceModel::Fixed => "race.motion = fixed (ω_r ≡ 0)".to_string(),
        RaceModel::Rotating => format!(
            "race.motion = rotating (J = {} kg m², b = {} N m s/rad, T_c = {} N m, R_r = {} m, ω_r(0) = {} rad/s)",
            p.race_inertia,
            p.race_drag_viscous,
            p.race_drag_coulomb,
            p.race_radius(),
            case.initial[rotor_aux_bearing::model::system::state::OMEGA_R]
        ),
    };
    let friction = match p.friction_model {
        FrictionModel::Regularised => format!(
            "contact.frictionModel = regularised (μ = {}, v_ε = {} m/s)",
            p.friction_coefficient, p.slip_regularisation
        ),
        FrictionModel::StickSlip => format!(
            "contact.frictionModel = stickSlip (μ = {}, sticking as a contact mode)",
            p.friction_coefficient
        ),
    };
    format!("{race}; {friction}")
}

/// How a single run starts: the output prefix with its folder made, the case printed, the
/// clock started and the simulation started.
pub fn begin(case: &Case, out: &mut Out) -> Result<(Instant, Simulation)> {
    out.prefix()?;
    print_case(case);
    let started = Instant::now();
    let sim = case.start().map_err(|e| e.to_string())?;
    Ok((started, sim))
}

/// Size the rayon pool of a sweep: `threads` workers, or every core when None.
pub fn thread_pool(threads: Option<usize>) -> Result<()> {
    if let Some(n) = threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The progress bar of a sweep of `todo` points.
fn progress_bar(todo: usize) -> Result<ProgressBar> {
    let bar = ProgressBar::new(todo as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{wide_bar}] {pos}/{len} points, {per_sec}, ETA {eta}",
        )
        .map_err(|e| e.to_string())?
        .progress_chars("=> "),
    );
    Ok(bar)
}

/// Run a sweep's `todo` points under a progress bar and report the time taken. `run` runs
/// them (on the rayon pool, see [`thread_pool`]) and calls the callback it is given as each
/// point finishes, from any worker; the callback writes the point with `write` (the first
/// write error is kept and returned once every point has run), prints `message`'s line for
/// the point above the bar (its failure, or what was asked to be printed of it), and moves
/// the bar on. Prints `ran N <noun>s in S s (M ms per <noun>)` and returns what `run`
/// returned.
pub fn run_points<P, W>(
    todo: usize,
    noun: &str,
    run: impl FnOnce(&(dyn Fn(&P) + Sync)) -> Result<Vec<P>>,
    write: W,
    message: impl Fn(&P) -> Option<String> + Sync,
) -> Result<Vec<P>>
where
    W: FnMut(&P) -> Result<()> + Send,
{
    let started = Instant::now();
    let bar = progress_bar(todo)?;
    let write = Mutex::new(write);
    let write_error = Mutex::new(None::<String>);
    let done = run(&|p: &P| {
        if let Err(e) = (write.lock().unwrap())(p) {
            write_error.lock().unwrap().get_or_insert(e);
        }
        if let Some(line) = message(p) {
            bar.println(line);
        }
        bar.inc(1);
    })?;
    bar.finish_and_clear();
    if let Some(e) = write_error.into_inner().unwrap() {
        return Err(e);
    }
    let elapsed = started.elapsed().as_secs_f64();
    println!(
        "ran {} {noun}s in {elapsed:.2} s ({:.1} ms per {noun})",
        done.len(),
        1e3 * elapsed / done.len().max(1) as f64
    );
    Ok(done)
}

/// The line that starts a sweep's report on how much there is to do.
pub fn points_to_run(todo: usize, finished: usize) -> String {
    format!(
        "{todo} points to run{} on {} threads",
        if finished == 0 {
            String::new()
        } else {
            format!(" ({finished} already finished, resumed)")
        },
        rayon::current_num_threads()
    )
}

/// A swept parameter's axis label: η spelt out, else its name.
pub fn param_label(param: &str) -> String {
    if param == "eta" {
        "η = Ω/ω_n".to_string()
    } else {
        param.to_string()
    }
}

/// The lines that print a Lyapunov spectrum of a motion `motion`: the exponents per period
/// and per second, and their sum against the mean divergence plus the saltations' ln |det S|
/// (Liouville, docs/lyapunov.md), which it must equal up to the integration's error.
pub fn spectrum_lines(s: &Spectrum, motion: Motion) -> [String; 2] {
    let list = |v: &[f64], digits: usize| {
        v.iter()
            .map(|l| format!("{l:.digits$}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let floquet = match motion {
        Motion::NoContactPeriod1 | Motion::Periodic(_) => format!(
            "; {} is periodic: these are its Floquet exponents ln|μ| per period",
            motion.label()
        ),
        _ => String::new(),
    };
    [
        format!(
            "Lyapunov spectrum (variational, {} tangent states, over {} periods{floquet}): λ = {} per period ({} 1/s)",
            s.states.len(),
            s.periods,
            list(&s.exponents, 6),
            list(&s.per_unit_time(), 3)
        ),
        format!(
            "  Σλ = {:.9} per period; divergence + Σ ln|det S| = {:.9} ({:.9} + {:.9}, {} saltations)",
            s.sum(),
            s.divergence + s.saltation_log_det,
            s.divergence,
            s.saltation_log_det,
            s.saltations
        ),
    ]
}
