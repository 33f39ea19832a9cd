//! The model set-up shared by every subcommand: parameters, inputs, solver settings and the
//! initial state, from built-in defaults, then a TOML scenario file, then command-line flags
//! (each later source overrides the earlier). Names follow the FMU variables (docs/interface.md).

use std::path::PathBuf;

use clap::Args;
use serde::Deserialize;

use rotor_aux_bearing::model::system::state;
use rotor_aux_bearing::model::Ramp;
use rotor_studies::analysis::setup::{
    code_named, friction_model_name, race_motion_name, Case, PARAMETERS,
};

/// A length or velocity: a number in SI units, or a multiple of the clearance c (suffix `c`,
/// e.g. `0.9c`) or of c ω_n (suffix `cwn`, e.g. `-1.2cwn`).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Quantity {
    Number(f64),
    Text(String),
}

impl std::str::FromStr for Quantity {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let q = Quantity::Text(s.to_string());
        q.resolve(1.0, 1.0)?;
        Ok(q)
    }
}

impl Quantity {
    /// The SI value given the clearance c (m) and c ω_n (m/s).
    pub fn resolve(&self, c: f64, cwn: f64) -> Result<f64, String> {
        match self {
            Quantity::Number(v) => Ok(*v),
            Quantity::Text(s) => {
                let s = s.trim();
                let (num, scale) = if let Some(n) = s.strip_suffix("cwn") {
                    (n, cwn)
                } else if let Some(n) = s.strip_suffix('c') {
                    (n, c)
                } else {
                    (s, 1.0)
                };
                num.trim().parse::<f64>().map(|v| v * scale).map_err(|_| {
                    format!("{s:?}: expected a number, optionally with suffix c or cwn")
                })
            }
        }
    }
}

/// Model parameters, inputs, initial state and solver settings. The parameters' flags come
/// from the FMU's variable table ([`parameter_flags`]): `--contact-alpha` for the row
/// `contact.alpha`, with the row's description, unit and default as help; the inputs,
/// solver settings and initial state are [`CaseArgs`].
#[derive(Clone, Debug, Default)]
pub struct ModelArgs {
    /// TOML scenario file with any of the settings under their FMU names.
    pub scenario: Option<PathBuf>,
    /// The parameters given as flags, by FMU name, in table order.
    pub parameters: Vec<(&'static str, FlagValue)>,
    /// The inputs, solver settings and initial state.
    pub run: CaseArgs,
}

/// The value of a parameter's flag or scenario key.
#[derive(Clone, Debug, PartialEq)]
pub enum FlagValue {
    /// A Real parameter.
    Number(f64),
    /// A length that may be given in clearances ([`LENGTHS_IN_C`]).
    Length(Quantity),
    /// An enumeration item, by name or code.
    Item(String),
}

const SCENARIO_HELP: &str = "TOML scenario file with any of the settings below under their FMU \
names, e.g. `clearance = 1.5e-4`, `contact.law = \"linear\"`, `drive.eta = 1.28`, `rotor.x = \
\"0.9c\"`, `race.motion = \"rotating\"`, `contact.frictionModel = \"stickSlip\"`, `solver.rtol = \
1e-8`; command-line flags override it.";

/// The short aliases of parameter flags, besides the flag the name gives.
const ALIASES: &[(&str, &[&str])] = &[
    ("contact.kc", &["kc"]),
    ("contact.kH", &["kH"]),
    ("contact.alpha", &["alpha"]),
    ("contact.mu", &["mu"]),
    ("contact.frictionModel", &["friction"]),
    ("race.motion", &["race"]),
    ("bearing.mount", &["mount"]),
];

/// The parameters that also take a length in clearances (suffix `c`, e.g. `0.8c`).
pub const LENGTHS_IN_C: &[&str] = &["bearing.xs", "bearing.ys"];

/// Parameter rows with a flag of their own elsewhere: `drive.mode` ([`DriveModeArgs`]).
const OWN_FLAG: &[&str] = &["drive.mode"];

/// What kind of value a parameter flag takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Number,
    Length,
    Item,
}

/// The flag of one parameter row of the table.
struct ParameterFlag {
    /// The FMU variable name, `contact.alpha`.
    name: &'static str,
    /// The flag without `--`: the name with `-` for `.`, `contact-alpha`.
    long: &'static str,
    aliases: &'static [&'static str],
    value_name: &'static str,
    help: String,
    kind: Kind,
}

/// A number as the help shows defaults: `2.92e-5`, `3.36`, `1e7`.
fn number_text(x: f64) -> String {
    if x != 0.0 && !(1e-2..1e4).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        x.to_string()
    }
}

fn leak(s: String) -> &'static str {
    Box::leak(s.into_boxed_str())
}

/// The flags of the table's parameter rows (Real and enumeration parameters of the physics),
/// in table order.
fn parameter_flags() -> &'static [ParameterFlag] {
    use rotor_aux_bearing::interface::{choice_parameters, real_parameters};
    use rotor_studies::analysis::setup::display_unit;
    static FLAGS: std::sync::LazyLock<Vec<ParameterFlag>> = std::sync::LazyLock::new(|| {
        let flag = |name: &'static str, value_name: String, help: String, kind| ParameterFlag {
            name,
            long: leak(name.replace('.', "-")),
            aliases: ALIASES.iter().find(|a| a.0 == name).map_or(&[], |a| a.1),
            value_name: leak(value_name),
            help,
            kind,
        };
        let reals = real_parameters().map(|(v, _)| {
            let unit = display_unit(v.unit.unwrap_or("1"));
            let default = number_text(v.start.unwrap_or(f64::NAN));
            let value_name = unit.to_uppercase().replace(' ', "");
            let help = format!("{}: {} ({unit}) [{default}]", v.name, v.description);
            match LENGTHS_IN_C.contains(&v.name) {
                true => flag(v.name, format!("{value_name}|Nc"), help, Kind::Length),
                false => flag(v.name, value_name, help, Kind::Number),
            }
        });
        let items = choice_parameters()
            .filter(|(v, _, _)| !OWN_FLAG.contains(&v.name))
            .map(|(v, _, e)| {
                let names: Vec<&str> = e.items.iter().map(|i| i.0).collect();
                let start = v.start.unwrap_or(0.0) as i32;
                let default = e.items.iter().find(|i| i.1 == start).map_or("", |i| i.0);
                let last = v.name.rsplit('.').next().unwrap_or(v.name);
                let help = format!(
                    "{}: {} ({}) [{default}]",
                    v.name,
                    names.join(" or "),
                    v.description
                );
                flag(v.name, last.to_uppercase(), help, Kind::Item)
            });
        reals.chain(items).collect()
    });
    &FLAGS
}

impl clap::Args for ModelArgs {
    fn augment_args(cmd: clap::Command) -> clap::Command {
        use clap::{value_parser, Arg};
        let mut cmd = cmd
            .next_help_heading("Model (FMU parameter names; default: docs/model.md §3)")
            .arg(
                Arg::new("scenario")
                    .long("scenario")
                    .value_name("FILE")
                    .value_parser(value_parser!(PathBuf))
                    .help(SCENARIO_HELP),
            );
        for f in parameter_flags() {
            let arg = Arg::new(f.long)
                .long(f.long)
                .visible_aliases(f.aliases.iter().copied())
                .value_name(f.value_name)
                .help(f.help.clone());
            cmd = cmd.arg(match f.kind {
                Kind::Number => arg.value_parser(value_parser!(f64)),
                Kind::Length => arg
                    .value_parser(value_parser!(Quantity))
                    .allow_hyphen_values(true),
                Kind::Item => arg,
            });
        }
        CaseArgs::augment_args(cmd)
    }

    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        Self::augment_args(cmd)
    }
}

impl clap::FromArgMatches for ModelArgs {
    fn from_arg_matches(m: &clap::ArgMatches) -> Result<Self, clap::Error> {
        let mut parameters = Vec::new();
        for f in parameter_flags() {
            let value = match f.kind {
                Kind::Number => m.get_one::<f64>(f.long).map(|v| FlagValue::Number(*v)),
                Kind::Length => m
                    .get_one::<Quantity>(f.long)
                    .cloned()
                    .map(FlagValue::Length),
                Kind::Item => m.get_one::<String>(f.long).cloned().map(FlagValue::Item),
            };
            if let Some(value) = value {
                parameters.push((f.name, value));
            }
        }
        Ok(ModelArgs {
            scenario: m.get_one::<PathBuf>("scenario").cloned(),
            parameters,
            run: CaseArgs::from_arg_matches(m)?,
        })
    }

    fn update_from_arg_matches(&mut self, m: &clap::ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(m)?;
        Ok(())
    }
}

/// The inputs, solver settings and initial state of a run (the model's parameters are
/// [`ModelArgs`]' flags from the table).
#[derive(Args, Clone, Debug, Default)]
pub struct CaseArgs {
    /// amb.active: the AMB spring–damper is on (false = AMB failure) [true]
    #[arg(long = "amb-active", value_name = "BOOL")]
    pub amb_active: Option<bool>,
    /// amb.Fx: constant external force on the rotor in x (N) [0]
    #[arg(long = "amb-Fx", value_name = "N")]
    pub amb_fx: Option<f64>,
    /// amb.Fy: constant external force on the rotor in y (N) [0]
    #[arg(long = "amb-Fy", value_name = "N")]
    pub amb_fy: Option<f64>,
    /// solver.rtol: relative tolerance of the integrator (1) [1e-8]
    #[arg(long, value_name = "1")]
    pub rtol: Option<f64>,
    /// solver.maxStep: largest integrator step (s) [1e-3]
    #[arg(long = "max-step", value_name = "S")]
    pub max_step: Option<f64>,
    /// rotor.x: initial x (m, or with suffix c: times the clearance, e.g. 0.9c) [0]
    #[arg(long = "rotor-x", value_name = "M|Nc", allow_hyphen_values = true)]
    pub rotor_x: Option<Quantity>,
    /// rotor.y: initial y (m, or Nc) [0]
    #[arg(long = "rotor-y", value_name = "M|Nc", allow_hyphen_values = true)]
    pub rotor_y: Option<Quantity>,
    /// rotor.vx: initial vx (m/s, or with suffix cwn: times c ω_n) [0]
    #[arg(long = "rotor-vx", value_name = "M/S|Ncwn", allow_hyphen_values = true)]
    pub rotor_vx: Option<Quantity>,
    /// rotor.vy: initial vy (m/s, or Ncwn) [0]
    #[arg(long = "rotor-vy", value_name = "M/S|Ncwn", allow_hyphen_values = true)]
    pub rotor_vy: Option<Quantity>,
    /// rotor.theta: initial unbalance phase θ (rad) [0]
    #[arg(long = "rotor-theta", value_name = "RAD", allow_hyphen_values = true)]
    pub rotor_theta: Option<f64>,
    /// bearing.x: initial bearing x, compliant mount (m, or Nc) [0]
    #[arg(long = "bearing-x", value_name = "M|Nc", allow_hyphen_values = true)]
    pub bearing_x: Option<Quantity>,
    /// bearing.y: initial bearing y, compliant mount (m, or Nc) [0]
    #[arg(long = "bearing-y", value_name = "M|Nc", allow_hyphen_values = true)]
    pub bearing_y: Option<Quantity>,
    /// bearing.vx: initial bearing vx, compliant mount (m/s, or Ncwn) [0]
    #[arg(
        long = "bearing-vx",
        value_name = "M/S|Ncwn",
        allow_hyphen_values = true
    )]
    pub bearing_vx: Option<Quantity>,
    /// bearing.vy: initial bearing vy, compliant mount (m/s, or Ncwn) [0]
    #[arg(
        long = "bearing-vy",
        value_name = "M/S|Ncwn",
        allow_hyphen_values = true
    )]
    pub bearing_vy: Option<Quantity>,
    /// race.omega: initial spin ω_r of the race, rotating race (rad/s) [0]
    #[arg(long = "race-omega", value_name = "RAD/S", allow_hyphen_values = true)]
    pub race_omega: Option<f64>,
}

/// The drive speed of a constant-speed study.
#[derive(Args, Clone, Debug, Default)]
#[command(next_help_heading = "Drive speed")]
pub struct DriveArgs {
    /// nd.eta: dimensionless drive speed η = Ω/ω_n (1) [1.0]
    #[arg(long, value_name = "1", conflicts_with = "drive_omega")]
    pub eta: Option<f64>,
    /// drive.Omega: drive speed Ω (rad/s)
    #[arg(long = "drive-Omega", value_name = "RAD/S")]
    pub drive_omega: Option<f64>,
}

/// The drive's mode of a run from the initial state (simulate, touchdown).
#[derive(Args, Clone, Debug)]
#[command(next_help_heading = "Drive mode")]
pub struct DriveModeArgs {
    /// drive.mode: speed (Ω = drive.Omega prescribed) or torque (Ω the state rotor.Omega,
    /// starting at drive.Omega, driven by --drive-torque and the friction torque)
    #[arg(long = "drive-mode", value_enum, default_value_t = crate::DriveModeArg::Speed)]
    pub drive_mode: crate::DriveModeArg,
    /// drive.torque: constant drive torque T on the rotor in torque mode (N m) [0]
    #[arg(long = "drive-torque", value_name = "N_M", allow_hyphen_values = true)]
    pub drive_torque: Option<f64>,
}

impl DriveModeArgs {
    /// Set `case`'s drive mode ([`Case::set_torque_mode`] in torque mode).
    pub fn apply(&self, case: &mut Case) -> Result<(), String> {
        match (self.drive_mode, self.drive_torque) {
            (crate::DriveModeArg::Speed, None) => Ok(()),
            (crate::DriveModeArg::Speed, Some(_)) => Err(
                "--drive-torque: in speed mode Ω is prescribed (use --drive-mode torque)".into(),
            ),
            (crate::DriveModeArg::Torque, torque) => {
                let torque = torque.unwrap_or(0.0);
                if !torque.is_finite() {
                    return Err(format!("--drive-torque {torque}: must be finite"));
                }
                case.set_torque_mode(torque);
                Ok(())
            }
        }
    }
}

/// The scenario keys besides the parameters' and the initial states' (the state vector's
/// names but `rotor.Omega`): the inputs, solver settings and drive speed.
const RUN_KEYS: &[&str] = &[
    "amb.active",
    "amb.Fx",
    "amb.Fy",
    "solver.rtol",
    "solver.maxStep",
];
const DRIVE_KEYS: &[&str] = &["drive.eta", "drive.Omega"];

/// Whether `key` may stand in a scenario file.
fn known_key(key: &str) -> bool {
    use rotor_aux_bearing::simulation::STATE_NAMES;
    let state = STATE_NAMES.contains(&key) && key != "rotor.Omega";
    state || RUN_KEYS.contains(&key) || DRIVE_KEYS.contains(&key) || is_parameter(key)
}

fn is_parameter(key: &str) -> bool {
    parameter_flags().iter().any(|f| f.name == key)
}

/// A scenario file's keys by FMU name (`[contact] alpha = 5` and `contact.alpha = 5` are
/// `contact.alpha`); a key that is not [`known_key`] is refused.
struct Scenario(std::collections::BTreeMap<String, toml::Value>);

impl Scenario {
    fn parse(text: &str) -> Result<Self, String> {
        fn flatten(
            prefix: &str,
            table: &toml::Table,
            out: &mut std::collections::BTreeMap<String, toml::Value>,
        ) {
            for (key, value) in table {
                let name = match prefix {
                    "" => key.clone(),
                    _ => format!("{prefix}.{key}"),
                };
                match value {
                    toml::Value::Table(inner) => flatten(&name, inner, out),
                    other => {
                        out.insert(name, other.clone());
                    }
                }
            }
        }
        let table: toml::Table = toml::from_str(text).map_err(|e| e.to_string())?;
        let mut keys = std::collections::BTreeMap::new();
        flatten("", &table, &mut keys);
        if let Some(unknown) = keys.keys().find(|k| !known_key(k)) {
            return Err(format!("unknown key {unknown}"));
        }
        Ok(Scenario(keys))
    }

    fn number(&self, key: &str) -> Result<Option<f64>, String> {
        match self.0.get(key) {
            None => Ok(None),
            Some(toml::Value::Float(x)) => Ok(Some(*x)),
            Some(toml::Value::Integer(i)) => Ok(Some(*i as f64)),
            Some(other) => Err(format!("{key} = {other}: expected a number")),
        }
    }

    fn quantity(&self, key: &str) -> Result<Option<Quantity>, String> {
        match self.0.get(key) {
            Some(toml::Value::String(s)) => Ok(Some(Quantity::Text(s.clone()))),
            _ => Ok(self.number(key)?.map(Quantity::Number)),
        }
    }

    fn text(&self, key: &str) -> Result<Option<String>, String> {
        match self.0.get(key) {
            None => Ok(None),
            Some(toml::Value::String(s)) => Ok(Some(s.clone())),
            Some(other) => Err(format!("{key} = {other}: expected a string")),
        }
    }

    fn boolean(&self, key: &str) -> Result<Option<bool>, String> {
        match self.0.get(key) {
            None => Ok(None),
            Some(toml::Value::Boolean(b)) => Ok(Some(*b)),
            Some(other) => Err(format!("{key} = {other}: expected true or false")),
        }
    }

    /// The value of parameter `name` in the scenario, of its flag's kind.
    fn parameter(&self, name: &str, kind: Kind) -> Result<Option<FlagValue>, String> {
        Ok(match kind {
            Kind::Number => self.number(name)?.map(FlagValue::Number),
            Kind::Length => self.quantity(name)?.map(FlagValue::Length),
            Kind::Item => self.text(name)?.map(FlagValue::Item),
        })
    }
}

fn pick<T: Clone>(flag: &Option<T>, file: Option<T>) -> Option<T> {
    flag.clone().or(file)
}

/// Set the Real parameter row `name` (one of [`PARAMETERS`]).
fn set_real(p: &mut rotor_aux_bearing::model::Parameters, name: &str, value: f64) {
    if let Some(entry) = PARAMETERS.iter().find(|e| e.name == name) {
        entry.set(p, value);
    }
}

/// Set the enumeration row `name` to the item named (or numbered) `text`.
fn set_item(
    p: &mut rotor_aux_bearing::model::Parameters,
    name: &str,
    text: &str,
) -> Result<(), String> {
    let (v, choice, enumeration) = rotor_aux_bearing::interface::choice_parameters()
        .find(|(v, _, _)| v.name == name)
        .ok_or_else(|| format!("{name} is not an enumeration parameter"))?;
    (choice.set)(p, v.name, code_named(v.name, enumeration, text)?)
}

/// What a command assumes where neither the scenario nor a flag says: the built-in model
/// defaults (docs/model.md §3) with this gravity and drive speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Defaults {
    /// g (m/s²).
    pub gravity: f64,
    /// η of the drive speed.
    pub eta: f64,
}

impl Default for Defaults {
    /// No gravity (the paper), η = 1.
    fn default() -> Self {
        Defaults {
            gravity: rotor_aux_bearing::model::Parameters::default().gravity,
            eta: 1.0,
        }
    }
}

impl ModelArgs {
    /// The case: defaults, then the scenario file, then the flags. The drive speed is
    /// `drive` if given, else the scenario's, else η = 1.
    pub fn case(&self, drive: Option<&DriveArgs>) -> Result<Case, String> {
        self.case_with(drive, Defaults::default())
    }

    /// [`ModelArgs::case`] with a command's own `defaults` for gravity and drive speed.
    pub fn case_with(&self, drive: Option<&DriveArgs>, defaults: Defaults) -> Result<Case, String> {
        let sc = match &self.scenario {
            Some(path) => {
                let text = std::fs::read_to_string(path)
                    .map_err(|e| format!("scenario {}: {e}", path.display()))?;
                Scenario::parse(&text).map_err(|e| format!("scenario {}: {e}", path.display()))?
            }
            None => Scenario(Default::default()),
        };
        let in_file = |e: String| match &self.scenario {
            Some(path) => format!("scenario {}: {e}", path.display()),
            None => e,
        };
        let mut case = Case::default();
        case.params.gravity = defaults.gravity;
        // The table's parameters: the flag's value, else the scenario's; numbers first, then
        // the lengths in clearances (they need the clearance), then the enumerations.
        let mut given = Vec::new();
        for f in parameter_flags() {
            let flag = self
                .parameters
                .iter()
                .find(|(n, _)| *n == f.name)
                .map(|(_, v)| v.clone());
            if let Some(value) = pick(&flag, sc.parameter(f.name, f.kind).map_err(in_file)?) {
                given.push((f.name, value));
            }
        }
        given.sort_by_key(|(_, v)| match v {
            FlagValue::Number(_) => 0,
            FlagValue::Length(_) => 1,
            FlagValue::Item(_) => 2,
        });
        for (name, value) in given {
            let p = &mut case.params;
            match value {
                FlagValue::Number(x) => set_real(p, name, x),
                FlagValue::Length(q) => set_real(p, name, q.resolve(p.clearance, f64::NAN)?),
                FlagValue::Item(text) => set_item(p, name, &text)?,
            }
        }
        case.params.validate().map_err(|e| e.to_string())?;
        let r = &self.run;
        let s = &mut case.settings;
        macro_rules! set {
            ($field:expr, $flag:expr, $key:literal) => {
                if let Some(v) = pick(&$flag, sc.number($key).map_err(in_file)?) {
                    $field = v;
                }
            };
        }
        set!(s.rtol, r.rtol, "solver.rtol");
        set!(s.max_step, r.max_step, "solver.maxStep");
        rotor_aux_bearing::simulation::validate_settings(s).map_err(|e| e.to_string())?;
        let i = &mut case.inputs;
        if let Some(v) = pick(&r.amb_active, sc.boolean("amb.active").map_err(in_file)?) {
            i.amb_active = v;
        }
        if let Some(v) = pick(&r.amb_fx, sc.number("amb.Fx").map_err(in_file)?) {
            i.amb_force[0] = Ramp::constant(v);
        }
        if let Some(v) = pick(&r.amb_fy, sc.number("amb.Fy").map_err(in_file)?) {
            i.amb_force[1] = Ramp::constant(v);
        }
        let (c, cwn) = (
            case.params.clearance,
            case.params.clearance * case.params.natural_frequency(),
        );
        let quantities = [
            (state::X, &r.rotor_x, "rotor.x"),
            (state::Y, &r.rotor_y, "rotor.y"),
            (state::VX, &r.rotor_vx, "rotor.vx"),
            (state::VY, &r.rotor_vy, "rotor.vy"),
            (state::XB, &r.bearing_x, "bearing.x"),
            (state::YB, &r.bearing_y, "bearing.y"),
            (state::VXB, &r.bearing_vx, "bearing.vx"),
            (state::VYB, &r.bearing_vy, "bearing.vy"),
        ];
        for (index, flag, key) in quantities {
            if let Some(q) = pick(flag, sc.quantity(key).map_err(in_file)?) {
                case.initial[index] = q.resolve(c, cwn)?;
            }
        }
        if let Some(th) = pick(&r.rotor_theta, sc.number("rotor.theta").map_err(in_file)?) {
            case.initial[state::THETA] = th;
        }
        if let Some(w) = pick(&r.race_omega, sc.number("race.omega").map_err(in_file)?) {
            if !w.is_finite() {
                return Err(format!("race.omega = {w}: must be a finite number"));
            }
            if case.params.race_model == rotor_aux_bearing::model::RaceModel::Fixed && w != 0.0 {
                return Err(format!(
                    "race.omega = {w}: the fixed race does not turn (set race.motion = rotating)"
                ));
            }
            case.initial[state::OMEGA_R] = w;
        }
        let (eta, omega) = match drive {
            Some(d) if d.eta.is_some() || d.drive_omega.is_some() => (d.eta, d.drive_omega),
            _ => (
                sc.number("drive.eta").map_err(in_file)?,
                sc.number("drive.Omega").map_err(in_file)?,
            ),
        };
        match (eta, omega) {
            (_, Some(w)) => case.inputs.drive_speed = Ramp::constant(w),
            (Some(e), None) => case.set_eta(e),
            (None, None) => case.set_eta(defaults.eta),
        }
        Ok(case)
    }
}

/// One line describing a case, for printing and file headers.
pub fn describe(case: &Case) -> String {
    let p = &case.params;
    let law = rotor_studies::analysis::setup::contact_law_name(p.contact_law);
    let mount = match p.mount {
        rotor_aux_bearing::model::Mount::Fixed => "fixed",
        rotor_aux_bearing::model::Mount::Compliant => "compliant",
    };
    // the state the run starts from, with the rotor placed by the start
    let y = &case.check_start().unwrap_or(case.initial);
    let race = race_motion_name(p.race_model);
    let friction = friction_model_name(p.friction_model);
    let drive = match p.drive_mode {
        rotor_aux_bearing::model::DriveMode::Speed => "speed".to_string(),
        rotor_aux_bearing::model::DriveMode::Torque => {
            format!("torque T={}", case.inputs.drive_torque.value)
        }
    };
    format!(
        "drive={drive} m={} e={} R={} Ip={} k1={} d1={} c={} g={} law={law} kc={} kH={} alpha={} mu={} vSlip={} \
friction={friction} mount={mount} mb={} k2={} d2={} xs={} ys={} race={race} J={} b={} Tc={} \
amb.active={} Fx={} Fy={} rtol={} maxStep={} y0=[{}]",
        p.mass,
        p.eccentricity,
        p.contact_radius,
        p.polar_inertia,
        p.amb_stiffness,
        p.amb_damping,
        p.clearance,
        p.gravity,
        p.linear_stiffness,
        p.hertz_stiffness,
        p.hunt_crossley_alpha,
        p.friction_coefficient,
        p.slip_regularisation,
        p.bearing_mass,
        p.mount_stiffness,
        p.mount_damping,
        p.misalignment[0],
        p.misalignment[1],
        p.race_inertia,
        p.race_drag_viscous,
        p.race_drag_coulomb,
        case.inputs.amb_active,
        case.inputs.amb_force[0].value,
        case.inputs.amb_force[1].value,
        case.settings.rtol,
        case.settings.max_step,
        y.iter()
            .map(|v| v.to_string())
            .collect::<Vec<_>>()
            .join(" ")
    )
}

/// Where the rotor starts (`--start`).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum StartArg {
    /// The state of --rotor-x, --rotor-y, --rotor-vx, --rotor-vy (default: at rest at the
    /// centre)
    #[default]
    Given,
    /// At rest on the race: --start-radius c from the bearing centre [c + 1 µm, docs/model.md
    /// row 14's start] at --start-angle
    Race,
    /// In a circular whirl about the bearing centre: at --start-radius c, at --start-angle,
    /// moving at ψ' = --start-ratio ω_n
    Whirl,
}

/// The start of a run: at the given state, at rest on the race, or in a whirl.
#[derive(Args, Clone, Debug, Default)]
#[command(next_help_heading = "Start")]
pub struct StartArgs {
    /// Where the rotor starts: given (the --rotor-x … state; at rest at the centre unless
    /// set), race (at rest on the race) or whirl (on a circle about the bearing centre,
    /// moving along it at ψ' = --start-ratio ω_n)
    #[arg(long, value_enum, default_value_t = StartArg::Given)]
    pub start: StartArg,
    /// Start in whirl: its speed ψ'/ω_n about the bearing centre, negative backward (1)
    /// [the friction-driven backward whirl −(ζ/μ + √(1 + ζ²/μ²)), −2.688 at μ = 0.015]
    #[arg(long = "start-ratio", value_name = "1", allow_hyphen_values = true)]
    pub start_ratio: Option<f64>,
    /// Start on the race or in whirl: distance r/c from the bearing centre (1) [race:
    /// 1 + 1 µm/c; whirl: the radius of the whirl's circular orbit without unbalance]
    #[arg(long = "start-radius", value_name = "1")]
    pub start_radius: Option<f64>,
    /// Start on the race or in whirl: the angle of the start position about the bearing
    /// centre, from +x (rad) [0]
    #[arg(long = "start-angle", value_name = "RAD", allow_hyphen_values = true)]
    pub start_angle: Option<f64>,
}

impl StartArgs {
    /// Set `case`'s start (and refuse one that cannot be placed, or a start on the race or
    /// in whirl together with --rotor-x … of `model`).
    pub fn apply(&self, case: &mut Case, model: &ModelArgs) -> Result<(), String> {
        self.apply_unchecked(case, model)?;
        case.check_start().map(|_| ())
    }

    /// [`StartArgs::apply`] without placing the rotor yet: for a map whose axes set the
    /// start's ratio or radius (a point whose start does not exist is then a failed point).
    pub fn apply_unchecked(&self, case: &mut Case, model: &ModelArgs) -> Result<(), String> {
        use rotor_studies::analysis::setup::StartKind;
        let kind = match self.start {
            StartArg::Given => StartKind::Given,
            StartArg::Race => StartKind::Race,
            StartArg::Whirl => StartKind::Whirl,
        };
        if kind == StartKind::Given {
            if self.start_ratio.is_some()
                || self.start_radius.is_some()
                || self.start_angle.is_some()
            {
                return Err(
                    "--start-ratio, --start-radius, --start-angle need --start race or whirl"
                        .into(),
                );
            }
            return Ok(());
        }
        if kind == StartKind::Race && self.start_ratio.is_some() {
            return Err("--start-ratio: a start on the race is at rest (use --start whirl)".into());
        }
        let r = &model.run;
        if r.rotor_x.is_some()
            || r.rotor_y.is_some()
            || r.rotor_vx.is_some()
            || r.rotor_vy.is_some()
        {
            return Err(
                "--start race/whirl places the rotor itself: leave out --rotor-x, --rotor-y, \
--rotor-vx, --rotor-vy"
                    .into(),
            );
        }
        case.start = rotor_studies::analysis::setup::StartSpec {
            kind,
            ratio: self.start_ratio,
            radius: self.start_radius,
            angle: self.start_angle.unwrap_or(0.0),
        };
        Ok(())
    }
}

/// The start in words, for the printed summaries: where the rotor is placed and how fast it
/// whirls (None for the given state).
pub fn describe_start(case: &Case) -> Option<String> {
    use rotor_studies::analysis::setup::StartKind;
    let kind = match case.start.kind {
        StartKind::Given => return None,
        StartKind::Race => "on the race, at rest",
        StartKind::Whirl => "in whirl",
    };
    Some(format!(
        "start {kind}: r = {} c from the bearing centre at angle {} rad, ψ'/ω_n = {}",
        case.get("start.radius").unwrap_or(f64::NAN),
        case.start.angle,
        case.get("start.ratio").unwrap_or(f64::NAN)
    ))
}
