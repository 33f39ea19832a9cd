//! [`Api`]: every `fmi2*` function of a loaded shared library, resolved by its C name. The
//! functions are those of the glue's own table (`fmi2::fmi2_functions!`, which `export_fmi2!`
//! exports), so the list is written once.

use std::path::{Path, PathBuf};

use ::fmi2::sys::*;
use libloading::Library;

/// Where the standard puts a function (FMI 2.0.4 sections 2.1, 3.2 and 4.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Group {
    /// The 25 functions of every FMU, Co-Simulation or Model Exchange.
    Common,
    /// The 9 functions of Co-Simulation.
    CoSimulation,
    /// The 10 functions of Model Exchange.
    ModelExchange,
}

macro_rules! api {
    ($($group:ident $c_name:ident: $ty:ident = $field:ident $(| $me:ident)? / $arity:tt;)*) => {
        /// Every FMI 2.0 function of an FMU's shared library, as a field named like the glue's
        /// `ffi` function (`do_step` for fmi2DoStep). The common and Co-Simulation functions
        /// must all be there; the Model Exchange ones are `None` when the library does not
        /// export them (a Co-Simulation-only FMU).
        pub struct Api {
            $(pub $field: $ty,)*
            pub path: PathBuf,
            _library: Library,
        }

        /// Every FMI 2.0 function: its C name and its group.
        pub const FUNCTIONS: &[(&str, Group)] = &[$((stringify!($c_name), Group::$group)),*];

        impl Api {
            /// Loads the library at `path` and resolves every function of [`FUNCTIONS`].
            pub fn load(path: &Path) -> Result<Api, String> {
                // SAFETY: loading a cdylib of this workspace; its initialisers are Rust's
                // (none).
                let library = unsafe { Library::new(path) }
                    .map_err(|e| format!("cannot load {}: {e}", path.display()))?;
                let name = |c_name: &str| format!("{c_name}\0").into_bytes();
                $(
                    // SAFETY: the symbol is the function of the standard's header with this
                    // exact type (checked at compile time by `export_fmi2!`).
                    let $field: $ty = unsafe { library.get::<$ty>(&name(stringify!($c_name))) }
                        .ok()
                        .and_then(|symbol| *symbol);
                    if $field.is_none() && Group::$group != Group::ModelExchange {
                        return Err(format!(
                            "{}: symbol {} not found",
                            path.display(),
                            stringify!($c_name)
                        ));
                    }
                )*
                Ok(Api { $($field,)* path: path.to_owned(), _library: library })
            }
        }
    };
}

::fmi2::fmi2_functions!((api));

/// The C names of the functions of `group`, in the standard's order.
pub fn symbols(group: Group) -> Vec<&'static str> {
    FUNCTIONS
        .iter()
        .filter(|(_, g)| *g == group)
        .map(|(name, _)| *name)
        .collect()
}
