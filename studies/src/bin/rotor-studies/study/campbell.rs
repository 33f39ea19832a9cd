//! `campbell`: the two-plane rotor's rigid-body natural frequencies against the spin
//! (docs/two-planes.md section 4), with the synchronous line and the critical speeds.

use std::io::Write;
use std::path::Path;

use clap::Args;

use rotor_studies::analysis::plot::{self, Panel, Series};
use rotor_studies::analysis::store;
use rotor_two_bearings::campbell::{self as diagram, campbell};
use rotor_two_bearings::linear::{LinearSystem, Shape, Whirl};
use rotor_two_bearings::parameters::Parameters;

use super::{Figure, Out, Result, Study, Written};

/// Campbell diagram of the two-plane rotor (RotorTwoBearings): its four rigid-body modes on
/// the AMBs (cylindrical and conical, forward and backward) against Ω, from the linearised
/// system about the centred axis, with the synchronous line ω = Ω and the critical speeds
#[derive(Args, Debug)]
pub struct Campbell {
    /// Largest spin speed of the diagram (rad/s)
    #[arg(long, default_value_t = 2000.0, value_name = "RAD/S")]
    pub omega_max: f64,
    /// Spin speeds from 0 to --omega-max
    #[arg(long, default_value_t = 201, value_name = "N")]
    pub points: usize,
    /// Transverse inertia I_t (kg m²), default Table 1's 0.017
    #[arg(long = "rotor-It", value_name = "KG M2")]
    pub transverse_inertia: Option<f64>,
    /// Polar inertia I_p (kg m²), default Table 1's 0.001
    #[arg(long = "rotor-Ip", value_name = "KG M2")]
    pub polar_inertia: Option<f64>,
}

/// The diagram and the parameters it was made for.
pub struct Results {
    params: Parameters,
    diagram: diagram::Campbell,
}

/// The natural frequency of the planar model, sqrt(k1 / m): the unit of η.
fn natural_frequency(p: &Parameters) -> f64 {
    (p.translational_stiffness() / p.mass).sqrt()
}

fn shape_name(shape: Shape) -> &'static str {
    match shape {
        Shape::Cylindrical => "cylindrical",
        Shape::Conical => "conical",
    }
}

fn whirl_name(whirl: Whirl) -> &'static str {
    match whirl {
        Whirl::Forward => "forward",
        Whirl::Backward => "backward",
    }
}

impl Study for Campbell {
    type Results = Results;

    const NAME: &'static str = "campbell";

    fn run(&self, _out: &mut Out) -> Result<Results> {
        if !(self.omega_max.is_finite() && self.omega_max > 0.0) || self.points < 2 {
            return Err(format!(
                "--omega-max must be > 0 and --points ≥ 2 (got {} rad/s, {})",
                self.omega_max, self.points
            ));
        }
        let mut params = Parameters::default();
        if let Some(it) = self.transverse_inertia {
            params.transverse_inertia = it;
        }
        if let Some(ip) = self.polar_inertia {
            params.polar_inertia = ip;
        }
        let system = LinearSystem::about_centred_axis(&params).map_err(|e| e.to_string())?;
        let step = self.omega_max / (self.points - 1) as f64;
        let omegas: Vec<f64> = (0..self.points).map(|k| k as f64 * step).collect();
        let diagram = campbell(&system, &omegas).map_err(|e| e.to_string())?;
        println!(
            "Campbell diagram of the two-plane rotor: m = {} kg, I_t = {} kg m², I_p = {} kg m², \
             AMBs at z = {} and {} m, Ω from 0 to {} rad/s in {} points",
            params.mass,
            params.transverse_inertia,
            params.polar_inertia,
            params.amb[0].z,
            params.amb[1].z,
            self.omega_max,
            self.points
        );
        Ok(Results { params, diagram })
    }

    fn save(&self, r: &Results, out: &Path) -> Result<Vec<Written>> {
        let csv = store::with_suffix(out, ".csv");
        let mut rows = 0;
        store::write_csv(
            &csv,
            "Omega,eta,frequency,decay_rate,shape,whirl,tilt_share",
            |w: &mut dyn Write| {
                let wn = natural_frequency(&r.params);
                for row in &r.diagram.rows {
                    for m in &row.modes {
                        rows += 1;
                        writeln!(
                            w,
                            "{},{},{},{},{},{},{}",
                            row.omega,
                            row.omega / wn,
                            m.frequency,
                            m.decay_rate,
                            shape_name(m.shape),
                            whirl_name(m.whirl),
                            m.tilt_share
                        )?;
                    }
                }
                Ok(())
            },
        )?;
        let critical = store::with_suffix(out, "-critical.csv");
        store::write_csv(&critical, "Omega,eta,shape", |w: &mut dyn Write| {
            let wn = natural_frequency(&r.params);
            for c in &r.diagram.critical_speeds {
                writeln!(w, "{},{},{}", c.omega, c.omega / wn, shape_name(c.shape))?;
            }
            Ok(())
        })?;
        Ok(vec![
            (csv, Some(format!("{rows} modes"))),
            (
                critical,
                Some(format!(
                    "{} critical speeds",
                    r.diagram.critical_speeds.len()
                )),
            ),
        ])
    }

    fn plot(&self, r: &Results, size: (u32, u32)) -> Figure {
        let mut panel = Panel::new(
            "Campbell diagram: rigid-body modes on the AMBs (solid forward, dots backward; \
             grey ω = Ω, red the critical speeds)",
            "Ω (rad/s)",
            "ω (rad/s)",
        );
        for (shape, color) in [
            (Shape::Cylindrical, plot::BLUE_),
            (Shape::Conical, plot::ORANGE_),
        ] {
            for whirl in [Whirl::Forward, Whirl::Backward] {
                let points: Vec<(f64, f64)> = r
                    .diagram
                    .rows
                    .iter()
                    .flat_map(|row| {
                        row.modes
                            .iter()
                            .filter(|m| m.shape == shape && m.whirl == whirl)
                            .map(move |m| (row.omega, m.frequency))
                    })
                    .collect();
                let label = format!("{} {}", whirl_name(whirl), shape_name(shape));
                let series = match whirl {
                    Whirl::Forward => Series::line(points, color),
                    Whirl::Backward => Series::dots(points, color),
                };
                panel = panel.with(series.labelled(label));
            }
        }
        let top = self.omega_max;
        panel = panel
            .with(Series::line(vec![(0.0, 0.0), (top, top)], plot::GREY_).labelled("ω = Ω"))
            .x_range(0.0, top)
            .y_range(0.0, top.max(1.6 * natural_frequency(&r.params)));
        for c in &r.diagram.critical_speeds {
            panel = panel.with(Series::dots(vec![(c.omega, c.omega)], plot::RED_));
        }
        Figure::charts(vec![panel], size)
    }

    fn report(&self, r: &Results) {
        let wn = natural_frequency(&r.params);
        let first = &r.diagram.rows[0];
        for m in &first.modes {
            println!(
                "at Ω = 0: {} {} {:.3} rad/s",
                whirl_name(m.whirl),
                shape_name(m.shape),
                m.frequency
            );
        }
        for c in &r.diagram.critical_speeds {
            println!(
                "critical speed ({}, forward): Ω = {:.3} rad/s, η = {:.4}",
                shape_name(c.shape),
                c.omega,
                c.omega / wn
            );
        }
    }
}
