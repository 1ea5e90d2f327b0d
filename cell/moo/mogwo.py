"""MOGWO — multi-objective grey wolf optimiser (Mirjalili, Saremi, Mirjalili & Coelho 2016).

The pack keeps an external archive (`GridArchive`, as MOPSO's). Each iteration every wolf draws
its α, β and δ leaders from the archive by roulette on hypercube density (three different members
when the archive has three), and moves to the mean of

    X_k = X_leader_k − A_k · |C_k · X_leader_k − X|,   A = 2a·r1 − a,   C = 2·r2,   r1, r2 ~ U(0, 1),

per component, with a falling linearly from 2 to 0 over the run; positions are clipped to
[xl, xu]. The new positions are evaluated and offered to the archive.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cell.moo.archive import ArchiveOptions, GridArchive


@dataclass(frozen=True)
class MOGWOOptions(ArchiveOptions):
    """Options of `minimize(..., algorithm="mogwo")`; defaults after Mirjalili et al. (2016).

    The archive's (`ArchiveOptions`: the paper's nGrid = 10, α = 0.1), and a_start, a_end: the a
    schedule, linear.
    """

    a_start: float = 2.0
    a_end: float = 0.0


def run(problem, pop_size: int, n_iter: int, rng: np.random.Generator, options: MOGWOOptions):
    """Pack of `pop_size` for `n_iter` iterations (the first is the random initialisation).

    problem : a `Checked` problem. Returns the archive's (X, F).
    """
    xl, xu = problem.xl, problem.xu
    n, d = pop_size, problem.n_var
    archive = options.make_archive(pop_size, rng)
    X = xl + rng.random((n, d)) * (xu - xl)
    archive.update(X, problem.evaluate(X))
    T = max(n_iter - 1, 1)
    for t in range(1, n_iter):
        a = options.a_start - (options.a_start - options.a_end) * (t - 1) / T
        lead = _three_leaders(archive, n, options.pressure, rng)
        r = rng.random((2, 3, n, d), dtype=np.float32)  # coefficients only: single precision is plenty
        A = (2.0 * a) * r[0] - a
        Xl = archive.X[lead]  # (3, n, d)
        D = Xl * (2.0 * r[1])  # C·X_leader, in double precision
        D -= X
        np.abs(D, out=D)
        D *= A
        np.subtract(Xl, D, out=D)
        X = D.sum(axis=0)
        X *= 1.0 / 3.0
        np.minimum(np.maximum(X, xl, out=X), xu, out=X)
        archive.update(X, problem.evaluate(X))
    return archive.X, archive.F


def _three_leaders(archive: GridArchive, n: int, pressure: float, rng) -> np.ndarray:
    """(3, n) archive indices: α, β, δ for each wolf, different from each other when possible."""
    lead = archive.leaders(3 * n, pressure).reshape(3, n)
    if len(archive) >= 3:
        for _ in range(3):  # redraw clashes (the paper removes a chosen leader before the next draw)
            clash = (lead[1] == lead[0]) | (lead[2] == lead[0]) | (lead[2] == lead[1])
            if not clash.any():
                break
            k = int(clash.sum())
            redo = archive.leaders(2 * k, pressure).reshape(2, k)
            lead[1, clash], lead[2, clash] = redo[0], redo[1]
    return lead
