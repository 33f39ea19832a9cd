//! Bifurcation sweeps: a parameter (η or any parameter of [`super::setup::PARAMETERS`])
//! stepped over a grid, with a transient and sampled periods per point, under two protocols:
//! - [`Protocol::SameInitial`] (the paper's): every point starts from the case's initial state;
//! - [`Protocol::Continuation`]: each point starts from the state the previous one ended in,
//!   swept up from the lowest value and, as a separate chain, down from the highest (the down
//!   chain starts from the case's initial state at the highest value, so that the two chains
//!   are independent and run at the same time).
//!
//! Points run in parallel on the rayon thread pool: the two continuation chains first (each
//! strictly in order), every same-initial-state point as its own task.

pub mod files;

use std::collections::{HashMap, VecDeque};
use std::sync::Mutex;

use rotor_aux_bearing::model::State;
use rotor_aux_bearing::simulation::Simulation;

pub use files::{by_branch, read_sections, read_summary, SectionRow, SummaryRow, SweepFiles};

use super::classify::{classify_with_spectrum, Classification, ClassifySettings};
use super::lyapunov::Spectrum;
use super::section::{sample_at, settle_at, Section};
use super::setup::Case;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Protocol {
    SameInitial,
    Continuation,
}

impl Protocol {
    pub fn label(&self) -> &'static str {
        match self {
            Protocol::SameInitial => "same-ic",
            Protocol::Continuation => "continuation",
        }
    }
    pub fn from_label(s: &str) -> Option<Self> {
        match s {
            "same-ic" => Some(Protocol::SameInitial),
            "continuation" => Some(Protocol::Continuation),
            _ => None,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Direction {
    Up,
    Down,
}

impl Direction {
    pub fn label(&self) -> &'static str {
        match self {
            Direction::Up => "up",
            Direction::Down => "down",
        }
    }
    pub fn from_label(s: &str) -> Option<Self> {
        match s {
            "up" => Some(Direction::Up),
            "down" => Some(Direction::Down),
            _ => None,
        }
    }
}

/// One branch of a sweep: a protocol and a direction (same-initial-state points are `Up`).
pub type Branch = (Protocol, Direction);

/// What to sweep and how.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSpec {
    pub case: Case,
    /// `eta`, `drive.Omega` or an FMU parameter name.
    pub parameter: String,
    /// The grid, ascending.
    pub values: Vec<f64>,
    /// Forcing periods discarded, and sampled on the section, per point.
    pub transient: usize,
    pub sampled: usize,
    pub classify: ClassifySettings,
    pub branches: Vec<Branch>,
}

/// The grid `from, from + step, …` up to `to` (inclusive within a millionth of a step).
pub fn grid(from: f64, to: f64, step: f64) -> Vec<f64> {
    let n = ((to - from) / step + 1e-6).floor().max(0.0) as usize;
    (0..=n).map(|i| from + i as f64 * step).collect()
}

/// The finished result of one point.
#[derive(Clone, Debug, PartialEq)]
pub struct PointResult {
    pub protocol: Protocol,
    pub direction: Direction,
    /// Index in the ascending grid.
    pub index: usize,
    pub value: f64,
    /// η of the point.
    pub eta: f64,
    pub section: Section,
    pub classification: Classification,
    /// The whole Lyapunov spectrum over the sampled periods, when
    /// [`ClassifySettings::spectrum`] asked for it (None: not asked, or the run failed).
    pub spectrum: Option<Spectrum>,
    /// Mean whirl ratio ψ'/Ω over the section samples, and over those in contact (NaN if none).
    pub whirl_mean: f64,
    pub whirl_contact: f64,
    /// Where the run ended (the start of the next continuation point).
    pub end_time: f64,
    pub end_state: State,
    /// Error message if the integration failed (then the section is what was reached).
    pub error: Option<String>,
}

impl PointResult {
    /// `forward`, `backward`, `mixed` (both signs over the samples) from the whirl ratio.
    pub fn whirl_direction(&self) -> &'static str {
        let pts = &self.section.points;
        let fwd = pts.iter().filter(|p| p.whirl_ratio > 0.0).count();
        let bwd = pts.iter().filter(|p| p.whirl_ratio < 0.0).count();
        match (fwd, bwd) {
            (_, 0) => "forward",
            (0, _) => "backward",
            _ => "mixed",
        }
    }
}

/// Where a point starts.
#[derive(Clone, Copy, Debug)]
pub enum Start {
    Initial,
    /// A continuation: time and state at the end of the previous point.
    From(f64, State),
}

/// One point's run ([`run_point`]): its section, classification and spectrum (when asked
/// for), where it ended, and its error if the integration failed (then the section is what
/// was reached).
#[derive(Clone, Debug)]
pub struct PointRun {
    pub section: Section,
    pub classification: Classification,
    pub spectrum: Option<Spectrum>,
    pub sim: Simulation,
    pub error: Option<String>,
}

/// Run one point: `case` already holds the point's parameter value.
pub fn run_point(
    case: &Case,
    start: Start,
    transient: usize,
    sampled: usize,
    settings: &ClassifySettings,
) -> PointRun {
    let sim = match start {
        Start::Initial => case.start(),
        Start::From(t, y) => Simulation::new(case.params, case.inputs, case.settings, t, y)
            .map_err(super::setup::StartError::Setup),
    };
    let mut sim = match sim {
        Ok(s) => s,
        // a start that does not exist at this point (a whirl without its orbit): a failed
        // point, reported with the given initial state
        Err(super::setup::StartError::Placement(e)) => {
            let sim = Simulation::new(case.params, case.inputs, case.settings, 0.0, case.initial)
                .unwrap_or_else(|e| panic!("invalid case: {e}"));
            return failed(Section::default(), sim, e);
        }
        Err(e) => panic!("invalid case: {e}"),
    };
    if let Err(e) = settle_at(&mut sim, transient, case.section_phase) {
        return failed(Section::default(), sim, e.to_string());
    }
    let after_transient = sim;
    let section = match sample_at(&mut sim, sampled, case.section_phase) {
        Ok(s) => s,
        Err(e) => return failed(Section::default(), sim, e.to_string()),
    };
    match classify_with_spectrum(&section, &after_transient, case.settings, settings) {
        Ok((classification, spectrum)) => PointRun {
            section,
            classification,
            spectrum,
            sim,
            error: None,
        },
        Err(e) => failed(section, sim, format!("Lyapunov run: {e}")),
    }
}

/// The run of a point that failed with `e` after reaching `section`, ending in `sim`.
fn failed(section: Section, sim: Simulation, e: String) -> PointRun {
    let classification = Classification {
        motion: super::classify::Motion::QuasiPeriodic,
        best_return: f64::NAN,
        best_period: 0,
        lyapunov: f64::NAN,
        k01: f64::NAN,
    };
    PointRun {
        section,
        classification,
        spectrum: None,
        sim,
        error: Some(e),
    }
}

/// The [`PointResult`] of a run of [`run_point`] for grid point `index` (value `value`) of
/// the branch (`protocol`, `direction`): its section, classification, whirl means and end.
pub fn finish(
    protocol: Protocol,
    direction: Direction,
    index: usize,
    value: f64,
    case: &Case,
    run: PointRun,
) -> PointResult {
    let PointRun {
        section,
        classification,
        spectrum,
        sim,
        error,
    } = run;
    let n = section.points.len().max(1) as f64;
    let whirl_mean = section.points.iter().map(|p| p.whirl_ratio).sum::<f64>() / n;
    let contact: Vec<f64> = section
        .points
        .iter()
        .filter(|p| p.in_contact)
        .map(|p| p.whirl_ratio)
        .collect();
    let whirl_contact = super::mean_or_nan(&contact);
    PointResult {
        protocol,
        direction,
        index,
        value,
        eta: case.eta(),
        section,
        classification,
        spectrum,
        whirl_mean,
        whirl_contact,
        end_time: sim.time(),
        end_state: *sim.state(),
        error,
    }
}

/// Points already finished (from an interrupted run): by branch and grid index, with the
/// end time and state that a continuation resumes from.
pub type Finished = HashMap<(Branch, usize), (f64, State)>;

enum Task {
    Chain(Direction, Vec<usize>, Start),
    Point(usize),
}

/// Run the sweep, skipping the `finished` points; `on_point` is called (from worker threads)
/// as each point completes, in order within a continuation chain. Returns the new points.
pub fn run_sweep<F>(spec: &SweepSpec, finished: &Finished, on_point: F) -> Vec<PointResult>
where
    F: Fn(&PointResult) + Sync,
{
    let point = |protocol: Protocol, direction: Direction, i: usize, start: Start| {
        let mut case = spec.case;
        case.set(&spec.parameter, spec.values[i])
            .unwrap_or_else(|e| panic!("sweep value: {e}"));
        let run = run_point(&case, start, spec.transient, spec.sampled, &spec.classify);
        finish(protocol, direction, i, spec.values[i], &case, run)
    };
    let mut tasks = VecDeque::new();
    let n = spec.values.len();
    for &(protocol, direction) in &spec.branches {
        if protocol != Protocol::Continuation {
            continue;
        }
        let order: Vec<usize> = match direction {
            Direction::Up => (0..n).collect(),
            Direction::Down => (0..n).rev().collect(),
        };
        let branch = (protocol, direction);
        let done = order
            .iter()
            .take_while(|&&i| finished.contains_key(&(branch, i)))
            .count();
        let start = match done {
            0 => Start::Initial,
            _ => {
                let (t, y) = finished[&(branch, order[done - 1])];
                Start::From(t, y)
            }
        };
        if done < n {
            tasks.push_back(Task::Chain(direction, order[done..].to_vec(), start));
        }
    }
    if spec
        .branches
        .contains(&(Protocol::SameInitial, Direction::Up))
    {
        let branch = (Protocol::SameInitial, Direction::Up);
        for i in 0..n {
            if !finished.contains_key(&(branch, i)) {
                tasks.push_back(Task::Point(i));
            }
        }
    }
    let results = Mutex::new(Vec::new());
    run_queue(tasks, |task| match task {
        Task::Chain(direction, order, mut start) => {
            for i in order {
                let r = point(Protocol::Continuation, direction, i, start);
                start = Start::From(r.end_time, r.end_state);
                on_point(&r);
                let failed = r.error.is_some();
                results.lock().unwrap().push(r);
                if failed {
                    break;
                }
            }
        }
        Task::Point(i) => {
            let r = point(Protocol::SameInitial, Direction::Up, i, Start::Initial);
            on_point(&r);
            results.lock().unwrap().push(r);
        }
    });
    let mut out = results.into_inner().unwrap();
    out.sort_by_key(|r| (r.protocol, r.direction, r.index));
    out
}

/// Work through `tasks` on every thread of the rayon pool, each worker taking the next task
/// from the front of the queue as it becomes free (a long task does not hold up the others).
pub fn run_queue<T: Send>(tasks: VecDeque<T>, work: impl Fn(T) + Sync) {
    let queue = Mutex::new(tasks);
    let workers = rayon::current_num_threads().max(1);
    rayon::scope(|s| {
        for _ in 0..workers {
            s.spawn(|_| loop {
                let task = queue.lock().unwrap().pop_front();
                let Some(task) = task else { break };
                work(task);
            });
        }
    });
}

/// `n` values from `from` to `to`, both included, evenly spaced (`from` alone if n = 1).
pub fn linspace(from: f64, to: f64, n: usize) -> Vec<f64> {
    match n {
        0 => Vec::new(),
        1 => vec![from],
        // rounded to 12 digits, so that 0.05:0.3:11 gives 0.075, not 0.07500000000000001
        _ => (0..n)
            .map(|i| {
                let v = from + (to - from) * i as f64 / (n - 1) as f64;
                format!("{v:.11e}").parse().unwrap_or(v)
            })
            .collect(),
    }
}

/// The number of points a sweep will run (for a progress bar).
pub fn point_count(spec: &SweepSpec, finished: &Finished) -> usize {
    spec.branches
        .iter()
        .map(|&b| {
            (0..spec.values.len())
                .filter(|&i| !finished.contains_key(&(b, i)))
                .count()
        })
        .sum()
}
