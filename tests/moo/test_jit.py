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
