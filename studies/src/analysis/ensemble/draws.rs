//! The draws of an ensemble (docs/ensembles.md, "The draws"): a pure function of (seed, case
//! index, variable name), the same arithmetic as the Python engine's
//! `rotor_tools.ensemble.draws`, so that both draw the same values bit for bit.

/// SplitMix64's output function (wrapping 64-bit arithmetic).
pub fn mix(z: u64) -> u64 {
    let z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    let z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// FNV-1a 64 of `name`'s UTF-8 bytes.
pub fn fnv(name: &str) -> u64 {
    name.bytes().fold(0xCBF2_9CE4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01B3)
    })
}

/// u_k(i, name) in [0, 1): the k-th uniform of variable `name` in case `case`.
pub fn uniform01(seed: u64, case: u64, name: &str, k: u64) -> f64 {
    let h = mix(mix(mix(mix(seed) ^ case) ^ fnv(name)) ^ k);
    (h >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// 2π, the contract's 6.283185307179586 (the same double).
const TWO_PI: f64 = std::f64::consts::TAU;

/// A distribution of docs/ensembles.md over values of type `T`.
#[derive(Clone, Debug, PartialEq)]
pub enum Distribution<T> {
    /// a + (b − a) u₀.
    Uniform(f64, f64),
    /// μ + σ √(−2 ln(1 − u₀)) cos(2π u₁).
    Normal(f64, f64),
    /// v_⌊n u₀⌋.
    List(Vec<T>),
}

/// What a Real draw gives; `from_real` wraps it as a value of the variable.
impl<T: Clone> Distribution<T> {
    pub fn sample(&self, seed: u64, case: u64, name: &str, from_real: impl Fn(f64) -> T) -> T {
        let u0 = uniform01(seed, case, name, 0);
        match self {
            Distribution::Uniform(a, b) => from_real(a + (b - a) * u0),
            Distribution::Normal(mean, sd) => {
                let u1 = uniform01(seed, case, name, 1);
                from_real(mean + sd * (-2.0 * (1.0 - u0).ln()).sqrt() * (TWO_PI * u1).cos())
            }
            Distribution::List(values) => {
                values[((values.len() as f64 * u0) as usize).min(values.len() - 1)].clone()
            }
        }
    }
}
