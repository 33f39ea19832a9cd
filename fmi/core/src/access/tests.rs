//! The table-driven defaults on a model of three fields and two computed outputs.

use model_description::builders::*;
use model_description::{BaseType, RowIndex, Variability, Variable};

use super::*;
use crate::{LogCategory, StepResult};

#[derive(Clone, Debug, PartialEq)]
struct Tank {
    level: f64,
    capacity: f64,
    open: bool,
}

const LEVEL: u32 = 0;
const CAPACITY: u32 = 1;
const OPEN: u32 = 2;
const FULL: u32 = 3;
const SPARE: u32 = 4;

static VARIABLES: [Variable; 5] = [
    real_input("level", "m", 0.5, "").at(LEVEL),
    real_parameter("capacity", Variability::Tunable, "m", 2.0, Some(0.0), "").at(CAPACITY),
    boolean_input("open", true, "").at(OPEN),
    output("full", BaseType::Boolean, None, &[], "").at(FULL),
    output("spare", BaseType::Real, Some("m"), &[], "").at(SPARE),
];

static ACCESSORS: [Access<Tank>; 5] = [
    field!(Real, level),
    field!(Real, capacity),
    field!(Boolean, open),
    Access::BooleanOf(|t| t.level >= t.capacity),
    Access::RealOf(|t| t.capacity - t.level),
];

const INDEX: RowIndex<8> = RowIndex::new(&VARIABLES);

impl CoSimModel for Tank {
    const MODEL_IDENTIFIER: &'static str = "Tank";
    const GUID: &'static str = "{tank}";

    fn variables() -> &'static [Variable] {
        &VARIABLES
    }

    fn new() -> Self {
        with_starts(Tank {
            level: 0.0,
            capacity: 0.0,
            open: false,
        })
    }

    fn access(vr: u32) -> Option<Access<Self>> {
        INDEX.row(vr).map(|row| ACCESSORS[row])
    }

    fn check_set(&self, _vr: u32) -> Result<(), String> {
        if self.capacity > 0.0 {
            Ok(())
        } else {
            Err(format!("capacity = {} must be > 0", self.capacity))
        }
    }

    fn setup_experiment(&mut self, _start_time: f64, _tolerance: Option<f64>) {}

    fn exit_initialization(&mut self) -> Result<(), String> {
        Ok(())
    }

    fn do_step(&mut self, _t: f64, _h: f64, _log: &mut dyn FnMut(LogCategory, &str)) -> StepResult {
        StepResult::Ok
    }

    fn time(&self) -> f64 {
        0.0
    }

    fn serialize(&self, out: &mut Vec<u8>) {
        write_settable(self, &mut Writer::new(out));
    }

    fn deserialize(bytes: &[u8]) -> Result<Self, String> {
        let mut model = Tank::new();
        let mut r = Reader::new(bytes);
        read_settable(&mut model, &mut r)?;
        r.finish("Tank")?;
        Ok(model)
    }
}

#[test]
fn new_takes_every_settable_start_from_the_table() {
    let tank = Tank::new();
    assert_eq!(
        tank,
        Tank {
            level: 0.5,
            capacity: 2.0,
            open: true
        }
    );
}

#[test]
fn getters_read_fields_and_computed_outputs_by_value_reference() {
    let tank = Tank::new();
    assert_eq!(tank.get_real(LEVEL), 0.5);
    assert_eq!(tank.get_real(SPARE), 1.5);
    assert!(tank.get_boolean(OPEN));
    assert!(!tank.get_boolean(FULL));
    // A value reference of another type or none at all: the neutral values.
    assert!(tank.get_real(OPEN).is_nan());
    assert!(tank.get_real(99).is_nan());
    assert_eq!(tank.get_integer(LEVEL), 0);
}

#[test]
fn setters_write_the_field_and_refuse_outputs_and_other_types() {
    let mut tank = Tank::new();
    tank.set_real(LEVEL, 2.5).unwrap();
    assert!(tank.get_boolean(FULL));
    tank.set_boolean(OPEN, false).unwrap();
    assert!(!tank.open);
    let before = tank.clone();
    assert_eq!(
        tank.set_real(SPARE, 1.0),
        Err("value reference 4 is not a settable Real".into())
    );
    assert_eq!(
        tank.set_boolean(LEVEL, true),
        Err("value reference 0 is not a settable Boolean".into())
    );
    assert_eq!(
        tank.set_integer(99, 1),
        Err("value reference 99 is not a settable Integer".into())
    );
    assert_eq!(tank, before);
}

#[test]
fn a_value_check_set_refuses_leaves_the_model_as_it_was() {
    let mut tank = Tank::new();
    let before = tank.clone();
    assert_eq!(
        tank.set_real(CAPACITY, -1.0),
        Err("capacity = -1 must be > 0".into())
    );
    assert_eq!(tank, before);
}

#[test]
fn settable_rows_round_trip_through_the_state_bytes_in_table_order() {
    let mut tank = Tank::new();
    tank.set_real(LEVEL, 0.25).unwrap();
    tank.set_real(CAPACITY, 3.0).unwrap();
    tank.set_boolean(OPEN, false).unwrap();
    let mut bytes = Vec::new();
    tank.serialize(&mut bytes);
    // level and capacity as f64, open as one byte; the outputs are not stored.
    assert_eq!(bytes.len(), 8 + 8 + 1);
    assert_eq!(bytes[..8], 0.25f64.to_bits().to_le_bytes());
    assert_eq!(Tank::deserialize(&bytes), Ok(tank));
    assert!(Tank::deserialize(&bytes[..16]).is_err());
}

#[test]
fn every_row_of_the_tank_fits_its_accessor() {
    assert_eq!(misfits::<Tank>(), Vec::<String>::new());
}

/// Accessors that do not fit the tank's rows: each misfit is named.
#[test]
fn misfits_name_the_row_and_what_is_wrong() {
    let shifted = |vr| match vr {
        LEVEL => Some(Access::<Tank>::RealOf(|_| 0.0)),
        CAPACITY => Some(Access::BooleanOf(|_| true)),
        _ => None,
    };
    assert_eq!(
        misfits_of(&VARIABLES, shifted),
        [
            "level: a read-only accessor on a Input row",
            "capacity: a Boolean accessor on a Real row",
            "capacity: a read-only accessor on a Parameter row",
            "open: no accessor",
            "full: no accessor",
            "spare: no accessor",
        ]
    );
}
