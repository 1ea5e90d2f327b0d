"""Indicators against values worked out by hand on tiny fronts."""

import numpy as np
import pytest

from cell.errors import InputError
from cell.moo.indicators import gd, hv, igd, spacing


def test_gd_and_igd_by_hand():
    F = np.array([[0.0, 1.0], [1.0, 0.0]])
    P = np.array([[0.0, 0.5], [0.5, 0.0], [0.25, 0.25]])
    # GD: each point of F is 0.5 from its nearest P point: sqrt(0.25 + 0.25) / 2
    assert gd(F, P) == pytest.approx(np.sqrt(0.5) / 2)
    # IGD: (0.5 + 0.5 + |(0.25, 0.25) - (0, 1)| = sqrt(0.0625 + 0.5625)) / 3
    assert igd(F, P) == pytest.approx((1.0 + np.sqrt(0.625)) / 3)
    assert gd(P, P) == 0.0 and igd(P, P) == 0.0


def test_spacing_by_hand():
    # L1 nearest-neighbour distances 2, 2, 3: mean 7/3, SP = sqrt(((1/3)^2 * 2 + (2/3)^2) / 2)
    F = np.array([[0.0, 2.0], [1.0, 1.0], [3.0, 0.0]])
    assert spacing(F) == pytest.approx(np.sqrt((2 / 9 + 4 / 9) / 2))
    even = np.column_stack([np.linspace(0, 1, 11), np.linspace(1, 0, 11)])
    assert spacing(even) == pytest.approx(0.0, abs=1e-12)
    assert np.isnan(spacing(F[:1]))


def test_hypervolume_by_hand():
    F = np.array([[0.0, 1.0], [1.0, 0.0]])
    assert hv(F, [2.0, 2.0]) == pytest.approx(3.0)  # 2 + 2 - overlap 1
    assert hv([[1.0, 1.0, 1.0]], [2.0, 3.0, 4.0]) == pytest.approx(6.0)
    assert hv([[3.0, 0.0]], [2.0, 2.0]) == 0.0  # outside the reference box


def test_indicator_inputs_are_checked():
    with pytest.raises(InputError, match="P must be"):
        gd([[0.0, 1.0]], [[0.0, 1.0, 2.0]])
    with pytest.raises(InputError, match="not finite"):
        igd([[np.inf, 1.0]], [[0.0, 1.0]])
    with pytest.raises(InputError, match="ref"):
        hv([[0.0, 1.0]], [1.0])
