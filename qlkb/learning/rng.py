"""A small, portable random number generator: xoshiro128** (Blackman and Vigna, 2018).

The learner runs in compiled code and must give the same bytes for the same seed on every machine
and with every numba or numpy version, and a plain-Python reference must be able to draw the very
same numbers in the same order. So the generator is written here, in 32-bit words held in int64
with explicit masks: the same code is valid numba and valid Python. Its state is a numpy array of
four int64 words, advanced in place.
"""

from __future__ import annotations

import numpy as np

from qlkb._jit import njit

_M32 = 0xFFFFFFFF


def seed_state(seed: int) -> np.ndarray:
    """The generator state for ``seed`` (0 <= seed < 2**63), expanded with a splitmix64 sequence."""
    if not 0 <= seed < 2**63:
        raise ValueError(f"seed must be in [0, 2**63), not {seed}")
    m64 = (1 << 64) - 1
    x = seed
    words: list[int] = []
    while len(words) < 4:
        x = (x + 0x9E3779B97F4A7C15) & m64
        z = x
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & m64
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & m64
        z ^= z >> 31
        words.extend((z & _M32, z >> 32))
    if not any(words[:4]):
        words[0] = 1
    return np.array(words[:4], dtype=np.int64)


@njit(cache=True)
def _rotl(x: int, k: int) -> int:
    return ((x << k) | (x >> (32 - k))) & 0xFFFFFFFF


@njit(cache=True)
def next_u32(s: np.ndarray) -> int:
    """The next 32-bit output; advances the state ``s`` in place."""
    s0 = s[0]
    s1 = s[1]
    s2 = s[2]
    s3 = s[3]
    result = (_rotl((s1 * 5) & 0xFFFFFFFF, 7) * 9) & 0xFFFFFFFF
    t = (s1 << 9) & 0xFFFFFFFF
    s2 ^= s0
    s3 ^= s1
    s1 ^= s2
    s0 ^= s3
    s2 ^= t
    s3 = _rotl(s3, 11)
    s[0] = s0
    s[1] = s1
    s[2] = s2
    s[3] = s3
    return result


@njit(cache=True)
def uniform(s: np.ndarray) -> float:
    """A float in [0, 1) with 53 random bits (two 32-bit draws)."""
    a = next_u32(s) >> 5
    b = next_u32(s) >> 6
    return (a * 67108864.0 + b) * (1.0 / 9007199254740992.0)


@njit(cache=True)
def below(s: np.ndarray, n: int) -> int:
    """An integer in [0, n), 1 <= n <= 2**16, with a bias below 2**-16 (none for powers of two)."""
    return (next_u32(s) * n) >> 32
