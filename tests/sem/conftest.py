"""Toy synthetic stacks shared by the SEM tests (generated once per session)."""

import pytest

from tangle.sem.synthetic import generate, toy_params


@pytest.fixture(scope="session")
def toy_stack():
    return generate(toy_params(side_um=28.0, voxel_um=0.5), seed=3, replicate=0, scene="test")


@pytest.fixture(scope="session")
def toy_training():
    return [
        generate(toy_params(side_um=28.0, voxel_um=0.5), seed=3, replicate=r, scene="train") for r in range(2)
    ]
