//! The picture of each study, as panels for [`plot::write_svg`]: the orbit and time
//! histories of a run at constant speed, the section of a run, the bifurcation diagram of a
//! sweep (from its files), and the revolutions of a run-up or run-down.

use std::collections::BTreeMap;

use super::classify::Motion;
use super::history::{Revolution, Sample};
use super::plot::{self, Panel, Series};
use super::section::Section;
use super::setup::{contact_law_name, Case};
use super::store::{self, SectionRow, SummaryRow};
use super::sweep::{Direction, Protocol};

/// The orbit with the clearance circle, X and Y, N̄ and the whirl ratio against time; in SI
/// units (mm, s, N) when `dimensional`, else nondimensional (X, τ, N̄).
pub fn history(rows: &[Sample], case: &Case, dimensional: bool) -> Vec<Panel> {
    let p = &case.params;
    let (c, k1c, wn) = (
        p.clearance,
        p.amb_stiffness * p.clearance,
        p.natural_frequency(),
    );
    let (sx, st, sn, xl, tl, nl) = if dimensional {
        (c * 1e3, 1.0 / wn, k1c, "x (mm)", "t (s)", "N (N)")
    } else {
        (1.0, 1.0, 1.0, "X = x/c", "τ = ω_n t", "N̄ = N/(k1 c)")
    };
    let yl = if dimensional { "y (mm)" } else { "Y = y/c" };
    let pts = |f: &dyn Fn(&Sample) -> (f64, f64)| rows.iter().map(f).collect::<Vec<_>>();
    let orbit = Panel::new(format!("orbit, η = {:.4}", case.eta()), xl, yl)
        .with_circle(sx, plot::GREY_)
        .with(Series::line(pts(&|s| (s.x * sx, s.y * sx)), plot::BLUE_));
    let lim = rows.iter().map(|s| s.radius).fold(1.0, f64::max) * sx * 1.05;
    let orbit = orbit.x_range(-lim, lim).y_range(-lim, lim);
    let xt = Panel::new("time history", tl, xl)
        .with(Series::line(pts(&|s| (s.tau * st, s.x * sx)), plot::BLUE_).labelled("X"))
        .with(Series::line(pts(&|s| (s.tau * st, s.y * sx)), plot::ORANGE_).labelled("Y"));
    let nt = Panel::new("contact force", tl, nl).with(Series::line(
        pts(&|s| (s.tau * st, s.normal_force * sn)),
        plot::RED_,
    ));
    let wt = Panel::new("whirl ratio ψ'/Ω (negative: backward)", tl, "ψ'/Ω").with(Series::line(
        pts(&|s| (s.tau * st, s.whirl_ratio)),
        plot::GREEN_,
    ));
    vec![orbit, xt, nt, wt]
}

/// The section in the (X, Y) and (X, X') planes, titled with η and the motion found;
/// `sampled` periods after a transient of `transient`.
pub fn section(
    section: &Section,
    eta: f64,
    motion: Motion,
    sampled: usize,
    transient: usize,
) -> Vec<Panel> {
    let xy: Vec<(f64, f64)> = section.points.iter().map(|s| (s.x, s.y)).collect();
    let xv: Vec<(f64, f64)> = section.points.iter().map(|s| (s.x, s.vx)).collect();
    let title = format!("section θ ≡ 0, η = {eta:.4}: {}", motion.label());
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

/// The plotted code of a motion: n for period-n, 0 quasi-periodic, -1 chaotic.
fn motion_code(m: Option<Motion>) -> f64 {
    match m {
        Some(Motion::NoContactPeriod1) => 1.0,
        Some(Motion::Periodic(n)) => n as f64,
        Some(Motion::QuasiPeriodic) => 0.0,
        Some(Motion::Chaotic) => -1.0,
        None => f64::NAN,
    }
}

/// The bifurcation diagram of a sweep of `param` read back from its files: X on the section
/// per protocol, the contact time fraction and the kind of motion against the parameter.
pub fn bifurcation(
    rows: &[SummaryRow],
    sections: &[SectionRow],
    param: &str,
    case: &Case,
) -> Vec<Panel> {
    let xlabel = if param == "eta" {
        "η = Ω/ω_n".to_string()
    } else {
        param.to_string()
    };
    let branch_pts = |b: (Protocol, Direction)| -> Vec<(f64, f64)> {
        sections
            .iter()
            .filter(|s| s.branch == b)
            .map(|s| (s.value, s.x))
            .collect()
    };
    let same = branch_pts((Protocol::SameInitial, Direction::Up));
    let up = branch_pts((Protocol::Continuation, Direction::Up));
    let down = branch_pts((Protocol::Continuation, Direction::Down));
    let law = contact_law_name(case.params.contact_law);
    let mut panels = Vec::new();
    if !same.is_empty() {
        panels.push(
            Panel::new(
                format!(
                    "X on the section, every point from the same state ({law}, c = {} mm)",
                    case.params.clearance * 1e3
                ),
                xlabel.clone(),
                "X = x/c",
            )
            .with(Series::dots(same, plot::BLUE_)),
        );
    }
    if !up.is_empty() || !down.is_empty() {
        panels.push(
            Panel::new("X on the section, continuation", xlabel.clone(), "X = x/c")
                .with(Series::dots(down, plot::ORANGE_).labelled("down"))
                .with(Series::dots(up, plot::BLUE_).labelled("up")),
        );
    }
    let by = store::by_branch(rows);
    let colors = [
        (
            (Protocol::SameInitial, Direction::Up),
            plot::BLUE_,
            "same state",
        ),
        (
            (Protocol::Continuation, Direction::Up),
            plot::GREEN_,
            "cont. up",
        ),
        (
            (Protocol::Continuation, Direction::Down),
            plot::ORANGE_,
            "cont. down",
        ),
    ];
    let mut fraction =
        Panel::new("contact time fraction", xlabel.clone(), "fraction").y_range(-0.05, 1.05);
    let mut kind = Panel::new(
        "motion: n = period-n, 0 = quasi-periodic, -1 = chaotic",
        xlabel.clone(),
        "n",
    );
    for (b, color, label) in colors {
        if let Some(pts) = by.get(&b) {
            fraction = fraction.with(
                Series::line(
                    pts.iter().map(|r| (r.value, r.contact_fraction)).collect(),
                    color,
                )
                .labelled(label),
            );
            let mut s = Series::dots(
                pts.iter()
                    .map(|r| (r.value, motion_code(r.motion)))
                    .collect(),
                color,
            )
            .labelled(label);
            s.style = plot::Style::Dots(2);
            kind = kind.with(s);
        }
    }
    panels.push(fraction);
    panels.push(kind);
    panels
}

/// A run-up or run-down: the largest radius, the largest contact force and the mean whirl
/// ratio per revolution against η, and the radius against time; one colour per leg (`legs`
/// per sample, `rev_legs` per revolution: "up" or "down").
pub fn run(
    samples: &[Sample],
    legs: &[&str],
    revs: &[Revolution],
    rev_legs: &[&str],
    case: &Case,
) -> Vec<Panel> {
    let mut by_leg: BTreeMap<&str, Vec<&Revolution>> = BTreeMap::new();
    for (r, l) in revs.iter().zip(rev_legs) {
        by_leg.entry(l).or_default().push(r);
    }
    let color = |l: &str| {
        if l == "up" {
            plot::BLUE_
        } else {
            plot::ORANGE_
        }
    };
    let mut radius = Panel::new(
        format!(
            "largest radius per revolution ({})",
            contact_law_name(case.params.contact_law)
        ),
        "η = Ω/ω_n",
        "r_max / c",
    );
    let mut force = Panel::new("largest contact force per revolution", "η = Ω/ω_n", "N̄ max");
    let mut whirl = Panel::new("mean whirl ratio per revolution", "η = Ω/ω_n", "ψ'/Ω");
    for (l, rs) in &by_leg {
        radius = radius.with(
            Series::line(rs.iter().map(|r| (r.eta, r.max_radius)).collect(), color(l)).labelled(*l),
        );
        force = force.with(
            Series::line(
                rs.iter().map(|r| (r.eta, r.max_normal_force)).collect(),
                color(l),
            )
            .labelled(*l),
        );
        whirl = whirl.with(
            Series::line(
                rs.iter().map(|r| (r.eta, r.whirl_ratio)).collect(),
                color(l),
            )
            .labelled(*l),
        );
    }
    let mut time = Panel::new("radius over time", "t (s)", "r / c");
    let mut k = 0;
    while k < samples.len() {
        let l = legs[k];
        let end = legs[k..]
            .iter()
            .position(|x| *x != l)
            .map_or(samples.len(), |n| k + n);
        time = time.with(Series::line(
            samples[k..end].iter().map(|s| (s.t, s.radius)).collect(),
            color(l),
        ));
        k = end;
    }
    vec![radius, time, force, whirl]
}
