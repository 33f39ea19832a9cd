//! The resumable files of a bifurcation sweep: `<prefix>-points.csv`, one summary row per
//! finished point with its end state (the start of the next continuation point), and
//! `<prefix>-section.csv`, the section samples of every point. Every finished point is
//! appended (its section samples first, then its summary row, each file flushed), so a
//! restarted sweep reads the summary file, skips the finished points and continues the
//! continuation chains from the end states stored there.

use std::collections::{HashMap, HashSet};
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};

use rotor_aux_bearing::model::system::state;

use super::{Branch, Direction, Finished, PointResult, Protocol};
use crate::analysis::classify::Motion;
use crate::analysis::store::{
    create, error_field, io, read_rows, section_x_range, with_suffix, PointFields, ResumableTable,
    SectionFields,
};

pub const SUMMARY_HEADER: &str = "protocol,direction,index,value,eta,motion,period,best_return,\
lyapunov_per_period,k01,contact_fraction,onsets,peak_N_bar,whirl_mean,whirl_contact,\
whirl_direction,X_min,X_max,events_lost,error,end_time,y0,y1,y2,y3,y4,y5,y6,y7,y8,y9,y10,y11,y12";

/// The column of y0 in a summary row: the end state fills the last `state::COUNT` columns.
const SUMMARY_STATE_COLUMN: usize = 21;

pub const SECTION_HEADER: &str =
    "protocol,direction,index,value,eta,k,tau,X,Y,dX_dtau,dY_dtau,whirl_ratio,contact";

/// A summary row read back from a sweep file.
#[derive(Clone, Debug, PartialEq)]
pub struct SummaryRow {
    pub branch: Branch,
    pub index: usize,
    pub value: f64,
    pub eta: f64,
    pub motion: Option<Motion>,
    pub contact_fraction: f64,
    pub lyapunov: f64,
    pub whirl_mean: f64,
    pub end_time: f64,
    pub end_state: [f64; state::COUNT],
}

/// A section row read back.
#[derive(Clone, Debug, PartialEq)]
pub struct SectionRow {
    pub branch: Branch,
    pub index: usize,
    pub value: f64,
    pub x: f64,
    pub y: f64,
    pub vx: f64,
}

/// The two files of a sweep, opened for appending.
pub struct SweepFiles {
    pub summary_path: PathBuf,
    pub section_path: PathBuf,
    summary: ResumableTable,
    section: BufWriter<File>,
}

/// Read the summary rows of a sweep file whose first line is `# <config>`; Err if the file
/// belongs to another configuration.
pub fn read_summary(path: &Path, config: &str) -> Result<Vec<SummaryRow>, String> {
    Ok(read_rows(path, config, SUMMARY_HEADER)?
        .iter()
        .filter_map(|l| parse_summary(l))
        .collect())
}

fn parse_summary(line: &str) -> Option<SummaryRow> {
    let f: Vec<&str> = line.split(',').collect();
    // 21 columns, then the end state (the model's state vector, y0...)
    if f.len() != SUMMARY_STATE_COLUMN + state::COUNT {
        return None;
    }
    let num = |i: usize| f[i].parse::<f64>().ok();
    let mut end_state = [0.0; state::COUNT];
    for (k, v) in end_state.iter_mut().enumerate() {
        *v = num(SUMMARY_STATE_COLUMN + k)?;
    }
    // the columns value, eta, lyapunov_per_period, contact_fraction, whirl_mean, end_time
    let [Some(value), Some(eta), Some(lyapunov), Some(contact_fraction), Some(whirl_mean), Some(end_time)] =
        [3, 4, 8, 10, 13, 20].map(num)
    else {
        return None;
    };
    Some(SummaryRow {
        branch: (Protocol::from_label(f[0])?, Direction::from_label(f[1])?),
        index: f[2].parse().ok()?,
        motion: Motion::from_label(f[5]),
        value,
        eta,
        lyapunov,
        contact_fraction,
        whirl_mean,
        end_time,
        end_state,
    })
}

/// Read the section rows of a sweep's section file (header line and `#` lines skipped).
pub fn read_sections(path: &Path) -> Result<Vec<SectionRow>, String> {
    let f = File::open(path).map_err(|e| io(path, e))?;
    let mut rows = Vec::new();
    for line in BufReader::new(f).lines() {
        let line = line.map_err(|e| io(path, e))?;
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 13 || line.starts_with("protocol") {
            continue;
        }
        let parsed = (|| {
            Some(SectionRow {
                branch: (Protocol::from_label(f[0])?, Direction::from_label(f[1])?),
                index: f[2].parse().ok()?,
                value: f[3].parse().ok()?,
                x: f[7].parse().ok()?,
                y: f[8].parse().ok()?,
                vx: f[9].parse().ok()?,
            })
        })();
        rows.extend(parsed);
    }
    Ok(rows)
}

impl SweepFiles {
    /// Open `<prefix>-points.csv` and `<prefix>-section.csv`. With `fresh` (or when they do
    /// not exist) they are created; otherwise the finished points are read back, the section
    /// file is cleaned of any point without a summary row (one cut off mid-write), and the
    /// finished points are returned.
    pub fn open(
        prefix: &Path,
        config: &str,
        fresh: bool,
    ) -> Result<(SweepFiles, Finished), String> {
        let summary_path = with_suffix(prefix, "-points.csv");
        let section_path = with_suffix(prefix, "-section.csv");
        let (summary, rows) =
            ResumableTable::open(&summary_path, config, SUMMARY_HEADER, fresh, |l| {
                parse_summary(l).is_some()
            })?;
        let mut finished = Finished::new();
        for r in rows.iter().filter_map(|l| parse_summary(l)) {
            finished.insert((r.branch, r.index), (r.end_time, r.end_state));
        }
        // Keep only the section rows of finished points (none when starting afresh).
        let keep: HashSet<(Branch, usize)> = finished.keys().copied().collect();
        let kept: Vec<String> = if !keep.is_empty() && section_path.exists() {
            let f = File::open(&section_path).map_err(|e| io(&section_path, e))?;
            BufReader::new(f)
                .lines()
                .map_while(Result::ok)
                .filter(|l| {
                    let f: Vec<&str> = l.split(',').collect();
                    f.len() == 13
                        && match (
                            Protocol::from_label(f[0]),
                            Direction::from_label(f[1]),
                            f[2].parse::<usize>(),
                        ) {
                            (Some(p), Some(d), Ok(i)) => keep.contains(&((p, d), i)),
                            _ => false,
                        }
                })
                .collect()
        } else {
            Vec::new()
        };
        let mut w = create(&section_path)?;
        writeln!(w, "{SECTION_HEADER}").map_err(|e| io(&section_path, e))?;
        for l in kept {
            writeln!(w, "{l}").map_err(|e| io(&section_path, e))?;
        }
        w.flush().map_err(|e| io(&section_path, e))?;
        drop(w);
        let section = BufWriter::new(
            OpenOptions::new()
                .append(true)
                .open(&section_path)
                .map_err(|e| io(&section_path, e))?,
        );
        let files = SweepFiles {
            summary,
            section,
            summary_path,
            section_path,
        };
        Ok((files, finished))
    }

    /// Append one finished point: section rows, then the summary row; both flushed.
    pub fn append(&mut self, r: &PointResult) -> Result<(), String> {
        let (p, d) = (r.protocol.label(), r.direction.label());
        for (k, s) in r.section.points.iter().enumerate() {
            writeln!(
                self.section,
                "{p},{d},{},{},{},{k},{}",
                r.index,
                r.value,
                r.eta,
                SectionFields(s)
            )
            .map_err(|e| io(&self.section_path, e))?;
        }
        self.section
            .flush()
            .map_err(|e| io(&self.section_path, e))?;
        let (x_min, x_max) = section_x_range(r);
        let state: Vec<String> = r.end_state.iter().map(|v| v.to_string()).collect();
        self.summary.append(&format!(
            "{p},{d},{},{},{},{},{},{x_min},{x_max},{},{},{},{}",
            r.index,
            r.value,
            r.eta,
            r.classification.motion.label(),
            PointFields(r),
            u8::from(r.section.events_lost),
            error_field(r),
            r.end_time,
            state.join(",")
        ))
    }
}

/// Group summary rows by branch, sorted by index.
pub fn by_branch(rows: &[SummaryRow]) -> HashMap<Branch, Vec<&SummaryRow>> {
    let mut m: HashMap<Branch, Vec<&SummaryRow>> = HashMap::new();
    for r in rows {
        m.entry(r.branch).or_default().push(r);
    }
    for v in m.values_mut() {
        v.sort_by_key(|r| r.index);
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The header names one column per value a summary row writes: 21, then the end state.
    #[test]
    fn the_summary_header_has_a_column_per_state() {
        let columns: Vec<&str> = SUMMARY_HEADER.split(',').collect();
        assert_eq!(columns.len(), SUMMARY_STATE_COLUMN + state::COUNT);
        assert_eq!(columns[SUMMARY_STATE_COLUMN], "y0");
        assert_eq!(columns[columns.len() - 1], format!("y{}", state::COUNT - 1));
    }
}
