"""Seed derivation: every stochastic result is a function of (seed, scene, parameters, replicate).

A generator is built from ``numpy.random.SeedSequence(entropy=seed, spawn_key=key)`` where the spawn
key is a tuple of 32-bit words derived deterministically from the given keys. The numbers therefore
do not depend on ``--cores``, on how an ensemble is split into jobs, or on the order jobs run in.

>>> a = generator(7, "tunnel", 0.3, 12).random()
>>> b = generator(7, "tunnel", 0.3, 12).random()
>>> a == b
True
"""

from __future__ import annotations

import hashlib
import struct

import numpy as np

Key = str | int | float


def _key_word(key: Key) -> int:
    """Map one key (string, int or float) to a 32-bit word, independent of platform and session."""
    if isinstance(key, bool):
        raise TypeError(f"seed key {key!r}: booleans are ambiguous, use an int or a string")
    if isinstance(key, (int, np.integer)):
        if 0 <= int(key) < 2**31:
            return int(key)
        payload = b"i" + str(int(key)).encode()
    elif isinstance(key, (float, np.floating)):
        payload = b"f" + struct.pack("<d", float(key))
    elif isinstance(key, str):
        payload = b"s" + key.encode()
    else:
        raise TypeError(f"seed key {key!r} has type {type(key).__name__}; use str, int or float")
    # strings and floats land in the upper half so they never collide with small ints
    return 2**31 + int.from_bytes(hashlib.sha256(payload).digest()[:4], "little") % 2**31


def seed_sequence(seed: int, *keys: Key) -> np.random.SeedSequence:
    """The SeedSequence for ``keys`` (scene name, parameter values, replicate index) under ``seed``."""
    if not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    return np.random.SeedSequence(entropy=int(seed), spawn_key=tuple(_key_word(k) for k in keys))


def generator(seed: int, *keys: Key) -> np.random.Generator:
    """A PCG64 generator for ``keys`` under the global ``seed``."""
    return np.random.Generator(np.random.PCG64(seed_sequence(seed, *keys)))


def kernel_seed(seed: int, *keys: Key) -> int:
    """A uint63 seed for a numba kernel's own generator, derived like :func:`generator`."""
    return int(seed_sequence(seed, *keys).generate_state(1, dtype=np.uint64)[0] >> np.uint64(1))
