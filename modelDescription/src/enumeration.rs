//! One declaration per enumeration ([`enumeration!`](crate::enumeration)): the Rust enum, its
//! FMI codes, item names and descriptions, and the FMI `Enumeration` type of the XML.

use crate::Enumeration;

/// A Rust enum declared with [`enumeration!`](crate::enumeration): its FMI type and codes.
pub trait Enumerated: Copy + PartialEq + 'static {
    /// The FMI type: its name, description and `(item name, code, description)` items, in
    /// the order of [`Self::ALL`].
    const ENUMERATION: Enumeration;
    /// Every value, in declaration order.
    const ALL: &'static [Self];

    /// The FMI code (the item's `value`).
    fn code(self) -> i32;

    /// The value of an FMI code.
    fn from_code(code: i32) -> Option<Self> {
        Self::ALL.iter().copied().find(|v| v.code() == code)
    }

    /// The item name (as in the XML, e.g. `hertz`).
    fn name(self) -> &'static str {
        let i = Self::ALL.iter().position(|v| *v == self).unwrap_or(0);
        Self::ENUMERATION.items[i].0
    }

    /// The value whose item name is `name`.
    fn named(name: &str) -> Option<Self> {
        let i = Self::ENUMERATION
            .items
            .iter()
            .position(|item| item.0 == name)?;
        Some(Self::ALL[i])
    }

    /// The codes with their names, `1 (linear), 2 (hertz)`.
    fn code_list() -> String {
        let list: Vec<String> = Self::ENUMERATION
            .items
            .iter()
            .map(|(name, code, _)| format!("{code} ({name})"))
            .collect();
        list.join(", ")
    }

    /// The value of `code` for the variable `variable`, or the refusal `contact.law = 5 is
    /// not one of 1 (linear), 2 (hertz)`.
    fn from_code_of(variable: &str, code: i32) -> Result<Self, String> {
        Self::from_code(code)
            .ok_or_else(|| format!("{variable} = {code} is not one of {}", Self::code_list()))
    }
}

/// A value a field holds before the table's start value is written into it.
pub trait Placeholder {
    const PLACEHOLDER: Self;
}

impl Placeholder for f64 {
    const PLACEHOLDER: Self = f64::NAN;
}

impl<const N: usize> Placeholder for [f64; N] {
    const PLACEHOLDER: Self = [f64::NAN; N];
}

/// Declares enums whose values are the items of FMI Enumeration types, one line each:
///
/// ```ignore
/// model_description::enumeration! {
///     /// How the bearing is mounted.
///     pub enum Mount: "Model.Mount", "How the auxiliary bearing is mounted" { Fixed = 1, "fixed", "Rigid"; Compliant = 2, "compliant", "On a spring-damper"; }
/// }
/// ```
///
/// gives each enum (`Clone, Copy, Debug, PartialEq, Eq`, `#[repr(i32)]`, its discriminants
/// the FMI codes, each variant documented by its item's description), its
/// [`Enumerated`](crate::Enumerated) implementation (`Mount::ENUMERATION` is the XML type) and
/// a `const fn code`. Further attributes (`#[derive(Default)]`, `#[default]` on a variant) are
/// the caller's; the first variant is the [`Placeholder`](crate::Placeholder).
#[macro_export]
macro_rules! enumeration {
    ($(
        $(#[$meta:meta])*
        $vis:vis enum $ty:ident : $type_name:literal, $type_description:literal {
            $( $(#[$vmeta:meta])* $variant:ident = $code:literal, $item:literal, $item_description:literal; )+
        }
    )+) => {$(
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        #[repr(i32)]
        $vis enum $ty {
            $( #[doc = $item_description] $(#[$vmeta])* $variant = $code, )+
        }

        impl $ty {
            /// The FMI code of this value.
            pub const fn code(self) -> i32 {
                self as i32
            }
        }

        impl $crate::Enumerated for $ty {
            const ENUMERATION: $crate::Enumeration = $crate::Enumeration {
                name: $type_name,
                description: $type_description,
                items: &[$(($item, $code, $item_description)),+],
            };
            const ALL: &'static [Self] = &[$($ty::$variant),+];
            fn code(self) -> i32 {
                self as i32
            }
        }

        impl $crate::Placeholder for $ty {
            const PLACEHOLDER: Self = <$ty as $crate::Enumerated>::ALL[0];
        }
    )+};
}

/// The index of the enumeration type named `name` in `enumerations` (an FMU's table of
/// types); panics (a compile error in a `const`) if there is none.
pub const fn enumeration_index(enumerations: &[Enumeration], name: &str) -> usize {
    let mut i = 0;
    while i < enumerations.len() {
        if crate::table::str_eq(enumerations[i].name, name) {
            return i;
        }
        i += 1;
    }
    panic!("no enumeration type of that name")
}
