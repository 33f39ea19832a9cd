"""The draws of docs/ensembles.md ("The draws"): SplitMix64's output function, FNV-1a 64, u_k and
the three distributions, as pure functions of (seed, case, name)."""

import math
import random
from pathlib import Path

import pytest

from rotor_tools.ensemble import draws
from rotor_tools.ensemble import spec as spec_mod

M = 2 ** 64


def test_mix_matches_the_formula_and_splitmix64s_first_output():
    # By hand from the doc's mix(z), modulo 2^64 written out.
    z = (0 + 0x9E3779B97F4A7C15) % M
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) % M
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) % M
    z = z ^ (z >> 31)
    assert draws.mix(0) == z
    # SplitMix64 seeded with 0 (Vigna's splitmix64.c): its first output is 0xE220A8397B1DCDAF.
    assert draws.mix(0) == 0xE220A8397B1DCDAF
    assert 0 <= draws.mix(M - 1) < M  # wraps: the sum overflows


def test_fnv_is_fnv1a_64():
    # FNV-1a 64 test vectors (Fowler/Noll/Vo): "" is the offset basis, "a" is 0xAF63DC4C8601EC8C.
    assert draws.fnv("") == 0xCBF29CE484222325
    assert draws.fnv("a") == 0xAF63DC4C8601EC8C
    h = 0xCBF29CE484222325
    for b in "contact.mu".encode():
        h = ((h ^ b) * 0x100000001B3) % M
    assert draws.fnv("contact.mu") == h


def test_u_is_the_top_53_bits_of_the_mixed_word():
    seed, i, name, k = 1, 7, "rotor.theta", 1
    z = draws.mix(draws.mix(draws.mix(draws.mix(seed) ^ i) ^ draws.fnv(name)) ^ k)
    assert draws.u(seed, i, name, k) == (z >> 11) / 2 ** 53
    assert draws.u(seed, i, name, 0) != draws.u(seed, i, name, 1)


def test_the_distributions_by_the_formulas():
    seed, i, name = 3, 11, "contact.mu"
    u0, u1 = draws.u(seed, i, name, 0), draws.u(seed, i, name, 1)
    assert draws.uniform(2.0, 5.0, seed, i, name) == 2.0 + (5.0 - 2.0) * u0
    expected = 0.015 + 0.002 * math.sqrt(-2.0 * math.log(1.0 - u0)) * math.cos(6.283185307179586 * u1)
    assert draws.normal(0.015, 0.002, seed, i, name) == expected
    assert draws.pick(3, seed, i, name) == math.floor(3 * u0)


def test_the_ranges():
    values = [draws.uniform(-1.0, 2.0, 5, i, "x") for i in range(2000)]
    assert all(-1.0 <= v < 2.0 for v in values)
    assert min(values) < -0.9 and max(values) > 1.9
    picks = [draws.pick(3, 5, i, "x") for i in range(2000)]
    assert set(picks) == {0, 1, 2}
    us = [draws.u(5, i, "y", k) for i in range(2000) for k in range(2)]
    assert all(0.0 <= v < 1.0 for v in us)
    assert all(math.isfinite(draws.normal(0.0, 1.0, 5, i, "z")) for i in range(2000))


def test_a_normal_sample_has_its_mean_and_std_within_4_standard_errors():
    n, mu, sigma = 20000, 0.015, 0.002
    x = [draws.normal(mu, sigma, 1, i, "contact.mu") for i in range(n)]
    mean = sum(x) / n
    std = math.sqrt(sum((v - mean) ** 2 for v in x) / (n - 1))
    assert abs(mean - mu) < 4 * sigma / math.sqrt(n)
    assert abs(std - sigma) < 4 * sigma / math.sqrt(2 * (n - 1))


SPEC = (Path(__file__).parent / "fixtures" / "ensemble-draws.toml").read_text(encoding="utf-8")


def test_a_cases_values_do_not_depend_on_which_cases_run_or_their_order(model_description):
    spec = spec_mod.parse(SPEC, model_description)
    assert spec.total == 5 * 2 * 3
    forward = {i: spec.values(i) for i in range(spec.total)}
    order = list(range(spec.total))
    random.Random(0).shuffle(order)
    shuffled = {i: spec.values(i) for i in order}
    assert forward == shuffled
    again = spec_mod.parse(SPEC, model_description)  # a fresh parse, one case alone
    assert again.values(17) == forward[17]
    # The draw is keyed by the variable's name: the same name gives the same value whatever
    # else the file draws.
    alone = SPEC.replace('[draw."contact.law"]\nlist = ["linear", "hertz"]\n', "")
    assert spec_mod.parse(alone, model_description).values(17)["contact.mu"] == forward[17]["contact.mu"]
    assert forward[17]["contact.law"] in (1, 2)
    assert forward[17]["contact.mu"] == draws.normal(0.015, 0.002, 42, 17, "contact.mu")
