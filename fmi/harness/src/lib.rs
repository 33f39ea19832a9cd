//! Calling an FMI 2.0 FMU's real shared library the way an importer does: `dlopen` by file
//! name, every `fmi2*` symbol by its C name ([`Api`]), a recording logger ([`Recorder`], from
//! `fmi2::test_support`) and a thin wrapper around one instance ([`Fmu`]). It knows no model:
//! an FMU's tests name their library with an [`FmuLibrary`] and keep their value references.
//!
//! ```ignore
//! use fmi2_harness::*;
//! const ROTOR: FmuLibrary = FmuLibrary::new("rotor_aux_bearing_fmu", rotor_aux_bearing::GUID);
//! let fmu = ROTOR.instantiate("rotor", false);
//! fmu.initialize();
//! ```

mod api;
mod fmu;

use std::collections::BTreeSet;
use std::ffi::CString;
use std::path::PathBuf;
use std::sync::Mutex;

pub use api::{symbols, Api, Group, FUNCTIONS};
pub use fmi2::sys::*;
pub use fmi2::test_support::{Record, Recorder};
pub use fmu::Fmu;

pub const OK: fmi2Status = fmi2Status_fmi2OK;
pub const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;
pub const FATAL: fmi2Status = fmi2Status_fmi2Fatal;

/// The standard's log-category names.
/// The Co-Simulation functions an instance in the Terminated or the Error state must refuse
/// with fmi2Error (FMI 2.0 section 4.2.4's state table: after fmi2Terminate, and in Error,
/// only the getters, fmi2Reset, fmi2FreeInstance and the FMU-state functions remain).
pub const REFUSED_WHEN_TERMINATED_OR_IN_ERROR: &[&str] = &[
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2SetRealInputDerivatives",
];

pub const LOG_CATEGORIES: &[&str] = &[
    "logEvents",
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logAll",
];

/// The shared library of one FMU of this workspace: the cdylib of crate `crate_name`, whose
/// `fmi2Instantiate` expects `guid`.
#[derive(Clone, Copy, Debug)]
pub struct FmuLibrary {
    /// The library crate's name (`rotor_aux_bearing_fmu`): the file is
    /// `lib<crate_name>.so` on Linux.
    pub crate_name: &'static str,
    pub guid: &'static str,
}

impl FmuLibrary {
    pub const fn new(crate_name: &'static str, guid: &'static str) -> FmuLibrary {
        FmuLibrary { crate_name, guid }
    }

    /// The environment variable that, when set, is the library's path: the crate name
    /// without `_fmu`, upper case, and `_SO` (`ROTOR_AUX_BEARING_SO`, `AMB_CONTROLLER_SO`).
    pub fn env_var(&self) -> String {
        let name = self
            .crate_name
            .strip_suffix("_fmu")
            .unwrap_or(self.crate_name);
        format!("{}_SO", name.to_uppercase())
    }

    /// File name of the cdylib on this platform (`librotor_aux_bearing_fmu.so`).
    pub fn file_name(&self) -> String {
        format!(
            "{}{}{}",
            std::env::consts::DLL_PREFIX,
            self.crate_name,
            std::env::consts::DLL_SUFFIX
        )
    }

    /// Where cargo put the cdylib of the profile this executable was built with:
    /// `target/<profile>/deps/<exe>` → `target/<profile>/deps/<file>`, which `cargo test` and
    /// `cargo bench` rebuild together with the executable of the library's own package (the
    /// copy in `target/<profile>/` is only refreshed by `cargo build` and may be stale), else
    /// `target/<profile>/<file>`. The environment variable [`FmuLibrary::env_var`] overrides both.
    pub fn path(&self) -> Result<PathBuf, String> {
        if let Some(path) = std::env::var_os(self.env_var()) {
            return Ok(PathBuf::from(path));
        }
        let file = self.file_name();
        let exe = std::env::current_exe().map_err(|e| format!("current_exe: {e}"))?;
        let deps = exe
            .parent()
            .ok_or_else(|| format!("{} has no parent directory", exe.display()))?;
        let mut candidates = vec![deps.join(&file)];
        if let Some(profile_dir) = deps.parent() {
            candidates.push(profile_dir.join(&file));
        }
        candidates
            .iter()
            .find(|p| p.is_file())
            .cloned()
            .ok_or_else(|| {
                format!(
                    "the FMU's shared library was not found (looked for {}). It is the cdylib of \
                     crate {}: build it with `cargo build --release` (or the profile of this \
                     test) first, or point {} at it",
                    candidates
                        .iter()
                        .map(|p| p.display().to_string())
                        .collect::<Vec<_>>()
                        .join(", "),
                    self.crate_name,
                    self.env_var()
                )
            })
    }

    /// The library, loaded once per process (it stays loaded: instances may outlive any
    /// scope); panics if it is missing or lacks a common or Co-Simulation function.
    pub fn api(&self) -> &'static Api {
        static LOADED: Mutex<Vec<(&str, &Api)>> = Mutex::new(Vec::new());
        let mut loaded = LOADED.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(&(_, api)) = loaded.iter().find(|(name, _)| *name == self.crate_name) {
            return api;
        }
        let path = self.path().unwrap_or_else(|e| panic!("{e}"));
        let api: &'static Api =
            Box::leak(Box::new(Api::load(&path).unwrap_or_else(|e| panic!("{e}"))));
        loaded.push((self.crate_name, api));
        api
    }

    pub fn guid(&self) -> CString {
        CString::new(self.guid).unwrap()
    }

    /// A Co-Simulation instance with the right GUID, no resources and `loggingOn` as given.
    pub fn instantiate(&self, name: &str, logging_on: bool) -> Fmu {
        Fmu::instantiate(
            self.api(),
            &self.guid(),
            name,
            fmi2Type_fmi2CoSimulation,
            logging_on,
        )
    }

    /// Asserts that the library's dynamic symbol table (`nm -D --defined-only`) holds exactly
    /// `expected`, and in particular nothing but `fmi2*` functions. Skipped, with a note on
    /// stderr, where `nm` is not available.
    pub fn assert_exports_exactly(&self, expected: &BTreeSet<&str>) {
        let path = self.path().unwrap_or_else(|e| panic!("{e}"));
        let output = match std::process::Command::new("nm")
            .args(["-D", "--defined-only"])
            .arg(&path)
            .output()
        {
            Ok(output) => output,
            Err(e) => {
                eprintln!(
                    "SKIPPED: nm is not available ({e}); install binutils to check the exports"
                );
                return;
            }
        };
        assert!(output.status.success(), "nm failed: {output:?}");
        let text = String::from_utf8_lossy(&output.stdout);
        // Lines are `address type name` (or `type name` for absolute/versioned entries).
        let exported: BTreeSet<&str> = text
            .lines()
            .filter_map(|line| line.split_whitespace().last())
            .collect();
        let foreign: Vec<&&str> = exported.iter().filter(|s| !s.starts_with("fmi2")).collect();
        assert!(
            foreign.is_empty(),
            "{} exports symbols other than fmi2*: {foreign:?}",
            path.display()
        );
        let missing: Vec<&&str> = expected.difference(&exported).collect();
        let extra: Vec<&&str> = exported.difference(expected).collect();
        assert!(
            missing.is_empty() && extra.is_empty(),
            "{} exports the wrong fmi2* functions: missing {missing:?}, not expected {extra:?}",
            path.display()
        );
    }
}

/// Value references of every Real, Integer (incl. enumerations) and Boolean variable of
/// `variables` with causality output, in table order.
pub fn output_vrs(variables: &[model_description::Variable]) -> (Vec<u32>, Vec<u32>, Vec<u32>) {
    use model_description::{BaseType, Causality};
    let mut out = (Vec::new(), Vec::new(), Vec::new());
    for v in variables {
        if v.causality != Causality::Output {
            continue;
        }
        match v.base_type {
            BaseType::Real => out.0.push(v.value_reference),
            BaseType::Integer | BaseType::Enumeration(_) => out.1.push(v.value_reference),
            BaseType::Boolean => out.2.push(v.value_reference),
        }
    }
    out
}

/// Every output of `f` (as [`output_vrs`] of `variables` lists them), bit for bit (Reals as
/// `to_bits`), in one vector; panics unless all three getters return OK.
pub fn output_bits(f: &Fmu, variables: &[model_description::Variable]) -> Vec<u64> {
    let (reals, ints, bools) = output_vrs(variables);
    let (s, r) = f.get_real(&reals);
    assert_eq!(s, OK, "{}: fmi2GetReal: {:#?}", f.name, f.log.take());
    let (s, i) = f.get_integer(&ints);
    assert_eq!(s, OK, "{}: fmi2GetInteger: {:#?}", f.name, f.log.take());
    let (s, b) = f.get_boolean(&bools);
    assert_eq!(s, OK, "{}: fmi2GetBoolean: {:#?}", f.name, f.log.take());
    r.iter()
        .map(|x| x.to_bits())
        .chain(i.iter().map(|&x| x as u32 as u64))
        .chain(b.iter().map(|&x| x as u32 as u64))
        .collect()
}
