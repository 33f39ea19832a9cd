"""The draws of docs/ensembles.md ("The draws"): every drawn value is a pure function of
(seed, case index i, variable name), computed with 64-bit unsigned wrapping arithmetic.

Python ints are unbounded, so every product and sum is masked to 64 bits (MASK); the floating
point steps are written in the doc's order of operations (left to right, as in the table), with
math.log, math.sqrt and math.cos, so that the Rust engine's f64 arithmetic gives the same bits."""

from __future__ import annotations

import math

MASK = (1 << 64) - 1
TWO_PI = 6.283185307179586  # docs/ensembles.md: "2π = 6.283185307179586"
TWO_POW_M53 = 2.0 ** -53


def mix(z: int) -> int:
    """SplitMix64's output function (docs/ensembles.md, mix(z))."""
    z = (z + 0x9E3779B97F4A7C15) & MASK
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return z ^ (z >> 31)


def fnv(name: str) -> int:
    """FNV-1a 64 of the name's UTF-8 bytes (docs/ensembles.md, fnv(s))."""
    h = 0xCBF29CE484222325
    for byte in name.encode("utf-8"):
        h = ((h ^ byte) * 0x100000001B3) & MASK
    return h


def u(seed: int, i: int, name: str, k: int) -> float:
    """u_k(i, name) in [0, 1): the top 53 bits of the mixed word, times 2^-53 (exact)."""
    z = mix(mix(mix(mix(seed) ^ i) ^ fnv(name)) ^ k)
    return (z >> 11) * TWO_POW_M53


def uniform(a: float, b: float, seed: int, i: int, name: str) -> float:
    """uniform = [a, b]: a + (b − a) u₀."""
    return a + (b - a) * u(seed, i, name, 0)


def normal(mu: float, sigma: float, seed: int, i: int, name: str) -> float:
    """normal = [μ, σ]: μ + σ √(−2 ln(1 − u₀)) cos(2π u₁), evaluated left to right:
    mu + ((sigma * sqrt(-2 * log(1 - u0))) * cos(TWO_PI * u1))."""
    u0 = u(seed, i, name, 0)
    u1 = u(seed, i, name, 1)
    return mu + sigma * math.sqrt(-2.0 * math.log(1.0 - u0)) * math.cos(TWO_PI * u1)


def pick(n: int, seed: int, i: int, name: str) -> int:
    """list = [v₀, …, vₙ₋₁]: the index ⌊n u₀⌋ (n u₀ < n for every n < 2⁵³; min() only guards)."""
    return min(int(math.floor(n * u(seed, i, name, 0))), n - 1)
