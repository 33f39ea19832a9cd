//! The two-plane rotor's recorded runs and its drop (docs/two-planes.md section 9): a run is
//! one case of a RotorTwoBearings ensemble ([`super::ensemble`], the same procedure as
//! `rotor-studies drop --ensemble` and `rotor-ensemble run`), sampled at every communication
//! point; the drop's figures per bearing come from the samples and the FMU's outputs, each
//! bearing's start of rolling from the planar drop's rule ([`super::touchdown::Rolling::find`])
//! on that bearing's samples and events.

use std::cell::RefCell;

use model_description::Variable;
use rotor_aux_bearing::model::{FrictionModel, RaceModel};
use rotor_two_bearings::state::{self, station, State, BEARING_STATES};

use super::ensemble::{case, Ensemble, Value};
use super::touchdown::{BearingPoint, Rolling, RollingRule};

/// The outputs a recorded run reads at every communication point, by bearing (A, B).
const PER_BEARING: [&str; 8] = [
    "x",
    "y",
    "N",
    "active",
    "slip",
    "sticking",
    "energy.friction",
    "energy.raceDrag",
];

/// One communication point of a recorded run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub t: f64,
    /// The continuous state (translation, tilt, θ).
    pub state: State,
    /// Each bearing's station relative to its centre, u(z_k) − misalignment (m).
    pub offset: [[f64; 2]; 2],
    /// Each bearing's normal force (N).
    pub normal: [f64; 2],
    pub in_contact: [bool; 2],
    /// Each bearing's slip velocity v_s (m/s), stick (stick–slip law), friction heat and race
    /// drag loss so far (J).
    pub slip: [f64; 2],
    pub sticking: [bool; 2],
    pub heat: [f64; 2],
    pub race_drag: [f64; 2],
}

impl Sample {
    /// Bearing `k` at this sample, its race's radius `race_radius` (m).
    fn bearing(&self, k: usize, race_radius: f64) -> BearingPoint {
        let race_omega = self.state[BEARING_STATES[k].omega_r];
        BearingPoint {
            t: self.t,
            in_contact: self.in_contact[k],
            slip: self.slip[k],
            heat: self.heat[k],
            race_drag: self.race_drag[k],
            race_omega,
            rotor_surface_speed: self.slip[k] + race_radius * race_omega,
        }
    }
}

/// What is set for a run: the FMU's settings by name (TOML values) and the `[run]` table.
#[derive(Clone, Debug, PartialEq)]
pub struct Setup {
    pub base: toml::Table,
    pub stop: f64,
    pub step: f64,
    /// Both AMBs fail (ambA.active = ambB.active = false) at this time; past `stop`: never.
    pub fail: f64,
    pub tolerance: Option<f64>,
}

/// A recorded run: its samples, the bearings' stations and the default outputs at the end.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    pub samples: Vec<Sample>,
    /// bearingA.z, bearingB.z (m).
    pub z: [f64; 2],
    /// The final values of the model's default outputs (ensemble::TWO_PLANE_OUTPUTS).
    pub outputs: Vec<(&'static str, f64)>,
    /// The ensemble the run is (for the table's other rows).
    pub ensemble: Ensemble,
    /// race.motion = rotating: the races spin up, and may roll.
    pub race_rotating: bool,
    /// Each bearing's start of rolling (docs/two-planes.md section 9; None with fixed races).
    pub rolling: [Option<Rolling>; 2],
}

impl Setup {
    /// The one-case ensemble file of this run.
    pub fn ensemble_text(&self) -> String {
        let mut run = toml::Table::new();
        run.insert("stop".into(), self.stop.into());
        run.insert("step".into(), self.step.into());
        run.insert("fail".into(), self.fail.into());
        if let Some(tol) = self.tolerance {
            run.insert("tolerance".into(), tol.into());
        }
        let mut doc = toml::Table::new();
        doc.insert("model".into(), "RotorTwoBearings".into());
        doc.insert("count".into(), 1.into());
        doc.insert("seed".into(), 0.into());
        doc.insert("run".into(), run.into());
        doc.insert("base".into(), self.base.clone().into());
        doc.to_string()
    }
}

fn real(v: Value) -> f64 {
    match v {
        Value::Real(x) => x,
        Value::Integer(k) => f64::from(k),
        Value::Boolean(b) => f64::from(u8::from(b)),
    }
}

/// Runs `setup` and records every communication point.
pub fn record(setup: &Setup) -> Result<Record, String> {
    record_case(Ensemble::parse(&setup.ensemble_text())?, 0)
}

/// Runs case `i` of the RotorTwoBearings ensemble `e` (its draws, the same procedure as its
/// row in the store) and records every communication point, and right after every event
/// each bearing's first stick (`case::run_observed`: the same samples).
pub fn record_case(e: Ensemble, i: u64) -> Result<Record, String> {
    let var = |name: &str| e.model.variable(name, "two-plane run");
    let states: Vec<&'static Variable> = state::STATE_NAMES
        .iter()
        .map(|n| var(n))
        .collect::<Result<_, _>>()?;
    let per: Vec<[&'static Variable; 8]> = ["A", "B"]
        .iter()
        .map(|k| {
            let v = |q: &str| var(&format!("bearing{k}.{q}"));
            Ok([
                v(PER_BEARING[0])?,
                v(PER_BEARING[1])?,
                v(PER_BEARING[2])?,
                v(PER_BEARING[3])?,
                v(PER_BEARING[4])?,
                v(PER_BEARING[5])?,
                v(PER_BEARING[6])?,
                v(PER_BEARING[7])?,
            ])
        })
        .collect::<Result<_, String>>()?;
    // Read once at t = 0: the stations, the races' radii R_r = R + c (docs/model.md), the
    // race and the friction law.
    let geometry: Vec<&'static Variable> = [
        "bearingA.z",
        "bearingB.z",
        "bearingA.R",
        "bearingB.R",
        "bearingA.clearance",
        "bearingB.clearance",
        "contact.vSlip",
        "race.motion",
        "contact.frictionModel",
    ]
    .iter()
    .map(|n| var(n))
    .collect::<Result<_, _>>()?;
    let rec = RefCell::new(Recorder {
        samples: Vec::with_capacity(e.run.steps as usize + 2),
        ..Recorder::default()
    });
    let sample = |t: f64, read: &dyn Fn(&'static Variable) -> Value| {
        let mut state = [0.0; state::N];
        for (x, v) in state.iter_mut().zip(&states) {
            *x = real(read(v));
        }
        let at = |k: usize, q: usize| real(read(per[k][q]));
        Sample {
            t,
            state,
            offset: [[at(0, 0), at(0, 1)], [at(1, 0), at(1, 1)]],
            normal: [at(0, 2), at(1, 2)],
            in_contact: [at(0, 3) != 0.0, at(1, 3) != 0.0],
            slip: [at(0, 4), at(1, 4)],
            sticking: [at(0, 5) != 0.0, at(1, 5) != 0.0],
            heat: [at(0, 6), at(1, 6)],
            race_drag: [at(0, 7), at(1, 7)],
        }
    };
    let mut on_sample = |t: f64, read: &dyn Fn(&'static Variable) -> Value| {
        let mut r = rec.borrow_mut();
        if r.samples.is_empty() {
            let g: Vec<f64> = geometry.iter().map(|v| real(read(v))).collect();
            r.z = [g[0], g[1]];
            r.race_radius = [g[2] + g[4], g[3] + g[5]];
            r.race_rotating = g[7] == f64::from(RaceModel::Rotating.code());
            r.rule = Some(RollingRule::of(
                g[8] == f64::from(FrictionModel::StickSlip.code()),
                g[6],
            ));
        }
        let s = sample(t, read);
        if r.samples.is_empty() {
            // As the planar run's first sample: a stick present at the start is none.
            r.sticking = s.sticking;
        } else {
            r.observe(&s);
            if let Err(why) = r.roll(&s) {
                r.error.get_or_insert(why);
            }
        }
        r.samples.push(s);
    };
    let mut on_event = |t: f64, read: &dyn Fn(&'static Variable) -> Value| {
        let s = sample(t, read);
        rec.borrow_mut().observe(&s);
    };
    let outputs = case::run_observed(&e, i, &mut on_sample, Some(&mut on_event))?;
    let r = rec.into_inner();
    if let Some(why) = r.error {
        return Err(why);
    }
    let outputs = e
        .outputs
        .iter()
        .zip(outputs)
        .map(|(v, x)| (v.name, real(x)))
        .collect();
    Ok(Record {
        samples: r.samples,
        z: r.z,
        outputs,
        ensemble: e,
        race_rotating: r.race_rotating,
        rolling: r.rolling,
    })
}

/// What [`record_case`] keeps while the run goes.
#[derive(Default)]
struct Recorder {
    samples: Vec<Sample>,
    z: [f64; 2],
    race_radius: [f64; 2],
    race_rotating: bool,
    rule: Option<RollingRule>,
    /// Each bearing's stick at the last point seen (a sample or an event).
    sticking: [bool; 2],
    /// Each bearing's first stick since the last sample, at the event that started it.
    stick: [Option<BearingPoint>; 2],
    rolling: [Option<Rolling>; 2],
    error: Option<String>,
}

impl Recorder {
    /// A point of the run (a sample or right after an event): a bearing that sticks there and
    /// did not at the point before has stuck at it (an event: the stick–slip law's Stick).
    fn observe(&mut self, s: &Sample) {
        for k in 0..2 {
            if s.sticking[k] && !self.sticking[k] && self.stick[k].is_none() {
                self.stick[k] = Some(s.bearing(k, self.race_radius[k]));
            }
            self.sticking[k] = s.sticking[k];
        }
    }

    /// The start of rolling of each bearing that has not rolled, in the interval ending at
    /// sample `s` (with a rotating race only).
    fn roll(&mut self, s: &Sample) -> Result<(), String> {
        for k in 0..2 {
            let stick = self.stick[k].take();
            let (Some(rule), true, None) = (self.rule, self.race_rotating, self.rolling[k]) else {
                continue;
            };
            let at = |_| stick.ok_or_else(|| "no stick recorded".to_string());
            self.rolling[k] = Rolling::find(
                rule,
                stick.map(|p| p.t),
                at,
                &s.bearing(k, self.race_radius[k]),
            )?;
        }
        Ok(())
    }
}

/// Forward or backward whirl of a station's orbit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Whirl {
    Forward,
    Backward,
}

/// In phase or in opposition: the two stations' orbits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    Cylindrical,
    Conical,
}

/// One bearing's figures of a drop (times from the failure).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BearingFigures {
    /// The first contact onset: time after the failure (s) and impact velocity δ' (m/s).
    pub impact: Option<(f64, f64)>,
    /// The largest normal force (N).
    pub peak_force: f64,
    pub onsets: f64,
    /// The friction heat (J).
    pub heat: f64,
    /// The time integral of the station orbit's angular momentum per unit mass about the
    /// bearing centre, ∫ (x v_y − y v_x) dt after the failure (m²), and its sign's whirl
    /// (relative to the spin, Ω > 0).
    pub angular_momentum: f64,
    pub whirl: Whirl,
    /// The start of the race's rolling (docs/two-planes.md section 9): its time after the
    /// failure (s) and the bearing's friction heat until then (J); None if it never rolls or
    /// the race is fixed ([`DropFigures::race_rotating`]).
    pub rolling: Option<(f64, f64)>,
}

/// The drop's figures: per bearing, and the whirl's shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DropFigures {
    pub bearing: [BearingFigures; 2],
    /// The phase of B's station orbit against A's after the failure (rad, in (−π, π]): the
    /// argument of Σ (u_B − ū_B) conj(u_A − ū_A) over the samples, each orbit about its mean.
    pub phase: f64,
    pub shape: Shape,
    /// race.motion = rotating.
    pub race_rotating: bool,
}

impl Record {
    /// A final output's value by name.
    pub fn output(&self, name: &str) -> Option<f64> {
        self.outputs
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, x)| *x)
    }

    /// The drop's figures, the AMBs having failed at `fail`.
    pub fn drop_figures(&self, fail: f64) -> DropFigures {
        let after: Vec<&Sample> = self.samples.iter().filter(|s| s.t >= fail).collect();
        let bearing = [0, 1].map(|k| {
            let name = ["A", "B"][k];
            let out = |q: &str| {
                self.output(&format!("bearing{name}.{q}"))
                    .unwrap_or(f64::NAN)
            };
            let count = out("count");
            let impact = (count > 0.0).then(|| (out("impactTime") - fail, out("impactVelocity")));
            let mut momentum = 0.0;
            for w in after.windows(2) {
                let l = |s: &Sample| {
                    let v = station(&s.state, self.z[k]).velocity;
                    s.offset[k][0] * v.y - s.offset[k][1] * v.x
                };
                momentum += 0.5 * (l(w[0]) + l(w[1])) * (w[1].t - w[0].t);
            }
            BearingFigures {
                impact,
                peak_force: out("Nmax"),
                onsets: count,
                heat: out("energy.friction"),
                angular_momentum: momentum,
                whirl: if momentum >= 0.0 {
                    Whirl::Forward
                } else {
                    Whirl::Backward
                },
                rolling: self.rolling[k].map(|r| (r.time - fail, r.heat)),
            }
        });
        let n = after.len().max(1) as f64;
        let mean = |k: usize| {
            after.iter().fold([0.0, 0.0], |m, s| {
                [m[0] + s.offset[k][0] / n, m[1] + s.offset[k][1] / n]
            })
        };
        let (ma, mb) = (mean(0), mean(1));
        // Σ (b conj a) with a = u_A − ū_A, b = u_B − ū_B as complex numbers.
        let (mut re, mut im) = (0.0, 0.0);
        for s in &after {
            let (ax, ay) = (s.offset[0][0] - ma[0], s.offset[0][1] - ma[1]);
            let (bx, by) = (s.offset[1][0] - mb[0], s.offset[1][1] - mb[1]);
            re += bx * ax + by * ay;
            im += by * ax - bx * ay;
        }
        let phase = f64::atan2(im, re);
        DropFigures {
            bearing,
            phase,
            shape: if phase.abs() < std::f64::consts::FRAC_PI_2 {
                Shape::Cylindrical
            } else {
                Shape::Conical
            },
            race_rotating: self.race_rotating,
        }
    }
}

/// Which bearing touched first.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum First {
    A,
    B,
    /// Both within [`TIE`].
    Both,
    Neither,
}

/// First impacts closer than this (s) are simultaneous: the events are located to ~1e-12 s.
pub const TIE: f64 = 1e-9;

impl DropFigures {
    /// The bearing that touched first.
    pub fn first(&self) -> First {
        match (self.bearing[0].impact, self.bearing[1].impact) {
            (None, None) => First::Neither,
            (Some(_), None) => First::A,
            (None, Some(_)) => First::B,
            (Some((a, _)), Some((b, _))) if (a - b).abs() <= TIE => First::Both,
            (Some((a, _)), Some((b, _))) if a < b => First::A,
            _ => First::B,
        }
    }
}

impl First {
    pub fn label(self) -> &'static str {
        match self {
            First::A => "A",
            First::B => "B",
            First::Both => "both (within 1e-9 s)",
            First::Neither => "neither",
        }
    }
}

impl Whirl {
    pub fn label(self) -> &'static str {
        match self {
            Whirl::Forward => "forward",
            Whirl::Backward => "backward",
        }
    }
}

impl Shape {
    pub fn label(self) -> &'static str {
        match self {
            Shape::Cylindrical => "cylindrical",
            Shape::Conical => "conical",
        }
    }
}
