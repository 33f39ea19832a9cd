//! Calling an FMU's real shared library the way an importer does, for the FMUs' tests and
//! benches: `dlopen` by file name ([`FmuLibrary`]), and per FMI version every function
//! resolved by its C name, a recording logger and a thin wrapper around one instance
//! ([`fmi2`]: `Api`, `Fmu`; [`fmi3`]: `Api`, `Fmu3`). It knows no model: an FMU's tests name
//! their library with an [`FmuLibrary`] and keep their value references.
//!
//! ```ignore
//! use fmi_harness::fmi2::*;
//! use fmi_harness::FmuLibrary;
//! const ROTOR: FmuLibrary = FmuLibrary::new("rotor_aux_bearing_fmu", rotor_aux_bearing::GUID);
//! let fmu = ROTOR.instantiate("rotor", false);
//! fmu.initialize();
//! let api3 = fmi_harness::fmi3::Api::load(&ROTOR.path().unwrap()).unwrap();
//! ```

/// Methods of an FMU wrapper (`self.api`, `self.c`) that hand their arguments, after the
/// instance, to one C function of the API and return its status:
/// `name(argument: Type, …) -> Status = api_field;`.
macro_rules! fmu_calls {
    ($($(#[$doc:meta])* $name:ident($($arg:ident: $ty:ty),*) -> $status:ty = $field:ident;)*) => {$(
        $(#[$doc])*
        pub fn $name(&self $(, $arg: $ty)*) -> $status {
            unsafe { (self.api.$field.unwrap())(self.c $(, $arg)*) }
        }
    )*};
}

pub mod fmi2;
pub mod fmi3;
pub mod suite;
pub mod timing;

use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The libraries of one FMI version loaded so far, by crate name (they stay loaded:
/// instances may outlive any scope).
type Loaded<A> = Mutex<Vec<(&'static str, &'static A)>>;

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

    pub fn guid(&self) -> CString {
        CString::new(self.guid).unwrap()
    }

    /// The library's functions of one FMI version (`load`), loaded once per process into
    /// `loaded`; panics if the library is missing or lacks a function `load` requires.
    fn load_once<A>(
        &self,
        loaded: &'static Loaded<A>,
        load: impl FnOnce(&Path) -> Result<A, String>,
    ) -> &'static A {
        let mut loaded = loaded.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(&(_, api)) = loaded.iter().find(|(name, _)| *name == self.crate_name) {
            return api;
        }
        let path = self.path().unwrap_or_else(|e| panic!("{e}"));
        let api: &'static A = Box::leak(Box::new(load(&path).unwrap_or_else(|e| panic!("{e}"))));
        loaded.push((self.crate_name, api));
        api
    }
}

/// Asserts that the library at `path` exports exactly `fmi2` (its FMI 2.0 functions,
/// `fmi2_count` of them) and every function of the FMI 3.0 header ([`fmi3::NAMES`], 75),
/// nothing else ([`assert_exports_exactly`]).
pub fn assert_exports_fmi2_and_all_of_fmi3(
    path: &Path,
    fmi2: std::collections::BTreeSet<&str>,
    fmi2_count: usize,
) {
    let mut expected = fmi2;
    expected.extend(fmi3::NAMES.iter().copied());
    assert_eq!(expected.len(), fmi2_count + 75);
    assert_exports_exactly(path, &expected);
}

/// Asserts that the dynamic symbol table of the library at `path` (`nm -D --defined-only`)
/// holds exactly `expected`, and nothing but `fmi2*` and `fmi3*` functions (the one library
/// of an FMU serves both standards). Skipped, with a note on stderr, where `nm` is missing.
pub fn assert_exports_exactly(path: &Path, expected: &std::collections::BTreeSet<&str>) {
    let output = match std::process::Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(path)
        .output()
    {
        Ok(output) => output,
        Err(e) => {
            eprintln!("SKIPPED: nm is not available ({e}); install binutils to check the exports");
            return;
        }
    };
    assert!(output.status.success(), "nm failed: {output:?}");
    let text = String::from_utf8_lossy(&output.stdout);
    let exported: std::collections::BTreeSet<&str> = text
        .lines()
        .filter_map(|line| line.split_whitespace().last())
        .collect();
    let foreign: Vec<&&str> = exported
        .iter()
        .filter(|s| !s.starts_with("fmi2") && !s.starts_with("fmi3"))
        .collect();
    assert!(
        foreign.is_empty(),
        "{} exports symbols other than fmi2* and fmi3*: {foreign:?}",
        path.display()
    );
    let missing: Vec<&&str> = expected.difference(&exported).collect();
    let extra: Vec<&&str> = exported.difference(expected).collect();
    assert!(
        missing.is_empty() && extra.is_empty(),
        "{} exports the wrong functions: missing {missing:?}, not expected {extra:?}",
        path.display()
    );
}
