//! Where the subcommands write and what they say about it: the output prefix and the
//! "wrote FILE" lines. The files themselves are written by the library
//! ([`rotor_studies::analysis::store`] for CSV, [`rotor_studies::analysis::plot`] for SVG).

use std::path::{Path, PathBuf};

use rotor_studies::analysis::plot::{self, Panel};
use rotor_studies::analysis::store;

use crate::OutputArgs;

/// The output prefix, `--out` or `out/studies/<default>`, with its folder made.
pub fn prefix(out: &OutputArgs, default: &str) -> Result<PathBuf, String> {
    let p = out
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out/studies").join(default));
    if let Some(dir) = p.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
    }
    Ok(p)
}

/// Draw `panels` two to a row into `<prefix>.svg` of `size` px; returns the file.
pub fn figure(prefix: &Path, panels: &[Panel], size: (u32, u32)) -> Result<PathBuf, String> {
    let svg = store::with_suffix(prefix, ".svg");
    plot::write_svg(&svg, panels, 2, size)?;
    Ok(svg)
}

/// Say that `path` was written, with what it holds in parentheses when given.
pub fn wrote(path: &Path, what: Option<&str>) {
    match what {
        Some(w) => println!("wrote {} ({w})", path.display()),
        None => println!("wrote {}", path.display()),
    }
}
