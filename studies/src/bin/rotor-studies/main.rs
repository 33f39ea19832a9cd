//! rotor-studies: the paper's studies (Xie, Nordmann, Aeschlimann) on the physics core —
//! time histories and orbits, Poincaré sections, bifurcation diagrams under both protocols,
//! run-ups and run-downs, touchdowns and drops — each writing CSV plus an SVG picture.
//!
//! Each study is one module of [`study`] (its flags, run, CSV files and figure behind
//! [`study::Study`]) and one line of the list of studies there.

mod model_args;
mod study;

use std::process::ExitCode;

use clap::Parser;

pub use study::DriveModeArg;

#[derive(Parser, Debug)]
#[command(
    name = "rotor-studies",
    version,
    about = "Studies of an AMB-supported rotor touching down in its auxiliary bearing: time \
histories, Poincaré sections, bifurcation diagrams, run-ups, run-downs and touchdowns (CSV + SVG).",
    long_about = "Studies of an AMB-supported rotor touching down in its auxiliary bearing \
(Xie, Nordmann, Aeschlimann), on the RotorAuxBearing physics core.\n\n\
The race is fixed or rotating (--race-motion) and the friction law regularised or \
stick-slip (--contact-frictionModel); every command prints both.\n\n\
Every subcommand reads the same model set-up: built-in defaults (docs/model.md §3), then an \
optional TOML --scenario file, then the flags (named like the FMU variables). Nondimensional \
quantities (docs/model.md §4): τ = ω_n t, X = x/c, Y = y/c, X' = dX/dτ, N̄ = N/(k1 c), \
η = Ω/ω_n. The Poincaré section samples the state once per forcing period at θ ≡ 0 (mod 2π). \
Each command prints what it did and the files it wrote."
)]
struct Cli {
    #[command(subcommand)]
    command: study::Command,
}

fn main() -> ExitCode {
    match Cli::parse().command.execute() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("rotor-studies: {e}");
            ExitCode::FAILURE
        }
    }
}
