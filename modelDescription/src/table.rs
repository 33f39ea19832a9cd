//! The form of an FMU's variable table: [`variable_table!`](crate::variable_table) and the
//! value-reference index [`RowIndex`].
//!
//! Each row of a table is a [`Variable`] followed by its accessor, the one piece of code that
//! reads or writes the variable in the model: `row => accessor`. A new variable is one edit,
//! and a row without an accessor does not compile. The FMU's library compiles the table with
//! its accessors; its build script, which cannot see the library's types, compiles the same
//! file without them, to render modelDescription.xml (docs/architecture.md, "Adding a
//! variable").

use crate::Variable;

/// Declares the variable table of an FMU from rows `variable => accessor`:
/// `variable_table!(accessors: A; rows…)` defines `pub const VARIABLES: &[Variable]` and, in
/// the same order, `pub const ACCESSORS: &[A]`.
///
/// `ACCESSORS` exists only where the cfg `fmu_library` is set: in the FMU's library, whose
/// build script ([`fmu_build_script!`](crate::fmu_build_script)) sets it. The build script
/// compiles the same table file without it, so the accessors, which name the library's
/// types, are never compiled there.
#[macro_export]
macro_rules! variable_table {
    (accessors: $accessor:ty; $($row:expr => $access:expr),* $(,)?) => {
        /// The variable table: the single source of truth for the interface.
        pub const VARIABLES: &[$crate::Variable] = &[$($row),*];
        /// The accessor of each row of [`VARIABLES`], in the same order.
        #[cfg(fmu_library)]
        pub const ACCESSORS: &[$accessor] = &[$($access),*];
    };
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
