//! The interface GUID: a 128-bit FNV-1a hash of every interface-relevant field.

use crate::{BaseType, Dependencies, Enumeration, ModelInfo, Unit, Variable};

/// `each!(x in slice => body)`: `for x in slice { body }` for a `const fn` (no iterators there),
/// `x` a reference to each element.
macro_rules! each {
    ($x:ident in $slice:expr => $body:expr) => {{
        let slice = $slice;
        let mut i = 0;
        while i < slice.len() {
            let $x = &slice[i];
            $body;
            i += 1;
        }
    }};
}

/// FNV-1a with the 128-bit parameters (offset basis and prime of the FNV specification).
struct Fnv1a128(u128);

impl Fnv1a128 {
    const OFFSET_BASIS: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    const PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;

    const fn new() -> Self {
        Fnv1a128(Self::OFFSET_BASIS)
    }

    const fn bytes(&mut self, bytes: &[u8]) {
        let mut i = 0;
        while i < bytes.len() {
            self.0 ^= bytes[i] as u128;
            self.0 = self.0.wrapping_mul(Self::PRIME);
            i += 1;
        }
    }

    /// A length-prefixed field, so that ("ab", "c") and ("a", "bc") hash differently.
    const fn field(&mut self, bytes: &[u8]) {
        self.bytes(&(bytes.len() as u64).to_le_bytes());
        self.bytes(bytes);
    }

    const fn str(&mut self, s: &str) {
        self.field(s.as_bytes());
    }

    const fn u64(&mut self, x: u64) {
        self.field(&x.to_le_bytes());
    }

    const fn f64(&mut self, x: f64) {
        self.field(&x.to_bits().to_le_bytes());
    }

    const fn opt_f64(&mut self, x: Option<f64>) {
        match x {
            None => self.u64(0),
            Some(x) => {
                self.u64(1);
                self.f64(x);
            }
        }
    }

    const fn opt_str(&mut self, x: Option<&str>) {
        match x {
            None => self.u64(0),
            Some(s) => {
                self.u64(1);
                self.str(s);
            }
        }
    }

    const fn bool(&mut self, x: bool) {
        self.u64(x as u64);
    }

    /// A count of what follows.
    const fn len(&mut self, n: usize) {
        self.u64(n as u64);
    }

    const fn strs(&mut self, xs: &[&str]) {
        each!(x in xs => self.str(x));
    }

    const fn f64s(&mut self, xs: &[f64]) {
        each!(x in xs => self.f64(*x));
    }

    const fn bools(&mut self, xs: &[bool]) {
        each!(x in xs => self.bool(*x));
    }

    const fn u32s(&mut self, xs: &[u32]) {
        each!(x in xs => self.u64(*x as u64));
    }

    /// Every attribute of a variable.
    const fn variable(&mut self, v: &Variable) {
        self.str(v.name);
        self.u64(v.value_reference as u64);
        match v.base_type {
            BaseType::Real => self.u64(1),
            BaseType::Integer => self.u64(2),
            BaseType::Boolean => self.u64(3),
            BaseType::Enumeration(i) => self.u32s(&[4, i as u32]),
        }
        self.str(v.causality.as_str());
        self.str(v.variability.as_str());
        self.opt_str(v.initial.as_str());
        self.opt_f64(v.start);
        self.opt_str(v.unit);
        self.opt_f64(v.min);
        self.opt_f64(v.max);
        self.opt_f64(v.nominal);
        self.str(v.description);
        match v.dependencies {
            Dependencies::All => self.u64(u64::MAX),
            Dependencies::Only(vrs) => {
                self.len(vrs.len());
                self.u32s(vrs);
            }
        }
    }
}

/// An interface GUID, `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}` (lower-case hex), as computed by
/// [`interface_guid`] (in a `const`: the library's GUID and the one its modelDescription.xml
/// states are this one value).
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Guid([u8; 38]);

impl Guid {
    /// The GUID's text.
    pub const fn as_str(&self) -> &str {
        match core::str::from_utf8(&self.0) {
            Ok(s) => s,
            Err(_) => panic!("a GUID is ASCII"),
        }
    }
}

impl std::fmt::Display for Guid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::fmt::Debug for Guid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl PartialEq<&str> for Guid {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}

/// The GUID of an FMU interface (the FMI 2.0 `guid`, the FMI 3.0 `instantiationToken`).
///
/// Every field that the modelDescription.xml carries enters the hash (names, value references,
/// types, causality, variability, initial, start, min, max, nominal, units, descriptions,
/// dependencies, enumerations, capability flags, default experiment, log categories), so the
/// GUID changes whenever the interface changes and stays the same across builds otherwise.
/// The generation time does not enter it. A `const fn`: the library evaluates it at compile
/// time, the XML writers at run time, from the same table.
pub const fn interface_guid(
    info: &ModelInfo,
    variables: &[Variable],
    enumerations: &[Enumeration],
    units: &[Unit],
) -> Guid {
    let mut h = Fnv1a128::new();
    h.str("fmi2-interface-v1");

    let texts = [
        info.model_name,
        info.model_identifier,
        info.description,
        info.version,
    ];
    h.strs(&texts);
    h.strs(&[
        info.author,
        info.copyright,
        info.license,
        info.generation_tool,
    ]);
    let e = &info.default_experiment;
    h.f64s(&[e.start_time, e.stop_time, e.step_size, e.tolerance]);
    match &info.co_simulation {
        None => h.u64(0),
        Some(cs) => {
            h.u64(1);
            h.bools(&[
                cs.can_handle_variable_communication_step_size,
                cs.can_interpolate_inputs,
            ]);
            h.u64(cs.max_output_derivative_order as u64);
            let (once, memory) = (
                cs.can_be_instantiated_only_once_per_process,
                cs.can_not_use_memory_management_functions,
            );
            h.bools(&[cs.can_run_asynchronuously, once, memory]);
            let state = [cs.can_get_and_set_fmu_state, cs.can_serialize_fmu_state];
            h.bools(&state);
            h.bool(cs.provides_directional_derivative);
        }
    }
    match &info.model_exchange {
        None => h.u64(0),
        Some(me) => {
            h.u64(1);
            h.bool(me.completed_integrator_step_not_needed);
            let once = me.can_be_instantiated_only_once_per_process;
            h.bools(&[once, me.can_not_use_memory_management_functions]);
            h.bools(&[me.can_get_and_set_fmu_state, me.can_serialize_fmu_state]);
            h.bool(me.provides_directional_derivative);
        }
    }
    h.len(info.log_categories.len());
    each!(c in info.log_categories => h.strs(&[c.name, c.description]));
    h.u64(info.number_of_event_indicators as u64);
    h.len(info.continuous_states.len());
    each!(s in info.continuous_states => h.u32s(&[s.state, s.derivative]));
    h.len(info.real_types.len());
    each!(t in info.real_types => h.strs(&[t.name, t.quantity, t.unit]));

    h.len(units.len());
    each!(u in units => {
        h.str(u.name);
        match u.base {
            None => h.u64(0),
            Some(exponents) => {
                h.u64(1);
                each!(x in &exponents => h.u64(*x as u64));
            }
        }
    });

    h.len(enumerations.len());
    each!(en in enumerations => {
        h.strs(&[en.name, en.description]);
        h.len(en.items.len());
        each!(item in en.items => {
            h.str(item.0);
            h.u64(item.1 as u64);
            h.str(item.2);
        });
    });

    h.len(variables.len());
    each!(v in variables => h.variable(v));

    format_guid(h.0)
}

/// `{8-4-4-4-12}` hex digits of a 128-bit value, most significant first.
const fn format_guid(x: u128) -> Guid {
    const HEX: &[u8; 16] = b"0123456789abcdef";
    let mut out = [0u8; 38];
    out[0] = b'{';
    out[37] = b'}';
    let mut digit = 0; // 0..32, most significant first
    let mut pos = 1;
    while digit < 32 {
        if digit == 8 || digit == 12 || digit == 16 || digit == 20 {
            out[pos] = b'-';
            pos += 1;
        }
        let nibble = (x >> (4 * (31 - digit))) & 0xf;
        out[pos] = HEX[nibble as usize];
        pos += 1;
        digit += 1;
    }
    Guid(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_128_matches_the_published_empty_and_a_vectors() {
        // FNV-1a 128 of "" is the offset basis; of "a" it is d228cb696f1a8caf78912b704e4a8964
        // (FNV reference test vectors).
        let h = Fnv1a128::new();
        assert_eq!(h.0, Fnv1a128::OFFSET_BASIS);
        let mut h = Fnv1a128::new();
        h.bytes(b"a");
        assert_eq!(h.0, 0xd228_cb69_6f1a_8caf_7891_2b70_4e4a_8964);
    }

    #[test]
    fn guid_format_is_8_4_4_4_12() {
        let g = format_guid(0x0123_4567_89ab_cdef_0011_2233_4455_6677);
        assert_eq!(g.as_str(), "{01234567-89ab-cdef-0011-223344556677}");
    }
}
