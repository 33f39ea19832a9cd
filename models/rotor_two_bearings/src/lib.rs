//! RotorTwoBearings, phase 2: the rigid rotor in two bearing planes, with tilt, gyroscopic
//! coupling, static and couple unbalance, two AMB stations and the two auxiliary bearings'
//! contacts (fixed mounts and races, the regularised friction), in speed mode
//! (docs/two-planes.md).
//!
//! Physics: [`parameters`], [`state`] (the layout and the station kinematics), [`forces`]
//! (station forces and unbalance), [`rotor`] (the equations of motion as a
//! `rotor_aux_bearing::solver::HybridSystem`), [`contacts`] (the rotor in its two auxiliary
//! bearings, each the planar model's per-bearing component). Analysis: [`linear`] (the linearised system
//! about the centred axis and its modes), [`campbell`] (the modes over a range of Ω and the
//! synchronous critical speeds). FMU: [`interface`] (the variable table) and [`fmu`] (the
//! Co-Simulation model behind it; the shared library is `fmu/rotor_two_bearings`).

pub mod campbell;
pub mod contacts;
pub mod fmu;
pub mod forces;
pub mod interface;
pub mod linear;
pub mod parameters;
pub mod rotor;
pub mod scenarios;
pub mod state;

pub use contacts::{BearingRecord, TwoBearingSystem};
pub use fmu::{RotorTwoBearings, GUID};
pub use parameters::{Amb, AuxBearing, ParameterError, Parameters, Problem};
pub use rotor::{Inputs, SpeedRamp, TwoPlaneRotor};
