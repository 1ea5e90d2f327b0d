"""MOGWO's compiled move (cell.moo._jit_swarm.move_pack) against the rule written in numpy."""

import numpy as np


def test_move_pack_is_the_grey_wolf_rule_in_float32_coefficients():
    from cell.moo._jit_swarm import move_pack

    rng = np.random.default_rng(0)
    n, d, k = 30, 4, 12
    xl, xu = np.zeros(d), np.full(d, 2.0)
    leaders = rng.random((k, d)) * 2.0
    X = rng.random((n, d)) * 2.0
    lead = rng.integers(0, k, (3, n))
    u = rng.integers(0, 1 << 16, (2, 3, n, d)).astype(np.uint16)
    bounded = 0
    for a in (2.0, 0.7, 0.0):
        A = np.multiply(u[0], a / 32768.0, dtype=np.float32) + np.float32(a / 65536.0 - a)
        C = np.multiply(u[1], 1.0 / 32768.0, dtype=np.float32) + np.float32(1.0 / 65536.0)
        L = leaders[lead]
        D = L - np.abs(C * L - X) * A
        expected = np.clip((D[0] + D[1] + D[2]) * (1.0 / 3.0), xl, xu)
        move_pack(X, leaders, lead, u, a, xl, xu)
        np.testing.assert_array_equal(X, expected)
        bounded += ((X == 0.0) | (X == 2.0)).sum()
    assert 0 < bounded < X.size  # the clipping took part
