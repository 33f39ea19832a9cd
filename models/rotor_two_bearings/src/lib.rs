//! RotorTwoBearings, phase 1: the rigid rotor in two bearing planes, with tilt, gyroscopic
//! coupling, static and couple unbalance and two AMB stations, in speed mode and without the
//! auxiliary bearings' contacts yet (docs/two-planes.md).
//!
//! Physics: [`parameters`], [`state`] (the layout and the station kinematics), [`forces`]
//! (station forces and unbalance), [`rotor`] (the equations of motion as a
//! `rotor_aux_bearing::solver::HybridSystem`). Analysis: [`linear`] (the linearised system
//! about the centred axis and its modes), [`campbell`] (the modes over a range of Ω and the
//! synchronous critical speeds).

pub mod campbell;
pub mod contacts;
pub mod forces;
pub mod linear;
pub mod parameters;
pub mod rotor;
pub mod state;

pub use contacts::{BearingRecord, TwoBearingSystem};
pub use parameters::{Amb, AuxBearing, ParameterError, Parameters, Problem};
pub use rotor::{Inputs, SpeedRamp, TwoPlaneRotor};
