//! `poincare`: the section of one run after a transient, classified; on request
//! (`--spectrum`) the whole Lyapunov spectrum of the motion, periodic or not.

use std::path::Path;
use std::time::Instant;

use clap::Args;

use rotor_studies::analysis::classify::{classify_with_spectrum, effective_method, Classification};
use rotor_studies::analysis::lyapunov::Spectrum;
use rotor_studies::analysis::plot::{self, Panel, Series};
use rotor_studies::analysis::section::{sample_at, settle_at, Section};
use rotor_studies::analysis::setup::Case;
use rotor_studies::analysis::store::{self, SectionFields};

use super::{begin, spectrum_lines, ClassifyArgs, Figure, Out, Result, SectionArgs};
use super::{Periods, SectionSetup, Study, Written};

/// The stroboscopic section once per forcing period after a transient, classified.
#[derive(Args, Debug)]
pub struct Poincare {
    #[command(flatten)]
    pub setup: SectionSetup,
    #[command(flatten)]
    pub periods: Periods<1000, false>,
    #[command(flatten)]
    pub section: SectionArgs,
    /// Also print the whole Lyapunov spectrum over the sampled periods (variational, every
    /// motion: for a periodic orbit its Floquet exponents), with its sum against the
    /// divergence plus the saltations (docs/lyapunov.md)
    #[arg(long)]
    pub spectrum: bool,
    #[command(flatten)]
    pub classify: ClassifyArgs,
}

/// A classified section.
pub struct Results {
    case: Case,
    section: Section,
    classification: Classification,
    spectrum: Option<Spectrum>,
    method: &'static str,
    started: Instant,
}

impl Study for Poincare {
    type Results = Results;

    const NAME: &'static str = "poincare";

    fn run(&self, out: &mut Out) -> Result<Results> {
        let case = self.setup.case(self.section.section_phase, true)?;
        let (started, mut sim) = begin(&case, out)?;
        settle_at(&mut sim, self.periods.transient, case.section_phase)
            .map_err(|e| e.to_string())?;
        let after = sim;
        let section = sample_at(&mut sim, self.periods.sampled, case.section_phase)
            .map_err(|e| e.to_string())?;
        let settings = self.classify.settings(self.spectrum);
        let (classification, spectrum) =
            classify_with_spectrum(&section, &after, case.settings, &settings)
                .map_err(|e| e.to_string())?;
        Ok(Results {
            case,
            section,
            classification,
            spectrum,
            method: effective_method(&after, settings.lyapunov_method).label(),
            started,
        })
    }

    fn save(&self, r: &Results, out: &Path) -> Result<Vec<Written>> {
        let csv = store::with_suffix(out, ".csv");
        store::write_csv(&csv, "k,tau,X,Y,dX_dtau,dY_dtau,whirl_ratio,contact", |w| {
            for (k, s) in r.section.points.iter().enumerate() {
                writeln!(w, "{k},{}", SectionFields(s))?;
            }
            Ok(())
        })?;
        Ok(vec![(csv, None)])
    }

    fn plot(&self, r: &Results, size: (u32, u32)) -> Figure {
        let mut panels = section_panels(
            &r.section,
            r.case.eta(),
            &r.classification.motion.label(),
            self.periods.sampled,
            self.periods.transient,
        );
        if self.section.section_phase != 0.0 {
            panels[0].title = format!(
                "section θ ≡ {} rad, η = {:.4}: {}",
                self.section.section_phase,
                r.case.eta(),
                r.classification.motion.label()
            );
        }
        let width = size.0;
        Figure::charts(panels, (width, width / 2))
    }

    fn report(&self, r: &Results) {
        let (cls, section) = (&r.classification, &r.section);
        println!(
            "sampled {} periods after {} in {:.2} s: {} (best return {:.2e} at n = {}; λ = {:.4} per period ({}); 0–1 test K = {:.3}); contact fraction {:.4}, {} onsets, time-mean whirl ratio ψ'/Ω {:.4}",
            self.periods.sampled,
            self.periods.transient,
            r.started.elapsed().as_secs_f64(),
            cls.motion.label(),
            cls.best_return,
            cls.best_period,
            cls.lyapunov,
            r.method,
            cls.k01,
            section.contact_fraction,
            section.onsets,
            section.whirl_time_mean
        );
        if let Some(s) = &r.spectrum {
            for line in spectrum_lines(s, cls.motion) {
                println!("{line}");
            }
        }
    }
}

/// The section in the (X, Y) and (X, X') planes, titled with η and the motion found;
/// `sampled` periods after a transient of `transient`.
fn section_panels(
    section: &Section,
    eta: f64,
    motion: &str,
    sampled: usize,
    transient: usize,
) -> Vec<Panel> {
    let xy: Vec<(f64, f64)> = section.points.iter().map(|s| (s.x, s.y)).collect();
    let xv: Vec<(f64, f64)> = section.points.iter().map(|s| (s.x, s.vx)).collect();
    let title = format!("section θ ≡ 0, η = {eta:.4}: {motion}");
    let mut a1 = Panel::new(title, "X", "Y").with(Series::dots(xy, plot::BLUE_));
    a1.series[0].style = plot::Style::Dots(2);
    let mut a2 = Panel::new(
        format!("{sampled} points after {transient} periods"),
        "X",
        "X' = dX/dτ",
    )
    .with(Series::dots(xv, plot::RED_));
    a2.series[0].style = plot::Style::Dots(2);
    vec![a1, a2]
}
