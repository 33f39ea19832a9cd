//! The ensemble's store (docs/ensembles.md, "The row"): `DIR/cases.csv`, one row per case
//! appended as it finishes, and `DIR/ensemble.toml`, the file it belongs to. A rerun skips the
//! cases already there; a torn last line (a run killed mid-write) is cut off and its case run
//! again; another ensemble file (other parsed content) is refused.

use std::collections::HashSet;
use std::fs::{self, File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

use super::case::Outcome;
use super::{Ensemble, Value};

/// An open store: the cases it holds and the file rows are appended to.
pub struct Store {
    pub path: PathBuf,
    pub done: HashSet<u64>,
    file: File,
}

/// The header of `ensemble`'s rows.
pub fn header(ensemble: &Ensemble) -> String {
    let mut columns = vec!["case"];
    columns.extend(ensemble.varied());
    columns.extend(ensemble.outputs.iter().map(|v| v.name));
    columns.push("error");
    columns.join(",")
}

/// A value as the store writes it: Reals in their shortest round-trip form, Integers as
/// integers, Booleans as 0 or 1.
pub fn field(value: &Value) -> String {
    match value {
        Value::Real(x) => format!("{x:?}"),
        Value::Integer(k) => k.to_string(),
        Value::Boolean(b) => u8::from(*b).to_string(),
    }
}

/// The row of case `i` with its outcome (an error leaves the outputs empty; its message is
/// one quoted field).
pub fn row(ensemble: &Ensemble, i: u64, outcome: &Outcome) -> String {
    let values = ensemble.values(i);
    let mut fields = vec![i.to_string()];
    fields.extend(ensemble.varied().iter().map(|name| field(&values[name])));
    match outcome {
        Ok(outputs) => {
            fields.extend(outputs.iter().map(field));
            fields.push(String::new());
        }
        Err(message) => {
            fields.extend(ensemble.outputs.iter().map(|_| String::new()));
            let one_line = message.replace(['\n', '\r'], " ").replace('"', "\"\"");
            fields.push(format!("\"{one_line}\""));
        }
    }
    fields.join(",")
}

impl Store {
    /// Opens (or makes) the store of `ensemble` in `dir`.
    pub fn open(dir: &Path, ensemble: &Ensemble) -> Result<Store, String> {
        fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let copy = dir.join("ensemble.toml");
        // The same file is the same parsed content (comments and layout may differ), as the
        // Python engine's store decides (docs/ensembles.md, "The row").
        let parsed = |text: &str| text.parse::<toml::Table>().ok();
        match fs::read_to_string(&copy) {
            Ok(text) if parsed(&text).is_none() || parsed(&text) != parsed(&ensemble.text) => {
                return Err(format!(
                    "{} holds the store of another ensemble file ({}): choose another --out",
                    dir.display(),
                    copy.display()
                ))
            }
            Ok(_) => {}
            Err(_) => {
                fs::write(&copy, &ensemble.text).map_err(|e| format!("{}: {e}", copy.display()))?
            }
        }
        let path = dir.join("cases.csv");
        let header = header(ensemble);
        let mut done = HashSet::new();
        let mut text = fs::read_to_string(&path).unwrap_or_default();
        if text.is_empty() {
            text = format!("{header}\n");
        } else {
            if !text.starts_with(&format!("{header}\n")) {
                return Err(format!("{}: its header is not {header:?}", path.display()));
            }
            // Only whole lines count: a torn last line is cut off.
            text.truncate(text.rfind('\n').map_or(0, |i| i + 1));
            for line in text.lines().skip(1) {
                let case = line.split(',').next().and_then(|c| c.parse().ok());
                done.insert(case.ok_or_else(|| format!("{}: bad row {line:?}", path.display()))?);
            }
        }
        fs::write(&path, &text).map_err(|e| format!("{}: {e}", path.display()))?;
        let file = OpenOptions::new()
            .append(true)
            .open(&path)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(Store { path, done, file })
    }

    /// Appends one row (a whole line in one write) unless its case is there already.
    pub fn append(&mut self, case: u64, row: &str) -> Result<(), String> {
        if self.done.insert(case) {
            self.file
                .write_all(format!("{row}\n").as_bytes())
                .map_err(|e| format!("{}: {e}", self.path.display()))?;
        }
        Ok(())
    }
}
