//! Specification tests of the FMI 2.0 glue, through the C types and raw pointers an importer
//! uses, with a toy model (a damped spring–mass oscillator) and a recording logger. One file
//! per seam: the toy models (`toy`), the in-process harness (`harness`), and the spec tests by
//! topic.

use std::ffi::{c_char, CStr, CString};
use std::ptr;

use crate::sys::*;
use model_description::{BaseType, Dependencies, Variable};

use super::ffi;
use super::instance::Instance;
use super::state_machine::{self, Interface, State};
use fmi_core::{CoSimModel, LogCategory};

mod derivatives;
mod exports;
mod fmu_state;
mod harness;
mod lifecycle;
mod logging;
mod model_exchange;
mod setting;
mod states;
mod step;

use fmi_core::toy::*;
use harness::*;
