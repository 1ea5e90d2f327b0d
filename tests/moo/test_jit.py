"""cell.moo's compiled kernels (numba) are imported only by the code that runs them."""

import subprocess
import sys


def test_importing_cell_and_its_cli_does_not_import_numba():
    code = ("import sys, cell, cell.cli, cell.moo, cell.bench.moo; "
            "import numpy as np; from cell.moo import get_problem; get_problem('ZDT1').evaluate(np.zeros((2, 30))); "
            "print('numba' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


def test_the_kernels_load_when_an_optimiser_runs():
    code = ("import sys; from cell.moo import minimize, get_problem; "
            "minimize(get_problem('SCH'), 'nsga2', pop_size=20, n_iter=3, seed=0); print('numba' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "True"


def test_the_bucket_argsort_is_numpys_stable_argsort():
    """Equal values by index, -0.0 equal to 0.0, ±inf at the ends, clustered values (full buckets),
    integers, a subnormal or an overflowing range (a DTLZ4 run's last front: 0 and 3.8e-315), sizes
    0-300."""
    import numpy as np

    from cell.moo._jit import argsort

    rng = np.random.default_rng(0)
    cases = [np.zeros(0), np.ones(1), np.ones(7), np.arange(5)[::-1].copy(), rng.integers(0, 4, 200),
             np.array([0.0, 3.8e-315]), np.array([1e-310, 0.0, 5e-324, 1e-310]), np.array([-1e308, 1e308, 0.0])]
    for _ in range(300):
        n = int(rng.integers(0, 300))
        x = rng.random(n) ** int(rng.integers(1, 12))  # up to very crowded near 0
        kind = int(rng.integers(0, 4))
        if kind == 1:
            x = np.floor(x * 5)
        elif kind == 2:
            x = np.where(rng.random(n) < 0.3, -0.0, x - 0.5)
        elif kind == 3:
            x[rng.random(n) < 0.1] = np.inf
            x[rng.random(n) < 0.1] = -np.inf
        cases.append(x)
    for x in cases:
        np.testing.assert_array_equal(argsort(x), np.argsort(x, kind="stable"))
