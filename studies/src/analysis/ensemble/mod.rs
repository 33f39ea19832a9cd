//! Ensembles of drops (issue 22, docs/ensembles.md): an ensemble file (TOML) says the base
//! settings, the variables drawn and their distributions, a grid, the count and the seed;
//! each case is a pure function of (seed, case index), runs the FMU's model in-process
//! ([`case`]) exactly as the Python engine runs the packaged FMU, and becomes one row of the
//! CSV store ([`store`]). `rotor-studies drop --ensemble FILE` runs them on this machine.
//! The file's `model` chooses one of [`MODELS`]: its variable table, the AMB switches the
//! failure turns off and its default outputs; the case procedure is one, generic over the
//! model's [`fmi_core::CoSimModel`].

pub mod case;
pub mod draws;
pub mod store;

use std::collections::BTreeMap;

use model_description::{BaseType, Causality, Enumeration, Initial, Variability, Variable};
use toml::Value as Toml;

use draws::Distribution;

/// A value of an FMU variable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// A variable of the ensemble: its table row.
pub type Var = &'static Variable;

/// An ensemble file, checked against the FMU's table.
#[derive(Clone, Debug, PartialEq)]
pub struct Ensemble {
    /// The file's text: the store keeps a copy and refuses another file.
    pub text: String,
    /// The FMU the cases run.
    pub model: &'static Model,
    pub count: u64,
    pub seed: u64,
    pub run: Run,
    pub base: BTreeMap<&'static str, Value>,
    pub draws: BTreeMap<&'static str, Distribution<Value>>,
    pub grid: BTreeMap<&'static str, Vec<Value>>,
    pub outputs: Vec<Var>,
}

/// The `[run]` table: the run's length, the communication step, the AMB's failure time and
/// the experiment's tolerance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Run {
    pub stop: f64,
    pub step: f64,
    pub fail: f64,
    pub tolerance: Option<f64>,
    /// stop / step, a whole number.
    pub steps: u64,
}

/// The default `outputs` of RotorAuxBearing: the drop quantities of docs/ensembles.md ("The
/// row").
pub const DEFAULT_OUTPUTS: [&str; 15] = [
    "touchdown.impactTime",
    "touchdown.impactVelocity",
    "touchdown.impactForce",
    "contact.Nmax",
    "contact.count",
    "touchdown.rolled",
    "touchdown.rollingTime",
    "touchdown.rollingHeat",
    "whirl.backwardTime",
    "energy.friction",
    "energy.raceDrag",
    "rotor.Omega",
    "race.omega",
    "rotor.x",
    "rotor.y",
];

/// The default `outputs` of RotorTwoBearings (docs/ensembles.md, "The row"): each bearing's
/// first impact, peak force, onsets and heat, and the final state of the translation and tilt
/// (from which the whirl at each station is classified, docs/two-planes.md section 9): the
/// model's own state names up to rotor.theta.
pub const TWO_PLANE_OUTPUTS: [&str; 10 + TWO_PLANE_STATES] = two_plane_outputs();

/// The translation and tilt: the first states of `rotor_two_bearings::state::STATE_NAMES`.
const TWO_PLANE_STATES: usize = rotor_two_bearings::state::THETA;

const fn two_plane_outputs() -> [&'static str; 10 + TWO_PLANE_STATES] {
    let per_bearing = [
        "bearingA.impactTime",
        "bearingA.impactVelocity",
        "bearingA.Nmax",
        "bearingA.count",
        "bearingA.energy.friction",
        "bearingB.impactTime",
        "bearingB.impactVelocity",
        "bearingB.Nmax",
        "bearingB.count",
        "bearingB.energy.friction",
    ];
    let mut out = [""; 10 + TWO_PLANE_STATES];
    let mut i = 0;
    while i < out.len() {
        out[i] = if i < per_bearing.len() {
            per_bearing[i]
        } else {
            rotor_two_bearings::state::STATE_NAMES[i - per_bearing.len()]
        };
        i += 1;
    }
    out
}

/// An FMU the ensembles can run: its table and what the contract needs of it.
pub struct Model {
    /// The `model` of the file: the FMU's model identifier.
    pub name: &'static str,
    pub variables: &'static [Variable],
    pub enumerations: &'static [Enumeration],
    /// The Boolean inputs `run.fail` sets false (docs/ensembles.md, "One case", step 4).
    pub fail: &'static [&'static str],
    pub default_outputs: &'static [&'static str],
    /// Case `i`'s procedure on this model (case::run_on).
    run: fn(
        &Ensemble,
        &BTreeMap<&'static str, Value>,
        case::Observer,
        Option<case::Observer>,
    ) -> case::Outcome,
}

impl std::fmt::Debug for Model {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name)
    }
}

impl PartialEq for Model {
    fn eq(&self, other: &Model) -> bool {
        self.name == other.name
    }
}

/// The FMUs of the ensemble files.
pub static MODELS: [Model; 2] = [
    Model {
        name: "RotorAuxBearing",
        variables: rotor_aux_bearing::interface::VARIABLES,
        enumerations: rotor_aux_bearing::interface::ENUMERATIONS,
        fail: &["amb.active"],
        default_outputs: &DEFAULT_OUTPUTS,
        run: case::run_on::<rotor_aux_bearing::adapter::RotorFmu>,
    },
    Model {
        name: "RotorTwoBearings",
        variables: rotor_two_bearings::interface::VARIABLES,
        enumerations: rotor_two_bearings::interface::ENUMERATIONS,
        fail: &["ambA.active", "ambB.active"],
        default_outputs: &TWO_PLANE_OUTPUTS,
        run: case::run_on::<rotor_two_bearings::RotorTwoBearings>,
    },
];

impl Model {
    /// The model named `name`.
    pub fn named(name: &str) -> Result<&'static Model, String> {
        MODELS.iter().find(|m| m.name == name).ok_or_else(|| {
            let names: Vec<_> = MODELS.iter().map(|m| m.name).collect();
            format!("model: {name:?} is none of {}", names.join(", "))
        })
    }

    /// The row of variable `name`.
    pub fn variable(&self, name: &str, key: &str) -> Result<Var, String> {
        self.variables
            .iter()
            .find(|v| v.name == name)
            .ok_or_else(|| format!("{key}: {name:?} is no variable of {}", self.name))
    }
}

/// A variable the importer may set before initialization (docs/ensembles.md): a parameter or
/// an input that is not a constant, or a variable with `initial` exact or approx (a
/// continuous state's start value, e.g. rotor.theta).
fn settable(model: &Model, name: &str, key: &str) -> Result<Var, String> {
    let v = model.variable(name, key)?;
    let ok = (matches!(v.causality, Causality::Parameter | Causality::Input)
        && v.variability != Variability::Constant)
        || matches!(v.initial, Initial::Exact | Initial::Approx);
    if ok {
        Ok(v)
    } else {
        Err(format!(
            "{key}: {name} is not a parameter, an input or a state's start value"
        ))
    }
}

/// `toml` as a value of `v` (numbers for Reals, integers or item names for Integers and
/// enumerations, booleans for Booleans).
fn value_of(model: &Model, v: Var, toml: &Toml, key: &str) -> Result<Value, String> {
    let wrong = || {
        format!(
            "{key}: {toml} is not a value of {} ({:?})",
            v.name, v.base_type
        )
    };
    match (v.base_type, toml) {
        (BaseType::Real, Toml::Float(x)) if x.is_finite() => Ok(Value::Real(*x)),
        (BaseType::Real, Toml::Integer(i)) => Ok(Value::Real(*i as f64)),
        (BaseType::Integer, Toml::Integer(i)) => {
            i32::try_from(*i).map(Value::Integer).map_err(|_| wrong())
        }
        (BaseType::Enumeration(e), Toml::Integer(i)) => {
            let items = model.enumerations[e].items;
            items
                .iter()
                .find(|item| i64::from(item.1) == *i)
                .map(|item| Value::Integer(item.1))
                .ok_or_else(wrong)
        }
        (BaseType::Enumeration(e), Toml::String(s)) => model.enumerations[e]
            .items
            .iter()
            .find(|item| item.0 == s)
            .map(|item| Value::Integer(item.1))
            .ok_or_else(wrong),
        (BaseType::Boolean, Toml::Boolean(b)) => Ok(Value::Boolean(*b)),
        _ => Err(wrong()),
    }
}

fn number(toml: Option<&Toml>, key: &str) -> Result<f64, String> {
    match toml {
        Some(Toml::Float(x)) if x.is_finite() => Ok(*x),
        Some(Toml::Integer(i)) => Ok(*i as f64),
        Some(other) => Err(format!("{key}: {other} is not a finite number")),
        None => Err(format!("{key} is missing")),
    }
}

fn table<'a>(toml: &'a Toml, key: &str) -> Result<&'a toml::Table, String> {
    toml.as_table()
        .ok_or_else(|| format!("{key}: expected a table"))
}

fn only_keys(t: &toml::Table, allowed: &[&str], key: &str) -> Result<(), String> {
    match t.keys().find(|k| !allowed.contains(&k.as_str())) {
        Some(k) => Err(format!(
            "{key}: unknown key {k:?} (allowed: {})",
            allowed.join(", ")
        )),
        None => Ok(()),
    }
}

fn pair(toml: &Toml, key: &str) -> Result<(f64, f64), String> {
    match toml.as_array().map(Vec::as_slice) {
        Some([a, b]) => Ok((number(Some(a), key)?, number(Some(b), key)?)),
        _ => Err(format!("{key}: expected two numbers [a, b]")),
    }
}

fn distribution(
    model: &Model,
    v: Var,
    toml: &Toml,
    key: &str,
) -> Result<Distribution<Value>, String> {
    let t = table(toml, key)?;
    if t.len() != 1 {
        return Err(format!("{key}: give exactly one of uniform, normal, list"));
    }
    let (kind, args) = t.iter().next().expect("one entry");
    let key = format!("{key}.{kind}");
    if kind != "list" && v.base_type != BaseType::Real {
        return Err(format!(
            "{key}: {} is not a Real: draw it from a list",
            v.name
        ));
    }
    match kind.as_str() {
        "uniform" => {
            let (a, b) = pair(args, &key)?;
            if a > b {
                return Err(format!("{key}: a = {a} is larger than b = {b}"));
            }
            Ok(Distribution::Uniform(a, b))
        }
        "normal" => {
            let (mean, sd) = pair(args, &key)?;
            if sd < 0.0 {
                return Err(format!("{key}: the standard deviation {sd} is negative"));
            }
            Ok(Distribution::Normal(mean, sd))
        }
        "list" => Ok(Distribution::List(values(model, v, args, &key)?)),
        other => Err(format!(
            "{key}: unknown distribution {other:?} (uniform, normal, list)"
        )),
    }
}

/// A non-empty array of values of `v`.
fn values(model: &Model, v: Var, toml: &Toml, key: &str) -> Result<Vec<Value>, String> {
    let items = toml
        .as_array()
        .filter(|a| !a.is_empty())
        .ok_or_else(|| format!("{key}: expected a non-empty array of values"))?;
    items.iter().map(|x| value_of(model, v, x, key)).collect()
}

/// The settable variables of the table `section` of `doc` (absent: none), each entry read by
/// `read` (given the variable, the entry and its key for messages).
fn settings<T>(
    model: &Model,
    doc: &toml::Table,
    section: &str,
    read: impl Fn(&Model, Var, &Toml, &str) -> Result<T, String>,
) -> Result<BTreeMap<&'static str, T>, String> {
    let Some(t) = doc.get(section) else {
        return Ok(BTreeMap::new());
    };
    table(t, section)?
        .iter()
        .map(|(name, entry)| {
            let key = format!("{section}.{name}");
            let v = settable(model, name, &key)?;
            Ok((v.name, read(model, v, entry, &key)?))
        })
        .collect()
}

impl Ensemble {
    /// Parses and checks an ensemble file, saying which key is wrong.
    pub fn parse(text: &str) -> Result<Ensemble, String> {
        let doc: toml::Table = text.parse().map_err(|e| format!("not TOML: {e}"))?;
        only_keys(
            &doc,
            &[
                "model", "count", "seed", "run", "base", "draw", "grid", "outputs",
            ],
            "the ensemble file",
        )?;
        let model = match doc.get("model").and_then(Toml::as_str) {
            Some(name) => Model::named(name)?,
            None => return Err("model is missing (model = \"RotorAuxBearing\")".into()),
        };
        let count = match doc.get("count") {
            Some(Toml::Integer(n)) if *n >= 1 => *n as u64,
            _ => return Err("count: expected a whole number >= 1".into()),
        };
        let seed = match doc.get("seed") {
            Some(Toml::Integer(s)) if *s >= 0 => *s as u64,
            _ => return Err("seed: expected a whole number >= 0".into()),
        };
        let run = table(doc.get("run").ok_or("[run] is missing")?, "run")?;
        only_keys(run, &["stop", "step", "fail", "tolerance"], "run")?;
        let (stop, step, fail) = (
            number(run.get("stop"), "run.stop")?,
            number(run.get("step"), "run.step")?,
            number(run.get("fail"), "run.fail")?,
        );
        if !(stop > 0.0 && step > 0.0) {
            return Err(format!("run: stop = {stop} and step = {step} must be > 0"));
        }
        let steps = (stop / step).round();
        if steps < 1.0 || (steps * step - stop).abs() > 1e-9 * stop {
            return Err(format!(
                "run: stop / step = {} is not a whole number",
                stop / step
            ));
        }
        let tolerance = match run.get("tolerance") {
            None => None,
            Some(t) => match number(Some(t), "run.tolerance")? {
                t if t > 0.0 => Some(t),
                t => return Err(format!("run.tolerance: {t} must be > 0")),
            },
        };
        let base = settings(model, &doc, "base", value_of)?;
        let draws = settings(model, &doc, "draw", distribution)?;
        let grid = settings(model, &doc, "grid", values)?;
        if let Some(name) = grid.keys().find(|name| draws.contains_key(*name)) {
            return Err(format!("grid.{name}: {name} is drawn too ([draw.{name}])"));
        }
        let outputs: Vec<Var> = match doc.get("outputs") {
            None => model
                .default_outputs
                .iter()
                .map(|name| model.variable(name, "outputs"))
                .collect::<Result<_, _>>()?,
            Some(list) => list
                .as_array()
                .ok_or("outputs: expected an array of variable names")?
                .iter()
                .map(|n| {
                    n.as_str()
                        .ok_or_else(|| format!("outputs: {n} is not a name"))
                        .and_then(|n| model.variable(n, "outputs"))
                })
                .collect::<Result<_, _>>()?,
        };
        let varied = |name: &str| draws.contains_key(name) || grid.contains_key(name);
        if let Some(v) = outputs.iter().find(|v: &&Var| varied(v.name)) {
            return Err(format!(
                "outputs: {0} is drawn or on the grid, so its column holds the value set; \
                 list the outputs without {0} (the default list reads rotor.x and rotor.y)",
                v.name
            ));
        }
        Ok(Ensemble {
            text: text.to_string(),
            model,
            count,
            seed,
            run: Run {
                stop,
                step,
                fail,
                tolerance,
                steps: steps as u64,
            },
            base,
            draws,
            grid,
            outputs,
        })
    }

    /// The number of cases: count × the number of grid points.
    pub fn cases(&self) -> u64 {
        self.grid.values().map(|v| v.len() as u64).product::<u64>() * self.count
    }

    /// The drawn and grid variables, in name order: the columns after `case`.
    pub fn varied(&self) -> Vec<&'static str> {
        let mut names: Vec<_> = self.draws.keys().chain(self.grid.keys()).copied().collect();
        names.sort_unstable();
        names
    }

    /// Every value case `i` sets, by name: the base, overridden by its grid point's values
    /// (the grid sorted by name, the last variable fastest) and its draws.
    pub fn values(&self, i: u64) -> BTreeMap<&'static str, Value> {
        let mut values = self.base.clone();
        let mut point = i / self.count;
        for (name, vs) in self.grid.iter().rev() {
            let n = vs.len() as u64;
            values.insert(name, vs[(point % n) as usize]);
            point /= n;
        }
        for (name, d) in &self.draws {
            values.insert(name, d.sample(self.seed, i, name, Value::Real));
        }
        values
    }
}

#[cfg(test)]
mod tests;
