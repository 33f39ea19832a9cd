//! The CSV helpers the studies share: the file of a time history (simulate, run-up,
//! touchdown, drop) and of located events (touchdown, drop), the columns of a section point
//! and of a classified point, a one-shot writer ([`write_csv`]) and the append-only file that
//! survives interruption ([`ResumableTable`], the base of every sweep's file). Each study's
//! own files are written by its module of the command line; the resumable files of the
//! sweeps are their engines' ([`super::sweep::files`], [`super::map`], [`super::drop`]).

use std::fmt;
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};

use super::classify::Motion;
use super::history::Sample;
use super::section::SectionPoint;
use super::setup::{friction_model_name, race_motion_name, Case};
use super::sweep::PointResult;
use super::touchdown::TouchdownRun;

pub(crate) fn io(path: &Path, e: std::io::Error) -> String {
    format!("{}: {e}", path.display())
}

pub(crate) fn create(path: &Path) -> Result<BufWriter<File>, String> {
    File::create(path)
        .map(BufWriter::new)
        .map_err(|e| io(path, e))
}

/// Create the CSV file `path`: its `header` line, then what `body` writes; flushed.
pub fn write_csv(
    path: &Path,
    header: &str,
    body: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), String> {
    let mut w = create(path)?;
    writeln!(w, "{header}")
        .and_then(|_| body(&mut w))
        .and_then(|_| w.flush())
        .map_err(|e| io(path, e))
}

/// The columns of a section point in every section file, after the leading ones:
/// `tau,X,Y,dX_dtau,dY_dtau,whirl_ratio,contact`.
pub struct SectionFields<'a>(pub &'a SectionPoint);

impl fmt::Display for SectionFields<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = self.0;
        write!(
            f,
            "{},{},{},{},{},{},{}",
            s.tau,
            s.x,
            s.y,
            s.vx,
            s.vy,
            s.whirl_ratio,
            u8::from(s.in_contact)
        )
    }
}

/// The columns of a swept or mapped point's classification and section figures, shared by
/// the sweep's summary file and the map's file: `period,best_return,lyapunov_per_period,k01,
/// contact_fraction,onsets,peak_N_bar,whirl_mean,whirl_contact,whirl_direction` (period 1
/// for the period-1 motion without contact, n for period n, else 0).
pub(crate) struct PointFields<'a>(pub &'a PointResult);

impl fmt::Display for PointFields<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let r = self.0;
        let c = &r.classification;
        let period = match c.motion {
            Motion::NoContactPeriod1 => 1,
            Motion::Periodic(n) => n,
            _ => 0,
        };
        write!(
            f,
            "{period},{},{},{},{},{},{},{},{},{}",
            c.best_return,
            c.lyapunov,
            c.k01,
            r.section.contact_fraction,
            r.section.onsets,
            r.section.peak_normal_force,
            r.whirl_mean,
            r.whirl_contact,
            r.whirl_direction()
        )
    }
}

/// The smallest and largest X over a point's section (∞ and −∞ for an empty section): the
/// `X_min,X_max` columns.
pub(crate) fn section_x_range(r: &PointResult) -> (f64, f64) {
    let xs = r.section.points.iter().map(|s| s.x);
    let x_min = xs.clone().fold(f64::INFINITY, f64::min);
    let x_max = xs.fold(f64::NEG_INFINITY, f64::max);
    (x_min, x_max)
}

/// A point's error message as one CSV field (commas and line breaks made `;`; empty when
/// the point ran).
pub(crate) fn error_field(r: &PointResult) -> String {
    r.error.as_deref().unwrap_or("").replace([',', '\n'], ";")
}

/// The columns of a time history (after the optional `leg`): nondimensional, then SI, then
/// the race and friction quantities under their FMU names.
pub const HISTORY_HEADER: &str = "t,tau,eta,X,Y,dX_dtau,dY_dtau,radius,N_bar,whirl_ratio,contact,\
contact_count,x_m,y_m,N,race.omega,contact.slip,contact.sticking,energy.friction,energy.raceDrag,\
rotor_surface_speed,race_surface_speed";

/// Write a time history: one row per sample, nondimensional and (`x_m`, `y_m`, `N`) in SI
/// units, then race.omega (rad/s), contact.slip (m/s), contact.sticking (0/1),
/// energy.friction and energy.raceDrag (J), and the surface speeds R Ω + v_t and R_r ω_r
/// (m/s); with `legs`, a first column naming each sample's leg ("up" or "down").
pub fn write_history(
    path: &Path,
    rows: &[Sample],
    case: &Case,
    legs: Option<&[&str]>,
) -> Result<(), String> {
    let p = &case.params;
    let header = format!(
        "{}{HISTORY_HEADER}",
        if legs.is_some() { "leg," } else { "" }
    );
    write_csv(path, &header, |w| {
        for (k, s) in rows.iter().enumerate() {
            if let Some(l) = legs {
                write!(w, "{},", l[k])?;
            }
            writeln!(
                w,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                s.t,
                s.tau,
                s.eta,
                s.x,
                s.y,
                s.vx,
                s.vy,
                s.radius,
                s.normal_force,
                s.whirl_ratio,
                u8::from(s.in_contact),
                s.contact_count,
                s.x * p.clearance,
                s.y * p.clearance,
                s.normal_force * p.amb_stiffness * p.clearance,
                s.race_omega,
                s.slip,
                u8::from(s.sticking),
                s.friction_energy,
                s.race_drag_energy,
                s.rotor_surface_speed,
                s.race_surface_speed
            )?;
        }
        Ok(())
    })
}

/// The short name of a touchdown run's variant, `<race.motion>-<contact.frictionModel>`
/// (e.g. `rotating-stickSlip`): the suffix of its history file and its name in the events file.
pub fn variant_name(case: &Case) -> String {
    format!(
        "{}-{}",
        race_motion_name(case.params.race_model),
        friction_model_name(case.params.friction_model)
    )
}

/// Write the located events of touchdown runs, one row each: the run's [`variant_name`], the
/// event's number, kind (Onset, Loss, ForceReleased, ForceRestored, Stick, Slip,
/// SlipReversed), time (s), δ' (m/s) and its force (N: the contact's largest N at a Loss, f*
/// at a stick or slip event, else 0).
pub fn write_events(path: &Path, runs: &[&TouchdownRun]) -> Result<(), String> {
    write_csv(path, "run,k,kind,t,penetration_rate,force", |w| {
        for run in runs {
            let label = variant_name(&run.case);
            for (k, ev) in run.events.iter().enumerate() {
                writeln!(
                    w,
                    "{label},{k},{:?},{},{},{}",
                    ev.kind, ev.time, ev.penetration_rate, ev.peak_normal_force
                )?;
            }
        }
        Ok(())
    })
}

/// The set-up fingerprint line of a resumable file: `# <config>`.
pub(crate) fn fingerprint(config: &str) -> String {
    format!("# {config}")
}

/// The data lines of a resumable file (after its fingerprint line, without its header and
/// blank lines); Err if the fingerprint is not `config`'s, saying how to start over.
pub fn read_rows(path: &Path, config: &str, header: &str) -> Result<Vec<String>, String> {
    let f = File::open(path).map_err(|e| io(path, e))?;
    let mut lines = BufReader::new(f).lines();
    let first = lines
        .next()
        .transpose()
        .map_err(|e| io(path, e))?
        .unwrap_or_default();
    if first != fingerprint(config) {
        return Err(format!(
            "{} was written by another sweep set-up:\n  file: {}\n  now:  {}\nuse --fresh to overwrite it, or another --out",
            path.display(),
            first,
            fingerprint(config)
        ));
    }
    let mut rows = Vec::new();
    for line in lines {
        let line = line.map_err(|e| io(path, e))?;
        if line == header || line.trim().is_empty() {
            continue;
        }
        rows.push(line);
    }
    Ok(rows)
}

/// An append-only CSV file that survives interruption: the set-up's fingerprint line
/// `# <config>`, a header, then one row per finished point, flushed as it is written.
pub struct ResumableTable {
    pub path: PathBuf,
    file: BufWriter<File>,
}

impl ResumableTable {
    /// Open `path` for the set-up `config`. With `fresh`, or when the file does not exist,
    /// it is created with its fingerprint and `header`. Otherwise its fingerprint must be
    /// `config`'s (else Err): its rows that pass `complete` are kept (a row cut off
    /// mid-write is dropped, the file rewritten through a temporary file) and returned.
    pub fn open(
        path: &Path,
        config: &str,
        header: &str,
        fresh: bool,
        complete: impl Fn(&str) -> bool,
    ) -> Result<(ResumableTable, Vec<String>), String> {
        if let Some(dir) = path.parent() {
            if !dir.as_os_str().is_empty() {
                std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
            }
        }
        let rows: Vec<String> = if !fresh && path.exists() {
            read_rows(path, config, header)?
                .into_iter()
                .filter(|l| complete(l))
                .collect()
        } else {
            Vec::new()
        };
        let tmp = with_suffix(path, ".tmp");
        let mut w = create(&tmp)?;
        writeln!(w, "{}\n{header}", fingerprint(config)).map_err(|e| io(&tmp, e))?;
        for r in &rows {
            writeln!(w, "{r}").map_err(|e| io(&tmp, e))?;
        }
        w.flush().map_err(|e| io(&tmp, e))?;
        drop(w);
        std::fs::rename(&tmp, path).map_err(|e| io(path, e))?;
        let file = BufWriter::new(
            OpenOptions::new()
                .append(true)
                .open(path)
                .map_err(|e| io(path, e))?,
        );
        Ok((
            ResumableTable {
                path: path.to_path_buf(),
                file,
            },
            rows,
        ))
    }

    /// Append one row and flush it.
    pub fn append(&mut self, row: &str) -> Result<(), String> {
        writeln!(self.file, "{row}").map_err(|e| io(&self.path, e))?;
        self.file.flush().map_err(|e| io(&self.path, e))
    }
}

/// `prefix` with `suffix` appended to its file name.
pub fn with_suffix(prefix: &Path, suffix: &str) -> PathBuf {
    let mut s = prefix.as_os_str().to_owned();
    s.push(suffix);
    PathBuf::from(s)
}
