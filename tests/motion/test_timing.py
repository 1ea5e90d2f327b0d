"""`cell.motion.timing`: the closed-form timing of a straight segment is TOPP-RA's answer."""

import numpy as np

from cell.motion.sweep import link_radii, sweep
from cell.motion.timing import time_path
from cell.reach.robots import robot


def test_a_straight_segment_is_timed_as_topp_ra_times_it_and_within_the_limits():
    r = robot("ur10")
    q0 = np.array(r.q_home, dtype=float)
    q1 = q0.copy()
    q1[r.arm_q] += [0.9, -0.4, 0.6, 0.3, -0.8, 1.2]
    vmax = 0.5 * np.asarray(r.model.velocityLimit, dtype=float)
    amax = np.full(r.model.nq, 2.0)
    radii = link_radii(r)
    kw = dict(vmax=vmax, amax=amax, radii=radii, step=0.01)
    closed = time_path(r, np.array([q0, q1]), **kw)
    topp = time_path(r, np.array([q0, 0.5 * (q0 + q1), q1]), **kw)       # three collinear waypoints: TOPP-RA
    assert closed.duration <= topp.duration
    assert closed.duration >= 0.97 * topp.duration
    np.testing.assert_array_equal(closed.q[[0, -1]], [q0, q1])
    assert np.all(np.diff(closed.t) > 0)
    assert np.all(np.abs(closed.qd) <= vmax + 1e-12)
    assert np.all(closed.qd[[0, -1]] == 0)
    assert sweep(radii, closed.q).max() <= 0.01 + 1e-12
    acc = np.diff(closed.qd, axis=0) / np.diff(closed.t)[:, None]     # the profile is piecewise linear
    assert np.all(np.abs(acc) <= amax + 1e-9)
