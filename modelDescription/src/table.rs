//! The form of an FMU's variable table: [`variable_table!`](crate::variable_table), the
//! value-reference index [`RowIndex`] and the `const fn`s that derive from a table what code
//! would otherwise restate (a row's start value, the continuous-state/derivative pairs).
//!
//! Each row of a table is its value-reference constant, a [`Variable`] and the row's
//! accessor, the one piece of code that reads or writes the variable in the model:
//! `NAME = vr: row => accessor`. The table is compiled once, in the FMU's library, with its
//! accessors (docs/architecture.md, "Adding a variable").

use crate::{ContinuousState, Variable};

/// Declares the variable table of an FMU from rows `NAME = value_reference: variable =>
/// accessor`: `variable_table!(accessors: A; rows…)` defines
/// - `pub mod vr` with one `pub const NAME: u32` per row,
/// - `pub const VARIABLES: &[Variable]`, each row's variable with its value reference,
/// - `pub const ACCESSORS: &[A]`, the accessors in the same order,
///
/// and fails to compile if two rows share a value reference ([`check_value_references`]).
#[macro_export]
macro_rules! variable_table {
    (accessors: $accessor:ty; $($name:ident = $vr:literal : $row:expr => $access:expr),* $(,)?) => {
        /// Value references, one named constant per row of [`VARIABLES`].
        pub mod vr {
            $(pub const $name: u32 = $vr;)*
        }
        /// The variable table: the single source of truth for the interface.
        pub const VARIABLES: &[$crate::Variable] = &[$(($row).at(vr::$name)),*];
        /// The accessor of each row of [`VARIABLES`], in the same order.
        pub const ACCESSORS: &[$accessor] = &[$($access),*];
        const _: () = $crate::check_value_references(VARIABLES);
    };
}

/// Panics (a compile error when evaluated in a `const`) if two rows share a value reference.
pub const fn check_value_references(variables: &[Variable]) {
    let mut i = 0;
    while i < variables.len() {
        let mut j = i + 1;
        while j < variables.len() {
            assert!(
                variables[i].value_reference != variables[j].value_reference,
                "two rows of the variable table share a value reference"
            );
            j += 1;
        }
        i += 1;
    }
}

/// `a == b`, usable in a constant.
pub const fn str_eq(a: &str, b: &str) -> bool {
    bytes_eq(a.as_bytes(), b.as_bytes())
}

/// The row of `variables` with value reference `vr`; panics (a compile error in a `const`)
/// if there is none.
pub const fn row(variables: &[Variable], vr: u32) -> &Variable {
    let mut i = 0;
    while i < variables.len() {
        if variables[i].value_reference == vr {
            return &variables[i];
        }
        i += 1;
    }
    panic!("no row has this value reference")
}

/// The start value of the row with value reference `vr` (panics if it has none).
pub const fn start_of(variables: &[Variable], vr: u32) -> f64 {
    match row(variables, vr).start {
        Some(start) => start,
        None => panic!("the row has no start value"),
    }
}

/// `name` without `der(` and `)` if it is the name of a first derivative, `der(x)`.
const fn derivative_of(name: &str) -> Option<&[u8]> {
    let b = name.as_bytes();
    let prefix = b.len() > 5 && b[0] == b'd' && b[1] == b'e' && b[2] == b'r' && b[3] == b'(';
    if prefix && b[b.len() - 1] == b')' {
        let (_, rest) = b.split_at(4);
        let (inner, _) = rest.split_at(rest.len() - 1);
        return Some(inner);
    }
    None
}

const fn bytes_eq(a: &[u8], b: &[u8]) -> bool {
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// How many rows of `variables` are derivatives `der(x)` of a continuous state.
pub const fn count_derivatives(variables: &[Variable]) -> usize {
    let mut n = 0;
    let mut i = 0;
    while i < variables.len() {
        if derivative_of(variables[i].name).is_some() {
            n += 1;
        }
        i += 1;
    }
    n
}

/// The continuous states of a table: one pair per row `der(x)`, in the order of those rows,
/// pairing it with the row named `x`. `N` is [`count_derivatives`]; panics (a compile error
/// in a `const`) if `x` has no row.
pub const fn continuous_states<const N: usize>(variables: &[Variable]) -> [ContinuousState; N] {
    let mut pairs = [ContinuousState {
        state: 0,
        derivative: 0,
    }; N];
    let mut n = 0;
    let mut i = 0;
    while i < variables.len() {
        if let Some(state) = derivative_of(variables[i].name) {
            let mut j = 0;
            while j < variables.len() && !bytes_eq(variables[j].name.as_bytes(), state) {
                j += 1;
            }
            assert!(j < variables.len(), "der(x) without a row x");
            pairs[n] = ContinuousState {
                state: variables[j].value_reference,
                derivative: variables[i].value_reference,
            };
            n += 1;
        }
        i += 1;
    }
    assert!(n == N, "N is not the number of der(x) rows");
    pairs
}

/// Row of a table by value reference, built at compile time. The tables of this project use
/// one numbering space for all base types (FMI 2.0 allows one per type), so a value
/// reference names one row.
#[derive(Clone, Copy, Debug)]
pub struct RowIndex<const N: usize> {
    rows: [u16; N],
}

const NO_ROW: u16 = u16::MAX;

impl<const N: usize> RowIndex<N> {
    /// The index of `variables`. Fails to compile (when evaluated in a `const`) if a value
    /// reference is `N` or more or two rows share one.
    pub const fn new(variables: &[Variable]) -> Self {
        let mut rows = [NO_ROW; N];
        let mut i = 0;
        while i < variables.len() {
            let vr = variables[i].value_reference as usize;
            assert!(vr < N, "a value reference exceeds the index size");
            assert!(rows[vr] == NO_ROW, "two rows share a value reference");
            rows[vr] = i as u16;
            i += 1;
        }
        RowIndex { rows }
    }

    /// The row of value reference `vr`.
    pub const fn row(&self, vr: u32) -> Option<usize> {
        let vr = vr as usize;
        if vr < N && self.rows[vr] != NO_ROW {
            Some(self.rows[vr] as usize)
        } else {
            None
        }
    }
}
