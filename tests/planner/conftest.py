import functools

import pytest

import cell


@functools.cache
def _plan(scenario: str, robot: str):
    return cell.plan(scenario, robot=robot)


@pytest.fixture(scope="session")
def planned():
    """`planned(scenario, robot)`: one plan per pair for the whole session (planning is deterministic)."""
    return _plan
