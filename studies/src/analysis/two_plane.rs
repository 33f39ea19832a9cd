//! The two-plane rotor's recorded runs and its drop (docs/two-planes.md section 9): a run is
//! one case of a RotorTwoBearings ensemble ([`super::ensemble`], the same procedure as
//! `rotor-studies drop --ensemble` and `rotor-ensemble run`), sampled at every communication
//! point; the drop's figures per bearing come from the samples and the FMU's outputs.

use model_description::Variable;
use rotor_two_bearings::state::{self, station, State};

use super::ensemble::{case, Ensemble, Value};

/// The outputs a recorded run reads at every communication point, by bearing (A, B).
const PER_BEARING: [&str; 4] = ["x", "y", "N", "active"];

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
/// row in the store) and records every communication point.
pub fn record_case(e: Ensemble, i: u64) -> Result<Record, String> {
    let var = |name: &str| e.model.variable(name, "two-plane run");
    let states: Vec<&'static Variable> = state::STATE_NAMES
        .iter()
        .map(|n| var(n))
        .collect::<Result<_, _>>()?;
    let per: Vec<[&'static Variable; 4]> = ["A", "B"]
        .iter()
        .map(|k| {
            let v = |q: &str| var(&format!("bearing{k}.{q}"));
            Ok([
                v(PER_BEARING[0])?,
                v(PER_BEARING[1])?,
                v(PER_BEARING[2])?,
                v(PER_BEARING[3])?,
            ])
        })
        .collect::<Result<_, String>>()?;
    let z_vars = [var("bearingA.z")?, var("bearingB.z")?];
    let mut z = [0.0; 2];
    let mut samples = Vec::with_capacity(e.run.steps as usize + 2);
    let outputs = case::run_sampled(&e, i, &mut |t, read| {
        if samples.is_empty() {
            z = z_vars.map(|v| real(read(v)));
        }
        let mut state = [0.0; state::N];
        for (x, v) in state.iter_mut().zip(&states) {
            *x = real(read(v));
        }
        let at = |k: usize, q: usize| real(read(per[k][q]));
        samples.push(Sample {
            t,
            state,
            offset: [[at(0, 0), at(0, 1)], [at(1, 0), at(1, 1)]],
            normal: [at(0, 2), at(1, 2)],
            in_contact: [at(0, 3) != 0.0, at(1, 3) != 0.0],
        });
    })?;
    let outputs = e
        .outputs
        .iter()
        .zip(outputs)
        .map(|(v, x)| (v.name, real(x)))
        .collect();
    Ok(Record {
        samples,
        z,
        outputs,
        ensemble: e,
    })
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
}

/// The drop's figures: per bearing, and the whirl's shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DropFigures {
    pub bearing: [BearingFigures; 2],
    /// The phase of B's station orbit against A's after the failure (rad, in (−π, π]): the
    /// argument of Σ (u_B − ū_B) conj(u_A − ū_A) over the samples, each orbit about its mean.
    pub phase: f64,
    pub shape: Shape,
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
