"""Seeds: results are functions of (seed, keys) only, never of order or job split."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tangle.rng import generator, kernel_seed, seed_sequence

keys = st.lists(st.one_of(st.integers(-10**12, 10**12), st.text(max_size=8),
                          st.floats(allow_nan=False)), max_size=4)


@given(seed=st.integers(0, 2**63), k=keys)
def test_same_keys_same_stream(seed, k):
    assert generator(seed, *k).integers(2**62) == generator(seed, *k).integers(2**62)


def test_streams_do_not_depend_on_order_of_creation_or_split():
    whole = [generator(5, "scene", 0.3, r).random(4) for r in range(10)]
    reversed_blocks = {r: generator(5, "scene", 0.3, r).random(4) for r in (9, 7, 3, 0, 8, 1, 2, 4, 6, 5)}
    for r in range(10):
        np.testing.assert_array_equal(whole[r], reversed_blocks[r])


def test_different_keys_give_different_streams():
    draws = {generator(1, *k).integers(2**62) for k in
             [("a",), ("b",), ("a", 1), ("a", 2), ("a", 1.0), ("a", "1"), (1, "a"), ()]}
    assert len(draws) == 8
    assert generator(1, "a").integers(2**62) != generator(2, "a").integers(2**62)


def test_kernel_seed_is_stable_and_fits_int64():
    s = kernel_seed(3, "tree", 4)
    assert s == kernel_seed(3, "tree", 4) and 0 <= s < 2**63


@pytest.mark.parametrize("bad", [-1, 1.5, True, "7"])
def test_bad_seed_rejected(bad):
    with pytest.raises((ValueError, TypeError)):
        seed_sequence(bad, "x")


def test_bad_key_type_rejected():
    with pytest.raises(TypeError, match="booleans"):
        generator(1, True)
    with pytest.raises(TypeError, match="use str, int or float"):
        generator(1, [1, 2])
