"""MOPSO's compiled steps (cell.moo._jit_swarm) against the rules written in numpy."""

import numpy as np

from cell.moo.operators import coello_mutation


def _swarm(rng, n=40, d=5):
    xl, xu = -rng.random(d), 1.0 + rng.random(d)
    x, P, L = xl + rng.random((3, n, d)) * (xu - xl)
    return x, rng.normal(0.0, 1.0, (n, d)), P, L, xl, xu


def test_fly_is_the_velocity_rule_with_limits_and_bounces():
    from cell.moo._jit_swarm import fly

    rng = np.random.default_rng(0)
    for per_entry in (False, True):
        for vmax in (None, 0.3):
            x, v, P, L, xl, xu = _swarm(rng)
            n, d = x.shape
            inertia = rng.random((n, 1))
            cognitive, social = rng.random((2, n, d if per_entry else 1)) * 2.0
            vlim = np.full(d, np.inf) if vmax is None else vmax * (xu - xl)
            w = v * inertia + cognitive * (P - x) + social * (L - x)
            w = np.minimum(np.maximum(w, -vlim), vlim)
            y = x + w
            expected_x = np.clip(y, xl, xu)
            expected_v = np.where(expected_x != y, -w, w)
            assert (expected_x != y).any()  # some particles hit a bound
            fly(x, v, P, L, inertia, cognitive, social, vlim, xl, xu)
            np.testing.assert_array_equal(x, expected_x)
            np.testing.assert_array_equal(v, expected_v)


def test_keep_best_replaces_pbest_by_dominance_then_coin_and_inf_loses():
    from cell.moo._jit_swarm import keep_best

    rng = np.random.default_rng(1)
    n, m = 400, 2
    f = rng.integers(0, 3, (n, m)).astype(float)
    PF = rng.integers(0, 3, (n, m)).astype(float)
    f[rng.random((n, m)) < 0.1] = np.inf
    PF[rng.random((n, m)) < 0.1] = np.inf
    coin = rng.random(n) < 0.5
    x, P = rng.random((n, 3)), rng.random((n, 3))
    expected = []
    for i in range(n):
        bad_new, bad_old = np.isinf(f[i]).any(), np.isinf(PF[i]).any()
        if bad_new != bad_old:
            expected.append(bad_old)
        elif (f[i] <= PF[i]).all() and (f[i] < PF[i]).any():
            expected.append(True)
        elif (PF[i] <= f[i]).all() and (PF[i] < f[i]).any():
            expected.append(False)
        else:
            expected.append(bool(coin[i]))
    take = np.array(expected)[:, None]
    P_expected, PF_expected = np.where(take, x, P), np.where(take, f, PF)
    keep_best(x, f, P, PF, coin)
    np.testing.assert_array_equal(P, P_expected)
    np.testing.assert_array_equal(PF, PF_expected)
    assert 0 < take.sum() < n


def test_mutate_redraws_one_component_of_the_chosen_rows_within_the_rate():
    rng = np.random.default_rng(2)
    x, _, _, _, xl, xu = _swarm(rng, n=200)
    rate = 0.3
    draws = np.random.default_rng(3)
    who = np.flatnonzero(draws.random(len(x)) < rate)
    dim = draws.integers(0, x.shape[1], who.size)
    centre = x[who, dim]
    lo = np.maximum(centre - rate * (xu[dim] - xl[dim]), xl[dim])
    hi = np.minimum(centre + rate * (xu[dim] - xl[dim]), xu[dim])
    expected = x.copy()
    expected[who, dim] = lo + draws.random(who.size) * (hi - lo)
    before = x.copy()
    coello_mutation(x, rate, xl, xu, np.random.default_rng(3))
    np.testing.assert_array_equal(x, expected)
    assert 0 < who.size < len(x) and (x != before).sum() == who.size
